//! The sensor model of WORLD §4: what the controller sees of the true state `x(t)`,
//!
//! ```text
//! y_k = x(t_k − d h) + b + n_k,   sampled every s controller periods and held in between,
//! ```
//!
//! channel by channel over `(x, y, φ, u, v, r)`:
//! - `n_k`: Gaussian white noise of standard deviation `σ_i`, drawn per channel from its own
//!   ChaCha8 stream (seed `seed`, stream `i`, `i = 0..6` in channel order), so a run is a
//!   function of its seed, and the noise of one channel does not change when another's `σ`
//!   does; a channel with `σ_i = 0` draws nothing;
//! - `b`: a constant bias per channel;
//! - `d`: a delay in whole controller periods; before `t = d h` the first sample, `x(t_0)`, is
//!   the delayed value;
//! - `s`: the sample period in controller periods; samples are taken at `k = 0, s, 2s, …`, each
//!   drawing its own noise, and held until the next.
//!
//! The heading is measured continuously with the true one, not wrapped: the guidance and the
//! controllers use `φ` only through `sin φ` and `cos φ` (the errors (2), (4b) are formed in
//! the body frame), so a measured heading is as good as any of its `2π` equivalents, and a
//! noise draw near `±π` makes no jump of `2π` in the log.
//!
//! A sample's `sin φ`, `cos φ` (what the guidance and the controller use) are computed from the
//! true heading's at the instant sampled, `t_k − d h` ([`sin_cos_near`]: to about an ulp of
//! `sin_cos`, as RK4's later stages do), and held with the sample. So the measurement is a
//! function of the delayed true state alone, to the last bit, and a held measurement is the same
//! at every step of its hold.
//!
//! The delay line is a ring buffer of `d + 1` measurements of the truth (the states with their
//! headings' trigonometry) sized once, at construction; a step
//! allocates nothing. The noise is drawn ahead, [`NOISE_BLOCK`] samples of each channel at a
//! time from its stream into a fixed buffer (the same draws in the same order as one at a
//! time, so the same measurements, bit for bit): a tight loop of independent draws instead of
//! six dependent ones on the step's path from the state to the controller.

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

use crate::integrate::sin_cos_near;
use crate::params::Violation;
use crate::vessel::{Measurement, VesselState};

/// The names of the six channels, in state order.
pub const CHANNELS: [&str; 6] = ["x", "y", "phi", "u", "v", "r"];

/// The largest delay, in controller periods (the delay line holds `d + 1` states).
pub const MAX_DELAY_PERIODS: usize = 1_000_000;

/// How many samples' noise is drawn at once, per channel (the buffer holds `NOISE_BLOCK × 6`
/// values).
pub const NOISE_BLOCK: usize = 32;

/// The sensor data of WORLD §4, unchecked: [`SensorSpec::check`] makes the [`Sensor`] that
/// runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorSpec {
    /// Standard deviation `σ` of the noise per channel `(x, y, φ, u, v, r)` (m, m, rad, m/s,
    /// m/s, rad/s; ≥ 0).
    pub noise_std: [f64; 6],
    /// Bias `b` per channel (the same units).
    pub bias: [f64; 6],
    /// Delay `d` in controller periods.
    pub delay: usize,
    /// Sample period `s` in controller periods (≥ 1).
    pub sample_every: usize,
    /// The seed of the noise streams.
    pub seed: u64,
}

impl Default for SensorSpec {
    /// An exact sensor: no noise, no bias, no delay, a sample every period, seed 0.
    fn default() -> Self {
        Self {
            noise_std: [0.0; 6],
            bias: [0.0; 6],
            delay: 0,
            sample_every: 1,
            seed: 0,
        }
    }
}

