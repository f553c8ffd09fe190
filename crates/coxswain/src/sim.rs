//! The fixed-step closed-loop simulator of SPEC §9.
//!
//! Per step `k` (at `t_k = k h`, never accumulated): measure the state and the reference, run
//! the controller, hand the step to the [`StepObserver`], then advance the plant by classical
//! RK4 over `[t_k, t_k + h]` with the inputs held (zero-order hold), `f` and `τ_e` evaluated at
//! each stage's own time and state. The simulator keeps nothing of the run: observers stream it
//! (CSV writers, metric accumulators, decimators), so memory does not grow with the duration,
//! and after construction a run allocates nothing (`tests/allocations.rs`).
//!
//! What a step evaluates once (the values are those of the plain formulas to rounding):
//! - `τ_e` at the three distinct stage times `t_k`, `t_k + h/2` (stages 2 and 3), `t_k + h`,
//!   by the environment's [`StageDisturbances`] for the run, which also serves the logged
//!   `D_u`, `D_r` at `t_k` ([`SinusoidalEnvironment`](crate::environment::SinusoidalEnvironment)'s
//!   shares its sines between terms, stage times and steps);
//! - `sin φ`, `cos φ` of the measured heading, for the controller
//!   ([`Controller::step_with_heading_trig`]) and RK4 stage 1; the later stages rotate them by
//!   their small heading increment ([`Plant::rk4_step_with_disturbances`]).

use std::ops::ControlFlow;

use crate::control::{ControlError, ControlOutput, Controller};
use crate::environment::{Environment, StageDisturbances};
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

    /// [`Plant::derivative`] with the disturbance `τ_e(t)` already evaluated
    /// ([`Environment::disturbance`]): the same value, without evaluating `τ_e` again.
    pub fn derivative_with_disturbance(
        &self,
        s: &VesselState,
        tau: [f64; 2],
        disturbance: [f64; 3],
    ) -> [f64; 6] {
        let (sin_phi, cos_phi) = s.phi.sin_cos();
        self.derivative_with_disturbance_and_heading(s, tau, disturbance, sin_phi, cos_phi)
    }

    /// [`Plant::derivative_with_disturbance`] with `sin φ`, `cos φ` already computed too.
    fn derivative_with_disturbance_and_heading(
        &self,
        s: &VesselState,
        tau: [f64; 2],
        disturbance: [f64; 3],
        sin_phi: f64,
        cos_phi: f64,
    ) -> [f64; 6] {
        let unknown = self
            .environment
            .unknown_forces_with_disturbance(s.nu(), disturbance);
        let forces = [tau[0] + unknown[0], unknown[1], tau[1] + unknown[2]];
        self.vessel
            .derivative_with_heading_trig(s, forces, sin_phi, cos_phi)
    }

    /// (42): the true lumped unknowns `(D_u, D_r)` at `(t, s)`:
    /// `D_u = m22 v r − d11 u + f_u + τ_eu`, `D_r = (m11 − m22) u v − d33 r + f_r + τ_er`.
    pub fn lumped_unknowns(&self, t: f64, s: &VesselState) -> [f64; 2] {
        self.lumped_unknowns_with_disturbance(s, self.environment.disturbance(t))
    }

    /// [`Plant::lumped_unknowns`] with the disturbance `τ_e(t)` already evaluated.
    pub fn lumped_unknowns_with_disturbance(
        &self,
        s: &VesselState,
        disturbance: [f64; 3],
    ) -> [f64; 2] {
        let nu = s.nu();
        let n = self.vessel.internal_forces(nu);
        let unknown = self
            .environment
            .unknown_forces_with_disturbance(nu, disturbance);
        [n[0] + unknown[0], n[2] + unknown[2]]
    }

    /// One RK4 step of length `h` from `(t, s)` with `τ` held constant: [`rk4`] of
    /// [`Plant::derivative`], to rounding. Evaluates `τ_e` three times, at `t`, at `t + h/2`
    /// (shared by stages 2 and 3) and at `t + h`, and the heading's `sin_cos` once (see
    /// [`Plant::rk4_step_with_disturbances`]).
    pub fn rk4_step(&self, t: f64, s: &VesselState, tau: [f64; 2], h: f64) -> VesselState {
        let [t0, t_half, t_end] = rk4_distinct_times(t, h);
        let env = &self.environment;
        let disturbances = [
            env.disturbance(t0),
            env.disturbance(t_half),
            env.disturbance(t_end),
        ];
        self.rk4_step_with_disturbances(s, tau, h, &disturbances)
    }

    /// [`Plant::rk4_step`] from `(t, s)` with the disturbance already evaluated at the three
    /// distinct stage times [`rk4_distinct_times`]`(t, h)`:
    /// `disturbances = [τ_e(t), τ_e(t + h/2), τ_e(t + h)]`.
    ///
    /// The heading's `sin φ`, `cos φ` are computed once, at the start; each later stage's, at
    /// `φ + δ` with the small stage increment `δ`, by the angle-addition formulas with short
    /// series for `sin δ` and `cos δ − 1` (exact to about one ulp for `|δ| ≤ 1/32`, `sin_cos`
    /// beyond): the same values to rounding, without three of the four `sin_cos` of the step.
    pub fn rk4_step_with_disturbances(
        &self,
        s: &VesselState,
        tau: [f64; 2],
        h: f64,
        disturbances: &[[f64; 3]; 3],
    ) -> VesselState {
        let (sin_phi, cos_phi) = s.phi.sin_cos();
        self.rk4_step_with_heading_trig(s, sin_phi, cos_phi, tau, h, disturbances)
    }

    /// [`Plant::rk4_step_with_disturbances`] with `sin φ`, `cos φ` of `s` already computed.
    fn rk4_step_with_heading_trig(
        &self,
        s: &VesselState,
        sin0: f64,
        cos0: f64,
        tau: [f64; 2],
        h: f64,
        disturbances: &[[f64; 3]; 3],
    ) -> VesselState {
        let y0 = s.to_array();
        let y = rk4_staged(
            #[inline(always)]
            |stage, y| {
                let d = disturbances[RK4_STAGE_TIME[stage]];
                let (sin_phi, cos_phi) = if stage == 0 {
                    (sin0, cos0)
                } else {
                    sin_cos_near(y0[2], sin0, cos0, y[2])
                };
                let state = VesselState::from_array(*y);
                self.derivative_with_disturbance_and_heading(&state, tau, d, sin_phi, cos_phi)
            },
            y0,
            h,
        );
        VesselState::from_array(y)
    }
}

