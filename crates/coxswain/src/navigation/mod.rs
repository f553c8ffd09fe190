//! The navigation filter of CONTROL §2: what sits between the sensor and the controller on a
//! real vessel. An extended Kalman filter ([`Ekf`]) on the nominal 3-DOF Fossen model
//! ([`ProcessModel`]: the scenario's `M`, `C(ν)`, `D(ν)`, optionally with three body-frame bias
//! forces, Fossen 2021 §13), predicted at every controller period with the input the plant
//! received and corrected at each new sensor sample with any subset of the channels
//! `(x, y, ψ, u, v, r)`. With a filter the controller sees its estimate `x̂`, never the
//! measurement; the simulator applies it ([`Simulation::with_navigation`](crate::sim::Simulation::with_navigation)).
//!
//! `model.rs` (the process model and its Jacobian) comes before `ekf.rs` (the filter's data,
//! checks, prediction and Joseph-form correction).

mod ekf;
mod model;

pub use ekf::{
    DEFAULT_INITIAL_VARIANCE, DEFAULT_PROCESS_NOISE, Ekf, EkfSpec, InvalidEkf, NavigationError,
    NavigationSample, R_FLOOR_STD, STATE_NAMES, wrap_angle,
};
pub use model::{MAX_STATES, Matrix, ProcessModel, Vector};
