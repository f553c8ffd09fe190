//! `coxswain._coxswain.Plant`: a scenario's true plant (SPEC §1–2: the vessel in Fossen's form,
//! its uncertain dynamics and disturbances) as a state derivative, for python-control's
//! `NonlinearIOSystem` (`coxswain.control.nlsys`) and any other integrator.

use coxswain::sim::Plant;
use coxswain::vessel::VesselState;
use coxswain_studies::assemble::{self, ScenarioEnvironment};
use numpy::PyArray1;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::input;

/// A scenario's plant, evaluated from Python.
#[pyclass(module = "coxswain._coxswain", name = "Plant", frozen)]
pub struct PyPlant {
    plant: Plant<ScenarioEnvironment>,
    initial: VesselState,
}

#[pymethods]
impl PyPlant {
    /// `Plant(scenario)`: the plant of `scenario` (a path, TOML text or a dict), built as
    /// `coxswain run` builds it.
    #[new]
    fn new(py: Python<'_>, scenario: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (s, _) = input::scenario(py, scenario)?;
        let plant = assemble::plant(&s)
            .map_err(|e| PyRuntimeError::new_err(format!("cannot build the vessel: {e}")))?;
        Ok(Self {
            plant,
            initial: s.initial,
        })
    }

    /// The state derivative `[ẋ, ẏ, φ̇, u̇, v̇, ṙ]` (1a)–(1f) at time `t`, state
    /// `[x, y, phi, u, v, r]` and inputs `(tau_u, tau_r)`. With `environment=False`, the
    /// vessel alone: no uncertain dynamics `f(ν)` and no disturbance `τ_e(t)`.
    #[pyo3(signature = (t, state, tau, environment=true))]
    fn derivative<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        state: [f64; 6],
        tau: [f64; 2],
        environment: bool,
    ) -> Bound<'py, PyArray1<f64>> {
        let s = VesselState::from_array(state);
        let d = if environment {
            self.plant.derivative(t, &s, tau)
        } else {
            self.plant.vessel.derivative(&s, [tau[0], 0.0, tau[1]])
        };
        PyArray1::from_slice(py, &d)
    }

    /// The true lumped unknowns `(D_u, D_r)` of (42) at `(t, state)`.
    fn lumped_unknowns(&self, t: f64, state: [f64; 6]) -> (f64, f64) {
        let [d_u, d_r] = self
            .plant
            .lumped_unknowns(t, &VesselState::from_array(state));
        (d_u, d_r)
    }

    /// The scenario's initial state `[x, y, phi, u, v, r]`.
    #[getter]
    fn initial<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.initial.to_array())
    }

    /// The vessel's data under the scenario's `[vessel]` key names (docs/scenario.md): the
    /// inertia matrix `mass` (M) and `linear_damping` (D_L) as nested lists (rows), and the
    /// nonlinear damping coefficients (`x_abs_u_u`, … `n_abs_r_r`; WORLD §1.2).
    #[getter]
    fn vessel<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let spec = self.plant.vessel.spec();
        let d = PyDict::new(py);
        d.set_item("mass", spec.mass.map(|row| row.to_vec()).to_vec())?;
        d.set_item(
            "linear_damping",
            spec.linear_damping.map(|row| row.to_vec()).to_vec(),
        )?;
        for (key, value) in spec.nonlinear.fields() {
            d.set_item(key, value)?;
        }
        Ok(d)
    }
}
