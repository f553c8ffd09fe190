//! Whole runs from Python: `run`, `compare` and `sweep`, through the CLI library's runner,
//! comparison and sweep (the same runs, rows and tables as `coxswain run`, `compare`, `sweep`),
//! with the time series as numpy arrays. The interpreter is detached while they simulate, so
//! runs in several Python threads run in parallel.

use std::ops::ControlFlow;
use std::path::PathBuf;

use coxswain::log::LogSchema;
use coxswain::sim::{Decimate, StepObserver, StepRecord};
use coxswain_studies::compare::{self as cli_compare, ArgNames, CompareOptions, Entry};
use coxswain_studies::failure::Failure;
use coxswain_studies::present::DataOnly;
use coxswain_studies::record::file::{RecordNames, Recording, RunTopics, check_target};
use coxswain_studies::runner::{self, RunOutcome};
use coxswain_studies::scenario::{CheckedScenario, Problem, ScenarioError as CliScenarioError};
use coxswain_studies::sweep::{self as cli_sweep, Sweep, stats, summary};
use coxswain_studies::trace::Trace;
use numpy::PyArray1;
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};

use crate::args::count_opt;
use crate::input::{self, ScenarioError, scenario_error};

/// The logged columns of a run, column-major, sized for the whole run up front.
struct Columns {
    schema: LogSchema,
    data: Vec<Vec<f64>>,
}

impl Columns {
    fn new(schema: LogSchema, rows: usize) -> Self {
        let data = (0..schema.len())
            .map(|_| Vec::with_capacity(rows))
            .collect();
        Self { schema, data }
    }
}

impl StepObserver for Columns {
    #[inline]
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        for (column, value) in self.data.iter_mut().zip(self.schema.values(record)) {
            column.push(value);
        }
        ControlFlow::Continue(())
    }
}

/// `log_every` as the CLI checks it.
fn check_log_every(log_every: usize) -> PyResult<usize> {
    if log_every == 0 {
        return Err(PyValueError::new_err("log_every: must be at least 1"));
    }
    Ok(log_every)
}

/// A run's outcome as the dict `coxswain.RunResult` is built from (`summary.json`'s fields,
/// plus the columns as float64 arrays and their units).
fn outcome_dict<'py>(
    py: Python<'py>,
    o: &RunOutcome,
    names: Vec<&'static str>,
    units: Vec<&'static str>,
    data: Vec<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("scenario", &o.scenario)?;
    d.set_item("controller", &o.scheme)?;
    d.set_item("status", o.status())?;
    d.set_item("error", o.error.as_ref().map(|e| e.to_string()))?;
    d.set_item("steps", o.steps)?;
    d.set_item("rows", o.rows)?;
    let metrics = PyDict::new(py);
    for (key, value) in o.metrics.reported() {
        metrics.set_item(key, value.filter(|x| x.is_finite()))?;
    }
    if o.metrics.follows_route() {
        // summary.json's list of the legs' times (its `metrics_json`).
        let legs: Vec<Option<f64>> = o
            .leg_times
            .iter()
            .map(|t| t.is_finite().then_some(*t))
            .collect();
        metrics.set_item(coxswain::metrics::LEG_TIMES_METRIC.0, legs)?;
    }
    d.set_item("metrics", metrics)?;
    let columns = PyDict::new(py);
    let unit_map = PyDict::new(py);
    for ((name, unit), column) in names.into_iter().zip(units).zip(data) {
        columns.set_item(name, PyArray1::from_vec(py, column))?;
        unit_map.set_item(name, unit)?;
    }
    d.set_item("columns", columns)?;
    d.set_item("units", unit_map)?;
    let last = match o.last {
        Some((t, s)) => {
            let l = PyDict::new(py);
            for (k, v) in [
                ("t", t),
                ("x", s.x),
                ("y", s.y),
                ("phi", s.phi),
                ("u", s.u),
                ("v", s.v),
                ("r", s.r),
            ] {
                l.set_item(k, v)?;
            }
            Some(l)
        }
        None => None,
    };
    d.set_item("last_state", last)?;
    d.set_item("warnings", o.warnings())?;
    let maxima = PyDict::new(py);
    for m in &o.monitors {
        maxima.set_item(format!("max_{}", m.name), m.max)?;
    }
    d.set_item("maxima", maxima)?;
    Ok(d)
}

fn setup_error(e: impl std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(format!("cannot set up the run: {e}"))
}

