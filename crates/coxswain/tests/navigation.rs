//! The navigation filter of CONTROL §2 in the simulation: the controller sees the estimate and
//! nothing else; without noise the estimate converges to the truth from a wrong start; on a
//! plant that is the filter's own model its innovations are consistent (the time-averaged NIS
//! within its two-sided 95 % χ² interval); on the paper's plant, whose unknown forces the
//! nominal model lacks, the bias states take them up; the same seed gives the same run, bit for
//! bit.

mod common;

use common::{Rows, supply_plant};
use coxswain::control::{Channel, ControlError};
use coxswain::log::{LogSchema, WorldColumns};
use coxswain::navigation::{DEFAULT_PROCESS_NOISE, EkfSpec, R_FLOOR_STD};
use coxswain::prelude::*;
use coxswain::sensor::SensorSpec;
use coxswain::sim::{Simulation, StepObserver};

const STEP: f64 = 0.01;

/// The noise of `scenarios/case1-noisy.toml`: 0.5 m, 0.01 rad, 0.05 m/s, 0.001 rad/s.
const GNSS: [f64; 6] = [0.5, 0.5, 0.01, 0.05, 0.05, 0.001];

fn ftordcl() -> FtOrdcl {
    FtOrdcl::from_params(FtOrdclParams::reference(Scheme::FtOrdcl), STEP).unwrap()
}

/// A sensor of noise `noise`, a sample every `every` periods, seed `seed`.
fn sensor(noise: [f64; 6], every: usize, seed: u64) -> SensorSpec {
    SensorSpec {
        noise_std: noise,
        sample_every: every,
        seed,
        ..SensorSpec::default()
    }
}

