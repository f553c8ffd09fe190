//! Allocation-freedom of the hot paths: after construction, a controller step and a plant RK4
//! step allocate nothing on the heap, and a whole `simulate` run allocates only once per run
//! (its diagnostics buffer), whatever its number of steps.
//!
//! This file is its own test binary, so its counting global allocator (`counting/`) affects
//! nobody else.

use std::hint::black_box;

use coxswain::PAPER_INITIAL_STATE;
use coxswain::environment::StageDisturbances;
use coxswain::prelude::*;
use coxswain::sim::Discard;

mod common;
mod counting;
#[path = "../benches/common/sea4.rs"]
mod sea4;

use counting::allocations_in;

const STEP: f64 = 0.01;

fn plant(case: PaperCase) -> Plant<SinusoidalEnvironment> {
    let vessel = Vessel::supply();
    Plant::new(vessel, SinusoidalEnvironment::paper(case, vessel.spec()))
}

fn new_controller(scheme: Scheme) -> FtOrdcl {
    FtOrdcl::from_params(FtOrdclParams::reference(scheme), STEP).expect("valid parameters")
}

/// The controller's input at `t` for the measured `state`, as the simulator builds it: the
/// measurement (with its heading's `sin_cos`), the reference sample and the task's errors.
fn control_input(t: f64, state: VesselState) -> ControlInput {
    let measurement = Measurement::new(state);
    let reference = Circle::PAPER.sample(t);
    ControlInput {
        t,
        measurement,
        reference,
        tracking: TrackingTask::PAPER.errors(&measurement, &reference),
        path: None,
    }
}

#[test]
fn the_counter_sees_allocations() {
    // Without this, a broken counter would pass every test below.
    let (n, v) = allocations_in(|| black_box(vec![1.0_f64; 64]));
    assert_eq!(v.len(), 64);
    assert!(n >= 1, "an allocation went uncounted");
    let (n, _) = allocations_in(|| {
        let mut v: Vec<f64> = Vec::with_capacity(1);
        v.extend_from_slice(&[1.0; 100]);
        black_box(v)
    });
    assert!(n >= 2, "a reallocation went uncounted ({n})");
}

/// Controller and plant stepped by hand, from the first step on: the window fills, runs full,
/// and passes a re-summation (every `RESUM_PERIOD` = 1024 pushes) within the 3,000 steps. The
/// controller's input (measurement, reference, the task's errors) is built in the measured
/// loop too; only the diagnostics buffer is made before it.
#[test]
fn controller_and_plant_steps_allocate_nothing() {
    for (case, scheme) in [
        (PaperCase::Case1, Scheme::FtOrdcl),
        (PaperCase::Case2, Scheme::FtNn),
    ] {
        let plant = plant(case);
        let mut controller = new_controller(scheme);
        let mut diagnostics = vec![0.0; controller.channels().len()];
        let mut state = PAPER_INITIAL_STATE;
        let (n, ()) = allocations_in(|| {
            for k in 0..3_000 {
                let t = k as f64 * STEP;
                let input = control_input(t, state);
                let out = controller
                    .step(&input, &mut diagnostics)
                    .expect("the run completes");
                state = plant.rk4_step(t, &state, [out.tau_u, out.tau_r], STEP);
            }
        });
        assert_eq!(n, 0, "{case:?} {scheme:?}: {n} allocations in 3,000 steps");
        assert!(state.is_finite());
        assert!(diagnostics.iter().all(|v| v.is_finite()));
    }
}

/// The simulator's own per-step path: the measurement shared by the task and the controller,
/// the stage disturbances of a run, the lumped unknowns, the RK4 step with the disturbances.
#[test]
fn simulator_step_parts_allocate_nothing() {
    let plant = plant(PaperCase::Case1);
    let mut controller = new_controller(Scheme::FtOrdcl);
    let mut diagnostics = vec![0.0; controller.channels().len()];
    let mut state = PAPER_INITIAL_STATE;
    let (n, ()) = allocations_in(|| {
        let mut stages = plant.environment.stage_disturbances(STEP);
        for k in 0..3_000 {
            let t = k as f64 * STEP;
            let input = control_input(t, state);
            let out = controller
                .step(&input, &mut diagnostics)
                .expect("the run completes");
            let disturbances = stages.at_step(&plant.environment, t);
            black_box(plant.lumped_unknowns_with_disturbance(&state, disturbances[0]));
            let tau = [out.tau_u, out.tau_r];
            state = plant.rk4_step_with_disturbances(&state, tau, STEP, &disturbances);
        }
    });
    assert_eq!(n, 0, "{n} allocations in 3,000 steps");
}

