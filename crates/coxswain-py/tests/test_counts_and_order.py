"""Counts taken from any integer and refused by name, the spectrum's frequencies checked, the
Gymnasium order of reset and step, and the vector environment's bound."""

from __future__ import annotations

import math

import numpy as np
import pytest

import coxswain
import coxswain.sea
from conftest import SCENARIOS


def small_tune(budget):
    """One PID gain over two 2-s training draws: a budget of 4 is one generation (one
    parameter gives the population 4 + floor(3 ln 1) = 4)."""
    return {
        "base": str(SCENARIOS / "case1.toml"),
        "train_runs": 2,
        "train_seed": 1,
        "validate_runs": 1,
        "validate_seed": 2,
        "budget": budget,
        "seed": 5,
        "objective": "mean(iae_z_e)",
        "failure_penalty": 1e4,
        "base_overrides": {
            "duration": 2.0,
            "metrics": {"steady_window": 1.0, "transient": 0.5},
            "controller": {"scheme": "pid"},
        },
        "vary": {"current_speed": {"uniform": [0.0, 0.5]}},
        "tune": {"controller": {"k_pu": {"min": 9.6e3, "max": 9.6e5, "scale": "log"}}},
    }


@pytest.mark.parametrize("threads", [-1, 0, -(2**70)])
def test_a_thread_count_below_one_is_a_value_error_naming_threads(threads: int) -> None:
    with pytest.raises(ValueError, match="threads"):
        coxswain.tune(small_tune(4), threads=threads)
    with pytest.raises(ValueError, match="threads"):
        coxswain.sweep(SCENARIOS.parent / "sweeps" / "realistic.toml", runs=1, threads=threads)


def test_a_thread_count_that_is_not_an_integer_is_a_type_error() -> None:
    with pytest.raises(TypeError, match="threads"):
        coxswain.tune(small_tune(4), threads=1.5)


def test_numpy_integers_are_integers() -> None:
    a = coxswain.tune(small_tune(np.int64(4)), threads=np.int64(1))
    b = coxswain.tune(small_tune(4), threads=1)
    assert len(a.history["objective"]) == 4
    np.testing.assert_array_equal(a.history["objective"], b.history["objective"])


@pytest.mark.parametrize("bad", [-1.0, -1e-300, math.nan, -math.inf])
def test_the_spectrum_refuses_a_negative_or_nan_frequency(bad: float) -> None:
    omega = np.array([0.5, bad, 1.0])
    for kind in ("jonswap", "pm"):
        with pytest.raises(ValueError, match=r"omega\[1\]"):
            coxswain.sea.spectrum(kind, omega, 2.0, 8.0)
    # Zero and positive frequencies are fine (S(0) = 0).
    s = coxswain.sea.spectrum("pm", np.array([0.0, 0.5, 1.0]), 2.0, 8.0)
    assert s[0] == 0.0 and np.all(np.isfinite(s))


def test_step_before_reset_is_an_error() -> None:
    pytest.importorskip("gymnasium")
    from gymnasium.error import ResetNeeded

    from coxswain.gym import TrackingEnv, TrackingVecEnv

    env = TrackingEnv({"duration": 1.0})
    with pytest.raises(ResetNeeded, match="reset"):
        env.step(np.zeros(2, dtype=np.float32))
    env.reset(seed=0)
    env.step(np.zeros(2, dtype=np.float32))
    vec = TrackingVecEnv(2, {"duration": 1.0})
    with pytest.raises(ResetNeeded, match="reset"):
        vec.step(np.zeros((2, 2)))
    vec.reset(seed=0)
    vec.step(np.zeros((2, 2)))


def test_a_vector_environment_past_its_bound_is_refused_at_once() -> None:
    pytest.importorskip("gymnasium")
    from coxswain.gym import TrackingVecEnv

    limit = coxswain._coxswain.MAX_NUM_ENVS
    assert limit == 65_536
    with pytest.raises(ValueError, match=r"num_envs = 1000000: at most 65536") as info:
        TrackingVecEnv(10**6, {"duration": 1.0})
    # The memory it would take is quoted: a million environments at the per-environment
    # estimate the message gives.
    text = str(info.value)
    kb = int(text.split("about ")[1].split(" kB")[0])
    assert f"about {kb * 1000 * 10**6 // 1_000_000} MB" in text
    with pytest.raises(ValueError, match="num_envs"):
        TrackingVecEnv(-3, {"duration": 1.0})
