//! The configurations the world benchmarks compare (`world.rs`, criterion, and
//! `world_cost.rs`, paired runs): a Case-1 FT-ORDCL run of 20 s in the paper's ideal world, and
//! with the actuator chain and the sensor model configured.

use coxswain::PAPER_INITIAL_STATE;
use coxswain::actuator::ActuatorSpec;
use coxswain::prelude::*;
use coxswain::sensor::SensorSpec;
use coxswain::sim::Simulation;

/// The benchmarks' simulation type.
pub type Sim = Simulation<SinusoidalEnvironment, Circle, FtOrdcl>;

pub const STEP: f64 = 0.01;

pub fn simulation() -> Sim {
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
pub fn actuator() -> ActuatorSpec {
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
pub fn sensor() -> SensorSpec {
    SensorSpec {
        noise_std: [0.5, 0.5, 0.01, 0.05, 0.05, 0.001],
        bias: [0.1, -0.1, 0.001, 0.0, 0.0, 0.0],
        delay: 5,
        sample_every: 1,
        seed: 1,
    }
}

/// The ideal world with the actuator chain above.
fn with_actuator(sim: Sim) -> Sim {
    sim.with_actuator(actuator().check(STEP).expect("valid actuator"))
}

/// `sim` measuring through `spec`.
fn with_sensor(sim: Sim, spec: SensorSpec) -> Sim {
    sim.with_sensor(spec.check().expect("valid sensor"))
}

/// Both models, every stage on.
pub fn with_world() -> Sim {
    with_sensor(with_actuator(simulation()), sensor())
}

/// The ideal world in a sea (issue 21's budget: at most 1.5 × the calm step): Beaufort 5
/// wind (9.35 m/s) with NORSOK gusts on the supply vessel's geometry, and sea state 4
/// (H_s = 1.875 m, T_p = 8.8 s) JONSWAP waves of 64 long-crested components.
pub fn with_sea(sim: Sim) -> Sim {
    sim.with_sea(crate::sea4::sea())
}

/// The configurations compared, by name: the ideal world first.
pub fn configurations() -> Vec<(&'static str, Sim)> {
    vec![
        ("case1_run_20s_ideal", simulation()),
        ("case1_run_20s_sea", with_sea(simulation())),
        ("case1_run_20s_actuators_sensors", with_world()),
        (
            // A GNSS-like rate: the sensor above sampled (and its noise drawn) at 10 Hz.
            "case1_run_20s_actuators_sensors_10hz",
            with_sensor(
                with_actuator(simulation()),
                SensorSpec {
                    sample_every: 10,
                    ..sensor()
                },
            ),
        ),
        (
            // `scenarios/case1-noisy.toml`'s sensor (noise at every step, no bias, no delay):
            // the measurement, and so its trigonometry and the controller's errors, depends on
            // the step's own true state.
            "case1_run_20s_actuators_noisy_sensor",
            with_sensor(
                with_actuator(simulation()),
                SensorSpec {
                    bias: [0.0; 6],
                    delay: 0,
                    ..sensor()
                },
            ),
        ),
        ("case1_run_20s_actuators", with_actuator(simulation())),
        ("case1_run_20s_sensors", with_sensor(simulation(), sensor())),
        (
            "case1_run_20s_sensor_without_noise",
            with_sensor(
                simulation(),
                SensorSpec {
                    noise_std: [0.0; 6],
                    ..sensor()
                },
            ),
        ),
    ]
}

/// One run from the initial state (the simulation reset, so that only stepping is timed).
pub fn run(sim: &mut Sim) {
    sim.reset(PAPER_INITIAL_STATE);
    sim.run(coxswain::sim::Discard).expect("the run completes");
}
