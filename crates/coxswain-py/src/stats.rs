//! `coxswain.stats`: the study statistics of `coxswain_studies::statistics` for Python (the
//! functions `sweep` and `tune` report with), so that they can be checked against
//! scipy.stats and used on a study's `runs.csv`.

use coxswain_studies::statistics::{self, StatsError};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn value_error(e: StatsError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The Clopper–Pearson exact two-sided interval `(lo, hi)` of a rate of `k` events in `n`
/// draws at `confidence` (default 0.95).
#[pyfunction]
#[pyo3(signature = (k, n, confidence=0.95))]
pub fn clopper_pearson(k: u64, n: u64, confidence: f64) -> PyResult<(f64, f64)> {
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(PyValueError::new_err(format!(
            "confidence = {confidence}: must be in (0, 1)"
        )));
    }
    let i = statistics::binomial::clopper_pearson_at(k, n, confidence).map_err(value_error)?;
    Ok((i.lo, i.hi))
}

/// The exact McNemar test of `b` and `c` discordant pairs: the two-sided p value.
#[pyfunction]
pub fn mcnemar(b: u64, c: u64) -> f64 {
    statistics::mcnemar(b, c).p
}

/// The Wilcoxon signed-rank test of `x − y` with scipy.stats.wilcoxon's defaults: a dict
/// with `n`, `nonzero`, `r_plus`, `r_minus`, `pvalue` (None without spread) and `method`
/// ("exact", "permutation" or "normal").
#[pyfunction]
pub fn wilcoxon<'py>(py: Python<'py>, x: Vec<f64>, y: Vec<f64>) -> PyResult<Bound<'py, PyDict>> {
    let t = statistics::wilcoxon(&x, &y).map_err(value_error)?;
    let d = PyDict::new(py);
    d.set_item("n", t.n)?;
    d.set_item("nonzero", t.nonzero)?;
    d.set_item("r_plus", t.r_plus)?;
    d.set_item("r_minus", t.r_minus)?;
    d.set_item("pvalue", t.p)?;
    d.set_item("method", t.method.name())?;
    Ok(d)
}

/// The Hodges–Lehmann estimate of `x − y` and its 95 % interval: `(estimate, lo, hi)`, the
/// bounds None for fewer than 6 pairs.
#[pyfunction]
pub fn hodges_lehmann(x: Vec<f64>, y: Vec<f64>) -> PyResult<(f64, Option<f64>, Option<f64>)> {
    let h = statistics::hodges_lehmann(&x, &y)
        .map_err(value_error)?
        .ok_or_else(|| PyValueError::new_err("x, y: need at least one pair"))?;
    Ok((
        h.estimate,
        h.interval.map(|i| i.lo),
        h.interval.map(|i| i.hi),
    ))
}

/// The median of `completed` values with `failed` failures ranked worst: a number, or the
/// string "failed" when it falls among the failures (None without any run).
#[pyfunction]
pub fn ranked_median(py: Python<'_>, completed: Vec<f64>, failed: usize) -> PyResult<Py<PyAny>> {
    let mut sorted = completed;
    if let Some((i, v)) = sorted.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(value_error(StatsError::NotFinite(*v, i)));
    }
    sorted.sort_by(f64::total_cmp);
    Ok(match statistics::ranked_median(&sorted, failed) {
        None => py.None(),
        Some(statistics::Ranked::Failed) => "failed".into_pyobject(py)?.into_any().unbind(),
        Some(statistics::Ranked::Value(x)) => x.into_pyobject(py)?.into_any().unbind(),
    })
}
