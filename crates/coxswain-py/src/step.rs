//! The step API: `coxswain.Simulation` (the scenario's closed loop, stepped from Python, with
//! its own controller or with the caller's inputs) and `coxswain.Controller` (a built-in
//! controller, stepped from Python against any plant). Both are built by the CLI library's
//! `assemble` functions, as `coxswain run` builds its runs.

use std::sync::{Mutex, MutexGuard};

use coxswain::control::{ControlInput, ControlOutput, Controller};
use coxswain::guidance::TrackingTask;
use coxswain::guidance::los::PathSample;
use coxswain::log::LogSchema;
use coxswain::metrics::MetricsAccumulator;
use coxswain::reference::{Reference, ReferenceSample};
use coxswain::sim::{ShaftSpeedError, StepRecord};
use coxswain::vessel::{Measurement, VesselState};
use coxswain_studies::assemble::{self, ScenarioEnvironment};
use coxswain_studies::runner;
use coxswain_studies::scenario::CheckedScenario;
use coxswain_studies::scenario::paths::PathConfig;
use numpy::PyArray1;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::input;

pyo3::create_exception!(
    coxswain,
    SimulationFault,
    PyRuntimeError,
    "A numerical fault of the simulator or the controller (singularity, non-finite value, divergence, unstable weight update): the message names the time, the quantity and the state."
);

/// The names of a path-following sample's values (BOATS §4), in order: `Simulation.guidance`'s
/// keys and those `Controller.step` takes as its `path`.
pub(crate) const PATH_FIELDS: [&str; 8] = [
    "psi_ref", "x_e", "y_e", "pi_h", "adaptive", "psi_d", "r_d", "waypoint",
];

/// A path sample's values in [`PATH_FIELDS`] order (the waypoint as a number).
fn path_values(p: &PathSample) -> [f64; 8] {
    [
        p.psi_ref,
        p.x_e,
        p.y_e,
        p.pi_h,
        p.adaptive,
        p.psi_d,
        p.r_d,
        p.waypoint as f64,
    ]
}

/// The path sample of `path`, a dict with every key of [`PATH_FIELDS`]: finite values and a
/// waypoint that is a whole number of at least 1; a `ValueError` naming the key otherwise.
fn path_of(path: &Bound<'_, PyAny>) -> PyResult<PathSample> {
    let d = path
        .cast::<PyDict>()
        .map_err(|_| PyValueError::new_err("path: must be a dict of the guidance's values"))?;
    let mut v = [0.0; 8];
    for (slot, name) in v.iter_mut().zip(PATH_FIELDS) {
        let item = d.get_item(name)?.ok_or_else(|| {
            PyValueError::new_err(format!(
                "path: no {name:?}; a path sample has {}",
                PATH_FIELDS.join(", ")
            ))
        })?;
        *slot = item.extract::<f64>()?;
    }
    let [psi_ref, x_e, y_e, pi_h, adaptive, psi_d, r_d, waypoint] = finite("path", v)?;
    if waypoint < 1.0 || waypoint.fract() != 0.0 {
        return Err(PyValueError::new_err(format!(
            "path: waypoint = {waypoint}: must be a whole number of at least 1"
        )));
    }
    Ok(PathSample {
        psi_ref,
        x_e,
        y_e,
        pi_h,
        adaptive,
        psi_d,
        r_d,
        waypoint: waypoint as usize,
    })
}

/// The scenario's controller as the registry builds it (FT-ORDCL by value).
pub(crate) type Built = coxswain_studies::scenario::controllers::BuiltController;
pub(crate) type ScenarioSimulation<C> =
    coxswain::sim::Simulation<ScenarioEnvironment, PathConfig, C>;

pub(crate) fn poisoned<T>(_: T) -> PyErr {
    PyRuntimeError::new_err("a previous call panicked while holding this object")
}

/// `values`, the Python argument `arg`, when every entry is finite; a `ValueError` naming
/// the argument, the entry and its value otherwise (a NaN or infinity would only come back
/// as a fault or a NaN later).
pub(crate) fn finite<const N: usize>(arg: &str, values: [f64; N]) -> PyResult<[f64; N]> {
    match values.iter().position(|x| !x.is_finite()) {
        None => Ok(values),
        Some(i) => Err(PyValueError::new_err(format!(
            "{arg}[{i}] = {}: must be finite",
            values[i]
        ))),
    }
}

