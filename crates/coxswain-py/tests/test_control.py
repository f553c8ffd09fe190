"""python-control: the plant as a NonlinearIOSystem, linearised at rest."""

from __future__ import annotations

import numpy as np
import pytest

ct = pytest.importorskip("control")
import coxswain  # noqa: E402
from coxswain.control import nlsys  # noqa: E402
from conftest import SCENARIOS  # noqa: E402


@pytest.mark.parametrize("environment", [True, False])
def test_linearisation_at_rest_is_minus_m_inverse_d(environment: bool) -> None:
    """At rest (ν = 0, φ = 0) the Jacobian of (1a)–(1f) is A = [[0, R(0)], [0, −M⁻¹D_L]]:
    C(0) = 0, the uncertain terms f(ν) are quadratic in ν (zero slope at 0) and τ_e(t) does not
    depend on the state; B = [[0], [M⁻¹ columns of u and r]]. The supply vessel's M and D_L are
    diagonal (SPEC §1: m11 = 120e3 kg, d11 = 215e2 kg/s, …)."""
    sys = nlsys(SCENARIOS / "case1.toml", environment=environment)
    assert sys.state_labels == ["x", "y", "phi", "u", "v", "r"]
    assert sys.input_labels == ["tau_u", "tau_r"] and sys.output_labels == sys.state_labels
    lin = ct.linearize(sys, np.zeros(6), np.zeros(2))
    m = np.diag([120e3, 177.9e3, 636e5])
    d = np.diag([215e2, 147e3, 802e4])
    expected = np.zeros((6, 6))
    expected[:3, 3:] = np.eye(3)
    expected[3:, 3:] = -np.linalg.solve(m, d)
    # python-control differentiates numerically (forward differences of size 1e-6): the
    # quadratic uncertainty adds about c·1e-6 to the slope, the differences' rounding about
    # 1e-10 relative to the derivative's magnitude.
    assert np.allclose(lin.A, expected, rtol=1e-5, atol=1e-8)
    b = np.zeros((6, 2))
    b[3, 0] = 1 / 120e3
    b[5, 1] = 1 / 636e5
    assert np.allclose(lin.B, b, rtol=1e-6, atol=1e-12)
    vessel = coxswain.control.Plant(SCENARIOS / "case1.toml").vessel
    assert np.array_equal(np.array(vessel["mass"]), m) and np.array_equal(np.array(vessel["linear_damping"]), d)


def test_open_loop_response_is_the_simulator() -> None:
    """A constant thrust through input_output_response (scipy's adaptive RK45, tight
    tolerances) against the simulator's fixed-step RK4 under the same inputs."""
    scenario = {"duration": 20.0}
    sys = nlsys(scenario)
    sim = coxswain.Simulation(scenario)
    tau = (2e4, 1e5)
    while not sim.finished:
        sim.step(tau)
    t = np.array([0.0, 20.01])  # the simulator's last step ends at (N + 1) h
    resp = ct.input_output_response(
        sys, t, np.array([[tau[0]] * 2, [tau[1]] * 2]), X0=coxswain.control.Plant(scenario).initial,
        solve_ivp_kwargs={"rtol": 1e-10, "atol": 1e-8},
    )
    # RK4 with h = 0.01 on dynamics with time constants of seconds: agreement to ~1e-6 of the
    # state's scale.
    assert np.allclose(resp.states[:, -1], sim.state, rtol=1e-6, atol=1e-6)
