//! The 3-DOF surface vessel in Fossen's form (WORLD §1; SPEC §1, equations (1a)–(1f)):
//!
//! ```text
//! η̇ = R(φ) ν,    M ν̇ + C(ν) ν + D(ν) ν = τ + τ_e(t) + f(ν)
//! ```
//!
//! with `η = (x, y, φ)` in the earth frame and `ν = (u, v, r)` in the body frame. A vessel is
//! data: a [`VesselSpec`] (inertia `M`, linear damping `D_L`, the nonlinear damping
//! coefficients, optionally the hull's cross-flow drag of BOATS §1.2, [`CrossFlowSpec`])
//! checked into a [`Vessel`]. The paper's supply vessel is [`VesselParams::SUPPLY_VESSEL`]
//! (diagonal `M` and `D`); a vessel with a coupled, non-diagonal inertia is just other data.

mod crossflow;
mod fossen;
mod state;

pub use crossflow::{
    CrossFlow, CrossFlowSpec, DragCoefficient, HOERNER_TABLE, SEA_WATER_DENSITY, STATIONS, hoerner,
};
pub use fossen::{InvalidVessel, NonlinearDamping, Vessel, VesselSpec};
pub use state::{Measurement, PAPER_INITIAL_STATE, VesselParams, VesselState};