/// Whole runs: `simulate` allocates as many times for 10,000 steps as for 1,000, that is
/// nothing per step, with the `Discard` observer and with a metrics accumulator built
/// beforehand. What it does allocate is once per run: the controller's diagnostics buffer.
#[test]
fn simulate_allocates_nothing_per_step() {
    let plant = plant(PaperCase::Case1);
    let mut per_run = Vec::new();
    for steps in [1_000, 10_000] {
        let config = SimConfig::new(steps as f64 * STEP, STEP);
        let mut controller = new_controller(Scheme::FtOrdcl);
        let (n, end) = allocations_in(|| {
            simulate(
                &plant,
                &Circle::PAPER,
                &mut controller,
                PAPER_INITIAL_STATE,
                &config,
                Discard,
            )
            .map_err(|e| e.time())
        });
        assert_eq!(
            end,
            Ok(Termination::Completed {
                observed: steps + 1
            })
        );
        per_run.push(("Discard", steps, n));

        let mut controller = new_controller(Scheme::FtOrdcl);
        let mut metrics = MetricsAccumulator::new(&MetricsConfig::default(), STEP, config.steps);
        let (n, end) = allocations_in(|| {
            simulate(
                &plant,
                &Circle::PAPER,
                &mut controller,
                PAPER_INITIAL_STATE,
                &config,
                &mut metrics,
            )
            .map_err(|e| e.time())
        });
        assert_eq!(
            end,
            Ok(Termination::Completed {
                observed: steps + 1
            })
        );
        per_run.push(("metrics", steps, n));
        assert!(metrics.finish().iae_z_e > 0.0);
    }
    let (_, _, first) = per_run[0];
    for &(observer, steps, n) in &per_run {
        assert_eq!(
            n, first,
            "{observer}, {steps} steps: {n} allocations vs {first} ({per_run:?})"
        );
        // Once per run: the diagnostics buffer, nothing else.
        assert!(n <= 1, "{observer}, {steps} steps: {n} allocations per run");
    }
}

/// A controller reset and run again still allocates nothing per step (the reset itself
/// rebuilds the window, so it is left outside the measurement): a run after a reset allocates
/// what a run of a fresh controller does (the simulator's diagnostics buffer), and 3,000 steps
/// by hand after a reset allocate nothing.
#[test]
fn steps_after_a_reset_allocate_nothing() {
    let plant = plant(PaperCase::Case1);
    let mut controller = new_controller(Scheme::FtOrdcl);
    let config = SimConfig::new(20.0, STEP);
    let run = |controller: &mut FtOrdcl| {
        simulate(
            &plant,
            &Circle::PAPER,
            controller,
            PAPER_INITIAL_STATE,
            &config,
            Discard,
        )
        .map_err(|e| e.time())
    };
    let (fresh, observed) = allocations_in(|| run(&mut controller));
    assert!(observed.is_ok_and(|end| end.is_completed()));
    controller.reset();
    let (n, observed) = allocations_in(|| run(&mut controller));
    assert!(observed.is_ok_and(|end| end.is_completed()));
    assert_eq!(n, fresh, "{n} allocations after a reset, {fresh} before");
    assert!(n <= 1, "{n} allocations per run");

    controller.reset();
    let mut diagnostics = vec![0.0; controller.channels().len()];
    let mut state = PAPER_INITIAL_STATE;
    let (n, ()) = allocations_in(|| {
        for k in 0..3_000 {
            let t = k as f64 * STEP;
            let out = controller
                .step(&control_input(t, state), &mut diagnostics)
                .expect("the run completes");
            state = plant.rk4_step(t, &state, [out.tau_u, out.tau_r], STEP);
        }
    });
    assert_eq!(n, 0, "{n} allocations in 3,000 steps after a reset");
}

