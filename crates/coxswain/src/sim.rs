//! The fixed-step closed-loop simulator of SPEC §9.
//!
//! Per step `k` (at `t_k = k h`, never accumulated): measure the state and the reference,
//! compute the tracking task's errors once (the controller gets them and the metrics score
//! them), run the controller, hand the step to the [`StepObserver`], then advance the plant by
//! classical RK4 over `[t_k, t_k + h]` with the inputs held (zero-order hold), `f` and `τ_e`
//! evaluated at each stage's own time and state. The simulator keeps nothing of the run:
//! observers stream it (CSV writers, metric accumulators, decimators), so memory does not grow
//! with the duration, and after construction a run allocates nothing (`tests/allocations.rs`).
//!
//! What a step evaluates once (the values are those of the plain formulas to rounding):
//! - `τ_e` at the three distinct stage times `t_k`, `t_k + h/2` (stages 2 and 3), `t_k + h`,
//!   by the environment's [`StageDisturbances`] for the run, which also serves the logged
//!   `D_u`, `D_r` at `t_k` ([`SinusoidalEnvironment`](crate::environment::SinusoidalEnvironment)'s
//!   shares its sines between terms, stage times and steps);
//! - `sin φ`, `cos φ` of the measured heading ([`Measurement`]), for the guidance, the
//!   controller and RK4 stage 1; the later stages rotate them by their small heading increment
//!   ([`crate::integrate::sin_cos_near`]).

use std::ops::ControlFlow;

use crate::control::{ControlError, ControlInput, ControlOutput, Controller};
use crate::environment::{Environment, StageDisturbances};
use crate::guidance::{TrackingError, TrackingTask};
use crate::integrate::{RK4_STAGE_TIME, rk4_distinct_times, rk4_staged, sin_cos_near};
use crate::reference::{Reference, ReferenceSample};
use crate::vessel::{Measurement, Vessel, VesselState};

/// The true plant: a vessel and what the controller does not know of it (uncertainty and
/// disturbance).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant<E> {
    /// The vessel (Fossen form).
    pub vessel: Vessel,
    /// Uncertain dynamics and disturbances.
    pub environment: E,
}

impl<E: Environment> Plant<E> {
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
    #[inline(always)]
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

    /// (42): the true lumped unknowns `(D_u, D_r)` at `(t, s)`, the surge and yaw rows of
    /// `−C(ν)ν − D(ν)ν + f + τ_e`; for the paper's vessel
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

    /// One RK4 step of length `h` from `(t, s)` with `τ` held constant: [`rk4`](crate::integrate::rk4) of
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
    #[inline(always)]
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
    /// The tracking task every controller is scored on.
    pub task: TrackingTask,
}

impl SimConfig {
    /// `N = round(duration / step)` steps of `step`, the paper's task, default limits.
    pub fn new(duration: f64, step: f64) -> Self {
        Self {
            step,
            steps: (duration / step).round() as usize,
            plant_substeps: 1,
            limits: DivergenceLimits::default(),
            task: TrackingTask::PAPER,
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
pub struct StepRecord<'a> {
    /// Step index `k`.
    pub k: usize,
    /// Time `t_k = k h` (s).
    pub t: f64,
    /// The true state at `t_k`.
    pub state: VesselState,
    /// The reference at `t_k`.
    pub reference: ReferenceSample,
    /// The tracking task's errors of the true state at `t_k` (what the metrics score).
    pub tracking: TrackingError,
    /// The controller's output at `t_k`.
    pub output: ControlOutput,
    /// The true lumped unknowns `(D_u, D_r)` of (42) at `t_k`.
    pub lumped: [f64; 2],
    /// The controller's diagnostics, one per channel it declares.
    pub diagnostics: &'a [f64],
}

/// Receives every step of a run as it happens.
pub trait StepObserver {
    /// Called once per step, in order; `Break` stops the run (a normal stop, reported as
    /// [`Termination::Stopped`], not an error).
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()>;
}

impl<O: StepObserver + ?Sized> StepObserver for &mut O {
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        (**self).observe(record)
    }
}

impl<A: StepObserver, B: StepObserver> StepObserver for (A, B) {
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        self.0.observe(record)?;
        self.1.observe(record)
    }
}

impl<A: StepObserver, B: StepObserver, C: StepObserver> StepObserver for (A, B, C) {
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        self.0.observe(record)?;
        self.1.observe(record)?;
        self.2.observe(record)
    }
}

/// An observer that ignores every step.
#[derive(Debug, Clone, Copy, Default)]
pub struct Discard;