/// Runs `scenario` (a path, TOML text or a dict) with its controller or `controller`, keeping
/// every `log_every`-th row (and recording them into the MCAP file `record`, replacing an
/// existing one with `force`); returns the fields of a `RunResult`.
#[pyfunction]
#[pyo3(signature = (scenario, controller=None, log_every=1, record=None, force=false))]
pub fn run<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    controller: Option<&Bound<'py, PyAny>>,
    log_every: usize,
    record: Option<PathBuf>,
    force: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let log_every = check_log_every(log_every)?;
    let (s, source) = input::scenario(py, scenario)?;
    let s = input::with_controller(py, s, controller, &source)?;
    let (outcome, columns) = match &record {
        None => py.detach(|| execute_columns(&s, log_every, coxswain::sim::Discard)),
        Some(path) => {
            check_target(path, force, RECORD_NAMES)
                .map_err(|f| failure_error(py, &source.file, &f.message))?;
            py.detach(|| execute_recorded(&s, log_every, path))
                .map_err(|f| PyRuntimeError::new_err(f.message))?
        }
    };
    let outcome = outcome.map_err(setup_error)?;
    let names = columns.schema.names().collect();
    let units = columns.schema.columns().iter().map(|c| c.unit).collect();
    // The rows kept: summary.json's `rows` of `coxswain run --log-every K`.
    let rows = columns.data.first().map_or(0, Vec::len);
    let d = outcome_dict(py, &outcome, names, units, columns.data)?;
    d.set_item("rows", rows)?;
    Ok(d)
}

/// Runs `s`, keeping every `log_every`-th row in [`Columns`]; `extra` sees every step too.
fn execute_columns<O: StepObserver>(
    s: &CheckedScenario,
    log_every: usize,
    extra: O,
) -> (
    Result<RunOutcome, coxswain_studies::assemble::SetupError>,
    Columns,
) {
    let rows = s.sim_config().steps / log_every + 1;
    let mut columns = Columns::new(s.log_schema(), rows);
    let outcome = runner::execute(
        s,
        (
            Decimate {
                every: log_every,
                inner: &mut columns,
            },
            extra,
        ),
    );
    (outcome, columns)
}

/// [`execute_columns`], recording the kept rows into `path` too (placed when the run ends,
/// also when it failed; removed when the run could not be set up).
fn execute_recorded(
    s: &CheckedScenario,
    log_every: usize,
    path: &std::path::Path,
) -> Result<
    (
        Result<RunOutcome, coxswain_studies::assemble::SetupError>,
        Columns,
    ),
    Failure,
> {
    let topics = RunTopics {
        label: None,
        scenario: s,
        schema: s.log_schema(),
        log_every,
    };
    let (recording, recorders) = Recording::create(path, vec![topics]).map_err(Failure::runtime)?;
    let mut recorder = recorders.into_iter().next().expect("one run, one recorder");
    let (outcome, columns) = execute_columns(
        s,
        log_every,
        Decimate {
            every: log_every,
            inner: &mut recorder,
        },
    );
    recorder.finish();
    if outcome.is_ok() {
        recording.finish().map_err(Failure::runtime)?;
    }
    Ok((outcome, columns))
}

/// How `coxswain.compare`'s bad-input messages name its arguments.
const PYTHON_NAMES: ArgNames = ArgNames {
    controllers: "controllers",
    log_every: "log_every",
    out: "out",
    record: RECORD_NAMES,
};

/// How `run`'s and `compare`'s bad-input messages name the recording's arguments.
const RECORD_NAMES: RecordNames = RecordNames {
    record: "record",
    force: "force=True",
};

/// A unique scratch directory for a comparison without `out`.
fn scratch_dir() -> PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    std::env::temp_dir().join(format!(
        "coxswain-compare-{}-{}",
        std::process::id(),
        NEXT.fetch_add(1, Ordering::Relaxed)
    ))
}

/// A CLI failure (bad input) as a `ScenarioError` whose problems are its lines.
fn failure_error(py: Python<'_>, file: &str, message: &str) -> PyErr {
    let problems = message
        .lines()
        .map(|line| Problem {
            key: String::new(),
            value: String::new(),
            rule: line
                .strip_prefix(&format!("{file}: "))
                .unwrap_or(line)
                .into(),
        })
        .collect();
    scenario_error(
        py,
        &CliScenarioError {
            file: file.to_owned(),
            problems,
        },
    )
}

fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (v.to_string(),))
}

fn trace_dict<'py>(py: Python<'py>, o: &RunOutcome, trace: &Trace) -> PyResult<Bound<'py, PyDict>> {
    let names: Vec<&'static str> = trace.names().to_vec();
    let units = names
        .iter()
        .map(|n| {
            o.schema
                .columns()
                .iter()
                .find(|c| c.name == *n)
                .map_or("", |c| c.unit)
        })
        .collect();
    let data = names.iter().map(|n| trace.col(n).to_vec()).collect();
    outcome_dict(py, o, names, units, data)
}

