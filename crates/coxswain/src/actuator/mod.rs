//! What stands between a controller's command and the plant.
//!
//! - [`chain`]: the generalised-force actuator chain of WORLD §3 (saturation, rate limit,
//!   first-order lag), for a vessel described by its forces alone;
//! - [`thruster`]: a vessel's own thrusters (BOATS §2: fixed propellers, tunnel thrusters,
//!   azimuths), their thrust curves and shaft dynamics;
//! - [`allocation`]: thrust allocation (BOATS §3), which turns the controller's `τ_c` into
//!   the thrusters' commands (`pseudo-inverse` as MSS, or a constrained `qp`);
//! - [`thrusters`]: a vessel's thrusters with their allocator, stepped once per controller
//!   period by the simulator.

pub mod allocation;
pub mod chain;
pub mod intern;
pub mod thruster;
pub mod thrusters;

pub use allocation::{AllocationKind, AllocationSpec};
pub use chain::{Actuator, ActuatorCommand, ActuatorSample, ActuatorSpec, InvalidActuator};
pub use thruster::{ThrusterKind, ThrusterSpec};
pub use thrusters::{InvalidThrusters, ThrusterRecord, ThrusterSample, ThrusterSet, Thrusters};
