# Needs no extra: pip install coxswain
"""A Monte Carlo study with concurrent.futures: FT-ORDCL on Case 1 with random disturbance
scales and phases, the runs in parallel threads (coxswain.run releases the interpreter while
it simulates).

    python examples/python/monte_carlo.py [--runs 16] [--duration 60] [--workers 2]
"""

import argparse
import concurrent.futures
import math
import random
import statistics
import time

import coxswain


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=int, default=16)
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    scenarios = [
        {
            "duration": args.duration,
            "disturbance": {
                "disturbance_scale": rng.uniform(0.5, 1.5),
                "phase_shift": rng.uniform(0.0, 2 * math.pi),
            },
        }
        for _ in range(args.runs)
    ]
    start = time.perf_counter()
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.workers) as pool:
        results = list(pool.map(lambda s: coxswain.run(s, log_every=100), scenarios))
    elapsed = time.perf_counter() - start
    iae = [m for r in results if r.completed and (m := r.metrics["iae_z_e"]) is not None]
    failed = sum(not r.completed for r in results)
    print(f"{args.runs} runs of {args.duration:g} s on {args.workers} threads in {elapsed:.2f} s: "
          f"IAE of z_e median {statistics.median(iae):.2f} m·s, "
          f"range {min(iae):.2f}–{max(iae):.2f}, {failed} failed")


if __name__ == "__main__":
    main()
