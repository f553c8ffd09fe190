//! Controllers: the [`Controller`] seam and the controllers shipped with coxswain.
//!
//! A controller is a component. Once per period it receives a [`ControlInput`] (the time, the
//! measurement, the reference sample and the tracking task's errors, which the simulator
//! computes once for every controller) and returns its inputs, a [`ControlOutput`], plus one
//! value per diagnostic [`Channel`] it declares (named, with units, like python-control's
//! named outputs). Nothing outside a controller knows its diagnostics' names: logs, traces
//! and watches read them through the declarations. A controller never sees the uncertain
//! dynamics or the disturbance; those live in the plant.
//!
//! - [`ftordcl`]: FT-ORDCL and its baseline FT-NN (SPEC §5–9).
//! - [`mpc`]: the MPC baseline of CONTROL §3 (`clarabel`).
//! - [`pid`]: the PID baseline; [`open_loop`]: scheduled inputs (WORLD §6).
//! - [`filter`]: the α̇ differentiating filter of SPEC §9, shared by controllers that use the
//!   virtual controls (13), (28) of [`crate::guidance`].

mod controller;
pub mod filter;
pub mod ftordcl;
pub mod mpc;
pub mod open_loop;
pub mod pid;

pub use crate::guidance::smooth_sign;
pub use controller::{
    Channel, ChannelGroup, ControlError, ControlInput, ControlOutput, Controller, ControllerParams,
    InvalidParams, Watch,
};
pub use ftordcl::{FtOrdcl, FtOrdclParams, Scheme};
pub use open_loop::{OpenLoop, OpenLoopParams};
pub use pid::{Pid, PidParams};