pub(crate) fn state_of(values: [f64; 6]) -> VesselState {
    VesselState::from_array(values)
}

fn array6<'py>(py: Python<'py>, s: &VesselState) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, &s.to_array())
}

fn reference_dict<'py>(py: Python<'py>, r: &ReferenceSample) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in [
        ("x_d", r.x_d),
        ("y_d", r.y_d),
        ("x_d_dot", r.x_d_dot),
        ("y_d_dot", r.y_d_dot),
        ("x_d_ddot", r.x_d_ddot),
        ("y_d_ddot", r.y_d_ddot),
    ] {
        d.set_item(k, v)?;
    }
    Ok(d)
}

fn reference_of(values: [f64; 6]) -> ReferenceSample {
    let [x_d, y_d, x_d_dot, y_d_dot, x_d_ddot, y_d_ddot] = values;
    ReferenceSample {
        x_d,
        y_d,
        x_d_dot,
        y_d_dot,
        x_d_ddot,
        y_d_ddot,
    }
}

struct Inner {
    sim: ScenarioSimulation<Built>,
    initial: VesselState,
    /// The columns of a step the scenario's controller took, and of one with the caller's input.
    own: LogSchema,
    caller: LogSchema,
    /// The last step's values, in the columns of `own` or (`by_caller`) of `caller`.
    row: Vec<f64>,
    by_caller: bool,
    metrics: MetricsAccumulator,
    fresh_metrics: MetricsAccumulator,
    seed: Option<u64>,
}

impl Inner {
    fn keep(row: &mut Vec<f64>, schema: &LogSchema, record: &StepRecord<'_>) {
        row.clear();
        row.extend(schema.values(record));
    }
}

/// The scenario's closed loop, stepped from Python.
#[pyclass(module = "coxswain._coxswain", name = "Simulation", frozen)]
pub struct PySimulation {
    inner: Mutex<Inner>,
    duration: f64,
    step: f64,
    steps: usize,
    name: String,
    scheme: String,
}

impl PySimulation {
    fn lock(&self) -> PyResult<MutexGuard<'_, Inner>> {
        self.inner.lock().map_err(poisoned)
    }
}

pub(crate) fn build_simulation(
    s: &CheckedScenario,
) -> PyResult<(ScenarioSimulation<Built>, LogSchema)> {
    let controller = assemble::controller(s)
        .map_err(|e| PyRuntimeError::new_err(format!("cannot build the controller: {e}")))?;
    let schema = runner::log_schema(s, &controller);
    let sim = assemble::simulation(s, s.reference.clone(), controller)
        .map_err(|e| PyRuntimeError::new_err(format!("cannot set up the run: {e}")))?;
    Ok((sim, schema))
}

#[pymethods]
impl PySimulation {
    /// `Simulation(scenario, controller=None)`: the closed loop of `scenario` (a path, TOML
    /// text or a dict), with its `[controller]` or `controller` (a scheme name or a dict of
    /// `[controller]` keys), at `k = 0`.
    #[new]
    #[pyo3(signature = (scenario, controller=None))]
    fn new(
        py: Python<'_>,
        scenario: &Bound<'_, PyAny>,
        controller: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let (s, source) = input::scenario(py, scenario)?;
        let s = input::with_controller(py, s, controller, &source)?;
        let (sim, own) = build_simulation(&s)?;
        let config = *sim.config();
        let metrics = MetricsAccumulator::new(&s.metrics, config.step, config.steps);
        Ok(Self {
            inner: Mutex::new(Inner {
                sim,
                initial: s.initial,
                row: Vec::with_capacity(own.len()),
                own,
                caller: LogSchema::with_world(&[], false, s.world_columns())
                    .with_thrusters(&s.thrusters),
                by_caller: false,
                fresh_metrics: metrics.clone(),
                metrics,
                seed: None,
            }),
            duration: s.duration,
            step: config.step,
            steps: config.steps,
            name: s.name.clone(),
            scheme: s.controller.kind().scheme.to_owned(),
        })
    }

