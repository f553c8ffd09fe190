"""The step API against whole runs: the scenario's controller stepped from Python, the
built-in controller wrapped and driven by a Python loop, and inputs from Python."""

from __future__ import annotations

import numpy as np
import pytest

import coxswain
from conftest import SCENARIOS

CASE1 = SCENARIOS / "case1.toml"


def rows_of_steps(sim: coxswain.Simulation, taus=None, until_fault: bool = False) -> dict:
    rows = []
    while not sim.finished:
        try:
            sim.step(None if taus is None else taus(sim))
        except coxswain.SimulationFault:
            if not until_fault:
                raise
            break
        rows.append(sim.record)
    return {name: np.array([r[name] for r in rows]) for name in rows[0]}


def test_built_in_controller_agrees_with_a_whole_run() -> None:
    """Stepping the reference configuration from Python gives every row of `run`, exactly."""
    whole = coxswain.run(CASE1)
    sim = coxswain.Simulation(CASE1)
    assert sim.columns == list(whole.columns)
    assert sim.steps == 30000 and sim.dt == 0.01 and sim.duration == 300.0
    stepped = rows_of_steps(sim)
    for name, values in whole.columns.items():
        assert np.array_equal(stepped[name], values), name
    assert sim.metrics() == whole.metrics


def test_reset_replays_exactly() -> None:
    sim = coxswain.Simulation({"duration": 2.0}, controller="pid")
    first = rows_of_steps(sim)
    sim.reset(seed=3)
    assert sim.t == 0.0 and sim.k == 0 and sim.record is None and sim.seed == 3
    second = rows_of_steps(sim)
    for name in first:
        assert np.array_equal(first[name], second[name]), name
    with pytest.raises(RuntimeError, match="call reset"):
        sim.step()


def test_a_seed_replaces_the_sensor_seed() -> None:
    """With a `[sensor]` table the noise is the run's random part: `reset(seed=s)` gives one
    realisation bit for bit, another seed another; the scenario's own seed is the default."""
    scenario = {
        "duration": 1.0,
        "sensor": {"seed": 7, "noise_x": 0.5, "noise_phi": 0.01, "noise_u": 0.05},
    }
    sim = coxswain.Simulation(scenario)
    configured = rows_of_steps(sim)
    assert "x_meas" in configured
    sim.reset(seed=7)
    assert np.array_equal(rows_of_steps(sim)["x_meas"], configured["x_meas"])
    sim.reset(seed=8)
    other = rows_of_steps(sim)
    sim.reset(seed=8)
    again = rows_of_steps(sim)
    for name in other:
        assert np.array_equal(other[name], again[name]), name
    assert not np.array_equal(other["x_meas"], configured["x_meas"])
    # The truth at t = 0 is the same initial state; only the measurement differs.
    assert other["x"][0] == configured["x"][0]


def test_wrapped_controller_against_the_rust_plant_is_the_whole_run() -> None:
    """`Controller` (FT-ORDCL from the same scenario) computing τ in a Python loop, with the
    simulator's plant taking it as the caller's input: the same inputs and states as the
    closed loop `run` simulates (the controller sees the same exact measurement, reference
    and errors)."""
    scenario = {"duration": 30.0}
    whole = coxswain.run(scenario)
    controller = coxswain.Controller(scenario)
    assert controller.scheme == "ft-ordcl" and controller.dt == 0.01
    sim = coxswain.Simulation(scenario)
    estimates = []

    def tau(s: coxswain.Simulation):
        out = controller.step(s.t, s.state)
        estimates.append(controller.estimate)
        return out

    stepped = rows_of_steps(sim, tau)
    # With the caller's inputs a row has the simulator's columns only.
    assert "u_e" not in stepped and "D_u_hat" not in stepped
    for name, values in stepped.items():
        assert np.array_equal(values, whole.columns[name]), name
    d_hat = np.array(estimates)
    assert np.array_equal(d_hat[:, 0], whole.columns["D_u_hat"])
    assert np.array_equal(d_hat[:, 1], whole.columns["D_r_hat"])
    assert set(controller.channels) >= {"u_e", "r_e", "W_u_norm"}
    assert controller.diagnostics["u_e"] == whole.columns["u_e"][-1]


def test_measurement_is_what_the_controller_sees() -> None:
    """`measurement` is the sensor's sample of the state at `t`, the one the next step's
    controller sees: the wrapped controller stepped on it in a Python loop gives the noisy
    closed loop `run` simulates (scenarios/case1-noisy.toml: GNSS-grade noise). Reading it
    twice changes nothing; without `[sensor]` it is `None`."""
    scenario = SCENARIOS / "case1-noisy.toml"
    whole = coxswain.run(scenario)
    controller = coxswain.Controller(scenario)
    sim = coxswain.Simulation(scenario)
    assert coxswain.Simulation(CASE1).measurement is None

    def tau(s: coxswain.Simulation):
        seen = s.measurement
        assert np.array_equal(seen, s.measurement)
        return controller.step(s.t, seen)

    stepped = rows_of_steps(sim, tau)
    # The first step's measurement, of the same initial state, is the same sample exactly.
    for name in ("x_meas", "y_meas", "phi_meas", "u_meas", "v_meas", "r_meas"):
        assert stepped[name][0] == whole.columns[name][0], name
    # The controller builds the measured heading's sin and cos with `sin_cos`, the simulator's
    # sensor by a Taylor step from the true heading's (agreeing to about an ulp), so the loops
    # agree to rounding, not bit for bit: 1e-9 of each column's scale over the 30,000 steps.
    for name, values in stepped.items():
        reference = whole.columns[name]
        scale = max(1.0, float(np.max(np.abs(reference))))
        assert np.max(np.abs(values - reference)) <= 1e-9 * scale, name