/// `(sin φ, cos φ)` from `(sin φ0, cos φ0)` for an angle `φ` near `φ0`: with `δ = φ − φ0`,
/// `sin φ = sin φ0 + (sin φ0 (cos δ − 1) + cos φ0 sin δ)` and
/// `cos φ = cos φ0 + (cos φ0 (cos δ − 1) − sin φ0 sin δ)`, where `sin δ` and `cos δ − 1` are
/// their Taylor series to `δ⁷` and `δ⁸` (truncation below 10⁻¹⁹ relative for `|δ| ≤ 1/32`).
/// The result agrees with `φ.sin_cos()` to about one ulp; for `|δ| > 1/32` (or a non-finite
/// `δ`) it is `φ.sin_cos()`.
fn sin_cos_near(phi0: f64, sin0: f64, cos0: f64, phi: f64) -> (f64, f64) {
    let delta = phi - phi0;
    if delta.is_nan() || delta.abs() > 1.0 / 32.0 {
        return phi.sin_cos();
    }
    // Horner in δ² with the coefficients 1/3!, 1/5!, … as constants (no division).
    const S3: f64 = -1.0 / 6.0;
    const S5: f64 = 1.0 / 120.0;
    const S7: f64 = -1.0 / 5040.0;
    const C4: f64 = 1.0 / 24.0;
    const C6: f64 = -1.0 / 720.0;
    const C8: f64 = 1.0 / 40320.0;
    let d2 = delta * delta;
    let sin_d = delta + delta * d2 * (S3 + d2 * (S5 + d2 * S7));
    let cos_d_m1 = d2 * (-0.5 + d2 * (C4 + d2 * (C6 + d2 * C8)));
    (
        sin0 + (sin0 * cos_d_m1 + cos0 * sin_d),
        cos0 + (cos0 * cos_d_m1 - sin0 * sin_d),
    )
}

