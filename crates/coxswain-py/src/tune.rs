//! `coxswain.tune`: the CLI library's tuner (`coxswain_studies::tune::run`, what `coxswain tune`
//! runs; docs/tune.md) on a tune file, TOML text or a dict of the same keys, with the history
//! as numpy arrays. The interpreter is detached while it searches.

use std::path::{Path, PathBuf};

use coxswain_studies::present::DataOnly;
use coxswain_studies::rundir::claim_out_dir;
use coxswain_studies::tune::journal::JournalError;
use coxswain_studies::tune::outputs::{Outcome, summary_json};
use coxswain_studies::tune::{self as cli_tune, Tune, TuneError, TuneFileError};
use numpy::PyArray1;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::input::{self, Given, ScenarioError};

/// The files and directories a tune's data outputs are (`coxswain tune --out DIR` writes
/// these and the convergence figure and report), relative to `DIR`.
const WRITTEN: [&str; 4] = ["best.toml", "history.csv", "summary.json", "validation"];

/// A tune file's problems as a `ScenarioError` (`problems`: its lines; `file`: the file).
fn tune_file_error(py: Python<'_>, file: &str, e: &TuneFileError) -> PyErr {
    let err = ScenarioError::new_err(e.lines.join("\n"));
    let value = err.value(py);
    let _ = value.setattr("problems", e.lines.clone());
    let _ = value.setattr("file", file.to_owned());
    err
}

/// Reads the tune given as `tunefile` (a path, TOML text or a dict; `base` of text or a dict
/// is relative to the working directory).
fn load(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Tune> {
    let (read, file) = match input::given(py, obj, "tunefile", "tune file keys")? {
        Given::File(path) => (Tune::load(&path), path.display().to_string()),
        Given::Text(text) => (
            Tune::from_str(&text, "<string>", "tune", Path::new("")),
            "<string>".to_owned(),
        ),
        Given::Table(table) => (
            Tune::from_str(&table.to_string(), "<dict>", "tune", Path::new("")),
            "<dict>".to_owned(),
        ),
    };
    read.map_err(|e| tune_file_error(py, &file, &e))
}

/// A journal that cannot be continued, in the Python arguments' names (the CLI's messages
/// name `--resume` and `--fresh`).
fn journal_error(e: &JournalError) -> PyErr {
    match e {
        JournalError::Exists { path } => PyValueError::new_err(format!(
            "{path}: a partial tune is in out: resume=True continues it, fresh=True discards it"
        )),
        JournalError::Mismatch {
            path,
            found,
            expected,
        } => PyValueError::new_err(format!(
            "{path}: the journal of another tune file (`{found}`, expected `{expected}`): resume it with its own file, or discard it with fresh=True"
        )),
        JournalError::Damaged { path, line, what } => PyValueError::new_err(format!(
            "{path}: line {line}: {what}: the journal is damaged; discard it with fresh=True"
        )),
        JournalError::Io { .. } => PyRuntimeError::new_err(e.to_string()),
    }
}

/// `coxswain tune`: searches the tune `tunefile` (a path, TOML text or a dict of its keys) on
/// `threads` worker threads (default one per core). With `out`, journals there (`resume`
/// continues a partial tune, `fresh` discards it) and writes what `coxswain tune --out`
/// writes; without, writes nothing. Returns `{"name", "parameters": [keys], "history":
/// {column: array}, "best": {key: value}, "best_objective", "best_index", "summary":
/// summary.json, "paths": {file: path}}`.
#[pyfunction]
#[pyo3(signature = (tunefile, out=None, threads=None, resume=false, fresh=false))]
pub fn tune<'py>(
    py: Python<'py>,
    tunefile: &Bound<'py, PyAny>,
    out: Option<PathBuf>,
    threads: Option<&Bound<'py, PyAny>>,
    resume: bool,
    fresh: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let threads = crate::args::count_opt("threads", threads, 1)?;
    if resume && fresh {
        return Err(PyValueError::new_err(
            "resume, fresh: give one of them (resume=True continues the journal in out, fresh=True discards it)",
        ));
    }
    if out.is_none() && (resume || fresh) {
        return Err(PyValueError::new_err(
            "resume, fresh: need out (the journal of a partial tune is in out)",
        ));
    }
    let tune = load(py, tunefile)?;
    let lock = match &out {
        Some(dir) => Some(claim_out_dir(dir, "out").map_err(|f| {
            if f.code == 2 {
                PyValueError::new_err(f.message)
            } else {
                PyRuntimeError::new_err(f.message)
            }
        })?),
        None => None,
    };
    let result = py.detach(|| {
        cli_tune::run(
            &tune,
            out.as_deref(),
            threads,
            resume,
            fresh,
            &DataOnly,
            |_, _| {},
        )
    });
    drop(lock);
    let tuned = match result {
        Ok(t) => t,
        Err(TuneError::Interrupted { done }) => {
            return Err(PyKeyboardInterrupt::new_err(format!(
                "the tune stopped after {done} of {} evaluations",
                tune.budget
            )));
        }
        Err(TuneError::Other(e)) => {
            return Err(match e.downcast_ref::<JournalError>() {
                Some(j) => journal_error(j),
                None => PyRuntimeError::new_err(format!("{e:#}")),
            });
        }
    };
    let best = &tuned.winner;
    let d = PyDict::new(py);
    d.set_item("name", &tune.name)?;
    let names: Vec<&str> = tune.params.iter().map(|p| p.key.name()).collect();
    d.set_item("parameters", names.clone())?;
    // history.csv's columns, in its order.
    let history = PyDict::new(py);
    let h = &tuned.history;
    let ints = |f: fn(&cli_tune::Evaluation) -> usize| -> Vec<i64> {
        h.iter().map(|e| f(e) as i64).collect()
    };
    history.set_item("index", PyArray1::from_vec(py, ints(|e| e.index)))?;
    history.set_item("generation", PyArray1::from_vec(py, ints(|e| e.generation)))?;
    for (i, name) in names.iter().enumerate() {
        let col: Vec<f64> = h.iter().map(|e| e.values[i]).collect();
        history.set_item(*name, PyArray1::from_vec(py, col))?;
    }
    let objective: Vec<f64> = h.iter().map(|e| e.objective).collect();
    history.set_item("objective", PyArray1::from_vec(py, objective))?;
    history.set_item("failures", PyArray1::from_vec(py, ints(|e| e.failures)))?;
    d.set_item("history", history)?;
    let best_values = PyDict::new(py);
    for (name, v) in names.iter().zip(&best.values) {
        best_values.set_item(*name, *v)?;
    }
    d.set_item("best", best_values)?;
    d.set_item("best_objective", best.objective)?;
    // The defaults may win the certification race: then there is no evaluation index.
    if best.index < tuned.history.len() {
        d.set_item("best_index", best.index)?;
    } else {
        d.set_item("best_index", py.None())?;
    }
    let outcome = Outcome {
        history: &tuned.history,
        best,
        default: tuned.default,
        validation: &tuned.validation,
        certificate: tuned.certificate.as_ref(),
    };
    let summary = summary_json(&tune, &outcome).to_string();
    d.set_item(
        "summary",
        py.import("json")?.call_method1("loads", (summary,))?,
    )?;
    let paths = PyDict::new(py);
    if let Some(dir) = &out {
        for name in WRITTEN {
            let path = dir.join(name);
            if path.exists() {
                paths.set_item(name, path)?;
            }
        }
    }
    d.set_item("paths", paths)?;
    Ok(d)
}