/// A run with the actuator chain (saturation, rate limit, lag) and the sensor model (noise on
/// every channel, a delay of 5 periods, a sample every 2) allocates nothing once built: its
/// delay line and noise streams are sized at construction, and `run` from `k = 0` to the
/// horizon allocates nothing, for 1,000 steps as for 2,500.
#[test]
fn actuators_and_sensors_allocate_nothing_per_step() {
    use coxswain::actuator::ActuatorSpec;
    use coxswain::sensor::SensorSpec;
    use coxswain::sim::Simulation;

    // Limits above FT-ORDCL's unsaturated peaks (2.8e5 N, 4.7e6 N·m), a rate limit and a lag
    // well within its dynamics. With the noise as well FT-ORDCL diverges after about 30 s
    // (docs/control.md, "Without a remedy: limits and noise"): the runs here stop at 10 and 25 s.
    let actuator = ActuatorSpec {
        tau_u_min: -4.0e5,
        tau_u_max: 4.0e5,
        tau_r_max: 1.0e7,
        rate_u: 1.0e6,
        rate_r: 2.0e7,
        time_constant: 0.1,
        initial: [0.0; 2],
    };
    let sensor = SensorSpec {
        noise_std: [0.5, 0.5, 0.01, 0.05, 0.05, 0.001],
        bias: [0.1; 6],
        delay: 5,
        sample_every: 2,
        seed: 11,
    };
    for steps in [1_000, 2_500] {
        let config = SimConfig::new(steps as f64 * STEP, STEP);
        let mut sim = Simulation::new(
            plant(PaperCase::Case1),
            Circle::PAPER,
            new_controller(Scheme::FtOrdcl),
            PAPER_INITIAL_STATE,
            config,
        )
        .with_actuator(actuator.check(STEP).expect("valid actuator"))
        .with_sensor(sensor.check().expect("valid sensor"));
        let mut metrics = MetricsAccumulator::new(&MetricsConfig::default(), STEP, config.steps);
        let (n, end) = allocations_in(|| sim.run(&mut metrics).map_err(|e| e.time()));
        assert_eq!(
            end,
            Ok(Termination::Completed {
                observed: steps + 1
            })
        );
        assert_eq!(n, 0, "{steps} steps: {n} allocations");
        assert!(metrics.finish().time_saturated_u.is_some());
    }
}

/// A run with the navigation filter (CONTROL §2: an EKF with bias states, every channel
/// measured, a sample every 10 periods) between the sensor and the controller, and the actuator
/// chain, allocates nothing once built: the filter's state and covariance are fixed arrays.
#[test]
fn the_navigation_filter_allocates_nothing_per_step() {
    use coxswain::actuator::ActuatorSpec;
    use coxswain::navigation::EkfSpec;
    use coxswain::sensor::SensorSpec;
    use coxswain::sim::Simulation;

    let actuator = ActuatorSpec {
        tau_u_min: -4.0e5,
        tau_u_max: 4.0e5,
        tau_r_max: 1.0e7,
        rate_u: 1.0e6,
        rate_r: 2.0e7,
        time_constant: 0.1,
        initial: [0.0; 2],
    };
    let noise = [0.5, 0.5, 0.01, 0.05, 0.05, 0.001];
    let sensor = SensorSpec {
        noise_std: noise,
        sample_every: 10,
        seed: 11,
        ..SensorSpec::default()
    };
    let mut filter = EkfSpec::new(VesselSpec::supply(), noise, PAPER_INITIAL_STATE);
    filter.bias = true;
    for steps in [1_000, 2_500] {
        let config = SimConfig::new(steps as f64 * STEP, STEP);
        let mut sim = Simulation::new(
            plant(PaperCase::Case1),
            Circle::PAPER,
            new_controller(Scheme::FtOrdcl),
            PAPER_INITIAL_STATE,
            config,
        )
        .with_actuator(actuator.check(STEP).expect("valid actuator"))
        .with_sensor(sensor.check().expect("valid sensor"))
        .with_navigation(filter.check().expect("valid filter"));
        let mut metrics = MetricsAccumulator::new(&MetricsConfig::default(), STEP, config.steps);
        let (n, end) = allocations_in(|| sim.run(&mut metrics).map_err(|e| e.time()));
        assert_eq!(
            end,
            Ok(Termination::Completed {
                observed: steps + 1
            })
        );
        assert_eq!(n, 0, "{steps} steps: {n} allocations");
    }
}