/// The rows of an FT-ORDCL run of `duration` on the supply vessel in `case` with `sensor` and
/// the filter `filter` (with the estimate and NIS columns, and the bias's with bias states).
fn run(case: PaperCase, sensor: SensorSpec, filter: EkfSpec, duration: f64) -> Rows {
    let mut sim = Simulation::new(
        supply_plant(case),
        Circle::PAPER,
        ftordcl(),
        PAPER_INITIAL_STATE,
        SimConfig::new(duration, STEP),
    )
    .with_sensor(sensor.check().unwrap())
    .with_navigation(filter.check().unwrap());
    let world = WorldColumns {
        sensor: true,
        navigation: true,
        navigation_bias: filter.bias,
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

const STATES: [&str; 6] = ["x", "y", "phi", "u", "v", "r"];

/// The estimation error `x̂ − x` of channel `i` at every row.
fn errors(rows: &Rows, i: usize) -> Vec<f64> {
    let (hat, truth) = (rows.col(&format!("{}_hat", STATES[i])), rows.col(STATES[i]));
    rows.rows.iter().map(|r| r[hat] - r[truth]).collect()
}

/// The NIS of the rows with a new sample at `t ≥ from`, and their degrees of freedom.
fn nis_after(rows: &Rows, from: f64) -> (Vec<f64>, f64) {
    let (t, nis, dof) = (rows.col("t"), rows.col("nis"), rows.col("nis_dof"));
    let samples: Vec<&Vec<f64>> = rows
        .rows
        .iter()
        .filter(|r| r[dof] > 0.0 && r[t] >= from)
        .collect();
    (
        samples.iter().map(|r| r[nis]).collect(),
        samples.first().map_or(0.0, |r| r[dof]),
    )
}

/// The `p` quantile of χ² with `k` degrees of freedom, by Wilson and Hilferty (1931):
/// `k (1 − 2/(9k) + z_p √(2/(9k)))³`, `z_p` the normal quantile; its relative error is below
/// 10⁻⁴ for `k > 100` (here `k` is in the thousands).
fn chi_square_quantile(k: f64, z_p: f64) -> f64 {
    let c = 2.0 / (9.0 * k);
    k * (1.0 - c + z_p * c.sqrt()).powi(3)
}

/// The normal quantile of 0.975 (the two-sided 95 % interval's upper end; −it the lower).
const Z_975: f64 = 1.959_963_984_540_054;

/// An exact sensor sampled at 10 Hz, a plant without SPEC §2's unknowns (the filter's own
/// model), the filter started 5 m, 5 m, 0.1 rad, 0.5 m/s, 0.2 m/s and 0.01 rad/s off the truth:
/// the estimate converges to the truth, for every channel measured and for the positions and
/// heading alone (GNSS and compass; the velocities then come from the model).
#[test]
fn without_noise_the_estimate_converges_to_the_truth() {
    let offset = [5.0, -5.0, 0.1, 0.5, -0.2, 0.01];
    for measured in [[true; 6], [true, true, true, false, false, false]] {
        let truth = PAPER_INITIAL_STATE.to_array();
        let start = VesselState::from_array(std::array::from_fn(|i| truth[i] + offset[i]));
        let mut filter = EkfSpec::new(VesselSpec::supply(), [0.0; 6], start);
        filter.measured = measured;
        // P_0 of the offset's size (one σ), as a consistent start would have it.
        for (p, o) in filter.initial_variance.iter_mut().zip(offset) {
            *p = o * o;
        }
        let rows = run(PaperCase::None, sensor([0.0; 6], 10, 1), filter, 60.0);
        for i in 0..6 {
            let e = errors(&rows, i);
            // Over the last 10 s (1000 steps, 100 samples): within the filter's own floor on
            // the measurement's σ (R_FLOOR_STD), 10³ below the offset in position, heading, u.
            let worst = e[e.len() - 1000..]
                .iter()
                .fold(0.0_f64, |m, v| m.max(v.abs()));
            assert!(
                worst <= R_FLOOR_STD[i],
                "measured {measured:?}: |{}_hat − {}| = {worst:e} over the last 10 s (offset {})",
                STATES[i],
                STATES[i],
                offset[i]
            );
        }
    }
}

/// A plant that is the filter's own model (no uncertainty, no disturbance, no current) measured
/// through GNSS-grade noise every period, a filter whose `Q` is 10⁻⁴ of the default (the plant
/// has no process noise): its innovations are consistent. For `N` samples of NIS with `m`
/// degrees of freedom each, `N · NIS̄` is χ² with `N m` degrees of freedom, so the time average
/// lies within `[χ²_{0.025}(N m), χ²_{0.975}(N m)] / N` with probability 0.95 (Bar-Shalom, Li
/// and Kirubarajan 2001, §5.4.2). After a 20 s transient (the estimate starts at the true
/// initial state, P_0 the default), for every channel measured and for GNSS alone.
#[test]
fn the_nis_is_within_its_chi_square_bounds_on_a_matching_plant() {
    for measured in [[true; 6], [true, true, false, false, false, false]] {
        let mut filter = EkfSpec::new(VesselSpec::supply(), GNSS, PAPER_INITIAL_STATE);
        filter.measured = measured;
        filter.process_noise = DEFAULT_PROCESS_NOISE.map(|q| q * 1e-4);
        let rows = run(PaperCase::None, sensor(GNSS, 1, 7), filter, 120.0);
        let (nis, m) = nis_after(&rows, 20.0);
        let n = nis.len() as f64;
        let k = n * m;
        let mean = nis.iter().sum::<f64>() / n;
        let (low, high) = (
            chi_square_quantile(k, -Z_975) / n,
            chi_square_quantile(k, Z_975) / n,
        );
        assert_eq!(m, measured.iter().filter(|m| **m).count() as f64);
        assert!(
            low <= mean && mean <= high,
            "measured {measured:?}: mean NIS {mean} over {n} samples outside [{low}, {high}]"
        );
    }
}

/// On the paper's Case 1 at 10 Hz (`scenarios/case1-noisy-10hz-ekf.toml`) the nominal model
/// lacks SPEC §2's `f(ν)` and `τ_e(t)`, about 0.7 m/s² of surge acceleration: without bias
/// states the surge estimate is biased and the NIS is above its `m`; with them the bias forces
/// take up the unknown forces: the mean surge error shrinks and the NIS comes nearer to `m`.
#[test]
fn bias_states_take_up_the_unknown_forces_of_the_papers_case() {
    let measure = |bias: bool| {
        let mut filter = EkfSpec::new(VesselSpec::supply(), GNSS, PAPER_INITIAL_STATE);
        filter.bias = bias;
        let rows = run(PaperCase::Case1, sensor(GNSS, 10, 1), filter, 150.0);
        let (nis, m) = nis_after(&rows, 50.0);
        let mean_nis = nis.iter().sum::<f64>() / nis.len() as f64;
        let t = rows.col("t");
        let e = errors(&rows, 3);
        let late: Vec<f64> = rows
            .rows
            .iter()
            .zip(&e)
            .filter(|(r, _)| r[t] >= 50.0)
            .map(|(_, e)| *e)
            .collect();
        let mean_u_error = late.iter().sum::<f64>() / late.len() as f64;
        (mean_nis, m, mean_u_error)
    };
    let (nis_without, m, u_without) = measure(false);
    let (nis_with, _, u_with) = measure(true);
    assert!(
        nis_without > m,
        "without bias states the NIS {nis_without} is not above m = {m}"
    );
    assert!(
        (nis_with - m).abs() < (nis_without - m).abs(),
        "NIS with bias {nis_with}, without {nis_without}, m = {m}"
    );
    assert!(
        u_with.abs() <= 0.25 * u_without.abs(),
        "mean surge error with bias {u_with}, without {u_without}"
    );
}

/// The same seed gives the same run, bit for bit; another seed another estimate.
#[test]
fn the_same_seed_gives_the_same_estimate() {
    let filter = EkfSpec {
        bias: true,
        ..EkfSpec::new(VesselSpec::supply(), GNSS, PAPER_INITIAL_STATE)
    };
    let bits = |rows: &Rows| -> Vec<Vec<u64>> {
        rows.rows
            .iter()
            .map(|r| r.iter().map(|v| v.to_bits()).collect())
            .collect()
    };
    let a = run(PaperCase::Case1, sensor(GNSS, 10, 3), filter, 10.0);
    assert_eq!(
        bits(&a),
        bits(&run(PaperCase::Case1, sensor(GNSS, 10, 3), filter, 10.0))
    );
    let b = run(PaperCase::Case1, sensor(GNSS, 10, 4), filter, 10.0);
    let x_hat = a.col("x_hat");
    assert!(
        a.rows
            .iter()
            .zip(&b.rows)
            .all(|(a, b)| a[x_hat] != b[x_hat])
    );
}

/// A controller that keeps what it was given.
struct Probe {
    seen: Vec<ControlInput>,
}

impl Controller for Probe {
    fn channels(&self) -> &[Channel] {
        &[]
    }

    fn estimates_unknowns(&self) -> bool {
        false
    }

    fn step(&mut self, input: &ControlInput, _: &mut [f64]) -> Result<ControlOutput, ControlError> {
        self.seen.push(*input);
        Ok(ControlOutput {
            tau_u: 2.0e4,
            tau_r: 1.0e5,
            estimate: None,
        })
    }

    fn reset(&mut self) {
        self.seen.clear();
    }
}

/// The controller sees the filter's estimate (with its heading's trigonometry) and the tracking
/// errors of it, never the measurement; the record keeps the truth and its errors. The
/// estimate moves between samples (the prediction), while the held measurement does not.
#[test]
fn the_controller_sees_the_estimate_and_never_the_measurement() {
    let mut sim = Simulation::new(
        supply_plant(PaperCase::Case1),
        Circle::PAPER,
        Probe { seen: Vec::new() },
        PAPER_INITIAL_STATE,
        SimConfig::new(1.0, STEP),
    )
    .with_sensor(sensor(GNSS, 10, 5).check().unwrap())
    .with_navigation(
        EkfSpec::new(VesselSpec::supply(), GNSS, PAPER_INITIAL_STATE)
            .check()
            .unwrap(),
    );
    let mut records = Vec::new();
    while !sim.is_finished() {
        let r = sim.step().unwrap();
        records.push((
            r.state,
            r.tracking,
            r.measured.unwrap(),
            r.navigation.unwrap(),
        ));
    }
    let seen = &sim.controller().seen;
    assert_eq!(seen.len(), records.len());
    for (k, (input, (truth, tracking, measured, nav))) in seen.iter().zip(&records).enumerate() {
        assert_eq!(input.measurement, Measurement::new(nav.estimate), "k = {k}");
        assert_ne!(input.measurement.state, *measured, "k = {k}");
        assert_ne!(input.measurement.state, *truth, "k = {k}");
        let want = sim
            .config()
            .task
            .errors(&input.measurement, &input.reference);
        assert_eq!(input.tracking, want, "k = {k}");
        assert_eq!(
            *tracking,
            sim.config()
                .task
                .errors(&Measurement::new(*truth), &input.reference)
        );
        // A new sample every 10 steps: NIS degrees of freedom 6 there, 0 between.
        assert_eq!(nav.nis_dof, if k % 10 == 0 { 6 } else { 0 }, "k = {k}");
        if k % 10 != 0 {
            assert_ne!(nav.estimate, records[k - 1].3.estimate, "k = {k}");
            assert_eq!(*measured, records[k - 1].2, "k = {k}");
        }
    }
}
