//! The fixed-step closed-loop simulator of SPEC §9.
//!
//! Per step `k` (at `t_k = k h`, never accumulated): measure the state and the reference, run
//! the controller, hand the step to the [`StepObserver`], then advance the plant by classical
//! RK4 over `[t_k, t_k + h]` with the inputs held (zero-order hold), `f` and `τ_e` evaluated at
//! each stage's own time and state. The simulator keeps nothing of the run: observers stream it
//! (CSV writers, metric accumulators, decimators), so memory does not grow with the duration.

use std::ops::ControlFlow;

use crate::control::{ControlError, ControlOutput, Controller};
use crate::environment::Environment;
use crate::reference::{Reference, ReferenceSample};
use crate::vessel::{VesselModel, VesselState};

/// The true plant: a vessel model and what it does not know (uncertainty and disturbance).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant<V, E> {
    /// The vessel model.
    pub vessel: V,
    /// Uncertain dynamics and disturbances.
    pub environment: E,
}

impl<V: VesselModel, E: Environment> Plant<V, E> {
    /// The state derivative (1a)–(1f) at time `t` with inputs `(τ_u, τ_r)`.
    pub fn derivative(&self, t: f64, s: &VesselState, tau: [f64; 2]) -> [f64; 6] {
        let unknown = self.environment.unknown_forces(t, s.nu());
        self.vessel
            .derivative(s, [tau[0] + unknown[0], unknown[1], tau[1] + unknown[2]])
    }

    /// (42): the true lumped unknowns `(D_u, D_r)` at `(t, s)`:
    /// `D_u = m22 v r − d11 u + f_u + τ_eu`, `D_r = (m11 − m22) u v − d33 r + f_r + τ_er`.
    pub fn lumped_unknowns(&self, t: f64, s: &VesselState) -> [f64; 2] {
        let nu = s.nu();
        let n = self.vessel.internal_forces(nu);
        let unknown = self.environment.unknown_forces(t, nu);
        [n[0] + unknown[0], n[2] + unknown[2]]
    }

    /// One RK4 step of length `h` from `(t, s)` with `τ` held constant.
    pub fn rk4_step(&self, t: f64, s: &VesselState, tau: [f64; 2], h: f64) -> VesselState {
        let y = rk4(
            |t, y| self.derivative(t, &VesselState::from_array(*y), tau),
            t,
            s.to_array(),
            h,
        );
        VesselState::from_array(y)
    }
}

/// One classical fourth-order Runge–Kutta step of `ẏ = f(t, y)` from `(t, y)` over `h`.
pub fn rk4<const N: usize>(
    mut f: impl FnMut(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: [f64; N],
    h: f64,
) -> [f64; N] {
    let offset = |y: &[f64; N], k: &[f64; N], c: f64| -> [f64; N] {
        let mut out = *y;
        for i in 0..N {
            out[i] += c * k[i];
        }
        out
    };
    let k1 = f(t, &y);
    let k2 = f(t + 0.5 * h, &offset(&y, &k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &offset(&y, &k2, 0.5 * h));
    let k4 = f(t + h, &offset(&y, &k3, h));
    let mut out = y;
    for i in 0..N {
        out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

/// Bounds beyond which a run is declared divergent before it overflows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DivergenceLimits {
    /// Bound on `|u|` and `|v|` (m/s).
    pub max_speed: f64,
    /// Bound on `|r|` (rad/s).
    pub max_yaw_rate: f64,
    /// Bound on the distance from the desired point `√((x − x_d)² + (y − y_d)²)` (m).
    pub max_distance: f64,
    /// Bound on `|τ_u|` (N).
    pub max_tau_u: f64,
    /// Bound on `|τ_r|` (N·m).
    pub max_tau_r: f64,
}

impl Default for DivergenceLimits {
    /// 100 m/s, 10 rad/s, 100 km, 10⁹ N, 10¹² N·m: far beyond anything a surface vessel
    /// does (the reference runs stay below 10 m/s, 0.1 rad/s, 200 m, 10⁷ N and 10⁹ N·m).
    fn default() -> Self {
        Self {
            max_speed: 100.0,
            max_yaw_rate: 10.0,
            max_distance: 1e5,
            max_tau_u: 1e9,
            max_tau_r: 1e12,
        }
    }
}

/// The timing of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Step `h` (s): controller period and RK4 step.
    pub step: f64,
    /// Number of steps `N`: samples `k = 0..=N`, horizon `N h`.
    pub steps: usize,
    /// Divergence bounds.
    pub limits: DivergenceLimits,
}

impl SimConfig {
    /// `N = round(duration / step)` steps of `step`.
    pub fn new(duration: f64, step: f64) -> Self {
        Self {
            step,
            steps: (duration / step).round() as usize,
            limits: DivergenceLimits::default(),
        }
    }

    /// The time of step `k`: `k h`.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.step
    }

    /// The horizon `N h` (s).
    pub fn horizon(&self) -> f64 {
        self.time(self.steps)
    }
}

/// Everything of one step that a log, a metric or a figure may need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    /// Step index `k`.
    pub k: usize,
    /// Time `t_k = k h` (s).
    pub t: f64,
    /// The measured (true) state at `t_k`.
    pub state: VesselState,
    /// The reference at `t_k`.
    pub reference: ReferenceSample,
    /// The controller's output at `t_k`.
    pub output: ControlOutput,
    /// The true lumped unknowns `(D_u, D_r)` of (42) at `t_k`.
    pub lumped: [f64; 2],
}

