//! What a run streams (one [`StepRecord`] per step, to [`StepObserver`]s) and how it ends.

use std::ops::ControlFlow;

use super::config::Bound;
use crate::actuator::chain::ActuatorSample;
use crate::actuator::thrusters::ThrusterRecord;
use crate::control::{ControlError, ControlOutput};
use crate::environment::SeaSample;
use crate::guidance::los::PathSample;
use crate::guidance::tracking::TrackingError;
use crate::navigation::{NavigationError, NavigationSample};
use crate::reference::ReferenceSample;
use crate::vessel::VesselState;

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
    /// What the actuator applied at `t_k` (WORLD §3), when the run has one; without one the
    /// applied input is the command, `output`.
    pub actuator: Option<ActuatorSample>,
    /// What the controller measured at `t_k` (WORLD §4), when the run has a sensor model;
    /// without one the measurement is the true `state`.
    pub measured: Option<VesselState>,
    /// What the navigation filter estimated at `t_k` (CONTROL §2: the state the controller
    /// saw, the bias forces, the NIS), when the run has one.
    pub navigation: Option<NavigationSample>,
    /// The sea's channels at `t_k` (wind, waves: their loads at RK4 stage 1), when the run
    /// has a sea.
    pub sea: Option<SeaSample>,
    /// The path-following guidance's sample at `t_k` (BOATS §4), when the run follows a
    /// route.
    pub path: Option<PathSample>,
    /// What the thrusters did at `t_k` (BOATS §2, §3), when the vessel has them.
    pub thrusters: Option<&'a ThrusterRecord>,
}

impl StepRecord<'_> {
    /// The input `(τ_u, τ_r)` the plant received at `t_k`: the thrusters' (BOATS §3), else
    /// the actuator's (WORLD §3), else the command.
    #[inline]
    pub fn applied(&self) -> [f64; 2] {
        if let Some(t) = self.thrusters {
            [t.applied[0], t.applied[2]]
        } else if let Some(a) = self.actuator {
            a.applied
        } else {
            [self.output.tau_u, self.output.tau_r]
        }
    }
}

/// Receives every step of a run as it happens.
pub trait StepObserver {
    /// Called once per step, in order; `Break` stops the run (a normal stop, reported as
    /// [`Termination::Stopped`], not an error).
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()>;
}

impl<O: StepObserver + ?Sized> StepObserver for &mut O {
    #[inline(always)]
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        (**self).observe(record)
    }
}

impl<A: StepObserver, B: StepObserver> StepObserver for (A, B) {
    #[inline(always)]
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        self.0.observe(record)?;
        self.1.observe(record)
    }
}

impl<A: StepObserver, B: StepObserver, C: StepObserver> StepObserver for (A, B, C) {
    #[inline(always)]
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
    #[inline(always)]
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
    #[inline(always)]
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
    /// The navigation filter met a numerical fault (CONTROL §2).
    #[error(transparent)]
    Navigation(#[from] NavigationError),
    /// A state or input magnitude passed its bound.
    #[error(
        "t = {t} s: divergence: |{quantity}| = {value:e} exceeds the bound {bound:e}; state {state}"
    )]
    Divergence {
        /// Time (s).
        t: f64,
        /// Which quantity.
        quantity: Bound,
        /// Its magnitude.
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
            Self::Navigation(e) => e.time(),
            Self::Divergence { t, .. }
            | Self::NonFiniteState { t, .. }
            | Self::NonFinitePlant { t, .. } => *t,
        }
    }
}

/// `Err(NonFinitePlant)` naming the first of the lumped unknowns `D_u`, `D_r` (42) at `t` in
/// `state` that is not finite. Inlined into the step, whose other checks return the same error.
#[inline(always)]
#[allow(clippy::result_large_err)]
pub(super) fn finite_lumped(t: f64, state: &VesselState, lumped: [f64; 2]) -> Result<(), SimError> {
    for (quantity, value) in [("D_u", lumped[0]), ("D_r", lumped[1])] {
        if !value.is_finite() {
            return Err(SimError::NonFinitePlant {
                t,
                quantity,
                value,
                state: *state,
            });
        }
    }
    Ok(())
}
