//! Desired trajectories (SPEC §3, WORLD §5): position, velocity and acceleration at any time
//! (Assumption 2 of the paper: the controller needs the first two derivatives), each
//! analytic.
//!
//! - [`Circle`] (SPEC §3) and [`StraightLine`];
//! - [`Lemniscate`]: the figure eight of Gerono (WORLD §5);
//! - [`Waypoints`]: a C² cubic spline through waypoints by chord length, traversed at a
//!   constant rate (WORLD §5).

mod basic;
mod lemniscate;
mod sample;
mod spline;
mod waypoints;

pub use basic::{Circle, StraightLine};
pub use lemniscate::Lemniscate;
pub use sample::{PathParams, Reference, ReferenceSample};
pub use waypoints::Waypoints;