/// The columns of [`StepRecord::log_row`], in order: the `timeseries.csv` header.
pub const LOG_COLUMNS: [&str; 25] = [
    "t", "x", "y", "phi", "u", "v", "r", "x_d", "y_d", "z_e", "theta_e", "u_e", "r_e", "alpha_u",
    "alpha_r", "tau_u", "tau_r", "D_u", "D_u_hat", "D_r", "D_r_hat", "W_u_norm", "W_r_norm", "E_u",
    "E_r",
];

impl StepRecord {
    /// The logged values of the step, in the order of [`LOG_COLUMNS`].
    pub fn log_row(&self) -> [f64; 25] {
        let s = &self.state;
        let sig = &self.output.signals;
        [
            self.t,
            s.x,
            s.y,
            s.phi,
            s.u,
            s.v,
            s.r,
            self.reference.x_d,
            self.reference.y_d,
            sig.tracking.z_e,
            sig.tracking.theta_e,
            sig.u_e,
            sig.r_e,
            sig.alpha_u,
            sig.alpha_r,
            self.output.tau_u,
            self.output.tau_r,
            self.lumped[0],
            sig.d_u_estimate(),
            self.lumped[1],
            sig.d_r_estimate(),
            sig.w_u_norm,
            sig.w_r_norm,
            sig.e_u,
            sig.e_r,
        ]
    }
}

/// Receives every step of a run as it happens.
pub trait StepObserver {
    /// Called once per step, in order; `Break` stops the run.
    fn observe(&mut self, record: &StepRecord) -> ControlFlow<()>;
}

impl<O: StepObserver + ?Sized> StepObserver for &mut O {
    fn observe(&mut self, record: &StepRecord) -> ControlFlow<()> {
        (**self).observe(record)
    }
}

impl<A: StepObserver, B: StepObserver> StepObserver for (A, B) {
    fn observe(&mut self, record: &StepRecord) -> ControlFlow<()> {
        self.0.observe(record)?;
        self.1.observe(record)
    }
}

impl<A: StepObserver, B: StepObserver, C: StepObserver> StepObserver for (A, B, C) {
    fn observe(&mut self, record: &StepRecord) -> ControlFlow<()> {
        self.0.observe(record)?;
        self.1.observe(record)?;
        self.2.observe(record)
    }
}

/// An observer that ignores every step.
#[derive(Debug, Clone, Copy, Default)]
pub struct Discard;

