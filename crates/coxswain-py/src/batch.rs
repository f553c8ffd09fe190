//! `coxswain._coxswain.TrackingBatch`: N closed loops of one scenario with the caller as the
//! controller, stepped together from numpy arrays, the interpreter released and the
//! simulations split across worker threads. It is the core of `coxswain.gym.TrackingVecEnv`
//! and does per environment exactly what `coxswain.gym.TrackingEnv.step` does through
//! `Simulation` (the action clipped to [-1, 1] and scaled, held for `action_repeat` steps,
//! the observation clipped to its bounds, the reward), so that the two agree bit for bit; with
//! `actions = "shaft-speeds"` an action is one number per thruster, mapped onto its speed
//! range as `TrackingEnv` maps it.

use std::sync::Mutex;

use coxswain::actuator::thrusters::MAX_THRUSTERS;
use coxswain_studies::scenario::CheckedScenario;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::args::{count, count_opt};
use crate::input;
use crate::step::{Built, ScenarioSimulation, build_simulation, finite, poisoned, state_of};

/// The most environments one batch holds: 65,536. Each holds its own simulation (plant,
/// controller, reference, metrics), about [`ENV_BYTES`] for Case 1, so the limit is about
/// 0.9 GB; a batch past it is refused before anything is built.
pub const MAX_NUM_ENVS: usize = 65_536;

/// The memory of one environment of Case 1: a million of them take about 13 GB resident.
/// The estimate the refusal of [`MAX_NUM_ENVS`] quotes.
pub const ENV_BYTES: u64 = 13_000;

/// The shaft-speed actions' ranges: thruster `i`'s `[n_min, n_max]` as `lo[i]`, `hi[i]`.
#[derive(Debug, Clone, Copy)]
struct Shafts {
    count: usize,
    lo: [f64; MAX_THRUSTERS],
    hi: [f64; MAX_THRUSTERS],
}

/// How actions become inputs and steps become rewards (`TrackingEnv`'s arguments).
#[derive(Debug, Clone, Copy)]
struct Task {
    /// With `actions = "shaft-speeds"`: the thrusters' speed ranges.
    shafts: Option<Shafts>,
    tau_limits: [f64; 2],
    repeat: usize,
    w_theta: f64,
    w_effort: f64,
    fault_penalty: f64,
    low: [f64; 5],
    high: [f64; 5],
}

/// One environment's result of a step.
#[derive(Debug, Clone, Default)]
struct Outcome {
    obs: [f64; 5],
    reward: f64,
    terminated: bool,
    truncated: bool,
    fault: Option<String>,
}

/// The observation `[z_e, theta_e, u, v, r]` of the true state at `t`, clipped to the bounds.
fn observe(sim: &ScenarioSimulation<Built>, task: &Task) -> [f64; 5] {
    let e = sim.tracking_error();
    let s = sim.state();
    let mut obs = [e.z_e, e.theta_e, s.u, s.v, s.r];
    for ((x, lo), hi) in obs.iter_mut().zip(task.low).zip(task.high) {
        *x = x.clamp(lo, hi);
    }
    obs
}

