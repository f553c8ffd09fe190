//! Integer arguments from Python: counts (`threads`, `runs`, `num_envs`, `log_every`, …)
//! accepted from any integer, a numpy one included, and refused with an error that names the
//! argument.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// The Python argument `arg` (`v`) as a count of at least `min`: any integer, an `int` or a
/// numpy integer (anything with `__index__`). A `TypeError` naming the argument when it is not
/// an integer, a `ValueError` when it is below `min` or beyond the 64-bit range (a negative
/// count would otherwise be an `OverflowError` that names nothing).
pub(crate) fn count(arg: &str, v: &Bound<'_, PyAny>, min: usize) -> PyResult<usize> {
    let shown = v.repr().map_or_else(|_| "?".to_owned(), |r| r.to_string());
    if v.is_instance_of::<pyo3::types::PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "{arg} = {shown}: must be an integer, not a bool"
        )));
    }
    let index = v
        .call_method0("__index__")
        .map_err(|_| PyTypeError::new_err(format!("{arg} = {shown}: must be an integer")))?;
    match index.extract::<i64>() {
        Ok(i) if i >= 0 && i as u64 >= min as u64 => usize::try_from(i).map_err(|_| {
            PyValueError::new_err(format!("{arg} = {i}: beyond this platform's range"))
        }),
        Ok(i) => Err(PyValueError::new_err(format!(
            "{arg} = {i}: must be at least {min}"
        ))),
        Err(_) => Err(PyValueError::new_err(format!(
            "{arg} = {shown}: must be at least {min} and within the 64-bit range"
        ))),
    }
}

/// [`count`] of an optional argument (`None` stays `None`).
pub(crate) fn count_opt(
    arg: &str,
    v: Option<&Bound<'_, PyAny>>,
    min: usize,
) -> PyResult<Option<usize>> {
    v.filter(|v| !v.is_none())
        .map(|v| count(arg, v, min))
        .transpose()
}