impl StepObserver for Discard {
    fn observe(&mut self, _: &StepRecord) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// Passes every `every`-th step (`k = 0, K, 2K, …`) to the inner observer.
#[derive(Debug, Clone)]
pub struct Decimate<O> {
    /// Keep steps whose index is a multiple of this (≥ 1).
    pub every: usize,
    /// The observer that receives the kept steps.
    pub inner: O,
}

impl<O: StepObserver> StepObserver for Decimate<O> {
    fn observe(&mut self, record: &StepRecord) -> ControlFlow<()> {
        if record.k % self.every.max(1) == 0 {
            self.inner.observe(record)
        } else {
            ControlFlow::Continue(())
        }
    }
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The controller met a numerical fault.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// A state or input magnitude passed its bound.
    #[error(
        "t = {t} s: divergence: |{quantity}| = {value:e} exceeds the bound {bound:e}; state {state}"
    )]
    Divergence {
        /// Time (s).
        t: f64,
        /// Which quantity.
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// The bound it passed.
        bound: f64,
        /// The state at `t`.
        state: VesselState,
    },
    /// The plant state became non-finite.
    #[error("t = {t} s: the plant state is not finite; state {state}")]
    NonFiniteState {
        /// Time (s).
        t: f64,
        /// The state at `t`.
        state: VesselState,
    },
    /// An observer asked to stop.
    #[error("t = {t} s: the run was stopped by its output")]
    Stopped {
        /// Time (s).
        t: f64,
    },
}

impl SimError {
    /// The time of the fault (s).
    pub fn time(&self) -> f64 {
        match self {
            Self::Control(e) => match e {
                ControlError::BearingSingularity { t, .. }
                | ControlError::RangeSingularity { t, .. }
                | ControlError::NonFinite { t, .. }
                | ControlError::UnstableUpdate { t, .. } => *t,
            },
            Self::Divergence { t, .. } | Self::NonFiniteState { t, .. } | Self::Stopped { t } => *t,
        }
    }
}

fn check_limits(
    t: f64,
    s: &VesselState,
    reference: &ReferenceSample,
    limits: &DivergenceLimits,
) -> Result<(), SimError> {
    if !s.is_finite() {
        return Err(SimError::NonFiniteState { t, state: *s });
    }
    let distance = (s.x - reference.x_d).hypot(s.y - reference.y_d);
    for (quantity, value, bound) in [
        ("u", s.u, limits.max_speed),
        ("v", s.v, limits.max_speed),
        ("r", s.r, limits.max_yaw_rate),
        (
            "distance to the desired point",
            distance,
            limits.max_distance,
        ),
    ] {
        if value.abs() > bound {
            return Err(SimError::Divergence {
                t,
                quantity,
                value: value.abs(),
                bound,
                state: *s,
            });
        }
    }
    Ok(())
}

/// Runs the closed loop from `initial` for `config.steps` steps, streaming each step
/// (`k = 0..=N`) to `observer`. Returns the number of steps observed (`N + 1`) or the fault
/// that stopped the run; the observer has then seen every step before the fault.
pub fn simulate<V, E, R, C, O>(
    plant: &Plant<V, E>,
    reference: &R,
    controller: &mut C,
    initial: VesselState,
    config: &SimConfig,
    mut observer: O,
) -> Result<usize, SimError>
where
    V: VesselModel,
    E: Environment,
    R: Reference + ?Sized,
    C: Controller + ?Sized,
    O: StepObserver,
{
    let h = config.step;
    let mut state = initial;
    for k in 0..=config.steps {
        let t = config.time(k);
        let reference_sample = reference.sample(t);
        check_limits(t, &state, &reference_sample, &config.limits)?;
        let output = controller.step(t, &state, &reference_sample)?;
        for (quantity, value, bound) in [
            ("tau_u", output.tau_u, config.limits.max_tau_u),
            ("tau_r", output.tau_r, config.limits.max_tau_r),
        ] {
            if value.abs() > bound {
                return Err(SimError::Divergence {
                    t,
                    quantity,
                    value: value.abs(),
                    bound,
                    state,
                });
            }
        }
        let record = StepRecord {
            k,
            t,
            state,
            reference: reference_sample,
            output,
            lumped: plant.lumped_unknowns(t, &state),
        };
        if observer.observe(&record).is_break() {
            return Err(SimError::Stopped { t });
        }
        if k < config.steps {
            state = plant.rk4_step(t, &state, [output.tau_u, output.tau_r], h);
        }
    }
    Ok(config.steps + 1)
}
