//! The sensor model of WORLD §4 in the simulation: the controller sees only the measurement
//! (and its own errors of it), the record's errors are the true state's, the noise is seeded
//! (same seed, same run bit for bit; another seed, another run) and has the configured
//! standard deviation, and an exact sensor is no sensor at all, bit for bit.

mod common;

use common::{Rows, supply_plant};
use coxswain::control::{Channel, ControlError};
use coxswain::log::{LogSchema, WorldColumns};
use coxswain::prelude::*;
use coxswain::sensor::SensorSpec;
use coxswain::sim::{Simulation, StepObserver};

const STEP: f64 = 0.01;

/// The noise of `scenarios/case1-noisy.toml`: 0.5 m, 0.01 rad, 0.05 m/s, 0.001 rad/s.
fn gnss(seed: u64) -> SensorSpec {
    SensorSpec {
        noise_std: [0.5, 0.5, 0.01, 0.05, 0.05, 0.001],
        seed,
        ..SensorSpec::default()
    }
}

fn ftordcl() -> FtOrdcl {
    FtOrdcl::from_params(FtOrdclParams::reference(Scheme::FtOrdcl), STEP).unwrap()
}

/// The rows of a Case 1 FT-ORDCL run of `duration` with `sensor` (measured columns when given).
fn run(sensor: Option<SensorSpec>, duration: f64) -> Rows {
    let sim = Simulation::new(
        supply_plant(PaperCase::Case1),
        Circle::PAPER,
        ftordcl(),
        PAPER_INITIAL_STATE,
        SimConfig::new(duration, STEP),
    );
    let mut sim = match sensor {
        Some(s) => sim.with_sensor(s.check().unwrap()),
        None => sim,
    };
    let world = WorldColumns {
        actuator: false,
        sensor: sensor.is_some(),
        ..WorldColumns::default()
    };
    let mut rows = Rows {
        schema: LogSchema::with_world(sim.controller().channels(), true, world),
        rows: Vec::new(),
    };
    while !sim.is_finished() {
        let record = sim.step().unwrap();
        let _ = rows.observe(&record);
    }
    rows
}

fn bits(rows: &Rows) -> Vec<Vec<u64>> {
    rows.rows
        .iter()
        .map(|r| r.iter().map(|v| v.to_bits()).collect())
        .collect()
}

#[test]
fn the_same_seed_gives_the_same_run_and_another_seed_another() {
    let a = run(Some(gnss(1)), 10.0);
    assert_eq!(bits(&a), bits(&run(Some(gnss(1)), 10.0)));
    let b = run(Some(gnss(2)), 10.0);
    let x_meas = a.col("x_meas");
    let differing = a
        .rows
        .iter()
        .zip(&b.rows)
        .filter(|(a, b)| a[x_meas] != b[x_meas])
        .count();
    // Two independent Gaussian draws are equal with probability 0.
    assert_eq!(differing, a.rows.len());
    // And the controller, fed other measurements, acts otherwise.
    let tau_u = a.col("tau_u");
    assert!(
        a.rows
            .iter()
            .zip(&b.rows)
            .any(|(a, b)| a[tau_u] != b[tau_u])
    );
}

/// An exact sensor (no noise, bias or delay, a sample every period) is the truth: the run is
/// the run without a sensor, bit for bit, and the measured columns equal the true ones.
#[test]
fn an_exact_sensor_is_bit_identical_to_no_sensor() {
    let plain = run(None, 20.0);
    let exact = run(Some(SensorSpec::default()), 20.0);
    for name in plain.names() {
        let (a, b) = (plain.col(name), exact.col(name));
        assert!(
            plain
                .rows
                .iter()
                .zip(&exact.rows)
                .all(|(p, e)| p[a].to_bits() == e[b].to_bits()),
            "column {name}"
        );
    }
    for channel in coxswain::sensor::CHANNELS {
        let (truth, measured) = (exact.col(channel), exact.col(&format!("{channel}_meas")));
        assert!(exact.rows.iter().all(|r| r[truth] == r[measured]));
    }
    // The measured columns follow the true state's block.
    assert_eq!(exact.col("x_meas"), exact.col("theta_e") + 1);
}

/// Over 100,001 samples the sample standard deviation of `measured − true` is within 3 % of
/// each channel's σ, and its mean within 5 standard errors of the bias. The standard error of
/// a sample standard deviation is σ / √(2n) = 0.22 % of σ here, so 3 % is 13 standard errors
/// (a chance below 1e-30 of failing for a correct model); a wrong σ by 3 % or more fails.
#[test]
fn the_noise_has_its_configured_standard_deviation_and_the_bias_its_mean() {
    let n = 100_000;
    let bias = [1.0, -2.0, 0.03, 0.0, 0.1, -0.002];
    let spec = SensorSpec { bias, ..gnss(7) };
    // The caller drives the plant (the controller is not needed for the noise's statistics):
    // the vessel without uncertainty or disturbance, a gentle constant thrust keeping the state
    // changing (u tends to τ_u / d11 = 0.47 m/s).
    let mut sim = Simulation::new(
        supply_plant(PaperCase::None),
        Circle::PAPER,
        ftordcl(),
        PAPER_INITIAL_STATE,
        SimConfig::new(n as f64 * STEP, STEP),
    )
    .with_sensor(spec.check().unwrap());
    let mut sum = [0.0f64; 6];
    let mut sum_sq = [0.0f64; 6];
    for _ in 0..=n {
        let record = sim.step_with_input([1.0e4, 0.0]).unwrap();
        let (measured, truth) = (record.measured.unwrap().to_array(), record.state.to_array());
        for i in 0..6 {
            let e = measured[i] - truth[i] - bias[i];
            sum[i] += e;
            sum_sq[i] += e * e;
        }
    }
    let count = (n + 1) as f64;
    for i in 0..6 {
        let sigma = spec.noise_std[i];
        let mean = sum[i] / count;
        let std = ((sum_sq[i] - count * mean * mean) / (count - 1.0)).sqrt();
        assert!(
            (std / sigma - 1.0).abs() < 0.03,
            "channel {i}: sample σ {std} vs {sigma}"
        );
        assert!(
            mean.abs() < 5.0 * sigma / count.sqrt(),
            "channel {i}: mean {mean} (bias removed)"
        );
    }
}