    /// Back to `k = 0`: from the scenario's `[initial]` state, or from `initial`
    /// (`x, y, phi, u, v, r`); the controller and the metrics reset. `seed` replaces the
    /// `[sensor]` table's seed (the sensor noise is a scenario's only random part): the same
    /// seed gives the same run bit for bit, another seed another noise realisation. Without
    /// a sensor every seed gives the same simulation (the seed is kept as `seed`, for
    /// wrappers that draw from it). A non-finite `initial` is a `ValueError`.
    #[pyo3(signature = (seed=None, initial=None))]
    fn reset(&self, seed: Option<u64>, initial: Option<[f64; 6]>) -> PyResult<()> {
        let initial = initial.map(|v| finite("initial", v)).transpose()?;
        let mut g = self.lock()?;
        let start = initial.map_or(g.initial, state_of);
        match seed {
            Some(seed) => g.sim.reset_with_seed(start, seed),
            None => g.sim.reset(start),
        }
        g.metrics = g.fresh_metrics.clone();
        g.row.clear();
        g.seed = seed;
        Ok(())
    }

    /// One step at `t_k`: with neither argument the scenario's controller acts; with
    /// `tau=(tau_u, tau_r)` (N, N·m) the caller is the controller, the input held over
    /// `[t_k, t_k + h)`; with `shaft_speeds` (rad/s, one per thruster in the vessel file's
    /// order, see `thrusters()`) the caller commands the shafts in the place of the
    /// controller and the allocation: each speed clipped to its `[n_min, n_max]`, each shaft
    /// following its command by its lag, the plant receiving what the held speeds produce.
    /// Raises `SimulationFault` on a numerical fault (and on every step after it until
    /// `reset`), `RuntimeError` past the horizon, `ValueError` (before stepping) for a
    /// non-finite `tau` or `shaft_speeds`, for both given, for `shaft_speeds` of another
    /// length than the thrusters or on a vessel without thrusters.
    #[pyo3(signature = (tau=None, shaft_speeds=None))]
    fn step(&self, tau: Option<[f64; 2]>, shaft_speeds: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let tau = tau.map(|v| finite("tau", v)).transpose()?;
        let shaft_speeds = shaft_speeds.map(speeds_of).transpose()?;
        if tau.is_some() && shaft_speeds.is_some() {
            return Err(PyValueError::new_err(
                "tau, shaft_speeds: give one of them (or neither, for the scenario's controller)",
            ));
        }
        let mut g = self.lock()?;
        let inner = &mut *g;
        if let Some(n_c) = &shaft_speeds {
            check_speeds(&inner.sim, n_c)?;
        }
        if inner.sim.is_finished() {
            return Err(PyRuntimeError::new_err(format!(
                "the simulation has taken its {} steps (t = {} s): call reset()",
                self.steps + 1,
                self.duration
            )));
        }
        let fault = |e: coxswain::sim::SimError| SimulationFault::new_err(e.to_string());
        let result = match (tau, &shaft_speeds) {
            (None, None) => inner.sim.step().map_err(fault),
            (Some(tau), _) => inner.sim.step_with_input(tau).map_err(fault),
            (None, Some(n_c)) => inner.sim.step_with_shaft_speeds(n_c).map_err(|e| match e {
                ShaftSpeedError::Fault(e) => fault(e),
                // `check_speeds` has refused the others, each in the argument's words.
                other => PyValueError::new_err(format!("shaft_speeds: {other}")),
            }),
        };
        let record = result?;
        inner.metrics.add(&record);
        inner.by_caller = tau.is_some() || shaft_speeds.is_some();
        let schema = if inner.by_caller {
            &inner.caller
        } else {
            &inner.own
        };
        Inner::keep(&mut inner.row, schema, &record);
        Ok(())
    }

