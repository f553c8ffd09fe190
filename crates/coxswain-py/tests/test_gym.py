"""The Gymnasium environment passes gymnasium's own checker and behaves as documented."""

from __future__ import annotations

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import coxswain.gym  # noqa: E402,F401  (registers coxswain/Tracking-v0)
from coxswain.gym import TrackingEnv  # noqa: E402


def test_check_env() -> None:
    check_env(TrackingEnv({"duration": 5.0}))
    # Made through the registry, the checker also tries the other render modes.
    check_env(gymnasium.make("coxswain/Tracking-v0", scenario={"duration": 5.0}).unwrapped)
    check_env(TrackingEnv({"duration": 5.0}, render_mode="rgb_array", initial_noise=(1.0, 1.0, 0.01, 0.1, 0.0, 0.0)))


def test_registered_and_documented_spaces() -> None:
    env = gymnasium.make("coxswain/Tracking-v0", scenario={"duration": 2.0})
    obs, info = env.reset(seed=1)
    assert obs.shape == (5,) and env.observation_space.contains(obs)
    # z_e = z_s − z0 with z_s in [0, max_distance]: the default z0 = 10 m, max_distance 1e5 m.
    assert env.observation_space.low[0] == -10.0
    assert env.observation_space.high[0] == 1e5 - 10.0
    assert info["t"] == 0.0
    env.close()


def test_truncation_at_the_duration_and_the_reward() -> None:
    """2 s at h = 0.01 is 201 samples; 10 per action: 21 actions, the last one truncated."""
    env = TrackingEnv({"duration": 2.0}, action_repeat=10, w_theta=2.0, w_effort=0.5)
    env.reset(seed=0)
    steps, truncated = 0, False
    while not truncated:
        obs, reward, terminated, truncated, _ = env.step(np.array([0.5, -0.5], dtype=np.float32))
        assert not terminated
        assert reward == pytest.approx(-(obs[0] ** 2 + 2.0 * obs[1] ** 2 + 0.5 * 0.5))
        steps += 1
    assert steps == 21


def test_divergence_terminates() -> None:
    """Full yaw moment on a scenario whose yaw-rate bound is 1e-3 rad/s: a divergence fault."""
    env = TrackingEnv({"duration": 100.0, "limits": {"max_yaw_rate": 1e-3}})
    env.reset(seed=0)
    for _ in range(1000):
        obs, reward, terminated, truncated, info = env.step(np.array([0.0, 1.0], dtype=np.float32))
        if terminated:
            break
    assert terminated and not truncated and "divergence" in info["fault"]
    assert env.observation_space.contains(obs)
    assert reward < -env.fault_penalty + 1e-9


def test_seeded_noise_is_deterministic() -> None:
    env = TrackingEnv({"duration": 2.0}, initial_noise=(5.0, 5.0, 0.05, 0.1, 0.0, 0.0))
    a, _ = env.reset(seed=42)
    b, _ = env.reset(seed=42)
    c, _ = env.reset(seed=43)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