/// `coxswain compare`: `scenario` under every controller of `controllers` (each a scheme name,
/// `LABEL=FILE.toml`, or a `(label, dict of [controller] keys)` pair), in parallel, writing
/// what the CLI writes into `out` (a scratch directory, removed afterwards, when `None`).
/// Returns `{"table": metrics.json, "markdown": metrics.md, "runs": {label: RunResult fields},
/// "out": out or None}`.
#[pyfunction]
#[pyo3(signature = (scenario, controllers, log_every=1, out=None, record=None, force=false))]
pub fn compare<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    controllers: &Bound<'py, PyAny>,
    log_every: usize,
    out: Option<PathBuf>,
    record: Option<PathBuf>,
    force: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (s, source) = input::scenario(py, scenario)?;
    let items: Vec<Bound<'py, PyAny>> = if let Ok(text) = controllers.extract::<String>() {
        text.split(',')
            .map(|x| PyString::new(py, x).into_any())
            .collect()
    } else {
        controllers
            .try_iter()?
            .collect::<PyResult<Vec<_>>>()
            .map_err(|_| PyTypeError::new_err("controllers: expected a list"))?
    };
    let mut entries = Vec::new();
    let mut lines = Vec::new();
    for item in &items {
        if let Ok(spec) = item.extract::<String>() {
            match Entry::parse_named(&spec, &s, &source.file, PYTHON_NAMES.controllers) {
                Ok(e) => entries.push(e),
                Err(f) => lines.push(f.message),
            }
        } else if let Ok(pair) = item.cast::<PyTuple>() {
            let (label, keys): (String, Bound<'py, PyAny>) = pair.extract()?;
            let layered = input::with_controller(py, s.clone(), Some(&keys), &source)?;
            entries.push(Entry::with_scenario(label, layered));
        } else {
            return Err(PyTypeError::new_err(
                "controllers: each item is a scheme name, LABEL=FILE.toml or (label, dict)",
            ));
        }
    }
    if !lines.is_empty() {
        return Err(failure_error(py, &source.file, &lines.join("\n")));
    }
    let (dir, scratch) = match &out {
        Some(d) => (d.clone(), false),
        None => (scratch_dir(), true),
    };
    let options = CompareOptions {
        log_every: check_log_every(log_every)?,
        names: PYTHON_NAMES,
        record,
        force,
        ..CompareOptions::default()
    };
    let result = py.detach(|| cli_compare::compare(&s, entries, &dir, &options));
    if scratch {
        let _ = std::fs::remove_dir_all(&dir);
    }
    let comparison = result.map_err(|f| {
        if f.code == 2 {
            failure_error(py, &source.file, &f.message)
        } else {
            PyRuntimeError::new_err(f.message)
        }
    })?;
    let table = comparison.table();
    let d = PyDict::new(py);
    d.set_item("table", json_to_py(py, &table.json())?)?;
    d.set_item("markdown", table.markdown())?;
    let runs = PyDict::new(py);
    for r in &comparison.runs {
        runs.set_item(&r.label, trace_dict(py, &r.outcome, &r.trace)?)?;
    }
    d.set_item("runs", runs)?;
    d.set_item("out", out)?;
    Ok(d)
}

/// `coxswain sweep`: the sweep file `path` (every run, or the first `runs`), on `threads`
/// worker threads (default: one per core). Returns `{"rows": {column: array or list},
/// "summary": summary.json, "manifest": manifest.json, "markdown": summary.md}`; with `out`,
/// also writes what `coxswain sweep --out` writes.
#[pyfunction]
#[pyo3(signature = (path, runs=None, threads=None, out=None))]
pub fn sweep<'py>(
    py: Python<'py>,
    path: PathBuf,
    runs: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let runs = count_opt("runs", runs, 1)?;
    let threads = count_opt("threads", threads, 1)?;
    if !path.exists() {
        return Err(pyo3::exceptions::PyFileNotFoundError::new_err((
            2,
            "path: no such file",
            path.display().to_string(),
        )));
    }
    let mut sw = Sweep::load(&path).map_err(|e| {
        let lines: Vec<String> = e.to_string().lines().map(str::to_owned).collect();
        let err = ScenarioError::new_err(lines.join("\n"));
        let _ = err.value(py).setattr("problems", lines);
        let _ = err.value(py).setattr("file", path.display().to_string());
        err
    })?;
    if let Some(n) = runs {
        if n == 0 || n > sw.runs {
            return Err(PyValueError::new_err(format!(
                "runs: must be 1 to the sweep's {} runs",
                sw.runs
            )));
        }
        sw.runs = n;
    }
    let workers = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from))
        .min(sw.total_runs());
    let rows = py
        .detach(|| run_sweep(&sw, workers))
        .ok_or_else(|| PyRuntimeError::new_err("a sweep worker thread panicked"))?;
    let manifest = sw.manifest(0, 1);
    if let Some(dir) = &out {
        let written = py.detach(|| {
            std::fs::create_dir_all(dir)
                .map_err(anyhow::Error::from)
                .and_then(|_| cli_sweep::write_all(dir, &manifest, &rows, &DataOnly))
        });
        written.map_err(|e| PyRuntimeError::new_err(format!("{e:#}")))?;
    }
    let summary = stats::summarize(&manifest, &rows);
    let d = PyDict::new(py);
    d.set_item("rows", rows_dict(py, &manifest, &rows)?)?;
    d.set_item(
        "summary",
        json_to_py(py, &summary::summary_json(&manifest, &summary))?,
    )?;
    d.set_item("manifest", json_to_py(py, &manifest.to_json())?)?;
    d.set_item("markdown", summary::summary_md(&manifest, &summary))?;
    Ok(d)
}

