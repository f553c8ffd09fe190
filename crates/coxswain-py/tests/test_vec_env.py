"""The native vector environment: N simulations stepped in one Rust call, bit for bit N
single `TrackingEnv`s with the same seeds and actions, with gymnasium's NEXT_STEP autoreset."""

from __future__ import annotations

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import coxswain.gym  # noqa: E402  (registers coxswain/Tracking-v0)
from coxswain.gym import TrackingEnv, TrackingVecEnv  # noqa: E402

# 2-s episodes (201 samples, 10 per action: 21 actions) whose yaw-rate bound 0.05 rad/s a
# random yaw moment can break (|τ_r| up to 1.5e7 N·m on m33 = 6.36e7 kg·m² turns at up to
# 0.24 rad/s², past 0.05 rad/s within a second): some episodes end in a fault, others at the
# horizon. Initial-state noise makes each seed's episode its own.
SCENARIO = {"duration": 2.0, "limits": {"max_yaw_rate": 0.05}}
KWARGS = {"initial_noise": (1.0, 1.0, 0.01, 0.1, 0.0, 0.0), "w_theta": 3.0}


def actions(rng: np.random.Generator, n: int) -> np.ndarray:
    """Uniform in [-1.2, 1.2]: some beyond the action space, to exercise the clipping."""
    return rng.uniform(-1.2, 1.2, size=(n, 2)).astype(np.float32)


def test_equals_single_envs_bit_for_bit() -> None:
    n, steps = 6, 70
    vec = TrackingVecEnv(n, SCENARIO, threads=2, **KWARGS)
    singles = [TrackingEnv(SCENARIO, **KWARGS) for _ in range(n)]
    obs, info = vec.reset(seed=11)
    assert np.array_equal(obs, np.stack([e.reset(seed=11 + i)[0] for i, e in enumerate(singles)]))
    assert np.array_equal(info["t"], np.zeros(n))
    rng = np.random.default_rng(3)
    done = [False] * n
    ended = {"terminated": 0, "truncated": 0, "autoreset": 0}
    for _ in range(steps):
        a = actions(rng, n)
        obs, reward, terminated, truncated, info = vec.step(a)
        for i, env in enumerate(singles):
            if done[i]:  # NEXT_STEP: this step resets, from the env's own generator
                o, _ = env.reset()
                r, te, tr = 0.0, False, False
                ended["autoreset"] += 1
            else:
                o, r, te, tr, single_info = env.step(a[i])
                if te:
                    assert info["_fault"][i] and info["fault"][i] == single_info["fault"]
            assert np.array_equal(obs[i], o), i
            assert reward[i] == r and terminated[i] == te and truncated[i] == tr, i
            done[i] = te or tr
            ended["terminated"] += te
            ended["truncated"] += tr
    # Both ends and the resets after them happened (so the comparison covered them).
    assert all(v > 0 for v in ended.values()), ended


def test_equals_gymnasiums_sync_vector_env() -> None:
    """make_vec gives the native env; vectorization_mode="sync" gymnasium's SyncVectorEnv of
    TrackingEnv: the same trajectories."""
    n = 4
    native = gymnasium.make_vec("coxswain/Tracking-v0", num_envs=n, scenario=SCENARIO, **KWARGS)
    assert isinstance(native.unwrapped, TrackingVecEnv)
    sync = gymnasium.make_vec(
        "coxswain/Tracking-v0", num_envs=n, vectorization_mode="sync", scenario=SCENARIO, **KWARGS
    )
    assert isinstance(sync.unwrapped, gymnasium.vector.SyncVectorEnv)
    a_obs, _ = native.reset(seed=5)
    b_obs, _ = sync.reset(seed=5)
    assert np.array_equal(a_obs, b_obs)
    rng = np.random.default_rng(0)
    for _ in range(50):
        act = actions(rng, n)
        a, b = native.step(act), sync.step(act)
        for x, y in zip(a[:4], b[:4]):
            assert np.array_equal(x, y)
    native.close()
    sync.close()


def test_threads_do_not_change_the_result() -> None:
    rng = np.random.default_rng(1)
    acts = [actions(rng, 5) for _ in range(30)]
    runs = []
    for threads in (1, 2, 3):
        env = TrackingVecEnv(5, SCENARIO, threads=threads, **KWARGS)
        env.reset(seed=2)
        runs.append([env.step(a)[:4] for a in acts])
    for other in runs[1:]:
        for x, y in zip(runs[0], other):
            assert all(np.array_equal(p, q) for p, q in zip(x, y))


def test_autoreset_and_shapes() -> None:
    """0.05 s at h = 0.01 is 6 samples: the first action (10 steps) reaches the horizon;
    the next step resets (t back to 0, reward 0, flags false) and the one after steps."""
    n = 3
    env = TrackingVecEnv(n, {"duration": 0.05})
    obs, info = env.reset(seed=0)
    assert obs.shape == (n, 5) and obs.dtype == np.float64
    assert env.observation_space.contains(obs)
    assert env.single_action_space.shape == (2,) and env.action_space.shape == (n, 2)
    zero = np.zeros((n, 2), dtype=np.float32)
    obs1, reward, terminated, truncated, info = env.step(zero)
    assert reward.shape == (n,) and reward.dtype == np.float64
    assert terminated.dtype == np.bool_ and truncated.dtype == np.bool_
    assert truncated.all() and not terminated.any()
    # All six samples k = 0..5 taken: t = 6 h.
    assert np.allclose(info["t"], 0.06)
    obs2, reward, terminated, truncated, info = env.step(zero)
    assert np.array_equal(obs2, obs)  # no initial noise: the first observation again
    assert np.array_equal(reward, np.zeros(n)) and not (terminated.any() or truncated.any())
    assert np.array_equal(info["t"], np.zeros(n))
    _, _, _, truncated, info = env.step(zero)
    assert truncated.all() and np.allclose(info["t"], 0.06)


def test_bad_arguments_and_actions() -> None:
    with pytest.raises(ValueError, match="num_envs"):
        TrackingVecEnv(0)
    with pytest.raises(ValueError, match="w_theta"):
        TrackingVecEnv(2, w_theta=float("nan"))
    env = TrackingVecEnv(2, {"duration": 1.0})
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros((3, 2)))
    bad = np.zeros((2, 2))
    bad[1, 0] = np.inf
    with pytest.raises(ValueError, match=r"actions\[1, 0\]"):
        env.step(bad)
    # Nothing stepped: the times are still 0.
    assert np.allclose(env.step(np.zeros((2, 2)))[4]["t"], 0.1)
