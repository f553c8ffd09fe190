//! Thrust allocation (BOATS §3, docs/spec-boats.md): the controller asks for
//! `τ_c = (τ_X, τ_Y, τ_N)` (an underactuated controller for `(τ_u, 0, τ_r)`), and allocation
//! turns it into each thruster's commanded shaft speed (and an azimuth's angle).
//!
//! - [`spec`]: the `[allocation]` data (`kind`, the QP's weights) and their rules;
//! - [`pseudo_inverse`]: MSS's allocation, `f = B⁺ τ_c`, then `n_c = sign(f) √|f / k_pos|`
//!   clipped to the speed limits;
//! - [`qp`]: the constrained allocation, `min ‖W (B f − τ_c)‖² + ε‖f‖² + ρ‖f − f_prev‖²`
//!   over the thrust bounds, on clarabel.

pub mod pseudo_inverse;
pub mod qp;
pub mod spec;

pub use pseudo_inverse::PseudoInverse;
pub use qp::ThrustQp;
pub use spec::{AllocationKind, AllocationSpec};
