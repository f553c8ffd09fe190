"""Benchmarks of the Python package (not tests: figures for the README).

    python crates/coxswain-py/bench.py

- `sim.step()` from a Python loop, the scenario's FT-ORDCL acting: steps per second;
- `sim.step(tau)` with `tau` a tuple from Python: steps per second;
- `coxswain.run` of the 300-s Case 1, without rows (`log_every` = N) and with every row as
  numpy arrays, against the CLI's own in-process run (`runner::execute` with no observer, in
  the same build): the minimum of repeated runs;
- the vector environment (with gymnasium installed): `TrackingVecEnv(64)` (one Rust call per
  step, the simulations split across the cores) against gymnasium's `SyncVectorEnv` of 8
  `TrackingEnv`s, in simulator steps per second (actions × environments × action_repeat),
  autoresets included.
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


def vector_steps_per_second(env, steps: int, repeat: int = 10) -> float:
    """Simulator steps per second of `steps` random actions on the vector environment `env`
    whose environments hold each action for `repeat` steps (the default 10); the best of
    three passes, the actions drawn beforehand."""
    import numpy as np

    n = env.action_space.shape[0]
    actions = np.random.default_rng(0).uniform(-1, 1, size=(steps, n, 2)).astype(np.float32)
    best = float("inf")
    for _ in range(3):
        env.reset(seed=0)
        start = time.perf_counter()
        for a in actions:
            env.step(a)
        best = min(best, time.perf_counter() - start)
    return steps * n * repeat / best


def vector_bench() -> None:
    try:
        import gymnasium
    except ImportError:
        print("vector environment: gymnasium is not installed")
        return
    import coxswain.gym  # noqa: F401

    native = coxswain.gym.TrackingVecEnv(64)
    print(f"TrackingVecEnv(64), native:        {vector_steps_per_second(native, 500):>10,.0f} simulator steps/s")
    sync = gymnasium.make_vec("coxswain/Tracking-v0", num_envs=8, vectorization_mode="sync")
    print(f"SyncVectorEnv of 8 TrackingEnv:    {vector_steps_per_second(sync, 100):>10,.0f} simulator steps/s")


def main() -> None:
    print(f"sim.step(), FT-ORDCL acting:       {steps_per_second(None):>10,.0f} steps/s")
    print(f"sim.step(tau), tau from Python:    {steps_per_second((0.0, 0.0)):>10,.0f} steps/s")
    cli = min(_coxswain._time_cli_execute(str(CASE1), REPEATS))
    bare = best_of(lambda: coxswain.run(CASE1, log_every=30000))
    full = best_of(lambda: coxswain.run(CASE1))
    print(f"CLI in process (runner::execute):  {cli * 1e3:>10.2f} ms")
    print(f"coxswain.run, 2 rows:              {bare * 1e3:>10.2f} ms ({bare / cli - 1:+.1%})")
    print(f"coxswain.run, 30,001 rows (numpy): {full * 1e3:>10.2f} ms ({full / cli - 1:+.1%})")
    vector_bench()


if __name__ == "__main__":
    main()