    /// The vessel's thrusters in the vessel file's order (`shaft_speeds`' order), each a dict:
    /// `name`, `kind` (`propeller`, `tunnel` or `azimuth`), `n_min`, `n_max` (rad/s),
    /// `k_pos`, `k_neg` (N·s²), `T_n` (s). Empty for a vessel without thrusters.
    fn thrusters<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let g = self.lock()?;
        let Some(thrusters) = g.sim.thrusters() else {
            return Ok(Vec::new());
        };
        thrusters
            .specs()
            .iter()
            .map(|t| {
                let d = PyDict::new(py);
                d.set_item("name", t.name)?;
                d.set_item("kind", t.kind.name())?;
                for (k, v) in [
                    ("n_min", t.n_min),
                    ("n_max", t.n_max),
                    ("k_pos", t.k_pos),
                    ("k_neg", t.k_neg),
                    ("T_n", t.time_constant),
                ] {
                    d.set_item(k, v)?;
                }
                Ok(d)
            })
            .collect()
    }

    /// The time `t_k = k h` of the next step (s).
    #[getter]
    fn t(&self) -> PyResult<f64> {
        Ok(self.lock()?.sim.t())
    }

    /// The index `k` of the next step.
    #[getter]
    fn k(&self) -> PyResult<usize> {
        Ok(self.lock()?.sim.k())
    }

    /// The true state at `t`: `[x, y, phi, u, v, r]` (η in m, m, rad; ν in m/s, m/s, rad/s).
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let s = *self.lock()?.sim.state();
        Ok(array6(py, &s))
    }

    /// The sensor's measurement of the state at `t` (WORLD §4: delayed, sampled, biased and
    /// noisy as the scenario's `[sensor]` says), `[x, y, phi, u, v, r]`: the very sample the
    /// next step's controller sees. `None` for a scenario without `[sensor]`. Reading it
    /// changes no number of the run.
    #[getter]
    fn measurement<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray1<f64>>>> {
        let measured = self.lock()?.sim.measure();
        Ok(measured.map(|m| array6(py, &m)))
    }

    /// The path-following guidance's sample of the step at `t` (BOATS §4: `psi_ref`, `x_e`,
    /// `y_e`, `pi_h`, `adaptive`, `psi_d`, `r_d`, `waypoint`), stepped from the position the
    /// controller will see and kept for that step: the very sample its controller gets.
    /// `None` without a `[route]`, and with an `[observer]` (whose estimate, which the guidance
    /// is stepped from, exists only inside the step). Reading it changes no number of the run.
    #[getter]
    fn guidance<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(sample) = self.lock()?.sim.guide_ahead() else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        for (name, value) in PATH_FIELDS.iter().zip(path_values(&sample)) {
            d.set_item(*name, value)?;
        }
        Ok(Some(d))
    }

    /// The tracking task's errors of the state at `t` (SPEC (2)–(5)): `z_e`, `theta_e`, `z_s`,
    /// `x_e`, `y_e`.
    #[getter]
    fn tracking_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = self.lock()?.sim.tracking_error();
        let d = PyDict::new(py);
        for (k, v) in [
            ("z_e", e.z_e),
            ("theta_e", e.theta_e),
            ("z_s", e.z_s),
            ("x_e", e.x_e),
            ("y_e", e.y_e),
        ] {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The reference at `t`: `x_d`, `y_d` and their first and second derivatives.
    #[getter]
    fn reference<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let r = self.lock()?.sim.reference_sample();
        reference_dict(py, &r)
    }

    /// The last step's row, as `timeseries.csv` has it (the row of `t_{k−1}`): the
    /// controller's columns, or the simulator's own after a step with `tau`. `None` before
    /// the first step.
    #[getter]
    fn record<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let g = self.lock()?;
        if g.row.is_empty() {
            return Ok(None);
        }
        let schema = if g.by_caller { &g.caller } else { &g.own };
        let d = PyDict::new(py);
        for (name, v) in schema.names().zip(&g.row) {
            d.set_item(name, *v)?;
        }
        Ok(Some(d))
    }

    /// The columns of a step the scenario's controller takes (`timeseries.csv`'s header).
    #[getter]
    fn columns(&self) -> PyResult<Vec<&'static str>> {
        Ok(self.lock()?.own.names().collect())
    }

    /// The metrics of the steps taken since the last reset (`summary.json`'s `metrics`; a
    /// route's `time_per_leg` a list).
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let g = self.lock()?;
        let m = g.metrics.finish();
        let d = PyDict::new(py);
        for (key, value) in m.reported() {
            d.set_item(key, value.filter(|x| x.is_finite()))?;
        }
        if m.follows_route() {
            let legs: Vec<Option<f64>> = g
                .metrics
                .leg_times()
                .map(|t| t.is_finite().then_some(t))
                .collect();
            d.set_item(coxswain::metrics::LEG_TIMES_METRIC.0, legs)?;
        }
        Ok(d)
    }

    /// The fault that stopped the simulation, or `None`.
    #[getter]
    fn fault(&self) -> PyResult<Option<String>> {
        Ok(self.lock()?.sim.fault().map(|e| e.to_string()))
    }

    /// Whether the steps `k = 0..=N` of the scenario's duration have all been taken.
    #[getter]
    fn finished(&self) -> PyResult<bool> {
        Ok(self.lock()?.sim.is_finished())
    }

    /// The seed of the last `reset`, if one was given.
    #[getter]
    fn seed(&self) -> PyResult<Option<u64>> {
        Ok(self.lock()?.seed)
    }

    /// The scenario's duration `T` (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.duration
    }

    /// The step `h` (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.step
    }

    /// The number of steps `N` of the duration (samples `k = 0..=N`).
    #[getter]
    fn steps(&self) -> usize {
        self.steps
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// The scenario's controller scheme.
    #[getter]
    fn scheme(&self) -> &str {
        &self.scheme
    }

    /// The tracking task's design distance `z0` (m).
    #[getter]
    fn z0(&self) -> PyResult<f64> {
        Ok(self.lock()?.sim.config().task.z0)
    }

    /// The divergence bounds (`[limits]`): `max_speed` (m/s), `max_yaw_rate` (rad/s),
    /// `max_distance` (m), `max_tau_u` (N), `max_tau_r` (N·m).
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let l = self.lock()?.sim.config().limits;
        let d = PyDict::new(py);
        for (k, v) in [
            ("max_speed", l.max_speed),
            ("max_yaw_rate", l.max_yaw_rate),
            ("max_distance", l.max_distance),
            ("max_tau_u", l.max_tau_u),
            ("max_tau_r", l.max_tau_r),
        ] {
            d.set_item(k, v)?;
        }
        Ok(d)
    }
}