/// A controller that keeps what it was given.
#[derive(Debug, Default)]
struct Probe {
    seen: Option<ControlInput>,
}

impl Controller for Probe {
    fn channels(&self) -> &[Channel] {
        &[]
    }

    fn estimates_unknowns(&self) -> bool {
        false
    }

    fn step(&mut self, input: &ControlInput, _: &mut [f64]) -> Result<ControlOutput, ControlError> {
        self.seen = Some(*input);
        Ok(ControlOutput {
            tau_u: 2.0e4,
            tau_r: 0.0,
            estimate: None,
        })
    }

    fn reset(&mut self) {
        self.seen = None;
    }
}

/// The controller's input is the measurement (delayed by d = 3 periods, sampled every 2, with
/// a bias and noise) and the task's errors of the measurement; the record keeps the true state
/// and the true state's errors, which the metrics score.
#[test]
fn the_controller_sees_only_the_measurement() {
    let spec = SensorSpec {
        bias: [0.5, 0.0, 0.01, 0.0, 0.0, 0.0],
        delay: 3,
        sample_every: 2,
        ..gnss(3)
    };
    let mut sim = Simulation::new(
        supply_plant(PaperCase::Case1),
        Circle::PAPER,
        Probe::default(),
        PAPER_INITIAL_STATE,
        SimConfig::new(1.0, STEP),
    )
    .with_sensor(spec.check().unwrap());
    let mut truths = Vec::new();
    let mut held = None;
    while !sim.is_finished() {
        let record = sim.step().unwrap();
        let (k, truth, measured) = (record.k, record.state, record.measured.unwrap());
        let (reference, tracking) = (record.reference, record.tracking);
        truths.push(truth);
        let seen = sim.controller().seen.unwrap();
        assert_eq!(seen.measurement.state, measured);
        // The measured heading's sin, cos agree with `sin_cos` to about an ulp (the simulator
        // rotates the true heading's by the small difference), and so do the errors.
        let task = TrackingTask::PAPER;
        let (sin_phi, cos_phi) = measured.phi.sin_cos();
        assert!((seen.measurement.sin_phi - sin_phi).abs() <= 4.5e-16);
        assert!((seen.measurement.cos_phi - cos_phi).abs() <= 4.5e-16);
        let expected = task.errors(&Measurement::new(measured), &reference);
        for (a, b) in [
            (seen.tracking.z_e, expected.z_e),
            (seen.tracking.theta_e, expected.theta_e),
            (seen.tracking.x_e, expected.x_e),
            (seen.tracking.y_e, expected.y_e),
        ] {
            assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} vs {b}");
        }
        assert_eq!(tracking, task.errors(&Measurement::new(truth), &reference));
        assert!((seen.tracking.z_e - tracking.z_e).abs() > 1e-6);
        // Sampled at even k, of x(t_{k−3}) (x(t_0) before t = 3 h), held at odd k; the noise
        // on x is within 6 σ of the delayed truth plus the bias.
        if k % 2 == 0 {
            let source = truths[k.saturating_sub(3)];
            assert!((measured.x - source.x - 0.5).abs() < 6.0 * 0.5);
            assert!((measured.phi - source.phi - 0.01).abs() < 6.0 * 0.01);
            held = Some(measured);
        } else {
            assert_eq!(Some(measured), held);
        }
    }
}

/// `measure` gives the measurement the next step's controller sees, ahead of the step, and
/// asking for it (twice, at every step) changes no number of the run: a delayed, sampled,
/// biased, noisy sensor's run with `measure` called before each step is the run without,
/// bit for bit, and each step's measured state is what `measure` returned for it.
#[test]
fn measuring_ahead_of_the_step_is_the_steps_own_measurement() {
    let spec = SensorSpec {
        delay: 3,
        sample_every: 2,
        bias: [0.2, -0.1, 0.005, 0.0, 0.01, 0.0],
        ..gnss(11)
    };
    let plain = run(Some(spec), 5.0);
    let mut sim = Simulation::new(
        supply_plant(PaperCase::Case1),
        Circle::PAPER,
        ftordcl(),
        PAPER_INITIAL_STATE,
        SimConfig::new(5.0, STEP),
    )
    .with_sensor(spec.check().unwrap());
    let world = WorldColumns {
        actuator: false,
        sensor: true,
        ..WorldColumns::default()
    };
    let mut rows = Rows {
        schema: LogSchema::with_world(sim.controller().channels(), true, world),
        rows: Vec::new(),
    };
    while !sim.is_finished() {
        let ahead = sim.measure().unwrap();
        assert_eq!(sim.measure(), Some(ahead), "asked again at k = {}", sim.k());
        let record = sim.step().unwrap();
        assert_eq!(record.measured, Some(ahead), "k = {}", record.k);
        let _ = rows.observe(&record);
    }
    assert_eq!(bits(&rows), bits(&plain));
    // Without a sensor there is nothing to measure.
    let mut bare = Simulation::new(
        supply_plant(PaperCase::Case1),
        Circle::PAPER,
        ftordcl(),
        PAPER_INITIAL_STATE,
        SimConfig::new(1.0, STEP),
    );
    assert_eq!(bare.measure(), None);
}