/// The distinct stage times of a classical RK4 step over `[t, t + h]`: `[t, t + h/2, t + h]`,
/// computed exactly as [`rk4`] computes them (`t + 0.5 h` and `t + h`).
pub fn rk4_distinct_times(t: f64, h: f64) -> [f64; 3] {
    [t, t + 0.5 * h, t + h]
}

/// Which of [`rk4_distinct_times`] each of the four RK4 stages uses.
const RK4_STAGE_TIME: [usize; 4] = [0, 1, 1, 2];

/// One classical fourth-order Runge–Kutta step of `ẏ = f(t, y)` from `(t, y)` over `h`.
pub fn rk4<const N: usize>(
    mut f: impl FnMut(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: [f64; N],
    h: f64,
) -> [f64; N] {
    let times = rk4_distinct_times(t, h);
    rk4_staged(|stage, y| f(times[RK4_STAGE_TIME[stage]], y), y, h)
}

/// The RK4 step of [`rk4`] with the right-hand side given per stage (`0..4`) instead of per
/// time: `f(stage, y)`, stage `i` at time `rk4_distinct_times(t, h)[RK4_STAGE_TIME[i]]`.
#[inline(always)]
fn rk4_staged<const N: usize>(
    mut f: impl FnMut(usize, &[f64; N]) -> [f64; N],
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
    let k1 = f(0, &y);
    let k2 = f(1, &offset(&y, &k1, 0.5 * h));
    let k3 = f(2, &offset(&y, &k2, 0.5 * h));
    let k4 = f(3, &offset(&y, &k3, h));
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
    /// Step `h` (s): the controller period (and the RK4 step when `plant_substeps` is 1).
    pub step: f64,
    /// Number of steps `N`: samples `k = 0..=N`, horizon `N h`.
    pub steps: usize,
    /// RK4 steps of `h / n` per controller period, the inputs held over all of them
    /// (SPEC §9's reference: 1, one RK4 step per period).
    pub plant_substeps: usize,
    /// Divergence bounds.
    pub limits: DivergenceLimits,
}

impl SimConfig {
    /// `N = round(duration / step)` steps of `step`.
    pub fn new(duration: f64, step: f64) -> Self {
        Self {
            step,
            steps: (duration / step).round() as usize,
            plant_substeps: 1,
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
    /// A logged plant quantity (the lumped unknowns `D_u`, `D_r` of (42)) is not finite.
    #[error("t = {t} s: the plant's {quantity} is not finite ({value}); state {state}")]
    NonFinitePlant {
        /// Time (s).
        t: f64,
        /// Which quantity.
        quantity: &'static str,
        /// Its value.
        value: f64,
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
            Self::Divergence { t, .. }
            | Self::NonFiniteState { t, .. }
            | Self::NonFinitePlant { t, .. }
            | Self::Stopped { t } => *t,
        }
    }
}

// `SimError` is large (its `ControlError` carries the state); a step returns `Ok(())`.
#[allow(clippy::result_large_err)]
fn check_limits(
    t: f64,
    s: &VesselState,
    reference: &ReferenceSample,
    limits: &DivergenceLimits,
) -> Result<(), SimError> {
    if !s.is_finite() {
        return Err(SimError::NonFiniteState { t, state: *s });
    }
    let (dx, dy) = (s.x - reference.x_d, s.y - reference.y_d);
    // `hypot` only when the distance may be near its bound: below half of it (by the squares,
    // with a margin far beyond their rounding) the check passes whatever `hypot` returns.
    let bound = limits.max_distance;
    let distance = if bound >= 0.0 && dx * dx + dy * dy <= 0.25 * (bound * bound) {
        0.0
    } else {
        dx.hypot(dy)
    };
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
#[allow(clippy::result_large_err)] // a public signature: once per run, not per step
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
    let mut stages = plant.environment.stage_disturbances(h);
    let mut state = initial;
    for k in 0..=config.steps {
        let t = config.time(k);
        let reference_sample = reference.sample(t);
        check_limits(t, &state, &reference_sample, &config.limits)?;
        // sin φ, cos φ of the measured heading: for the controller and RK4 stage 1.
        let (sin_phi, cos_phi) = state.phi.sin_cos();
        let output =
            controller.step_with_heading_trig(t, &state, &reference_sample, sin_phi, cos_phi)?;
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
        // τ_e at t_k (for the logged D_u, D_r and RK4 stage 1), t_k + h/2 and t_k + h.
        let disturbances = stages.at_step(t);
        let lumped = plant.lumped_unknowns_with_disturbance(&state, disturbances[0]);
        for (quantity, value) in [("D_u", lumped[0]), ("D_r", lumped[1])] {
            if !value.is_finite() {
                return Err(SimError::NonFinitePlant {
                    t,
                    quantity,
                    value,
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
            lumped,
        };
        if observer.observe(&record).is_break() {
            return Err(SimError::Stopped { t });
        }
        if k < config.steps {
            let tau = [output.tau_u, output.tau_r];
            if config.plant_substeps <= 1 {
                state = plant.rk4_step_with_heading_trig(
                    &state,
                    sin_phi,
                    cos_phi,
                    tau,
                    h,
                    &disturbances,
                );
            } else {
                // Zero-order hold over n RK4 steps of h / n, τ_e at each stage's own time.
                let n = config.plant_substeps;
                let dt = h / n as f64;
                for j in 0..n {
                    state = plant.rk4_step(t + j as f64 * dt, &state, tau, dt);
                }
            }
        }
    }
    Ok(config.steps + 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::{PaperCase, SinusoidalEnvironment};
    use crate::vessel::{DiagonalVessel, VesselParams};

    #[test]
    fn sin_cos_near_agrees_with_sin_cos_to_an_ulp() {
        let mut worst = 0.0_f64;
        for i in 0..2_000 {
            let phi0 = -7.0 + 0.007 * i as f64;
            let (sin0, cos0) = phi0.sin_cos();
            for delta in [
                0.0,
                1e-9,
                -3e-5,
                2e-4,
                -1e-3,
                0.01,
                -0.03,
                1.0 / 32.0,
                0.05,
                -0.4,
            ] {
                let phi = phi0 + delta;
                let (s, c) = sin_cos_near(phi0, sin0, cos0, phi);
                let (s_ref, c_ref) = phi.sin_cos();
                worst = worst.max((s - s_ref).abs()).max((c - c_ref).abs());
            }
        }
        // |sin|, |cos| ≤ 1: an ulp of 1 is 2.2e-16; allow two.
        assert!(worst <= 4.5e-16, "worst {worst:e}");
        assert!(sin_cos_near(0.0, 0.0, 1.0, f64::NAN).0.is_nan());
    }

    fn case_plant(case: PaperCase) -> Plant<DiagonalVessel, SinusoidalEnvironment> {
        let params = VesselParams::SUPPLY_VESSEL;
        Plant {
            vessel: DiagonalVessel::new(params),
            environment: SinusoidalEnvironment::paper(case, &params),
        }
    }

    /// The plant's RK4 step agrees to rounding with the plain RK4 of `Plant::derivative`
    /// (one `τ_e` and one `sin_cos` per stage).
    #[test]
    fn plant_rk4_step_agrees_with_plain_rk4_of_the_derivative() {
        let plant = case_plant(PaperCase::Case2);
        let mut s = VesselState {
            x: 20.0,
            y: 190.0,
            phi: -0.06,
            u: -3.9,
            v: 0.2,
            r: 0.02,
        };
        let tau = [2.0e4, -3.0e5];
        for k in 0..2_000 {
            let t = k as f64 * 0.01;
            let plain = VesselState::from_array(rk4(
                |t, y| plant.derivative(t, &VesselState::from_array(*y), tau),
                t,
                s.to_array(),
                0.01,
            ));
            let fast = plant.rk4_step(t, &s, tau, 0.01);
            for (a, b) in fast.to_array().into_iter().zip(plain.to_array()) {
                assert!(
                    (a - b).abs() <= 1e-14 * b.abs().max(1e-3),
                    "k = {k}: {a} vs {b}"
                );
            }
            s = plain;
        }
    }
}
