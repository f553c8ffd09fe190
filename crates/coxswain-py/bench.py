"""Benchmarks of the Python package (not tests: figures for the README).

    python crates/coxswain-py/bench.py

- `sim.step()` from a Python loop, the scenario's FT-ORDCL acting: steps per second;
- `sim.step(tau)` with `tau` a tuple from Python: steps per second;
- `coxswain.run` of the 300-s Case 1, without rows (`log_every` = N) and with every row as
  numpy arrays, against the CLI's own in-process run (`runner::execute` with no observer, in
  the same build): the minimum of repeated runs.
"""

from __future__ import annotations

import time
from pathlib import Path

import coxswain
from coxswain import _coxswain

CASE1 = Path(__file__).resolve().parents[2] / "scenarios" / "case1.toml"
REPEATS = 15


def steps_per_second(tau) -> float:
    sim = coxswain.Simulation(CASE1)
    best = float("inf")
    for _ in range(5):
        sim.reset()
        step = sim.step
        n = sim.steps + 1
        start = time.perf_counter()
        if tau is None:
            for _ in range(n):
                step()
        else:
            for _ in range(n):
                step(tau)
        best = min(best, time.perf_counter() - start)
    return n / best


def best_of(f) -> float:
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    print(f"sim.step(), FT-ORDCL acting:       {steps_per_second(None):>10,.0f} steps/s")
    print(f"sim.step(tau), tau from Python:    {steps_per_second((0.0, 0.0)):>10,.0f} steps/s")
    cli = min(_coxswain._time_cli_execute(str(CASE1), REPEATS))
    bare = best_of(lambda: coxswain.run(CASE1, log_every=30000))
    full = best_of(lambda: coxswain.run(CASE1))
    print(f"CLI in process (runner::execute):  {cli * 1e3:>10.2f} ms")
    print(f"coxswain.run, 2 rows:              {bare * 1e3:>10.2f} ms ({bare / cli - 1:+.1%})")
    print(f"coxswain.run, 30,001 rows (numpy): {full * 1e3:>10.2f} ms ({full / cli - 1:+.1%})")


if __name__ == "__main__":
    main()
