//! `[sensor]`: what the controller measures of the true state (WORLD §4): per-channel seeded
//! Gaussian noise, bias, a delay and sample-and-hold. The table's presence configures it (an
//! exact sensor by default); without it the controller measures the true state, bit for bit.
//! Times are in seconds, whole multiples of the step; the library's model counts periods.

use coxswain::params::{Field, Param, Rule};
use coxswain::sensor::MAX_DELAY_PERIODS;

use super::key_kind::{Key, table_key};
use super::model::Scenario;
use super::problem::Problem;
use super::world_settings::{SensorConfig, whole_steps};

/// The cross-field rules of `[sensor]`, for a scenario whose step is `step` (> 0): the delay
/// and the sample period whole numbers of steps, the delay at most
/// [`MAX_DELAY_PERIODS`] steps. A key with a range problem already is left out.
pub fn violations(s: &Scenario, step: f64, out: &mut Vec<Problem>) {
    let Some(sensor) = &s.sensor else { return };
    for (key, value, max) in [
        ("sensor.delay", sensor.delay, MAX_DELAY_PERIODS),
        ("sensor.sample_period", sensor.sample_period, usize::MAX),
    ] {
        if out.iter().any(|p| p.key == key) || !value.is_finite() {
            continue;
        }
        if whole_steps(value, step, max).is_none() {
            let rule = if whole_steps(value, step, usize::MAX).is_some() {
                format!("must be at most {max} steps of {step} s")
            } else {
                format!("must be a whole number of steps (step = {step} s)")
            };
            out.push(Problem {
                key: key.into(),
                value: value.to_string(),
                rule,
            });
        }
    }
}

/// A number key of `[sensor]` ([`table_key`]).
macro_rules! sensor {
    ($($args:tt)+) => {
        table_key!(sensor: SensorConfig, $($args)+)
    };
}

/// The `[sensor]` keys.
pub static KEYS: &[Key] = &[
    Key {
        param: Param {
            key: "seed",
            unit: "",
            doc: "Seed of the noise: channel i draws from ChaCha8 seeded with it on stream i (x, y, phi, u, v, r = 0..5); the same seed gives the same run, bit for bit.",
            rule: Rule::IntegerRange {
                min: 0,
                max: i64::MAX,
            },
            field: Field::Integer {
                get: |s| s.sensor.unwrap_or_default().seed,
                set: |s, v| s.sensor.get_or_insert_with(SensorConfig::default).seed = v,
            },
        },
        vary: None,
    },
    sensor!(
        "noise_x",
        "m",
        Rule::NonNegative,
        "Standard deviation of the Gaussian white noise on x (WORLD §4), drawn at each sample.",
        noise[0]
    ),
    sensor!(
        "noise_y",
        "m",
        Rule::NonNegative,
        "The same on y.",
        noise[1]
    ),
    sensor!(
        "noise_phi",
        "rad",
        Rule::NonNegative,
        "The same on the heading φ.",
        noise[2]
    ),
    sensor!(
        "noise_u",
        "m/s",
        Rule::NonNegative,
        "The same on u.",
        noise[3]
    ),
    sensor!(
        "noise_v",
        "m/s",
        Rule::NonNegative,
        "The same on v.",
        noise[4]
    ),
    sensor!(
        "noise_r",
        "rad/s",
        Rule::NonNegative,
        "The same on r.",
        noise[5]
    ),
    sensor!(
        "noise_scale",
        "1",
        Rule::NonNegative,
        "Factor on every noise standard deviation (one knob for a sweep).",
        noise_scale
    ),
    sensor!("bias_x", "m", Rule::Finite, "Constant bias on x.", bias[0]),
    sensor!("bias_y", "m", Rule::Finite, "Constant bias on y.", bias[1]),
    sensor!(
        "bias_phi",
        "rad",
        Rule::Finite,
        "Constant bias on φ.",
        bias[2]
    ),
    sensor!(
        "bias_u",
        "m/s",
        Rule::Finite,
        "Constant bias on u.",
        bias[3]
    ),
    sensor!(
        "bias_v",
        "m/s",
        Rule::Finite,
        "Constant bias on v.",
        bias[4]
    ),
    sensor!(
        "bias_r",
        "rad/s",
        Rule::Finite,
        "Constant bias on r.",
        bias[5]
    ),
    sensor!(
        "delay",
        "s",
        Rule::NonNegative,
        "Delay d h: the controller sees x(t_k − d h); before t = d h, x(0). A whole number of steps, at most 1e6.",
        delay
    ),
    sensor!(
        "sample_period",
        "s",
        Rule::NonNegative,
        "Sample period s h: samples at t = 0, s h, 2 s h, …, held in between; a whole number of steps; 0 for every step.",
        sample_period
    ),
];