/// The numbers of `arg`, the Python argument `shaft_speeds` (a list, a tuple, a numpy array:
/// any iterable of numbers); a `TypeError` naming the argument otherwise.
fn speeds_of(arg: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let not_numbers = || {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "shaft_speeds: need a sequence of numbers (rad/s), not {}",
            arg.get_type()
                .name()
                .map_or_else(|_| "this".to_owned(), |n| n.to_string())
        ))
    };
    if arg.is_instance_of::<pyo3::types::PyString>() {
        return Err(not_numbers());
    }
    arg.try_iter()
        .map_err(|_| not_numbers())?
        .map(|x| {
            x.and_then(|x| x.extract::<f64>())
                .map_err(|_| not_numbers())
        })
        .collect()
}

/// `n_c`, the Python argument `shaft_speeds`, when the simulation has thrusters, one speed per
/// thruster and every speed finite; a `ValueError` naming the argument otherwise.
pub(crate) fn check_speeds<E, R, C>(
    sim: &coxswain::sim::Simulation<E, R, C>,
    n_c: &[f64],
) -> PyResult<()>
where
    E: coxswain::environment::Environment,
    R: Reference,
    C: Controller,
{
    let Some(thrusters) = sim.thrusters() else {
        return Err(PyValueError::new_err(
            "shaft_speeds: the scenario's vessel has no thrusters (a vessel file with [[thruster]] tables has)",
        ));
    };
    let m = thrusters.specs().len();
    if n_c.len() != m {
        return Err(PyValueError::new_err(format!(
            "shaft_speeds: {} values for the vessel's {m} thrusters (one per thruster, in the vessel file's order)",
            n_c.len()
        )));
    }
    if let Some(i) = n_c.iter().position(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "shaft_speeds[{i}] = {}: must be finite (rad/s)",
            n_c[i]
        )));
    }
    Ok(())
}

struct ControllerInner {
    controller: Built,
    reference: PathConfig,
    task: TrackingTask,
    diagnostics: Vec<f64>,
    last: Option<ControlOutput>,
}

/// A built-in controller, stepped from Python against any plant.
#[pyclass(module = "coxswain._coxswain", name = "Controller", frozen)]
pub struct PyController {
    inner: Mutex<ControllerInner>,
    step: f64,
    scheme: String,
    channels: Vec<&'static str>,
}

