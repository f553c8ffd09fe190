//! Criterion benchmarks of the world models' cost (WORLD §3, §4): Case-1 FT-ORDCL runs of
//! 20 s (2,001 steps) in the paper's ideal world, and with the actuator chain (saturation,
//! rate limit, lag) and the sensor model (noise on every channel, a delay, sample-and-hold)
//! configured. The budget: at most 15 % more per step. Instruction counts (callgrind,
//! release build, the marginal cost of 1,000 more steps): 5,426 per step in the ideal world,
//! 6,166 with this configuration (+13.6 %), of which the sensor's six draws and the controller's
//! own tracking errors of the measurement are the most. Wall time on the quiet machine: +24 %
//! with both models, the actuators alone within the noise, the sensor without noise +8 %
//! (docs/world.md).
//!
//! `cargo bench -p coxswain --bench world` (add `-- --quick` for a short run). Each run
//! starts from `Simulation::reset`, so the iterations time stepping only.

// `criterion_group!` generates an undocumented public function.
#![allow(missing_docs)]

use std::time::Duration;

use coxswain::PAPER_INITIAL_STATE;
use coxswain::actuator::ActuatorSpec;
use coxswain::prelude::*;
use coxswain::sensor::SensorSpec;
use coxswain::sim::{Discard, Simulation};
use criterion::{Criterion, criterion_group, criterion_main};

const STEP: f64 = 0.01;

fn simulation() -> Simulation<SinusoidalEnvironment, Circle, FtOrdcl> {
    let vessel = Vessel::supply();
    let plant = Plant::new(
        vessel,
        SinusoidalEnvironment::paper(PaperCase::Case1, vessel.spec()),
    );
    let controller = FtOrdcl::from_params(FtOrdclParams::reference(Scheme::FtOrdcl), STEP)
        .expect("valid parameters");
    Simulation::new(
        plant,
        Circle::PAPER,
        controller,
        PAPER_INITIAL_STATE,
        SimConfig::new(20.0, STEP),
    )
}

/// Every actuator stage on: limits above FT-ORDCL's peaks (its run completes; the cost of a
/// stage does not depend on whether it clips), a rate limit, a lag of 0.1 s.
fn actuator() -> ActuatorSpec {
    ActuatorSpec {
        tau_u_min: -4.0e5,
        tau_u_max: 4.0e5,
        tau_r_max: 1.0e7,
        rate_u: 1.0e6,
        rate_r: 2.0e7,
        time_constant: 0.1,
        initial: [0.0; 2],
    }
}

/// The noise of `scenarios/case1-noisy.toml` drawn at every step (six draws per step, the
/// costliest sampling), a bias and a delay of 5 steps.
fn sensor() -> SensorSpec {
    SensorSpec {
        noise_std: [0.5, 0.5, 0.01, 0.05, 0.05, 0.001],
        bias: [0.1, -0.1, 0.001, 0.0, 0.0, 0.0],
        delay: 5,
        sample_every: 1,
        seed: 1,
    }
}

/// Both models, every stage on.
fn with_world() -> Simulation<SinusoidalEnvironment, Circle, FtOrdcl> {
    simulation()
        .with_actuator(actuator().check(STEP).expect("valid actuator"))
        .with_sensor(sensor().check().expect("valid sensor"))
}

fn world_runs(c: &mut Criterion) {
    let mut group = c.benchmark_group("world");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(500));
    for (name, mut sim) in [
        ("case1_run_20s_ideal", simulation()),
        ("case1_run_20s_actuators_sensors", with_world()),
        (
            "case1_run_20s_actuators",
            simulation().with_actuator(actuator().check(STEP).expect("valid actuator")),
        ),
        (
            "case1_run_20s_sensors",
            simulation().with_sensor(sensor().check().expect("valid sensor")),
        ),
        (
            "case1_run_20s_sensor_without_noise",
            simulation().with_sensor(
                SensorSpec {
                    noise_std: [0.0; 6],
                    ..sensor()
                }
                .check()
                .expect("valid sensor"),
            ),
        ),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                sim.reset(PAPER_INITIAL_STATE);
                sim.run(Discard).expect("the run completes")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, world_runs);
criterion_main!(benches);