/// A run in a sea (wind with NORSOK gusts, 64 long-crested JONSWAP components: the stepping
/// benchmark's) allocates nothing once built: the phasors, the RAO table and the nodes are
/// sized at construction, and `run` from `k = 0` allocates nothing over its fresh start,
/// re-anchorings and heading refreshes, for 1,000 steps as for 3,000.
#[test]
fn a_sea_allocates_nothing_per_step() {
    use coxswain::sim::Simulation;

    for steps in [1_000, 3_000] {
        let config = SimConfig::new(steps as f64 * STEP, STEP);
        let mut sim = Simulation::new(
            plant(PaperCase::Case1),
            Circle::PAPER,
            new_controller(Scheme::FtOrdcl),
            PAPER_INITIAL_STATE,
            config,
        )
        .with_sea(sea4::sea());
        let mut metrics = MetricsAccumulator::new(&MetricsConfig::default(), STEP, config.steps);
        let (n, end) = allocations_in(|| sim.run(&mut metrics).map_err(|e| e.time()));
        assert_eq!(
            end,
            Ok(Termination::Completed {
                observed: steps + 1
            })
        );
        assert_eq!(n, 0, "{steps} steps: {n} allocations");
    }
}

/// A vessel with thrusters (BOATS §2, §3) allocates nothing per step with the pseudo-inverse;
/// with the QP, whose buffers (clarabel's solver among them) are made at `check`, only what
/// clarabel's solve allocates inside itself, at most one per step. CyberShip II with the
/// Otter's two propellers (a test vessel), a command that saturates them, 10 and 25 s.
#[test]
fn thrusters_allocate_nothing_per_step_beyond_the_solvers_own() {
    use coxswain::actuator::{AllocationSpec, ThrusterSet};
    use coxswain::control::{Channel, ControlError};
    use coxswain::sim::Simulation;

    struct Constant;
    impl Controller for Constant {
        fn channels(&self) -> &[Channel] {
            &[]
        }
        fn step(&mut self, _: &ControlInput, _: &mut [f64]) -> Result<ControlOutput, ControlError> {
            Ok(ControlOutput {
                tau_u: 300.0,
                tau_r: 20.0,
                estimate: None,
            })
        }
        fn reset(&mut self) {}
    }
    let propeller = common::otter_propeller;
    for allocation in [AllocationSpec::PSEUDO_INVERSE, AllocationSpec::QP] {
        for steps in [1_000, 2_500] {
            let config = SimConfig::new(steps as f64 * STEP, STEP);
            let thrusters = ThrusterSet {
                thrusters: vec![propeller("left", -0.395), propeller("right", 0.395)],
                allocation,
            }
            .check(STEP)
            .expect("valid thrusters");
            let vessel = Vessel::cybership2();
            let mut sim = Simulation::new(
                Plant::new(vessel, SinusoidalEnvironment::NONE),
                Circle::PAPER,
                Constant,
                VesselState::default(),
                config,
            )
            .with_thrusters(thrusters);
            let mut metrics =
                MetricsAccumulator::new(&MetricsConfig::default(), STEP, config.steps);
            let (n, end) = allocations_in(|| sim.run(&mut metrics).map_err(|e| e.time()));
            assert_eq!(
                end,
                Ok(Termination::Completed {
                    observed: steps + 1
                })
            );
            // The QP's own buffers are made at `check`; clarabel's solve allocates once inside
            // itself (its timers: each solve clears the last one's sub-timer maps and fills
            // them again), one solve per step, plus once at the first solve: N + 1 solves,
            // at most N + 2 allocations, whatever N.
            match allocation.kind {
                coxswain::actuator::AllocationKind::PseudoInverse => {
                    assert_eq!(n, 0, "{steps} steps: {n} allocations")
                }
                coxswain::actuator::AllocationKind::Qp => {
                    assert!(n <= steps + 2, "{steps} steps: {n} allocations")
                }
            }
            assert_eq!(metrics.finish().thrusters().count(), 2);
        }
    }
}

