//! `Simulation::run` chooses its loop's instruction set at run time (AVX2 where the CPU has it,
//! x86-64's baseline otherwise); `Simulation::run_portable` is the baseline loop on any CPU.
//! Both compile the same operations in the same order, so every logged value of every step
//! must be the same to the bit: here over the paper's reference runs (both cases, both
//! schemes) and over runs that take every other path of the step (sensor and navigation
//! filter, actuator limits, rate bounds and lag, anti-windup, the benchmark sea of wind with
//! gusts and waves (`benches/common/sea4.rs`), PID, MPC). On a CPU without AVX2 both calls
//! run the baseline loop and the test still holds; the CI machine and this one have AVX2, so
//! there it compares the two instruction sets.

mod common;
#[path = "../benches/common/sea4.rs"]
mod sea4;

use common::{Rows, anti_windup_on, supply_plant};
use coxswain::actuator::ActuatorSpec;
use coxswain::control::mpc::{Mpc, MpcParams};
use coxswain::control::pid::{Pid, PidParams};
use coxswain::control::{Controller, ControllerParams};
use coxswain::log::{LogSchema, WorldColumns};
use coxswain::navigation::EkfSpec;
use coxswain::prelude::*;
use coxswain::sensor::SensorSpec;
use coxswain::sim::{SimError, Simulation, Termination};

const STEP: f64 = 0.01;

/// What one way of running a simulation produced: every row's bits and how the run ended.
type Outcome = (Vec<Vec<u64>>, Result<Termination, SimError>);

/// Runs `make()`'s simulation with `run` and with `run_portable` and asserts that every
/// logged value of every step and the ending agree to the bit. Returns the number of rows.
fn assert_same_bits<C: Controller>(
    label: &str,
    world: WorldColumns,
    make: impl Fn() -> Simulation<SinusoidalEnvironment, Circle, C>,
) -> usize {
    let outcome = |portable: bool| -> Outcome {
        let mut sim = make();
        let mut schema = LogSchema::with_world(sim.controller().channels(), true, world);
        if let Some(sea) = sim.sea() {
            schema = schema.with_sea_channels(sea.channels());
        }
        let mut rows = Rows {
            schema,
            rows: Vec::new(),
        };
        let end = if portable {
            sim.run_portable(&mut rows)
        } else {
            sim.run(&mut rows)
        };
        let bits = rows
            .rows
            .iter()
            .map(|row| row.iter().map(|v| v.to_bits()).collect())
            .collect();
        (bits, end)
    };
    let (dispatched, end_dispatched) = outcome(false);
    let (portable, end_portable) = outcome(true);
    assert_eq!(dispatched.len(), portable.len(), "{label}: row count");
    for (k, (a, b)) in dispatched.iter().zip(&portable).enumerate() {
        assert_eq!(a, b, "{label}: step {k} differs");
    }
    assert_eq!(
        format!("{end_dispatched:?}"),
        format!("{end_portable:?}"),
        "{label}: ending"
    );
    dispatched.len()
}

fn ftordcl(scheme: Scheme) -> FtOrdcl {
    FtOrdcl::from_params(FtOrdclParams::reference(scheme), STEP).unwrap()
}

fn simulation<C: Controller>(
    case: PaperCase,
    controller: C,
    duration: f64,
) -> Simulation<SinusoidalEnvironment, Circle, C> {
    Simulation::new(
        supply_plant(case),
        Circle::PAPER,
        controller,
        PAPER_INITIAL_STATE,
        SimConfig::new(duration, STEP),
    )
}

/// The saturation of `scenarios/case1-saturated.toml` with rate bounds and a lag.
fn actuator() -> ActuatorSpec {
    ActuatorSpec {
        tau_u_min: -1.5e5,
        tau_u_max: 1.5e5,
        tau_r_max: 3.0e6,
        rate_u: 2.0e5,
        rate_r: 4.0e6,
        time_constant: 0.3,
        ..ActuatorSpec::default()
    }
}

/// GNSS-grade noise (`scenarios/case1-noisy.toml`), sampled every 10 periods.
fn sensor() -> SensorSpec {
    SensorSpec {
        noise_std: [0.5, 0.5, 0.01, 0.05, 0.05, 0.001],
        sample_every: 10,
        seed: 7,
        ..SensorSpec::default()
    }
}

#[test]
fn the_reference_runs_are_the_same_on_every_instruction_set() {
    for case in [PaperCase::Case1, PaperCase::Case2] {
        for scheme in [Scheme::FtOrdcl, Scheme::FtNn] {
            let rows = assert_same_bits(
                &format!("{case:?} {scheme:?}"),
                WorldColumns::default(),
                || simulation(case, ftordcl(scheme), 300.0),
            );
            // 300 s at h = 0.01 s: steps k = 0..=30000.
            assert_eq!(rows, 30_001);
        }
    }
}

#[test]
fn the_real_world_paths_are_the_same_on_every_instruction_set() {
    let spec = actuator();
    let anti_windup = anti_windup_on(&spec);
    let world = WorldColumns {
        actuator: true,
        sensor: true,
        navigation: true,
        navigation_bias: false,
        wind: true,
        waves: true,
        path: None,
    };
    let rows = assert_same_bits("FT-ORDCL-AW, sensor, EKF, actuator, sea", world, || {
        let controller = FtOrdcl::from_params(
            FtOrdclParams {
                anti_windup,
                ..FtOrdclParams::reference(Scheme::FtOrdcl)
            },
            STEP,
        )
        .unwrap();
        let filter = EkfSpec::new(
            VesselSpec::supply(),
            sensor().noise_std,
            PAPER_INITIAL_STATE,
        );
        simulation(PaperCase::Case1, controller, 60.0)
            .with_actuator(spec.check(STEP).unwrap())
            .with_sensor(sensor().check().unwrap())
            .with_navigation(filter.check().unwrap())
            .with_sea(sea4::sea())
    });
    assert_eq!(rows, 6_001);
    let pid_world = WorldColumns {
        actuator: true,
        ..WorldColumns::default()
    };
    assert_same_bits("PID, actuator", pid_world, || {
        let pid = Pid::from_params(PidParams::default(), STEP).unwrap();
        simulation(PaperCase::Case2, pid, 60.0).with_actuator(spec.check(STEP).unwrap())
    });
    assert_same_bits("MPC", WorldColumns::default(), || {
        let mpc = MpcParams::default().build(STEP).unwrap();
        simulation::<Mpc>(PaperCase::Case1, mpc, 5.0)
    });
}
