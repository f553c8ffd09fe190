"""The Otter USV from Python (vessels/otter.toml, BOATS §1–§5): `coxswain.run` of SIMotter's
ALOS case against `coxswain run` and MSS's own run, the step with commanded shaft speeds, and
the Gymnasium environment whose actions are the propellers' speeds."""

from __future__ import annotations

import json
import math
import subprocess
import tomllib
from pathlib import Path
from typing import Any, Dict, List

import numpy as np
import pytest

import coxswain
from conftest import REPO, SCENARIOS

OTTER_ALOS = SCENARIOS / "otter-alos.toml"
MSS = REPO / "crates" / "coxswain-studies" / "tests" / "data" / "mss_simotter_alos.toml"


def short_otter(tmp_path: Path, duration: float) -> Path:
    """scenarios/otter-alos.toml for `duration` seconds (its vessel file named absolutely)."""
    text = OTTER_ALOS.read_text()
    assert "duration = 600.0" in text and 'vessel = "../vessels/otter.toml"' in text
    text = text.replace("duration = 600.0", f"duration = {duration!r}")
    text = text.replace('"../vessels/otter.toml"', json.dumps(str(REPO / "vessels" / "otter.toml")))
    path = tmp_path / "otter-short.toml"
    path.write_text(text)
    return path


def lag(n_0: float, n_c: float, z: float, k: int) -> float:
    """BOATS §2's shaft step n ← n + z (n_c − n) (z = h / T_n), k times from n_0, in closed
    form: n_k = n_c + (n_0 − n_c)(1 − z)^k."""
    return n_c + (n_0 - n_c) * (1.0 - z) ** k


