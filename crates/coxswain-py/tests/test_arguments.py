"""Paper cuts a new user hit: a path that names no file, messages in the Python arguments'
names, non-finite arguments refused at once, `coxswain.Plant` and its key names."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import coxswain
from conftest import SCENARIOS

NAN, INF = float("nan"), float("inf")


@pytest.mark.parametrize("path", ["/nonexistent/x", "/nonexistent/x.toml", "missing.toml", "dir/case"])
def test_a_path_that_names_no_file(path: str) -> None:
    with pytest.raises(FileNotFoundError) as info:
        coxswain.run(path)
    assert info.value.filename == path and "scenario" in str(info.value)
    with pytest.raises(FileNotFoundError):
        coxswain.Simulation(Path(path))
    with pytest.raises(FileNotFoundError):
        coxswain.sweep(path)


def test_text_with_a_slash_is_still_toml() -> None:
    """One line with `=` is TOML text even with a slash in it (a name, a path value)."""
    r = coxswain.run('name = "a/b"\nduration = 1.0')
    assert r.completed and r.scenario == "a/b"
    assert coxswain.run("duration = 1.0").completed


def test_compare_names_the_python_arguments(tmp_path: Path) -> None:
    with pytest.raises(coxswain.ScenarioError) as info:
        coxswain.compare({"duration": 1.0}, ["lqr"])
    text = str(info.value)
    assert "controllers" in text and "--controllers" not in text
    with pytest.raises(coxswain.ScenarioError) as info:
        coxswain.compare({"duration": 1.0}, [("a", {}), ("a", {})])
    assert "controllers: label" in str(info.value) and "--" not in str(info.value)
    with pytest.raises(coxswain.ScenarioError) as info:
        coxswain.compare({"duration": 1.0}, [])
    assert str(info.value).endswith("controllers: no controllers to compare")
    assert "--" not in str(info.value)
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(coxswain.ScenarioError) as info:
        coxswain.compare({"duration": 1.0}, ["pid"], out=blocker)
    assert f"out {blocker}: exists and is not a directory" in str(info.value)
    assert "--out" not in str(info.value)


def test_tune_names_the_python_arguments(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    study = {
        "base": str(SCENARIOS / "case1.toml"), "train_runs": 1, "train_seed": 1,
        "validate_runs": 1, "validate_seed": 2, "budget": 4, "objective": "mean(iae_z_e)",
        "failure_penalty": 1.0, "base_overrides": {"duration": 1.0},
        "tune": {"controller": {"k_z1": {"min": 0.1, "max": 1.0}}},
    }
    with pytest.raises(ValueError) as info:
        coxswain.tune(study, out=blocker)
    assert str(info.value).startswith(f"out {blocker}:")
    # A partial tune's journal in out: named by the Python arguments, not --resume / --fresh.
    (tmp_path / "partial").mkdir()
    (tmp_path / "partial" / "tune.journal").write_text("coxswain tune journal: other\n")
    with pytest.raises(ValueError) as info:
        coxswain.tune(study, out=tmp_path / "partial")
    assert "resume=True" in str(info.value) and "fresh=True" in str(info.value)
    assert "--" not in str(info.value)


@pytest.mark.parametrize("bad", [NAN, INF, -INF])
def test_non_finite_simulation_arguments(bad: float) -> None:
    sim = coxswain.Simulation({"duration": 1.0})
    with pytest.raises(ValueError, match=r"initial\[0\]"):
        sim.reset(initial=[bad] * 6)
    with pytest.raises(ValueError, match=r"initial\[5\]"):
        sim.reset(initial=[0.0] * 5 + [bad])
    with pytest.raises(ValueError, match=r"tau\[1\]"):
        sim.step((0.0, bad))
    # Nothing was stepped or reset by the refused calls.
    assert sim.k == 0 and sim.fault is None
    sim.step((1e4, 0.0))
    assert sim.k == 1
    c = coxswain.Controller()
    with pytest.raises(ValueError, match=r"state\[2\]"):
        c.step(0.0, [0.0, 0.0, bad, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"t\[0\]"):
        c.step(bad, [0.0] * 6)


def test_plant_at_the_top_level_with_the_scenario_key_names() -> None:
    from coxswain import _coxswain

    assert coxswain.Plant is _coxswain.Plant and "Plant" in coxswain.__all__
    v = coxswain.Plant(SCENARIOS / "case1.toml").vessel
    # The supply vessel (SPEC §1): M = diag(m11, m22, m33), D_L = diag(d11, d22, d33), no
    # nonlinear damping (docs/scenario.md's defaults).
    assert np.array_equal(np.array(v["mass"]), np.diag([1.2e5, 1.779e5, 6.36e7]))
    assert np.array_equal(np.array(v["linear_damping"]), np.diag([21500.0, 1.47e5, 8.02e6]))
    assert "damping" not in v
    assert v["x_abs_u_u"] == 0.0 and v["n_abs_r_r"] == 0.0
    # The keys read back: the vessel as a custom [vessel] table is the same plant.
    custom = coxswain.Plant({"vessel": {"model": "custom", **v}}).vessel
    assert custom == v


gymnasium = pytest.importorskip("gymnasium")


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"w_theta": NAN}, "w_theta"),
        ({"w_effort": INF}, "w_effort"),
        ({"fault_penalty": NAN}, "fault_penalty"),
        ({"w_theta": -1.0}, "w_theta"),
        ({"tau_limits": (INF, 1.0)}, "tau_limits"),
        ({"tau_limits": (1.0, NAN)}, "tau_limits"),
        ({"initial_noise": (INF, 0, 0, 0, 0, 0)}, "initial_noise"),
    ],
)
def test_tracking_env_refuses_non_finite_arguments(kwargs: dict, name: str) -> None:
    from coxswain.gym import TrackingEnv

    with pytest.raises(ValueError, match=name):
        TrackingEnv({"duration": 1.0}, **kwargs)


@pytest.mark.parametrize("action", [[NAN, 0.0], [0.0, INF], [-INF, 0.0]])
def test_a_non_finite_action_is_a_value_error(action: list) -> None:
    from coxswain.gym import TrackingEnv

    env = TrackingEnv({"duration": 1.0})
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(np.array(action, dtype=np.float32))
    # The episode goes on: a finite action steps and gives a finite reward.
    _, reward, _, _, _ = env.step(np.zeros(2, dtype=np.float32))
    assert math.isfinite(reward)