/// `TrackingEnv.step` of one environment: the action `a` clipped to [-1, 1], scaled to
/// `(tau_u, tau_r)` (or, with shaft-speed actions, mapped onto each thruster's
/// `[n_min, n_max]`: `n_c = n_min + (a + 1) (n_max - n_min) / 2`) and held for up to `repeat`
/// steps (fewer at a fault or at the horizon); the reward
/// `-(z_e² + w_theta θ_e² + w_effort |a|²) - fault_penalty [fault]`.
fn step_one(sim: &mut ScenarioSimulation<Built>, a: &[f64; MAX_THRUSTERS], task: &Task) -> Outcome {
    let mut fault = None;
    let effort = match &task.shafts {
        None => {
            let a = [a[0].clamp(-1.0, 1.0), a[1].clamp(-1.0, 1.0)];
            let tau = [a[0] * task.tau_limits[0], a[1] * task.tau_limits[1]];
            for _ in 0..task.repeat {
                if sim.is_finished() {
                    break;
                }
                if let Err(e) = sim.step_with_input(tau) {
                    fault = Some(e.to_string());
                    break;
                }
            }
            a[0] * a[0] + a[1] * a[1]
        }
        Some(shafts) => {
            let m = shafts.count;
            let mut n_c = [0.0; MAX_THRUSTERS];
            let mut effort = 0.0;
            for i in 0..m {
                let x = a[i].clamp(-1.0, 1.0);
                let (lo, hi) = (shafts.lo[i], shafts.hi[i]);
                n_c[i] = lo + (x + 1.0) * (0.5 * (hi - lo));
                effort += x * x;
            }
            for _ in 0..task.repeat {
                if sim.is_finished() {
                    break;
                }
                if let Err(e) = sim.step_with_shaft_speeds(&n_c[..m]) {
                    fault = Some(e.to_string());
                    break;
                }
            }
            effort
        }
    };
    let obs = observe(sim, task);
    let mut reward = -(obs[0] * obs[0] + task.w_theta * (obs[1] * obs[1]) + task.w_effort * effort);
    let terminated = fault.is_some();
    if terminated {
        reward -= task.fault_penalty;
    }
    Outcome {
        obs,
        reward,
        terminated,
        truncated: !terminated && sim.is_finished(),
        fault,
    }
}

struct Inner {
    sims: Vec<ScenarioSimulation<Built>>,
    outcomes: Vec<Outcome>,
}

/// N closed loops of one scenario, stepped together (see the module's documentation).
#[pyclass(module = "coxswain._coxswain", name = "TrackingBatch", frozen)]
pub struct PyTrackingBatch {
    inner: Mutex<Inner>,
    task: Task,
    pool: rayon::ThreadPool,
    /// Environments per work item: the batch split into about one chunk per thread.
    chunk: usize,
}

/// `n` rows of `width` values as an `(n, width)` array.
fn rows_array<'py, const W: usize>(
    py: Python<'py>,
    rows: impl Iterator<Item = [f64; W]>,
    n: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = rows.flatten().collect();
    Array2::from_shape_vec((n, W), flat)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| PyRuntimeError::new_err(format!("rows of {W}: {e}")))
}

impl PyTrackingBatch {
    fn build(s: &CheckedScenario, n: usize) -> PyResult<Vec<ScenarioSimulation<Built>>> {
        (0..n)
            .map(|_| build_simulation(s).map(|(sim, _)| sim))
            .collect()
    }
}

