//! Guidance: what the vessel is asked to do, computed once per step by the simulator.
//!
//! - [`tracking`] — the trajectory-tracking task (SPEC §4): the errors every tracking
//!   controller is scored on, the smooth sign of SPEC §5 and the shared virtual controls.
//! - [`los`] — path following along a route of waypoints (BOATS §4): LOS, ILOS and ALOS
//!   and the LOS observer, which give a heading autopilot its `ψ_d`, `r_d`.

pub mod los;
pub mod tracking;

pub use los::{
    BEYOND_LAST, InvalidLos, LosGuidance, LosLaw, LosObserver, LosSpec, PathSample, densify, ssa,
};
pub use tracking::{GuidanceError, TrackingError, TrackingTask, VirtualControlGains, smooth_sign};