impl StepObserver for Discard {
    fn observe(&mut self, _: &StepRecord<'_>) -> ControlFlow<()> {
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
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        if record.k.is_multiple_of(self.every.max(1)) {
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
}

/// How a run that met no fault ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Termination {
    /// Every step `k = 0..=N` was observed.
    Completed {
        /// The number of steps observed, `N + 1`.
        observed: usize,
    },
    /// An observer stopped the run after step `t` (an interrupt, a full disk, enough data).
    Stopped {
        /// The time of the last observed step (s).
        t: f64,
        /// The number of steps observed.
        observed: usize,
    },
}

impl Termination {
    /// The number of steps observed.
    pub fn observed(&self) -> usize {
        match self {
            Self::Completed { observed } | Self::Stopped { observed, .. } => *observed,
        }
    }

    /// Whether every planned step was observed.
    pub fn is_completed(&self) -> bool {
        matches!(self, Self::Completed { .. })
    }
}

impl SimError {
    /// The time of the fault (s).
    pub fn time(&self) -> f64 {
        match self {
            Self::Control(e) => e.time(),
            Self::Divergence { t, .. }
            | Self::NonFiniteState { t, .. }
            | Self::NonFinitePlant { t, .. } => *t,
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
/// (`k = 0..=N`) to `observer`. Returns how the run ended, or the fault that stopped it; the
/// observer has then seen every step before the fault.
///
/// The controller's diagnostics are written into one buffer sized once, before the first step;
/// every value of them, the inputs and the estimate is checked to be finite before the step is
/// observed.
#[allow(clippy::result_large_err)] // a public signature: once per run, not per step
pub fn simulate<E, R, C, O>(
    plant: &Plant<E>,
    reference: &R,
    controller: &mut C,
    initial: VesselState,
    config: &SimConfig,
    mut observer: O,
) -> Result<Termination, SimError>
where
    E: Environment,
    R: Reference + ?Sized,
    C: Controller + ?Sized,
    O: StepObserver,
{
    let h = config.step;
    let mut stages = plant.environment.stage_disturbances(h);
    let mut diagnostics = vec![0.0; controller.channels().len()];
    let mut state = initial;
    for k in 0..=config.steps {
        let t = config.time(k);
        let reference_sample = reference.sample(t);
        check_limits(t, &state, &reference_sample, &config.limits)?;
        // The measurement (exact: SPEC §9) and the task's errors, computed once for the
        // controller, the metrics and RK4 stage 1.
        let measurement = Measurement::new(state);
        let tracking = config.task.errors(&measurement, &reference_sample);
        let input = ControlInput {
            t,
            measurement,
            reference: reference_sample,
            tracking,
        };
        let output = controller.step(&input, &mut diagnostics)?;
        check_output(t, &state, &output, &diagnostics, controller, &config.limits)?;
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
            tracking,
            output,
            lumped,
            diagnostics: &diagnostics,
        };
        if observer.observe(&record).is_break() {
            return Ok(Termination::Stopped { t, observed: k + 1 });
        }
        if k < config.steps {
            let tau = [output.tau_u, output.tau_r];
            if config.plant_substeps <= 1 {
                state = plant.rk4_step_with_heading_trig(
                    &state,
                    measurement.sin_phi,
                    measurement.cos_phi,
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
    Ok(Termination::Completed {
        observed: config.steps + 1,
    })
}

/// The inputs' bounds, and that everything the controller returned is finite.
#[allow(clippy::result_large_err)]
fn check_output<C: Controller + ?Sized>(
    t: f64,
    state: &VesselState,
    output: &ControlOutput,
    diagnostics: &[f64],
    controller: &C,
    limits: &DivergenceLimits,
) -> Result<(), SimError> {
    for (quantity, value, bound) in [
        ("tau_u", output.tau_u, limits.max_tau_u),
        ("tau_r", output.tau_r, limits.max_tau_r),
    ] {
        if !value.is_finite() {
            return Err(ControlError::non_finite(t, quantity, value, state).into());
        }
        if value.abs() > bound {
            return Err(SimError::Divergence {
                t,
                quantity,
                value: value.abs(),
                bound,
                state: *state,
            });
        }
    }
    if let Some(estimate) = output.estimate {
        for (quantity, value) in [("D_u_hat", estimate[0]), ("D_r_hat", estimate[1])] {
            if !value.is_finite() {
                return Err(ControlError::non_finite(t, quantity, value, state).into());
            }
        }
    }
    if let Some(i) = diagnostics.iter().position(|v| !v.is_finite()) {
        let name = controller
            .channels()
            .get(i)
            .map_or("a diagnostic", |c| c.name);
        return Err(ControlError::non_finite(t, name, diagnostics[i], state).into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::{PaperCase, SinusoidalEnvironment};
    use crate::integrate::rk4;

    fn case_plant(case: PaperCase) -> Plant<SinusoidalEnvironment> {
        let vessel = Vessel::supply();
        Plant {
            vessel,
            environment: SinusoidalEnvironment::paper(case, vessel.spec()),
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
