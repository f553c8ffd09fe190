//! MPC: the constrained baseline of CONTROL §3, on the nominal 3-DOF model.
//!
//! Every period `T_s` (a whole number of controller steps `h`) the controller solves
//!
//! ```text
//! minimise    Σ_{i=1..N} ‖p_i − p_d,i‖²_Q + ½ q_ψ ρ_i² + ‖τ_i‖²_R + ‖Δτ_i‖²_S
//! subject to  the discretised model, τ_min ≤ τ_i ≤ τ_max, |Δτ_i| ≤ ρ T_s
//! ```
//!
//! and holds the first input for the period (its command changes only at a solve, by at
//! most `ρ T_s`, and never leaves the box: the solver's solution is clamped into both before
//! it is applied, to absorb the solver's tolerance).
//!
//! - **Targets** (the paper's task, SPEC §4): `p_i` is the point `z0` behind the vessel on its
//!   centre line, `p − z0 (cos ψ, sin ψ)`, so that `p_i = p_d,i` is `z_e = 0`, `θ_e = 0`
//!   (`z0 = z_s − z_e` from the task's errors in the input); `ψ_d` is the reference's course
//!   `atan2(ẏ_d, ẋ_d)`. The controller receives only the current reference sample; the
//!   future `p_d,i`, `ψ_d,i` come from it at constant speed and turn rate
//!   ([`model::ReferencePrediction`]: exact on the circle and the line). The heading target is
//!   weighed on the vessel's course over ground `χ = ψ + atan2(v, u)`, wrapped into
//!   `[−π, π)`: `½ q_ψ ρ²`, `ρ = (V / V_d) wrap(χ − ψ_d)` (CONTROL §3's `q_ψ (1 − cos e)` to
//!   fourth order at the reference's speed; unlike `1 − cos e`, not stationary at `π`). The
//!   task holds ahead or astern (SPEC §11); in Case 1 the MPC sails astern, as FT-ORDCL does.
//! - **The period** is at most the nominal model's shortest time constant
//!   ([`MpcParams::longest_period`]).
//! - **Model** ([`model`]): the diagonal `M`, `D` of (1d)–(1f) (keys `m11 … d33`, the
//!   plant's by default in a scenario) with a constant input disturbance `d̂` estimated from
//!   the last period's prediction error (offset-free MPC, `disturbance_gain`), one RK4 step per
//!   period with the input held.
//! - **QP** ([`qp`]): the model linearised along the previous solution shifted by one period
//!   (real-time iteration), condensed onto the inputs, solved by `clarabel`'s interior-point
//!   method. Clarabel has no warm start of its iterates: the warm start is the linearisation
//!   trajectory. The solver and its workspace are built once; each solve updates `P`, `q`, `b`
//!   in place.
//! - **Diagnostics** ([`controller::CHANNELS`]): status, iterations, predicted cost, the
//!   failures (a Monitor), and the wall-clock solve time only with `log_solve_time = true`
//!   (it is not reproducible; off, the column is 0 and runs are bit-identical).
//!
//! `docs/mpc.md` has the keys' defaults, the solver's choice and the measurements.

pub mod controller;
pub mod model;
pub mod params;
pub mod qp;

pub use controller::{CHANNELS, Mpc, SolveTimes};
pub use params::{MpcParams, ValidMpcParams};
