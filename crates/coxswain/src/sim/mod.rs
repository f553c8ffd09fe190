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
//!   by the environment's [`StageDisturbances`](crate::environment::StageDisturbances) for the run, which also serves the logged
//!   `D_u`, `D_r` at `t_k` ([`SinusoidalEnvironment`](crate::environment::SinusoidalEnvironment)'s
//!   shares its sines between terms, stage times and steps);
//! - `sin φ`, `cos φ` of the measured heading ([`Measurement`](crate::vessel::Measurement)), for the guidance, the
//!   controller and RK4 stage 1; the later stages rotate them by their small heading increment
//!   ([`crate::integrate::sin_cos_near`]).

mod checks;
mod config;
mod failure;
mod observe;
mod path;
mod plant;
mod record;
mod run;
mod sea_step;
mod stepper;
mod thrust_step;
mod thrusters;

pub use config::{Bound, DivergenceLimits, SimConfig};
pub use failure::{FailureKind, RunFailure};
pub use plant::Plant;
pub use record::{Decimate, Discard, SimError, StepObserver, StepRecord, Termination};
pub use run::simulate;
pub use stepper::Simulation;
pub use thrusters::ShaftSpeedError;