def test_guidance_is_what_the_path_follower_steers_by() -> None:
    """`guidance` is the route's guidance sample of the step at `t`, the one the step's
    controller gets: the wrapped heading autopilot stepped on it (and on the state) in a
    Python loop gives `run`'s path-following closed loop of scenarios/otter-alos.toml (the
    Otter, its propellers, ALOS) bit for bit. Reading it twice changes nothing; without a
    `[route]` it is `None`."""
    scenario = SCENARIOS / "otter-alos.toml"
    whole = coxswain.run(scenario)
    controller = coxswain.Controller(scenario)
    assert controller.scheme == "heading-autopilot"
    sim = coxswain.Simulation(scenario)
    assert coxswain.Simulation(CASE1).guidance is None
    waypoints = []

    def tau(s: coxswain.Simulation):
        path = s.guidance
        assert path == s.guidance
        waypoints.append(path["waypoint"])
        return controller.step(s.t, s.state, None, path)

    stepped = rows_of_steps(sim, tau)
    for name, values in stepped.items():
        assert np.array_equal(values, whole.columns[name]), name
    assert np.array_equal(np.array(waypoints), whole.columns["waypoint"])
    assert waypoints[-1] > waypoints[0]


def test_a_bad_path_sample_is_a_value_error() -> None:
    controller = coxswain.Controller(SCENARIOS / "otter-alos.toml")
    good = coxswain.Simulation(SCENARIOS / "otter-alos.toml").guidance
    state = [0.0] * 6
    for bad, message in [
        ({k: v for k, v in good.items() if k != "psi_d"}, 'path: no "psi_d"'),
        ({**good, "r_d": float("nan")}, "path"),
        ({**good, "waypoint": 0.5}, "waypoint = 0.5"),
        ([1.0] * 8, "must be a dict"),
    ]:
        with pytest.raises(ValueError, match=message):
            controller.step(0.0, state, None, bad)


def test_state_reference_and_errors() -> None:
    """At t = 0: the scenario's initial state, the circle's desired point (SPEC §3:
    x_d = 200 sin(0.02 t), y_d = 200 cos(0.02 t), so (0, 200) with velocity (4, 0) m/s), and
    the task's errors (2), (4) of them."""
    sim = coxswain.Simulation(CASE1)
    assert list(sim.state) == [20.0, 190.0, -0.02 * np.pi, 0.0, 0.0, 0.0]
    ref = sim.reference
    assert ref["x_d"] == 0.0 and ref["y_d"] == 200.0
    assert ref["x_d_dot"] == 200.0 * 0.02 and ref["y_d_dot"] == 0.0
    x, y, phi = sim.state[:3]
    x_e = x * np.cos(phi) + (y - 200.0) * np.sin(phi)
    y_e = -x * np.sin(phi) + (y - 200.0) * np.cos(phi)
    e = sim.tracking_error
    assert e["z_e"] == pytest.approx(np.hypot(x_e, y_e) - sim.z0, rel=1e-12)
    assert e["theta_e"] == pytest.approx(np.arctan2(y_e, x_e), rel=1e-12)


def test_fault_raises_and_sticks() -> None:
    """A 1e13 N·m yaw moment passes the default bound max_tau_r = 1e12: a divergence, raised,
    and raised again until reset."""
    sim = coxswain.Simulation({"duration": 1.0})
    sim.step((0.0, 0.0))
    with pytest.raises(coxswain.SimulationFault, match="tau_r"):
        sim.step((0.0, 1e13))
    assert sim.fault is not None and "tau_r" in sim.fault
    with pytest.raises(coxswain.SimulationFault):
        sim.step((0.0, 0.0))
    sim.reset()
    assert sim.fault is None
    sim.step((0.0, 0.0))


def test_initial_state_of_reset() -> None:
    sim = coxswain.Simulation({"duration": 1.0})
    sim.reset(initial=[1.0, 2.0, 0.5, 0.1, 0.0, 0.0])
    assert list(sim.state) == [1.0, 2.0, 0.5, 0.1, 0.0, 0.0]


WORLD = ["case1-saturated.toml", "case1-noisy.toml", "cs2-circle.toml", "cs2-waypoints.toml"]


@pytest.mark.parametrize("name", WORLD)
def test_world_models_step_like_a_whole_run(name: str) -> None:
    """Scenarios with actuators, sensors, other vessels and paths: the step API is built by
    the same function as the runner's closed loop, so its rows are the whole run's (and a
    run that fails, as the saturated Case 1 does, fails at the same step)."""
    whole = coxswain.run(SCENARIOS / name)
    sim = coxswain.Simulation(SCENARIOS / name)
    assert sim.columns == list(whole.columns)
    stepped = rows_of_steps(sim, until_fault=True)
    assert sim.fault == whole.error
    for column, values in whole.columns.items():
        assert np.array_equal(stepped[column], values), column
    assert sim.metrics() == whole.metrics
