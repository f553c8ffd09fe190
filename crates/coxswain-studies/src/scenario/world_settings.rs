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

/// The `[observer]` table as a scenario gives it (CONTROL §2): the navigation filter's kind
/// and settings; `r = 0` for a channel takes the sensor's `σ²`.
#[derive(Debug, Clone, PartialEq)]
pub struct ObserverConfig {
    /// The kind of filter (`"ekf"`).
    pub kind: String,
    /// Which channels `(x, y, φ, u, v, r)` the filter corrects with.
    pub measured: [bool; 6],
    /// Measurement noise variance per channel; 0: the sensor's `σ²` (floored).
    pub r: [f64; 6],
    /// Process noise spectral density per state `(x, y, φ, u, v, r, b_u, b_v, b_r)`.
    pub q: [f64; 9],
    /// Whether the filter has the three bias-force states.
    pub bias: bool,
    /// The bias's time constant (s); `inf` for a random walk.
    pub bias_time_constant: f64,
    /// The initial variance per state.
    pub p0: [f64; 9],
}

impl Default for ObserverConfig {
    fn default() -> Self {
        Self {
            kind: "ekf".into(),
            measured: [true; 6],
            r: [0.0; 6],
            q: coxswain::navigation::DEFAULT_PROCESS_NOISE,
            bias: false,
            bias_time_constant: f64::INFINITY,
            p0: coxswain::navigation::DEFAULT_INITIAL_VARIANCE,
        }
    }
}

impl ObserverConfig {
    /// The library's filter data for the nominal `vessel`, a sensor of noise standard
    /// deviations `sensor_std` and the initial estimate `initial`.
    pub fn spec(
        &self,
        vessel: coxswain::vessel::VesselSpec,
        sensor_std: [f64; 6],
        initial: coxswain::vessel::VesselState,
    ) -> coxswain::navigation::EkfSpec {
        let mut spec = coxswain::navigation::EkfSpec::new(vessel, sensor_std, initial);
        spec.measured = self.measured;
        for (variance, r) in spec.measurement_variance.iter_mut().zip(self.r) {
            if r > 0.0 {
                *variance = r;
            }
        }
        spec.process_noise = self.q;
        spec.bias = self.bias;
        spec.bias_time_constant = self.bias_time_constant;
        spec.initial_variance = self.p0;
        spec
    }
}