/// Commanded shaft speeds (`Simulation::step_with_shaft_speeds`) take the place of the
/// allocation, so not even the QP's solver runs: nothing is allocated per step, whatever the
/// number of steps. CyberShip II with the Otter's two propellers, as above, set for the QP.
#[test]
fn commanded_shaft_speeds_allocate_nothing_per_step() {
    use coxswain::actuator::{AllocationSpec, ThrusterSet};
    use coxswain::control::{Channel, ControlError};
    use coxswain::sim::Simulation;

    struct Idle;
    impl Controller for Idle {
        fn channels(&self) -> &[Channel] {
            &[]
        }
        fn step(&mut self, _: &ControlInput, _: &mut [f64]) -> Result<ControlOutput, ControlError> {
            Ok(ControlOutput {
                tau_u: 0.0,
                tau_r: 0.0,
                estimate: None,
            })
        }
        fn reset(&mut self) {}
    }
    let propeller = common::otter_propeller;
    for steps in [1_000, 2_500] {
        let config = SimConfig::new(steps as f64 * STEP, STEP);
        let thrusters = ThrusterSet {
            thrusters: vec![propeller("left", -0.395), propeller("right", 0.395)],
            allocation: AllocationSpec::QP,
        }
        .check(STEP)
        .expect("valid thrusters");
        let mut sim = Simulation::new(
            Plant::new(Vessel::cybership2(), SinusoidalEnvironment::NONE),
            Circle::PAPER,
            Idle,
            VesselState::default(),
            config,
        )
        .with_thrusters(thrusters);
        // Beyond the limits on one shaft, within them on the other.
        let n_c = [150.0, -40.0];
        // A refusal or a fault ends the loop with the index of the step it met.
        let (n, end) = allocations_in(|| {
            for _ in 0..=steps {
                if sim.step_with_shaft_speeds(&n_c).is_err() {
                    return Err(sim.k());
                }
            }
            Ok(sim.k())
        });
        assert_eq!(end, Ok(steps + 1));
        assert_eq!(n, 0, "{steps} steps: {n} allocations");
    }
}

/// A run that follows a route (BOATS §4: ALOS and its observer, stepped by the simulator)
/// with the heading autopilot (BOATS §5) allocates nothing once built, whatever its length:
/// the route is densified and stored at `check`, and a step only reads it.
#[test]
fn path_following_allocates_nothing_per_step() {
    use coxswain::control::ControllerParams;
    use coxswain::control::HeadingAutopilotParams;
    use coxswain::guidance::{LosLaw, LosSpec};
    use coxswain::sim::Simulation;

    // The Otter's inertia (vessels/otter.toml) on a diagonal hull, a square route of 50 m legs.
    let otter = common::otter_inertia();
    let route = LosSpec {
        waypoints: vec![
            [0.0, 0.0],
            [50.0, 0.0],
            [50.0, 50.0],
            [0.0, 50.0],
            [0.0, 0.0],
        ],
        densify: 2,
        law: LosLaw::Alos { gamma: 0.001 },
        delta: 10.0,
        r_switch: 5.0,
        k_f: 0.3,
    };
    let h = 0.05;
    for steps in [1_000, 2_500] {
        let config = SimConfig::new(steps as f64 * h, h);
        let vessel = VesselSpec::diagonal(&otter).check().unwrap();
        let controller = HeadingAutopilotParams::default().build(h).unwrap();
        let mut sim = Simulation::new(
            Plant::new(vessel, SinusoidalEnvironment::NONE),
            Circle::PAPER,
            controller,
            VesselState::default(),
            config,
        )
        .with_path_following(route.check().unwrap());
        // Sized for the route's switches, as the runner sizes it: the legs' times are kept
        // without allocating.
        let mut metrics = MetricsAccumulator::new(&MetricsConfig::default(), h, config.steps)
            .with_route(route.route().len());
        let (n, end) = allocations_in(|| sim.run(&mut metrics).map_err(|e| e.time()));
        assert_eq!(
            end,
            Ok(Termination::Completed {
                observed: steps + 1
            })
        );
        assert_eq!(n, 0, "{steps} steps: {n} allocations");
        // 50 s at about 1.2 m/s (100 N against d11 = 77.6) reach the first waypoints.
        assert!(metrics.finish().waypoints_reached.unwrap() >= 1.0);
        assert_eq!(
            metrics.leg_times().count() as f64,
            metrics.finish().waypoints_reached.unwrap()
        );
    }
}
