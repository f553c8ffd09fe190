//! Controllers: the [`Controller`] seam and the controllers shipped with coxswain.
//!
//! A controller is a component. Once per period it receives a [`ControlInput`] (the time, the
//! measurement, the reference sample and the tracking task's errors, which the simulator
//! computes once for every controller) and returns its inputs, a [`ControlOutput`], plus one
//! value per diagnostic [`Channel`] it declares (named, with units, like python-control's
//! named outputs), and the figures of those channels it asks for ([`ChannelFigure`]). Nothing
//! outside a controller knows its diagnostics' names: logs, traces, watches and figures read
//! them through the declarations. A controller never sees the uncertain
//! dynamics or the disturbance; those live in the plant.
//!
//! - [`ftordcl`]: FT-ORDCL and its baseline FT-NN (SPEC §5–9).
//! - [`mpc`]: the MPC baseline of CONTROL §3 (`clarabel`).
//! - [`pid`]: the PID baseline; [`open_loop`]: scheduled inputs (WORLD §6).
//! - [`heading_autopilot`]: SIMotter's heading autopilot (BOATS §5), for path following.
//! - [`front_end`]: the front end those controllers share (CONTROL §4): guidance (13), (28),
//!   the α̇ filters ([`filter`], SPEC §9), `u_e`, `r_e`, and their rules between keys;
//!   docs/tutorial-controller.md builds a controller on it.
//! - [`anti_windup`]: the auxiliary anti-windup system of CONTROL §1.
//! - [`certificate`]: Theorem 1's constants (67), (70) for a run of FT-ORDCL or FT-NN, and the
//!   Lyapunov function (43) of the proof along it (SPEC §13).

pub mod anti_windup;
pub mod certificate;
mod controller;
pub mod filter;
pub mod front_end;
pub mod ftordcl;
pub mod heading_autopilot;
pub mod mpc;
pub mod open_loop;
pub mod pid;

pub use crate::guidance::tracking::smooth_sign;
pub use controller::{
    ANTI_WINDUP_CHANNELS, Channel, ChannelFigure, ChannelGroup, ChannelPanel, ControlError,
    ControlInput, ControlOutput, Controller, ControllerParams, InvalidParams,
    VIRTUAL_CONTROL_CHANNELS, Watch, checked_for_period,
};
pub use ftordcl::{FtOrdcl, FtOrdclParams, Scheme};
pub use heading_autopilot::{HeadingAutopilot, HeadingAutopilotParams};
pub use open_loop::{OpenLoop, OpenLoopParams};
pub use pid::{Pid, PidParams};
