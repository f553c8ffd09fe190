//! # coxswain
//!
//! Trajectory-tracking control of underactuated marine surface vessels: the FT-ORDCL
//! finite-time composite neural controller driven by online recorded data (Zhao, Yan and Gao,
//! 2022) and its baseline FT-NN, vessels in Fossen's form with uncertain dynamics and
//! disturbances, a fixed-step closed-loop simulator, a log schema and run metrics.
//!
//! This crate does no I/O. Data flows one way: checked parameters → [`sim::simulate`] (plant,
//! reference, tracking task and controller) → [`sim::StepObserver`]s (logs through
//! [`log::LogSchema`], [`metrics::MetricsAccumulator`]) → outputs. Equation numbers `(n)` are
//! the paper's, as reconstructed in the project's SPEC (`docs/spec.md`).
//!
//! ```
//! use coxswain::prelude::*;
//!
//! let vessel = Vessel::supply();
//! let plant = Plant::new(vessel, SinusoidalEnvironment::paper(PaperCase::Case1, vessel.spec()));
//! let config = SimConfig::new(10.0, 0.01);
//! let params = FtOrdclParams::reference(Scheme::FtOrdcl).check(config.step)?;
//! let mut controller = FtOrdcl::new(params);
//! let mut metrics = MetricsAccumulator::new(&MetricsConfig::default(), config.step, config.steps);
//! let end = simulate(&plant, &Circle::PAPER, &mut controller, PAPER_INITIAL_STATE, &config, &mut metrics)?;
//! assert!(end.is_completed());
//! assert!(metrics.finish().iae_z_e > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod actuator;
pub mod control;
pub mod current;
pub mod environment;
pub mod guidance;
pub mod integrate;
mod isa;
pub mod log;
pub mod metrics;
pub mod navigation;
pub mod params;
pub mod rbf;
pub mod reference;
pub mod sensor;
pub mod sim;
pub mod vessel;

pub use params::Violation;

/// The crate README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

pub use vessel::PAPER_INITIAL_STATE;

/// The types most programs need.
pub mod prelude {
    pub use crate::PAPER_INITIAL_STATE;
    pub use crate::control::{
        Channel, ChannelGroup, ControlError, ControlInput, ControlOutput, Controller, FtOrdcl,
        FtOrdclParams, Scheme,
    };
    pub use crate::environment::{Environment, PaperCase, SinusoidalEnvironment};
    pub use crate::guidance::tracking::{TrackingError, TrackingTask};
    pub use crate::log::LogSchema;
    pub use crate::metrics::{Metrics, MetricsAccumulator, MetricsConfig};
    pub use crate::reference::{Circle, Reference, ReferenceSample};
    pub use crate::sim::{
        Plant, SimConfig, SimError, Simulation, StepObserver, StepRecord, Termination, simulate,
    };
    pub use crate::vessel::{Measurement, Vessel, VesselParams, VesselSpec, VesselState};
}

/// docs/tutorial-controller.md, whose Rust blocks run as doctests (a new controller from a
/// paper, step by step: CI compiles and runs its example).
#[cfg(doctest)]
#[doc = include_str!("../../../docs/tutorial-controller.md")]
pub struct TutorialDoctests;

/// docs/library.md, whose Rust block (the library's closed loop, end to end) runs as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../../../docs/library.md")]
pub struct LibraryDoctests;