#[pymethods]
impl PyTrackingBatch {
    /// `TrackingBatch(scenario, num_envs, tau_limits, action_repeat, w_theta, w_effort,
    /// fault_penalty, low, high, threads=None, actions="tau")`: `num_envs` closed loops of
    /// `scenario` at `k = 0` (the arguments as `TrackingEnv` checks them; `low`, `high` the
    /// observation's bounds), stepped on `threads` worker threads (default one per core);
    /// `actions`: `"tau"` (two per environment) or `"shaft-speeds"` (one per thruster; a
    /// scenario without thrusters is a `ValueError`).
    #[new]
    #[pyo3(signature = (scenario, num_envs, tau_limits, action_repeat, w_theta, w_effort, fault_penalty, low, high, threads=None, actions="tau"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        scenario: &Bound<'_, PyAny>,
        num_envs: &Bound<'_, PyAny>,
        tau_limits: [f64; 2],
        action_repeat: &Bound<'_, PyAny>,
        w_theta: f64,
        w_effort: f64,
        fault_penalty: f64,
        low: [f64; 5],
        high: [f64; 5],
        threads: Option<&Bound<'_, PyAny>>,
        actions: &str,
    ) -> PyResult<Self> {
        if actions != "tau" && actions != "shaft-speeds" {
            return Err(PyValueError::new_err(format!(
                "actions = {actions:?}: must be \"tau\" or \"shaft-speeds\""
            )));
        }
        let num_envs = count("num_envs", num_envs, 1)?;
        if num_envs > MAX_NUM_ENVS {
            return Err(PyValueError::new_err(format!(
                "num_envs = {num_envs}: at most {MAX_NUM_ENVS} (each environment holds its own \
                 simulation, about {} kB for Case 1: {num_envs} would take about {} MB)",
                ENV_BYTES / 1000,
                num_envs as u64 * ENV_BYTES / 1_000_000
            )));
        }
        let action_repeat = count("action_repeat", action_repeat, 1)?;
        let threads = count_opt("threads", threads, 1)?;
        let tau_limits = finite("tau_limits", tau_limits)?;
        let [w_theta] = finite("w_theta", [w_theta])?;
        let [w_effort] = finite("w_effort", [w_effort])?;
        let [fault_penalty] = finite("fault_penalty", [fault_penalty])?;
        let low = finite("low", low)?;
        let high = finite("high", high)?;
        if low.iter().zip(&high).any(|(lo, hi)| lo > hi) {
            return Err(PyValueError::new_err("low, high: need low <= high"));
        }
        let (s, _) = input::scenario(py, scenario)?;
        let sims = Self::build(&s, num_envs)?;
        let shafts = if actions == "tau" {
            None
        } else {
            let Some(thrusters) = sims.first().and_then(|sim| sim.thrusters()) else {
                return Err(PyValueError::new_err(
                    "actions = \"shaft-speeds\": the scenario's vessel has no thrusters (a vessel file with [[thruster]] tables has)",
                ));
            };
            let mut shafts = Shafts {
                count: thrusters.specs().len(),
                lo: [0.0; MAX_THRUSTERS],
                hi: [0.0; MAX_THRUSTERS],
            };
            for (i, t) in thrusters.specs().iter().enumerate() {
                shafts.lo[i] = t.n_min;
                shafts.hi[i] = t.n_max;
            }
            Some(shafts)
        };
        let threads = threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from))
            .min(num_envs);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| {
                PyRuntimeError::new_err(format!("cannot start the worker threads: {e}"))
            })?;
        Ok(Self {
            inner: Mutex::new(Inner {
                sims,
                outcomes: vec![Outcome::default(); num_envs],
            }),
            task: Task {
                shafts,
                tau_limits,
                repeat: action_repeat,
                w_theta,
                w_effort,
                fault_penalty,
                low,
                high,
            },
            pool,
            chunk: num_envs.div_ceil(threads),
        })
    }

    /// The environments `indices` back to `k = 0`, each from its row of `initial` (`(len,
    /// 6)`: `x, y, phi, u, v, r`) with its sensor seed of `seeds`, as `Simulation.reset(seed,
    /// initial)`. Returns every environment's observation, `(num_envs, 5)`.
    fn reset<'py>(
        &self,
        py: Python<'py>,
        indices: Vec<usize>,
        initial: PyReadonlyArray2<'py, f64>,
        seeds: Vec<u64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let initial = initial.as_array();
        if initial.shape() != [indices.len(), 6] || seeds.len() != indices.len() {
            return Err(PyValueError::new_err(format!(
                "initial, seeds: need one row of 6 and one seed per index ({} indices, initial of shape {:?}, {} seeds)",
                indices.len(),
                initial.shape(),
                seeds.len()
            )));
        }
        let mut g = self.inner.lock().map_err(poisoned)?;
        let n = g.sims.len();
        let mut states = Vec::with_capacity(indices.len());
        for (row, &i) in initial.rows().into_iter().zip(&indices) {
            if i >= n {
                return Err(PyValueError::new_err(format!(
                    "indices: {i} is not one of the {n} environments"
                )));
            }
            let v = [row[0], row[1], row[2], row[3], row[4], row[5]];
            states.push(finite("initial", v)?);
        }
        for ((&i, state), seed) in indices.iter().zip(states).zip(seeds) {
            g.sims[i].reset_with_seed(state_of(state), seed);
        }
        let task = self.task;
        rows_array(py, g.sims.iter().map(|s| observe(s, &task)), n)
    }

    /// Every environment's observation, `(num_envs, 5)`.
    fn observe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let g = self.inner.lock().map_err(poisoned)?;
        let task = self.task;
        rows_array(py, g.sims.iter().map(|s| observe(s, &task)), g.sims.len())
    }

    /// One `TrackingEnv.step` of every environment whose `active` entry is true, with its
    /// row of `actions` (`(num_envs, width)`, `width` 2 or one per thruster, finite where
    /// active), the interpreter released and
    /// the environments split across the worker threads. Returns `(obs (num_envs, 5),
    /// reward, terminated, truncated, faults)`: an inactive environment is not stepped (reward
    /// 0, both flags false); `faults` lists `(index, message)` of the environments a fault
    /// ended.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
        active: PyReadonlyArray1<'py, bool>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Vec<(usize, String)>,
    )> {
        let n = self.inner.lock().map_err(poisoned)?.sims.len();
        let width = self.task.shafts.map_or(2, |s| s.count);
        let actions = actions.as_array();
        let active = active.as_array();
        if actions.shape() != [n, width] || active.len() != n {
            return Err(PyValueError::new_err(format!(
                "actions: need shape ({n}, {width}) and active ({n},), not {:?} and ({},)",
                actions.shape(),
                active.len()
            )));
        }
        let mut work: Vec<Option<[f64; MAX_THRUSTERS]>> = Vec::with_capacity(n);
        for (i, (row, &on)) in actions.rows().into_iter().zip(active.iter()).enumerate() {
            if !on {
                work.push(None);
                continue;
            }
            let mut a = [0.0; MAX_THRUSTERS];
            for (x, v) in a.iter_mut().zip(row.iter()) {
                *x = *v;
            }
            if let Some(j) = a[..width].iter().position(|x| !x.is_finite()) {
                return Err(PyValueError::new_err(format!(
                    "actions[{i}, {j}] = {}: must be finite",
                    a[j]
                )));
            }
            work.push(Some(a));
        }
        let task = self.task;
        let chunk = self.chunk;
        let stepped = py.detach(|| -> PyResult<()> {
            let mut g = self.inner.lock().map_err(poisoned)?;
            let inner = &mut *g;
            self.pool.install(|| {
                inner
                    .sims
                    .par_iter_mut()
                    .zip(inner.outcomes.par_iter_mut())
                    .zip(work.par_iter())
                    .with_min_len(chunk)
                    .for_each(|((sim, out), a)| {
                        *out = match a {
                            Some(a) => step_one(sim, a, &task),
                            None => Outcome {
                                obs: observe(sim, &task),
                                ..Outcome::default()
                            },
                        };
                    });
            });
            Ok(())
        });
        stepped?;
        let g = self.inner.lock().map_err(poisoned)?;
        let o = &g.outcomes;
        let obs = rows_array(py, o.iter().map(|x| x.obs), n)?;
        let reward = PyArray1::from_iter(py, o.iter().map(|x| x.reward));
        let terminated = PyArray1::from_iter(py, o.iter().map(|x| x.terminated));
        let truncated = PyArray1::from_iter(py, o.iter().map(|x| x.truncated));
        let faults = o
            .iter()
            .enumerate()
            .filter_map(|(i, x)| x.fault.clone().map(|f| (i, f)))
            .collect();
        Ok((obs, reward, terminated, truncated, faults))
    }

    /// The time `t` of every environment's next step (s), `(num_envs,)`.
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let g = self.inner.lock().map_err(poisoned)?;
        Ok(PyArray1::from_iter(py, g.sims.iter().map(|s| s.t())))
    }

    /// Every environment's true state `[x, y, phi, u, v, r]`, `(num_envs, 6)`.
    #[getter]
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let g = self.inner.lock().map_err(poisoned)?;
        rows_array(
            py,
            g.sims.iter().map(|s| s.state().to_array()),
            g.sims.len(),
        )
    }

    /// The number of environments.
    fn __len__(&self) -> PyResult<usize> {
        Ok(self.inner.lock().map_err(poisoned)?.sims.len())
    }
}
