"""Lock-stepped over DDS on loopback, the plant and the controller nodes reproduce the
in-process closed loop of Case 1 bit for bit: every value crosses as a float64 that CDR carries
unchanged, the controller's time is the simulator's own `t_k = k h` (from the stamp's step
index), its reference is the one the simulator sampled, and the heading, the one value sent in
another form (a quaternion), is recovered exactly (`messages.yaw_quaternion`). The runs are
shorter than Case 1's 300 s (docs/ros2.md gives the exchange's rate): the first 1000 steps,
t = 0 to 9.99 s, in which FT-ORDCL takes the vessel from its offset start into the turn."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import coxswain
from ros_helpers import CASE1, lockstep

pytestmark = pytest.mark.ros

STEPS = 1000


def test_lockstep_reproduces_the_in_process_run() -> None:
    whole = coxswain.run(CASE1)
    result = lockstep(CASE1, STEPS)
    assert result.status == "completed" and result.steps == STEPS
    print(f"lock-step: {result.steps} steps in {result.seconds:.1f} s "
          f"({result.steps_per_second:.0f} steps/s)")
    # The rows of a step with the caller's input: the simulator's columns, every one of them
    # the in-process run's, bit for bit (the state, the inputs, the errors, the unknowns).
    assert {"x", "y", "phi", "u", "v", "r", "tau_u", "tau_r"} <= set(result.columns)
    for name, values in result.columns.items():
        assert np.array_equal(values, whole.columns[name][:STEPS]), name


def test_sil_command_with_the_scenarios_own_path() -> None:
    """`python -m coxswain.ros sil` (the plant here, the controller in a child process taking
    the reference from its own scenario's path): the last state of 200 steps is the
    in-process run's, bit for bit (JSON carries a double's shortest round-trip text)."""
    steps = 200
    out = subprocess.run(
        [sys.executable, "-m", "coxswain.ros", "sil", str(CASE1), "--steps", str(steps),
         "--reference-source", "scenario"],
        capture_output=True, text=True, timeout=600,
    )
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["mode"] == "lockstep" and report["steps"] == steps
    whole = coxswain.run(CASE1)
    for name, value in report["final_state"].items():
        assert value == whole.columns[name][steps - 1], name


def test_lockstep_with_a_sensor_publishes_the_measurement() -> None:
    """With a `[sensor]` (scenarios/case1-noisy.toml, GNSS-grade noise) the plant publishes
    the sensor's measurement as the odometry, the sample the in-process controller sees: the
    first 500 steps reproduce the in-process noisy run. The controller node builds the
    measured heading's sin and cos with `sin_cos`, the in-process sensor by a Taylor step from
    the true heading's (to about an ulp), so the runs agree to rounding: 1e-9 of each
    column's scale, the issue's bound."""
    noisy = CASE1.parent / "case1-noisy.toml"
    steps = 500
    whole = coxswain.run(noisy)
    result = lockstep(noisy, steps)
    assert result.status == "completed" and result.steps == steps
    assert "x_meas" in result.columns
    for name, values in result.columns.items():
        reference = whole.columns[name][:steps]
        scale = max(1.0, float(np.max(np.abs(reference))))
        assert np.max(np.abs(values - reference)) <= 1e-9 * scale, name
    # The measurement is not the truth: the odometry carried noise.
    assert not np.array_equal(result.columns["x_meas"], result.columns["x"])


def test_lockstep_follows_a_route_with_the_plants_guidance() -> None:
    """scenarios/otter-alos.toml (the Otter, its two propellers, SIMotter's ALOS route): the
    plant publishes the guidance's sample with the reference, the controller node's heading
    autopilot steers by it, and the first 2000 steps (100 s, past the first waypoint's switch)
    are the in-process run's, bit for bit."""
    route = CASE1.parent / "otter-alos.toml"
    steps = 2000
    whole = coxswain.run(route)
    result = lockstep(route, steps)
    assert result.status == "completed" and result.steps == steps
    assert {"psi_d", "r_d", "waypoint", "n_left", "n_right"} <= set(result.columns)
    for name, values in result.columns.items():
        assert np.array_equal(values, whole.columns[name][:steps]), name
    assert result.columns["waypoint"][-1] > result.columns["waypoint"][0]
