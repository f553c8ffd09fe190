//! The disturbance observers (25) and (40).
//!
//! `d̂ = m ν − σ`, `σ̇ = Ŵᵀ Φ + d̂ + τ − e` with the velocity error `e` (`u_e` or `r_e`). The
//! sign of `e` follows the error equation (26) and the proof (51), not the printed (25b):
//! see SPEC §8's sign note.

/// One disturbance observer channel (surge or yaw).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisturbanceObserver {
    mass: f64,
    sigma: f64,
}

impl DisturbanceObserver {
    /// An observer for a channel of inertia `mass` whose initial estimate is zero:
    /// `σ(0) = m ν(0)` (SPEC §9).
    pub fn new(mass: f64, initial_velocity: f64) -> Self {
        Self {
            mass,
            sigma: mass * initial_velocity,
        }
    }

    /// An observer whose initial estimate is `d_hat`: `σ(0) = m ν(0) − d̂(0)`.
    pub fn with_estimate(mass: f64, initial_velocity: f64, d_hat: f64) -> Self {
        Self {
            mass,
            sigma: mass * initial_velocity - d_hat,
        }
    }

    /// The observer state `σ`.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// (25a)/(40a): `d̂ = m ν − σ`.
    pub fn estimate(&self, velocity: f64) -> f64 {
        self.mass * velocity - self.sigma
    }

    /// (25b)/(40b) by forward Euler: `σ_{k+1} = σ_k + h (Ŵᵀ Φ + d̂ + τ − e)`.
    pub fn advance(&mut self, step: f64, network_estimate: f64, d_hat: f64, tau: f64, error: f64) {
        self.sigma += step * (network_estimate + d_hat + tau - error);
    }
}