impl SensorSpec {
    /// Every rule the data breaks: `σ` finite and `≥ 0`, the bias finite, the delay at most
    /// [`MAX_DELAY_PERIODS`], the sample period at least one period. Fields are named
    /// `noise_<channel>`, `bias_<channel>`, `delay`, `sample_every`.
    // `!(a >= b)`: a NaN must break the rules.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        for (i, channel) in CHANNELS.iter().enumerate() {
            Violation::check_non_negative(&mut out, &format!("noise_{channel}"), self.noise_std[i]);
        }
        for (i, channel) in CHANNELS.iter().enumerate() {
            Violation::check_finite(&mut out, &format!("bias_{channel}"), self.bias[i]);
        }
        if self.delay > MAX_DELAY_PERIODS {
            out.push(Violation::new(
                "delay",
                self.delay as f64,
                format!("must be at most {MAX_DELAY_PERIODS} controller periods"),
            ));
        }
        if self.sample_every == 0 {
            out.push(Violation::new(
                "sample_every",
                0.0,
                "must be at least 1 controller period",
            ));
        }
        out
    }

    /// Checks the data; the only way to make a [`Sensor`]. Allocates its delay line.
    pub fn check(self) -> Result<Sensor, InvalidSensor> {
        let violations = self.violations();
        if !violations.is_empty() {
            return Err(InvalidSensor(violations));
        }
        let mut noisy = [0; 6];
        let mut noisy_len = 0;
        for (i, sigma) in self.noise_std.iter().enumerate() {
            if *sigma > 0.0 {
                noisy[noisy_len] = i;
                noisy_len += 1;
            }
        }
        Ok(Sensor {
            spec: self,
            history: vec![Measurement::new(VesselState::default()); self.delay + 1]
                .into_boxed_slice(),
            streams: streams(self.seed),
            noisy,
            noisy_len,
            noise: Box::new([[-0.0; 6]; NOISE_BLOCK]),
            drawn: NOISE_BLOCK,
            held: Measurement::new(VesselState::default()),
            next: 0,
            slot: 0,
            until_sample: 0,
        })
    }
}

/// The six noise streams of `seed`: ChaCha8 seeded from `seed`, on streams 0 to 5.
fn streams(seed: u64) -> [ChaCha8Rng; 6] {
    std::array::from_fn(|i| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(i as u64);
        rng
    })
}

/// The error of checking sensor data that breaks rules: every broken rule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid sensor: {}", crate::params::join_violations(.0))]
pub struct InvalidSensor(pub Vec<Violation>);

/// A checked sensor and its state: the delay line, the noise streams and the held sample.
#[derive(Debug, Clone)]
pub struct Sensor {
    spec: SensorSpec,
    /// `x(t_j)` with its heading's trigonometry at slot `j mod (d + 1)`.
    history: Box<[Measurement]>,
    streams: [ChaCha8Rng; 6],
    /// The channels with `σ > 0`, in channel order: `noisy[..noisy_len]`.
    noisy: [usize; 6],
    noisy_len: usize,
    /// The next samples' noise `σ_i n`, a row per sample: `-0.0` (which adds exactly nothing,
    /// to any value) in the channels without noise. Rows `drawn..` are still to be used.
    noise: Box<[[f64; 6]; NOISE_BLOCK]>,
    drawn: usize,
    held: Measurement,
    /// The step index the next [`Sensor::measure`] expects.
    next: usize,
    /// The delay line's slot of the last step measured (`k mod (d + 1)`, kept by counting).
    slot: usize,
    /// Steps until the next sample (0: this one).
    until_sample: usize,
}

impl Sensor {
    /// The checked data.
    pub fn spec(&self) -> &SensorSpec {
        &self.spec
    }

    /// [`Sensor::reset`] with the noise drawn from `seed` from now on (in place of the
    /// configured seed): a new, equally reproducible realisation of the same sensor.
    pub fn reseed(&mut self, seed: u64) {
        self.spec.seed = seed;
        self.reset();
    }

    /// Back to the start of a run: the delay line forgotten, the noise streams at their start.
    pub fn reset(&mut self) {
        self.streams = streams(self.spec.seed);
        self.drawn = NOISE_BLOCK;
        self.held = Measurement::new(VesselState::default());
        self.next = 0;
        self.slot = 0;
        self.until_sample = 0;
    }

