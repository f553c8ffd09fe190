"""python-control models of a scenario's vessel: ``pip install coxswain[control]``.

:func:`nlsys` returns the plant as a ``control.NonlinearIOSystem`` whose update function is
the simulator's own state derivative (SPEC (1a)–(1f), evaluated in Rust), so
``control.linearize``, ``control.input_output_response`` and interconnections with
python-control's controllers all act on the plant ``coxswain run`` simulates.
"""

from __future__ import annotations

from typing import Any

import control as ct
import numpy as np

from ._coxswain import Plant

__all__ = ["nlsys", "STATES", "INPUTS", "Plant"]

#: The states: η = (x, y, phi) in the earth frame, ν = (u, v, r) in the body frame.
STATES = ("x", "y", "phi", "u", "v", "r")
#: The inputs: surge force (N) and yaw moment (N·m).
INPUTS = ("tau_u", "tau_r")


def nlsys(scenario: Any = None, environment: bool = True, name: str = "vessel") -> Any:
    """The plant of ``scenario`` (a path, TOML text or a dict; default: the reference
    configuration, Case 1) as a ``control.NonlinearIOSystem``.

    States ``x, y, phi, u, v, r`` (η, ν); inputs ``tau_u, tau_r``; outputs the states, named
    ``x, y, phi, u, v, r``. Time is the scenario's: the disturbance ``τ_e(t)`` is evaluated at
    the solver's ``t``. With ``environment=False`` the vessel alone (no uncertain dynamics
    ``f(ν)``, no disturbance). ``params`` are not used.

    At rest (ν = 0, any φ = 0 pose) the linearisation has ``A[3:, 3:] = −M⁻¹ D_L`` (the uncertain
    terms are quadratic in ν and the disturbance does not depend on the state).
    """
    plant = Plant({} if scenario is None else scenario)

    def update(t: float, x: np.ndarray, u: np.ndarray, params: Any = None) -> np.ndarray:
        return plant.derivative(float(t), [float(v) for v in x], (float(u[0]), float(u[1])), environment)

    def output(t: float, x: np.ndarray, u: np.ndarray, params: Any = None) -> np.ndarray:
        return np.asarray(x, dtype=np.float64)

    return ct.nlsys(
        update,
        output,
        states=list(STATES),
        inputs=list(INPUTS),
        outputs=list(STATES),
        name=name,
    )
