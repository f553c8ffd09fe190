//! `coxswain.sea`: the wave spectra of WORLD §8 for Python, evaluated by the library's own
//! functions.

use coxswain::environment::spectrum::{jonswap, pierson_moskowitz};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// `S(ω)` (m²·s/rad) of the spectrum `kind` ("jonswap" or "pm") at the frequencies `omega`
/// (rad/s) for `hs` (m) and `tp` (s); JONSWAP's `gamma` 3.3 unless given (in [1, 7]).
#[pyfunction]
#[pyo3(signature = (kind, omega, hs, tp, gamma=None))]
pub fn spectrum<'py>(
    py: Python<'py>,
    kind: &str,
    omega: PyReadonlyArray1<'py, f64>,
    hs: f64,
    tp: f64,
    gamma: Option<f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    if !(hs.is_finite() && hs >= 0.0) {
        return Err(PyValueError::new_err(format!(
            "hs = {hs}: must be finite and >= 0"
        )));
    }
    if !(tp.is_finite() && tp > 0.0) {
        return Err(PyValueError::new_err(format!(
            "tp = {tp}: must be finite and > 0"
        )));
    }
    let omega = omega.as_slice()?;
    // A frequency is a number >= 0: the spectra are defined for ω > 0 (0 at ω = 0), and a
    // negative or NaN ω would come back as 0 or NaN, indistinguishable from a real value.
    if let Some(i) = omega.iter().position(|w| w.is_nan() || *w < 0.0) {
        return Err(PyValueError::new_err(format!(
            "omega[{i}] = {}: must be >= 0 (rad/s) and not NaN",
            omega[i]
        )));
    }
    let values: Vec<f64> = match kind {
        "jonswap" => {
            let g = gamma.unwrap_or(3.3);
            if !(1.0..=7.0).contains(&g) {
                return Err(PyValueError::new_err(format!(
                    "gamma = {g}: must be in [1, 7] (WORLD §8)"
                )));
            }
            omega.iter().map(|&w| jonswap(w, hs, tp, g)).collect()
        }
        "pm" => {
            if gamma.is_some() {
                return Err(PyValueError::new_err("gamma: only for kind = \"jonswap\""));
            }
            omega
                .iter()
                .map(|&w| pierson_moskowitz(w, hs, tp))
                .collect()
        }
        other => {
            return Err(PyValueError::new_err(format!(
                "kind = {other:?}: must be \"jonswap\" or \"pm\""
            )));
        }
    };
    Ok(PyArray1::from_vec(py, values))
}