    /// The measurement `y_k`, with its heading's trigonometry, at step `k` of the true state
    /// `truth = x(t_k)` (with its heading's `sin φ`, `cos φ`). Steps come in order from 0 after
    /// construction or [`Sensor::reset`]; a step out of order starts the run afresh (`k = 0`)
    /// or repeats the last measurement (the same `k`).
    #[inline]
    pub fn measure(&mut self, k: usize, truth: &Measurement) -> Measurement {
        if k != self.next {
            if k == 0 {
                self.reset();
            } else if k + 1 == self.next {
                return self.held;
            }
        }
        self.next = k + 1;
        let d = self.spec.delay;
        let len = self.history.len();
        // Slot j mod (d + 1) holds x(t_j): k's slot follows k − 1's, and k − d's is the slot
        // after k's (the oldest), without a division per step.
        let next_slot = |slot: usize| if slot + 1 == len { 0 } else { slot + 1 };
        if d > 0 {
            self.slot = if k == 0 { 0 } else { next_slot(self.slot) };
            self.history[self.slot] = *truth;
        }
        let sample = self.until_sample == 0;
        self.until_sample = if sample {
            self.spec.sample_every - 1
        } else {
            self.until_sample - 1
        };
        if sample {
            let delayed = if d == 0 {
                *truth
            } else if k >= d {
                self.history[next_slot(self.slot)]
            } else {
                // Before t = d h: the first sample, x(t_0) (still in slot 0, as k < d + 1).
                self.history[0]
            };
            let mut y = delayed.state.to_array();
            for (value, bias) in y.iter_mut().zip(&self.spec.bias) {
                *value += bias;
            }
            if self.noisy_len > 0 {
                if self.drawn == NOISE_BLOCK {
                    self.draw_noise();
                }
                for (value, noise) in y.iter_mut().zip(&self.noise[self.drawn]) {
                    *value += noise;
                }
                self.drawn += 1;
            }
            let y = VesselState::from_array(y);
            let (sin_phi, cos_phi) =
                sin_cos_near(delayed.state.phi, delayed.sin_phi, delayed.cos_phi, y.phi);
            self.held = Measurement {
                state: y,
                sin_phi,
                cos_phi,
            };
        }
        self.held
    }
}