/// Every run of `sw` (each with every variant, as `coxswain sweep` runs it: [`Sweep::run`]),
/// on `workers` threads taking the next index in turn; rows sorted by run, then variant.
fn run_sweep(sw: &Sweep, workers: usize) -> Option<Vec<cli_sweep::table::Row>> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let mut runs: Vec<(usize, Vec<cli_sweep::table::Row>)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers.max(1))
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        if k >= sw.total_runs() {
                            return done;
                        }
                        done.push((k, sw.run(k)));
                    }
                })
            })
            .collect();
        let mut all = Vec::new();
        for h in handles {
            all.extend(h.join().ok()?);
        }
        Some(all)
    })?;
    runs.sort_by_key(|(k, _)| *k);
    Some(runs.into_iter().flat_map(|(_, rows)| rows).collect())
}

/// `runs.csv`'s columns: `run`, `variant`, `status`, `error`, `steps`, the draws by key, the
/// metrics (NaN where undefined or failed), the failure columns (empty strings, and NaN for
/// `failure_value` and `failure_time`, where the field is empty).
fn rows_dict<'py>(
    py: Python<'py>,
    m: &cli_sweep::table::Manifest,
    rows: &[cli_sweep::table::Row],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let ints = |f: fn(&cli_sweep::table::Row) -> usize| -> Vec<i64> {
        rows.iter().map(|r| f(r) as i64).collect()
    };
    d.set_item("run", PyArray1::from_vec(py, ints(|r| r.run)))?;
    d.set_item(
        "variant",
        PyList::new(py, rows.iter().map(|r| r.variant.as_str()))?,
    )?;
    d.set_item("status", PyList::new(py, rows.iter().map(|r| r.status()))?)?;
    d.set_item(
        "error",
        PyList::new(py, rows.iter().map(|r| r.error.as_str()))?,
    )?;
    d.set_item("steps", PyArray1::from_vec(py, ints(|r| r.steps)))?;
    for (i, key) in m.vary.iter().enumerate() {
        let col: Vec<f64> = rows.iter().map(|r| r.draws[i]).collect();
        d.set_item(key, PyArray1::from_vec(py, col))?;
    }
    for (i, (key, _, _)) in stats::metric_info().enumerate() {
        let col: Vec<f64> = rows
            .iter()
            .map(|r| r.metrics[i].unwrap_or(f64::NAN))
            .collect();
        d.set_item(key, PyArray1::from_vec(py, col))?;
    }
    d.set_item(
        "failure_kind",
        PyList::new(py, rows.iter().map(|r| r.failure.kind.as_str()))?,
    )?;
    d.set_item(
        "failure_quantity",
        PyList::new(py, rows.iter().map(|r| r.failure.quantity.as_str()))?,
    )?;
    let nan_when_empty = |f: fn(&cli_sweep::table::Row) -> Option<f64>| -> Vec<f64> {
        rows.iter().map(|r| f(r).unwrap_or(f64::NAN)).collect()
    };
    d.set_item(
        "failure_value",
        PyArray1::from_vec(py, nan_when_empty(|r| r.failure.value)),
    )?;
    d.set_item(
        "failure_time",
        PyArray1::from_vec(py, nan_when_empty(|r| r.failure.time)),
    )?;
    Ok(d)
}

/// The CLI's in-process run for `bench.py`: `repeats` times `runner::execute(scenario,
/// Discard)` (what `coxswain run` simulates, without its files), each timed in seconds.
#[pyfunction]
pub fn _time_cli_execute(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    repeats: usize,
) -> PyResult<Vec<f64>> {
    let (s, _) = input::scenario(py, scenario)?;
    py.detach(|| {
        (0..repeats)
            .map(|_| {
                let start = std::time::Instant::now();
                let outcome = runner::execute(&s, coxswain::sim::Discard).map_err(setup_error)?;
                std::hint::black_box(outcome);
                Ok(start.elapsed().as_secs_f64())
            })
            .collect()
    })
}
