//! The extension module `coxswain._coxswain` of the Python package `coxswain`: scenarios read
//! by the CLI's reader (paths, TOML text, dicts), whole runs, comparisons, sweeps and tunes with their
//! time series as numpy arrays, and a step API over the library's simulator. The pure-Python
//! modules of the package (`python/coxswain/`) wrap it: `RunResult`, the Gymnasium
//! environment, the python-control system.

mod args;
mod batch;
mod input;
mod plant;
mod run;
mod sea;
mod stats;
mod step;
mod tune;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _coxswain(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<input::ScenarioError>())?;
    m.add("SimulationFault", py.get_type::<step::SimulationFault>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MAX_NUM_ENVS", batch::MAX_NUM_ENVS)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(sea::spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(run::compare, m)?)?;
    m.add_function(wrap_pyfunction!(run::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(tune::tune, m)?)?;
    m.add_function(wrap_pyfunction!(stats::clopper_pearson, m)?)?;
    m.add_function(wrap_pyfunction!(stats::mcnemar, m)?)?;
    m.add_function(wrap_pyfunction!(stats::wilcoxon, m)?)?;
    m.add_function(wrap_pyfunction!(stats::hodges_lehmann, m)?)?;
    m.add_function(wrap_pyfunction!(stats::ranked_median, m)?)?;
    m.add_function(wrap_pyfunction!(run::_time_cli_execute, m)?)?;
    m.add_class::<step::PySimulation>()?;
    m.add_class::<step::PyController>()?;
    m.add_class::<plant::PyPlant>()?;
    m.add_class::<batch::PyTrackingBatch>()?;
    Ok(())
}
