//! The settings of the world models a [`Scenario`](super::Scenario) holds in the scenario's own
//! units (seconds where the library counts controller periods).

use coxswain::sensor::SensorSpec;

/// The `[sensor]` table as a scenario gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorConfig {
    /// Noise standard deviation per channel `(x, y, φ, u, v, r)`.
    pub noise: [f64; 6],
    /// Factor on every noise standard deviation.
    pub noise_scale: f64,
    /// Bias per channel.
    pub bias: [f64; 6],
    /// Delay (s), a whole number of steps.
    pub delay: f64,
    /// Sample period (s), a whole number of steps; 0 for every step.
    pub sample_period: f64,
    /// Seed of the noise streams.
    pub seed: i64,
}

impl Default for SensorConfig {
    fn default() -> Self {
        Self {
            noise: [0.0; 6],
            noise_scale: 1.0,
            bias: [0.0; 6],
            delay: 0.0,
            sample_period: 0.0,
            seed: 0,
        }
    }
}

/// `value / step` as a whole number of steps, if it is one (to a relative 10⁻⁹, far above the
/// rounding of a decimal step and far below any period a user means), and at most `max`.
pub fn whole_steps(value: f64, step: f64, max: usize) -> Option<usize> {
    let n = value / step;
    let rounded = n.round();
    ((n - rounded).abs() <= 1e-9 * rounded.max(1.0) && rounded >= 0.0 && rounded <= max as f64)
        .then_some(rounded as usize)
}

impl SensorConfig {
    /// The library's sensor data for controller period `step` (the times rounded to whole
    /// periods; [`Scenario::check`](super::Scenario::check) has made sure they are whole).
    pub fn spec(&self, step: f64) -> SensorSpec {
        let periods = |v: f64| whole_steps(v, step, usize::MAX).unwrap_or(0);
        SensorSpec {
            noise_std: self.noise.map(|s| s * self.noise_scale),
            bias: self.bias,
            delay: periods(self.delay),
            sample_every: periods(self.sample_period).max(1),
            seed: self.seed.max(0) as u64,
        }
    }
}
