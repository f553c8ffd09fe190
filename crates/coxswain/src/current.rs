//! A constant, irrotational ocean current in the earth frame (WORLD §2), and the
//! relative-velocity model it enters:
//!
//! ```text
//! η̇ = R(ψ) ν,    M ν̇_r + C(ν_r) ν_r + D(ν_r) ν_r = τ + τ_e(t) + f(ν_r),    ν_r = ν − ν_c
//! ```
//!
//! `ν` is the velocity over ground (what the controller measures, by GNSS/INS), `ν_c` the
//! current's velocity in the body frame, `ν_c = R(ψ)ᵀ (V_x, V_y, 0)`. Since the current is
//! constant in the earth frame, `ν̇_c = −S(r) ν_c` and `ν̇ = ν̇_r − S(r) ν_c` with
//! `S(r) ν_c = (−r v_c, r u_c, 0)`: the hydrodynamics see the water, the kinematics the ground.
//! With `V = 0` this is WORLD §1 exactly.

use crate::params::Violation;

/// The current `V_c = V (cos β, sin β)` in the earth frame (the direction it flows towards,
/// measured like the heading φ, from the x axis towards y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Current {
    speed: f64,
    direction: f64,
    /// `(V_x, V_y)` (m/s).
    velocity: [f64; 2],
}

impl Current {
    /// The current of speed `V` (m/s) flowing towards `β` (rad).
    pub fn new(speed: f64, direction: f64) -> Self {
        let (s, c) = direction.sin_cos();
        Self {
            speed,
            direction,
            velocity: [speed * c, speed * s],
        }
    }

    /// Its speed `V` (m/s).
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Its direction `β` (rad).
    pub fn direction(&self) -> f64 {
        self.direction
    }

    /// `(V_x, V_y) = V (cos β, sin β)`, earth frame (m/s).
    pub fn velocity(&self) -> [f64; 2] {
        self.velocity
    }

    /// `ν_c = R(ψ)ᵀ (V_x, V_y, 0)` for the heading's `sin ψ`, `cos ψ`: the current in the
    /// body frame (m/s, m/s, rad/s).
    #[inline(always)]
    pub fn body_velocity(&self, sin_phi: f64, cos_phi: f64) -> [f64; 3] {
        let [vx, vy] = self.velocity;
        [
            vx * cos_phi + vy * sin_phi,
            -vx * sin_phi + vy * cos_phi,
            0.0,
        ]
    }

    /// Every rule broken: the speed finite and ≥ 0, the direction finite.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        Violation::check_non_negative(&mut out, "speed", self.speed);
        Violation::check_finite(&mut out, "direction", self.direction);
        out
    }
}