#[pymethods]
impl PyController {
    /// `Controller(scenario={}, controller=None)`: the controller of `scenario`'s
    /// `[controller]` (or of `controller`, a scheme name or a dict of keys), for its period
    /// `h`, with its tracking task (`z0`) and its `[reference]` path (used when `step` is given
    /// no reference).
    #[new]
    #[pyo3(signature = (scenario=None, controller=None))]
    fn new(
        py: Python<'_>,
        scenario: Option<&Bound<'_, PyAny>>,
        controller: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let empty = PyDict::new(py).into_any();
        let (s, source) = input::scenario(py, scenario.unwrap_or(&empty))?;
        let s = input::with_controller(py, s, controller, &source)?;
        let built = assemble::controller(&s)
            .map_err(|e| PyRuntimeError::new_err(format!("cannot build the controller: {e}")))?;
        let channels = built.channels().iter().map(|c| c.name).collect();
        Ok(Self {
            inner: Mutex::new(ControllerInner {
                diagnostics: vec![0.0; built.channels().len()],
                controller: built,
                reference: s.reference.clone(),
                task: s.task,
                last: None,
            }),
            step: s.sim_config().step,
            scheme: s.controller.kind().scheme.to_owned(),
            channels,
        })
    }

    /// The inputs `(tau_u, tau_r)` (N, N·m) at time `t` for the measured `state`
    /// (`x, y, phi, u, v, r`) and the desired point `reference` (`x_d, y_d, x_d_dot, y_d_dot,
    /// x_d_ddot, y_d_ddot`; by default the scenario's path at `t`) and, for path following,
    /// the guidance's sample `path` (a dict of `Simulation.guidance`'s keys; what
    /// `heading-autopilot` steers by). Call it once per period `h`, in order: the controller
    /// advances its own state by `h`. Raises `SimulationFault` on a numerical fault (a
    /// singularity of the guidance, a non-finite value), `ValueError` for a non-finite
    /// argument or a path sample without one of its keys.
    #[pyo3(signature = (t, state, reference=None, path=None))]
    fn step(
        &self,
        t: f64,
        state: [f64; 6],
        reference: Option<[f64; 6]>,
        path: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<(f64, f64)> {
        let [t] = finite("t", [t])?;
        let state = finite("state", state)?;
        let reference = reference.map(|v| finite("reference", v)).transpose()?;
        let path = path.map(path_of).transpose()?;
        let mut g = self.inner.lock().map_err(poisoned)?;
        let inner = &mut *g;
        let reference = reference.map_or_else(|| inner.reference.sample(t), reference_of);
        let measurement = Measurement::new(state_of(state));
        let tracking = inner.task.errors(&measurement, &reference);
        let input = ControlInput {
            t,
            measurement,
            reference,
            tracking,
            path,
        };
        let output = inner
            .controller
            .step(&input, &mut inner.diagnostics)
            .map_err(|e| SimulationFault::new_err(e.to_string()))?;
        inner.last = Some(output);
        Ok((output.tau_u, output.tau_r))
    }

    /// Forgets everything learned and recorded, as at construction.
    fn reset(&self) -> PyResult<()> {
        let mut g = self.inner.lock().map_err(poisoned)?;
        g.controller.reset();
        g.diagnostics.fill(0.0);
        g.last = None;
        Ok(())
    }

    /// The controller's estimate `(D_u_hat, D_r_hat)` of the lumped unknowns (42) at the last
    /// step, or `None` (before a step, or for a controller that estimates nothing).
    #[getter]
    fn estimate(&self) -> PyResult<Option<(f64, f64)>> {
        let g = self.inner.lock().map_err(poisoned)?;
        Ok(g.last.and_then(|o| o.estimate).map(|e| (e[0], e[1])))
    }

    /// The last step's diagnostics, by channel name.
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let g = self.inner.lock().map_err(poisoned)?;
        let d = PyDict::new(py);
        for (name, v) in self.channels.iter().zip(&g.diagnostics) {
            d.set_item(*name, *v)?;
        }
        Ok(d)
    }

    /// The names of the controller's diagnostic channels.
    #[getter]
    fn channels(&self) -> Vec<&'static str> {
        self.channels.clone()
    }

    /// The controller's period `h` (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.step
    }

    /// The scheme (any registered one, e.g. `ft-ordcl`).
    #[getter]
    fn scheme(&self) -> &str {
        &self.scheme
    }

    /// The tracking task's design distance `z0` (m).
    #[getter]
    fn z0(&self) -> PyResult<f64> {
        Ok(self.inner.lock().map_err(poisoned)?.task.z0)
    }
}