def test_otter_alos_route_metrics_equal_the_cli_and_follow_mss(cli: Path, tmp_path: Path) -> None:
    """The whole 600-s case: every metric `coxswain.run` reports is summary.json's, exactly;
    and the route metrics are within the tolerances crates/coxswain-studies/tests/otter.rs
    holds them to against MSS's SIMotter (RMS |y_e| after 50 s within 2 %, max |y_e| within
    5 %, the same 7 waypoints reached, the last switch within half a step of MSS's)."""
    done = subprocess.run(
        [str(cli), "run", str(OTTER_ALOS), "--out", str(tmp_path)], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    summary = json.loads((tmp_path / "summary.json").read_text())
    result = coxswain.run(OTTER_ALOS)
    assert result.status == summary["status"] == "completed"
    assert result.metrics == summary["metrics"]
    assert result.last_state == summary["last_state"]
    m = result.metrics
    mss = tomllib.loads(MSS.read_text())
    want = mss["rms_y_e_after_50_trapezoid"]
    assert abs(m["rms_y_e"] - want) < 0.02 * want, (m["rms_y_e"], want)
    want_max = mss["max_abs_y_e_after_50"]
    assert abs(m["max_abs_y_e"] - want_max) < 0.05 * want_max, (m["max_abs_y_e"], want_max)
    # MSS's final waypoint is counted from 1: waypoint 8 active means 7 reached.
    assert m["waypoints_reached"] == mss["final_waypoint"] - 1
    assert abs(m["time_last_waypoint"] - mss["switch_times"][-1]) < 0.5 * mss["step"]


def test_thrusters_lists_the_vessel_files_propellers() -> None:
    """vessels/otter.toml's two propellers, in its order, with BOATS §2's numbers."""
    sim = coxswain.Simulation(OTTER_ALOS)
    thrusters = sim.thrusters()
    assert [t["name"] for t in thrusters] == ["left", "right"]
    g = 9.81
    for t in thrusters:
        assert t["kind"] == "propeller"
        assert (t["k_pos"], t["k_neg"], t["T_n"]) == (0.01108, 0.006445, 0.1)
        # BOATS §2: half the boat's 24.4 kgf ahead and 13.6 kgf astern per propeller.
        assert t["n_max"] == pytest.approx(math.sqrt(0.5 * 24.4 * g / 0.01108), rel=1e-15)
        assert t["n_min"] == pytest.approx(-math.sqrt(0.5 * 13.6 * g / 0.006445), rel=1e-15)
    assert coxswain.Simulation({"duration": 1.0}).thrusters() == []


def test_step_with_shaft_speeds_follows_the_shaft_lag(tmp_path: Path) -> None:
    """Constant commanded speeds (60, −40) rad/s, inside the limits: the row of step k holds
    n = lag(0, n_c, h/T_n, k) (BOATS §2; h = 0.05 s, T_n = 0.1 s: z = 0.5), its thrust
    k± n|n| and the command; after 60 steps (0.5^60 ≈ 1e-18) n is n_c and the thrust
    k_pos n_c² ahead, −k_neg n_c² astern."""
    sim = coxswain.Simulation(short_otter(tmp_path, 10.0))
    thrusters = sim.thrusters()
    z = sim.dt / thrusters[0]["T_n"]
    n_c = [60.0, -40.0]
    for k in range(61):
        sim.step(shaft_speeds=np.array(n_c))
        row = sim.record
        assert row is not None
        for t, c in zip(thrusters, n_c):
            name = t["name"]
            n = lag(0.0, c, z, k)
            assert row[f"n_c_{name}"] == c
            # |n| ≤ 60 rad/s: the recursion and the closed form agree to rounding.
            assert row[f"n_{name}"] == pytest.approx(n, abs=1e-12)
            k_sign = t["k_pos"] if n > 0 else t["k_neg"]
            assert row[f"f_{name}"] == pytest.approx(k_sign * n * abs(n), abs=1e-9)
        # The plant receives the thrusters' surge force (the two arms: τ_X = f_l + f_r).
        assert row["tau_u"] == pytest.approx(row["f_left"] + row["f_right"], abs=1e-12)
    assert row["f_left"] == pytest.approx(0.01108 * 60.0**2, rel=1e-12)
    assert row["f_right"] == pytest.approx(-0.006445 * 40.0**2, rel=1e-12)


def test_step_with_shaft_speeds_refuses_bad_input(tmp_path: Path) -> None:
    sim = coxswain.Simulation(short_otter(tmp_path, 1.0))
    with pytest.raises(ValueError, match=r"shaft_speeds: 1 values for the vessel's 2 thrusters"):
        sim.step(shaft_speeds=[10.0])
    with pytest.raises(ValueError, match=r"shaft_speeds\[1\] = NaN: must be finite"):
        sim.step(shaft_speeds=[10.0, float("nan")])
    with pytest.raises(ValueError, match=r"tau, shaft_speeds: give one of them"):
        sim.step(tau=(1.0, 0.0), shaft_speeds=[10.0, 10.0])
    assert sim.k == 0
    with pytest.raises(ValueError, match=r"shaft_speeds: the scenario's vessel has no thrusters"):
        coxswain.Simulation({"duration": 1.0}).step(shaft_speeds=[10.0, 10.0])


gymnasium = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

from coxswain.gym import (  # noqa: E402
    SHAFT_SPEEDS_ENV_ID,
    TrackingEnv,
    TrackingVecEnv,
)


def test_shaft_speed_env_passes_the_checker(tmp_path: Path) -> None:
    scenario = str(short_otter(tmp_path, 20.0))
    check_env(TrackingEnv(scenario, actions="shaft-speeds"))
    made = gymnasium.make(SHAFT_SPEEDS_ENV_ID, scenario=scenario)
    check_env(made.unwrapped)
    assert made.action_space.shape == (2,)
    made.close()


def test_a_constant_action_drives_each_shaft_to_its_mapped_speed(tmp_path: Path) -> None:
    """The action (−0.5, 0.8) maps onto n_c = n_min + (a + 1)(n_max − n_min)/2 of each
    propeller; held for j actions of R simulator steps each, the last row is step jR − 1,
    whose speed is lag(0, n_c, z, jR − 1); after 10 actions of 10 steps (0.5^99) it is n_c."""
    repeat = 10
    env = TrackingEnv(str(short_otter(tmp_path, 20.0)), actions="shaft-speeds", action_repeat=repeat)
    env.reset(seed=0)
    thrusters = env.sim.thrusters()
    z = env.sim.dt / thrusters[0]["T_n"]
    a = np.array([-0.5, 0.8], dtype=np.float32)
    n_c = [
        t["n_min"] + (float(x) + 1.0) * (t["n_max"] - t["n_min"]) / 2
        for t, x in zip(thrusters, a)
    ]
    for j in range(1, 11):
        _, reward, terminated, truncated, _ = env.step(a)
        assert not (terminated or truncated)
        row = env.sim.record
        assert row is not None
        for t, c in zip(thrusters, n_c):
            assert row[f"n_c_{t['name']}"] == pytest.approx(c, rel=1e-15)
            assert row[f"n_{t['name']}"] == pytest.approx(lag(0.0, c, z, j * repeat - 1), abs=1e-12)
    for t, c in zip(thrusters, n_c):
        k_sign = t["k_pos"] if c > 0 else t["k_neg"]
        assert row[f"f_{t['name']}"] == pytest.approx(k_sign * c * abs(c), rel=1e-12)
    # The effort term is w_effort |a|² of the clipped action.
    obs = env._observation()
    effort = float(a[0]) ** 2 + float(a[1]) ** 2
    assert reward == pytest.approx(-(obs[0] ** 2 + env.w_theta * obs[1] ** 2 + env.w_effort * effort))


def test_shaft_speed_actions_need_thrusters() -> None:
    with pytest.raises(ValueError, match="has no thrusters"):
        TrackingEnv({"duration": 5.0}, actions="shaft-speeds")
    with pytest.raises(ValueError, match="has no thrusters"):
        TrackingVecEnv(2, {"duration": 5.0}, actions="shaft-speeds")
    with pytest.raises(ValueError, match="actions = 'speeds'"):
        TrackingEnv({"duration": 5.0}, actions="speeds")
    # The default is the normalised τ, as before.
    assert TrackingEnv({"duration": 5.0}).action_space.shape == (2,)


def test_vec_env_with_shaft_speeds_equals_single_envs_bit_for_bit(tmp_path: Path) -> None:
    """Three environments of the short Otter case, seeded 7, 8, 9, with random actions: the
    vector environment's observations and rewards equal three single environments' exactly."""
    scenario = str(short_otter(tmp_path, 5.0))
    vec = TrackingVecEnv(3, scenario, actions="shaft-speeds", threads=2)
    singles = [TrackingEnv(scenario, actions="shaft-speeds") for _ in range(3)]
    obs, _ = vec.reset(seed=7)
    assert vec.single_action_space.shape == (2,) and vec.action_space.shape == (3, 2)
    for i, env in enumerate(singles):
        o, _ = env.reset(seed=7 + i)
        assert np.array_equal(o, obs[i])
    rng = np.random.default_rng(3)
    # 5 s at h = 0.05 s is 101 samples: 10 actions of 10, the 11th truncated.
    for _ in range(11):
        actions = rng.uniform(-1.2, 1.2, size=(3, 2))
        obs, reward, terminated, truncated, _ = vec.step(actions)
        for i, env in enumerate(singles):
            o, r, te, tr, _ = env.step(actions[i])
            assert np.array_equal(o, obs[i]) and r == reward[i]
            assert (te, tr) == (terminated[i], truncated[i])
