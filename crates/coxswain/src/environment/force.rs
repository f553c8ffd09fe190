//! State-aware environmental loads: force terms of `(t, η, ν)`, evaluated at each RK4 stage's
//! own time and state and summed by the simulator ([`Sea`](super::Sea)).
//!
//! The plant's equation (WORLD §1, §2) gains a body-frame load `τ_sea(t, η, ν)` beside the
//! paper's `τ_e(t)`:
//!
//! ```text
//! M ν̇_r + C(ν_r) ν_r + D(ν_r) ν_r = τ + τ_e(t) + f(ν_r) + Σ_j τ_j(t, η, ν)
//! ```
//!
//! Each term is a [`ForceTerm`]: wind (WORLD §7, [`Wind`](super::Wind)), waves (WORLD §8,
//! [`Waves`](super::Waves)) and a user's own. The paper's disturbance keeps its own fast path (the plant's
//! [`Environment`](super::Environment)), and the current stays the relative-velocity model of
//! WORLD §2 (it changes the velocity the hydrodynamics see, not a force): a run without a sea
//! is evaluated exactly as before, bit for bit.

use crate::integrate::RK4_STAGE_TIME;
use crate::vessel::VesselState;

/// Where an RK4 stage evaluates the loads: its index, time and state (η and ν over ground),
/// with the heading's trigonometry the plant computed for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StagePoint {
    /// The stage, `0..4`; stages 1 and 2 share the time `t + h/2`
    /// ([`RK4_STAGE_TIME`]).
    pub stage: usize,
    /// The stage's time (s).
    pub t: f64,
    /// The stage's state.
    pub state: VesselState,
    /// `sin φ` of the stage's heading.
    pub sin_phi: f64,
    /// `cos φ` of the stage's heading.
    pub cos_phi: f64,
}

impl StagePoint {
    /// Which of the step's three distinct times (`t`, `t + h/2`, `t + h`) the stage is at.
    pub fn time_index(&self) -> usize {
        RK4_STAGE_TIME[self.stage]
    }
}

/// A logged channel of a force term: its CSV column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoadChannel {
    /// The column name.
    pub name: &'static str,
    /// The unit.
    pub unit: &'static str,
    /// What it is.
    pub doc: &'static str,
}

/// A state-aware body-frame load `(X, Y, N)` (N, N, N·m).
///
/// The simulator calls [`ForceTerm::start`] once before a run's first step (and on reset),
/// then, for every RK4 step of the plant, [`ForceTerm::load`] at its four stages in order
/// (stage 0 at the step's start first). A term may share work between the stages and the steps
/// (the waves and gusts advance their phases by rotation) on that order; a stage 0 at a time
/// other than the last step's end starts afresh.
pub trait ForceTerm: std::fmt::Debug + Send + Sync {
    /// The term's log channels, in the order [`ForceTerm::record`] writes them.
    fn channels(&self) -> &[LoadChannel];

    /// Fresh for a run whose RK4 steps are `h` long.
    fn start(&mut self, h: f64);

    /// The load at `point`.
    fn load(&mut self, point: &StagePoint) -> [f64; 3];

    /// The channels' values at the last stage 0 evaluated, one per [`ForceTerm::channels`].
    fn record(&self, out: &mut [f64]);

    /// A copy (for a simulation's `Clone`).
    fn clone_box(&self) -> Box<dyn ForceTerm>;
}

impl Clone for Box<dyn ForceTerm> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}