impl Sensor {
    /// The next [`NOISE_BLOCK`] samples' noise of every noisy channel, each channel from its
    /// own stream, in order.
    #[cold]
    #[inline(never)]
    fn draw_noise(&mut self) {
        for &i in &self.noisy[..self.noisy_len] {
            let (sigma, stream) = (self.spec.noise_std[i], &mut self.streams[i]);
            for row in self.noise.iter_mut() {
                let n: f64 = StandardNormal.sample(stream);
                row[i] = sigma * n;
            }
        }
        self.drawn = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(k: usize) -> VesselState {
        let t = k as f64;
        VesselState {
            x: t,
            y: 2.0 * t,
            phi: 0.1 * t,
            u: 1.0,
            v: -t,
            r: 0.01,
        }
    }

    #[test]
    fn an_exact_sensor_returns_the_truth() {
        let mut s = SensorSpec::default().check().unwrap();
        for k in 0..10 {
            assert_eq!(s.measure(k, &Measurement::new(state(k))).state, state(k));
        }
    }

    #[test]
    fn delay_bias_and_sample_and_hold() {
        let mut s = SensorSpec {
            bias: [1.0, 0.0, 0.0, 0.0, 0.0, -0.5],
            delay: 2,
            sample_every: 3,
            ..SensorSpec::default()
        }
        .check()
        .unwrap();
        // Samples at k = 0, 3, 6, 9 of x(t_{k-2}) (x(t_0) before t = 2 h), held in between.
        let expected_source = [0, 0, 0, 1, 1, 1, 4, 4, 4, 7];
        for (k, source) in expected_source.into_iter().enumerate() {
            let y = s.measure(k, &Measurement::new(state(k))).state;
            let x = state(source);
            assert_eq!(y.x, x.x + 1.0, "k = {k}");
            assert_eq!(y.v, x.v, "k = {k}");
            assert_eq!(y.r, x.r - 0.5, "k = {k}");
        }
        // Asking again for the same step repeats it; k = 0 starts afresh.
        assert_eq!(s.measure(9, &Measurement::new(state(100))).state.x, 8.0);
        assert_eq!(s.measure(0, &Measurement::new(state(5))).state.x, 6.0);
    }

    #[test]
    fn a_measurement_is_a_function_of_the_delayed_truth_alone() {
        // Delay 2, a sample every 3 steps, a heading bias and noise: the measurement at step k
        // (trigonometry included) is made of x(t_{k'−2}) at the last sample k' only. Two
        // sensors fed the same truths except at the steps that are neither sampled nor
        // delayed into a sample measure the same, bit for bit.
        let spec = SensorSpec {
            noise_std: [0.0, 0.0, 0.01, 0.0, 0.0, 0.0],
            bias: [0.0, 0.0, 0.02, 0.0, 0.0, 0.0],
            delay: 2,
            sample_every: 3,
            seed: 3,
        };
        let (mut a, mut b) = (spec.check().unwrap(), spec.check().unwrap());
        // Samples at 0, 3, 6, … read x(t_0), x(t_1), x(t_4), …: steps 2, 5, 8, … are read by
        // no sample.
        let unread = |k: usize| k % 3 == 2;
        for k in 0..30 {
            let truth = Measurement::new(state(k));
            let other = if unread(k) {
                Measurement::new(state(k + 1000))
            } else {
                truth
            };
            let (ya, yb) = (a.measure(k, &truth), b.measure(k, &other));
            assert_eq!(ya, yb, "k = {k}");
            // Held between samples, to the last bit; the trigonometry that of the measured
            // heading (|sin|, |cos| ≤ 1: two ulps of 1).
            if k % 3 != 0 {
                assert_eq!(ya, a.measure(k, &truth));
            }
            let (s, c) = ya.state.phi.sin_cos();
            assert!((ya.sin_phi - s).abs() <= 4.5e-16 && (ya.cos_phi - c).abs() <= 4.5e-16);
        }
    }

    #[test]
    fn the_noise_is_seeded_per_channel() {
        let noisy = |seed, sigma_x| {
            let mut s = SensorSpec {
                noise_std: [sigma_x, 0.0, 0.01, 0.0, 0.0, 0.0],
                seed,
                ..SensorSpec::default()
            }
            .check()
            .unwrap();
            (0..100)
                .map(|k| {
                    s.measure(k, &Measurement::new(VesselState::default()))
                        .state
                })
                .collect::<Vec<_>>()
        };
        let a = noisy(7, 0.5);
        assert_eq!(a, noisy(7, 0.5));
        assert_ne!(a, noisy(8, 0.5));
        // Another σ on x leaves φ's noise as it was.
        let b = noisy(7, 2.0);
        assert!(a.iter().zip(&b).all(|(a, b)| a.phi == b.phi));
        assert!(a.iter().zip(&b).all(|(a, b)| 4.0 * a.x == b.x));
        assert!(a.iter().all(|m| m.y == 0.0 && m.u == 0.0));
    }

    #[test]
    fn noise_drawn_ahead_is_each_streams_draws_in_order() {
        // WORLD §4 one draw at a time: sample j of channel i is σ_i times the j-th standard
        // normal of stream i. Over several blocks, with samples every 3 steps, a channel
        // without noise, and a restart in the middle of a block.
        let sigma = [0.5, 0.0, 0.01, 0.05, 2.0, 1e-3];
        let mut sensor = SensorSpec {
            noise_std: sigma,
            sample_every: 3,
            seed: 42,
            ..SensorSpec::default()
        }
        .check()
        .unwrap();
        let truth = Measurement::new(VesselState {
            x: 1.0,
            y: -2.0,
            phi: 0.5,
            u: 3.0,
            v: -0.25,
            r: 0.0,
        });
        let samples = 3 * NOISE_BLOCK + 5;
        for restart in [false, true] {
            let mut expected = streams(42);
            let expected_samples = if restart { 7 } else { samples };
            for j in 0..expected_samples {
                let y = sensor.measure(3 * j, &truth).state.to_array();
                for (i, (y, x)) in y.iter().zip(truth.state.to_array()).enumerate() {
                    let want = if sigma[i] > 0.0 {
                        let n: f64 = StandardNormal.sample(&mut expected[i]);
                        x + sigma[i] * n
                    } else {
                        x
                    };
                    assert_eq!(y.to_bits(), want.to_bits(), "sample {j}, channel {i}");
                }
                // The held sample in between.
                assert_eq!(sensor.measure(3 * j + 1, &truth).state.to_array(), y);
                sensor.measure(3 * j + 2, &truth);
            }
            // `k = 0` starts afresh: the streams from their start.
        }
    }

    #[test]
    fn bad_data_names_every_broken_rule() {
        let v = SensorSpec {
            noise_std: [-1.0, 0.0, f64::NAN, 0.0, 0.0, 0.0],
            bias: [0.0, f64::INFINITY, 0.0, 0.0, 0.0, 0.0],
            delay: MAX_DELAY_PERIODS + 1,
            sample_every: 0,
            seed: 1,
        }
        .violations();
        let fields: Vec<&str> = v.iter().map(|v| v.field.as_str()).collect();
        assert_eq!(
            fields,
            ["noise_x", "noise_phi", "bias_y", "delay", "sample_every"]
        );
    }
}
