//! The actuator chain of WORLD §3 in the simulation: the applied input never leaves its
//! limits, the rate limit holds per period, a lag is integrated with the plant (every RK4 stage
//! sees its own applied input, which is a continuous function of time), and a chain with every
//! stage off is no chain at all, bit for bit.

mod common;

use common::{Rows, supply_plant};
use coxswain::actuator::{Actuator, ActuatorSpec};
use coxswain::integrate::rk4;
use coxswain::log::{LogSchema, WorldColumns};
use coxswain::prelude::*;
use coxswain::sim::{Simulation, StepObserver};
use proptest::prelude::*;

const STEP: f64 = 0.01;

/// The saturation of `scenarios/case1-saturated.toml`: ±1.5e5 N, ±3e6 N·m.
fn saturated() -> ActuatorSpec {
    ActuatorSpec {
        tau_u_min: -1.5e5,
        tau_u_max: 1.5e5,
        tau_r_max: 3.0e6,
        ..ActuatorSpec::default()
    }
}

fn ftordcl() -> FtOrdcl {
    FtOrdcl::from_params(FtOrdclParams::reference(Scheme::FtOrdcl), STEP).unwrap()
}

fn simulation(
    actuator: Option<ActuatorSpec>,
    duration: f64,
) -> Simulation<SinusoidalEnvironment, Circle, FtOrdcl> {
    let sim = Simulation::new(
        supply_plant(PaperCase::Case1),
        Circle::PAPER,
        ftordcl(),
        PAPER_INITIAL_STATE,
        SimConfig::new(duration, STEP),
    );
    match actuator {
        Some(a) => sim.with_actuator(a.check(STEP).unwrap()),
        None => sim,
    }
}

/// A bang-bang command far beyond the limits, switching sign every `period` steps.
fn bang_bang(k: usize, period: usize) -> [f64; 2] {
    let sign = if (k / period).is_multiple_of(2) {
        1.0
    } else {
        -1.0
    };
    [sign * 1.0e6, -sign * 2.0e7]
}

fn within(value: f64, (lo, hi): (f64, f64)) -> bool {
    value >= lo && value <= hi
}

/// FT-ORDCL's own commands on Case 1 pass 1.5e5 N (its unsaturated peak is 2.8e5 N): the
/// saturation clips them, and the applied input, logged at every step, stays within the limits
/// with and without a rate limit and a lag.
#[test]
fn the_applied_input_never_leaves_its_limits_in_a_closed_loop() {
    for spec in [
        saturated(),
        ActuatorSpec {
            rate_u: 5.0e4,
            rate_r: 1.0e6,
            time_constant: 0.5,
            ..saturated()
        },
    ] {
        let mut sim = simulation(Some(spec), 20.0);
        let limits = sim.actuator().unwrap().limits();
        let mut clipped = 0;
        while !sim.is_finished() {
            let Ok(record) = sim.step() else { break };
            let a = record.actuator.expect("an actuator is configured");
            for (value, limit) in a.applied.into_iter().zip(limits) {
                assert!(within(value, limit), "k = {}: {a:?}", record.k);
            }
            clipped += usize::from(a.saturated[0]);
        }
        assert!(sim.k() > 1000, "{spec:?}: stopped at k = {}", sim.k());
        assert!(clipped > 0, "{spec:?}: the command never reached the limit");
    }
}

/// The caller's commands switch between far beyond one limit and far beyond the other: the
/// rate limit moves the target by at most ρ h per period, and the applied input and every RK4
/// stage's input stay within the limits.
#[test]
fn the_rate_limit_holds_per_period() {
    let spec = ActuatorSpec {
        rate_u: 2.0e5,
        rate_r: 4.0e6,
        ..saturated()
    };
    let mut sim = simulation(Some(spec), 10.0);
    let mut previous = spec.initial;
    for k in 0..900 {
        let record = sim.step_with_input(bang_bang(k, 150)).unwrap();
        let applied = record.actuator.unwrap().applied;
        // ρ h = 2000 N and 40000 N·m; the sums are exact in binary to far below these.
        assert!((applied[0] - previous[0]).abs() <= 2.0e5 * STEP * (1.0 + 1e-12));
        assert!((applied[1] - previous[1]).abs() <= 4.0e6 * STEP * (1.0 + 1e-12));
        previous = applied;
    }
    // 75 periods of ρ h reach a limit from 0, 150 the other limit from one: the last half
    // period (k = 750..899) ends exactly on the limits (the last change is within ρ h).
    assert_eq!(previous, [-1.5e5, 3.0e6]);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    /// Any limits, rates and lag (T_a ≥ h, the checked rule), any commands: every stage input
    /// of every RK4 step and every applied input lies within the saturation limits.
    #[test]
    fn stage_inputs_stay_within_any_limits(
        lo in -1.0e6..=0.0f64,
        hi in 1.0..1.0e6f64,
        r_max in 1.0..1.0e7f64,
        rate in prop_oneof![Just(f64::INFINITY), 1.0..1.0e7f64],
        lag_over_h in prop_oneof![Just(0.0), 1.0..100.0f64],
        commands in proptest::collection::vec((-1.0e7..1.0e7f64, -1.0e8..1.0e8f64), 1..200),
    ) {
        let spec = ActuatorSpec {
            tau_u_min: lo,
            tau_u_max: hi,
            tau_r_max: r_max,
            rate_u: rate,
            rate_r: rate,
            time_constant: lag_over_h * STEP,
            initial: [0.0, 0.0],
        };
        let mut a: Actuator = spec.check(STEP).unwrap();
        let limits = a.limits();
        for (u, r) in commands {
            let command = a.command([u, r], STEP);
            let inside = |values: [f64; 2]| values.into_iter().zip(limits).all(|(v, l)| within(v, l));
            prop_assert!(inside(command.target));
            if a.has_lag() {
                for stage in a.lag_step(command.target, STEP) {
                    prop_assert!(inside(stage), "{stage:?} {limits:?}");
                }
                prop_assert!(inside(a.applied()));
            }
        }
    }
}

/// The lag's input to the plant, sampled at every RK4 stage time (`t_k`, `t_k + h/2` twice,
/// `t_k + h`) and at every step's end, is a continuous function of time under a bang-bang
/// command: between samples `Δt` apart it changes by at most `L Δt + ε`, with `L` the largest
/// slope `|τ_k − τ_applied| / T_a ≤ (τ_max − τ_min) / T_a` and `ε = (h / T_a)² (τ_max − τ_min)`
/// the RK4 stages' own discrepancy at equal times (stage 3 against stage 2 is
/// `−(h / 2T_a)² (τ_k − τ_applied)`, stage 4 against the step's end is of the same order).
/// The command jumps by the whole range `τ_max − τ_min` from one period to the next.
#[test]
fn with_a_lag_the_applied_input_is_continuous_at_the_rk4_stages() {
    let t_a = 0.2;
    let mut a = ActuatorSpec {
        time_constant: t_a,
        ..saturated()
    }
    .check(STEP)
    .unwrap();
    let ranges = [3.0e5, 6.0e6];
    let mut samples: Vec<(f64, [f64; 2])> = vec![(0.0, a.applied())];
    for k in 0..2_000 {
        let t = k as f64 * STEP;
        let target = a.command(bang_bang(k, 30), STEP).target;
        let stages = a.lag_step(target, STEP);
        for (stage, offset) in [0.0, 0.5, 0.5, 1.0].into_iter().enumerate() {
            samples.push((t + offset * STEP, stages[stage]));
        }
        samples.push((t + STEP, a.applied()));
    }
    let mut largest_jump = [0.0f64; 2];
    for pair in samples.windows(2) {
        let ((t0, a0), (t1, a1)) = (pair[0], pair[1]);
        let dt = (t1 - t0).abs();
        for i in 0..2 {
            let slope = ranges[i] / t_a;
            let epsilon = (STEP / t_a).powi(2) * ranges[i];
            let jump = (a1[i] - a0[i]).abs();
            assert!(
                jump <= slope * dt + epsilon,
                "input {i} jumps by {jump} over {dt} s (t = {t0})"
            );
            largest_jump[i] = largest_jump[i].max(jump);
        }
    }
    // The bound is tight enough to mean something: it is far below the command's jumps.
    for i in 0..2 {
        assert!(largest_jump[i] < 0.1 * ranges[i], "{largest_jump:?}");
    }
}

/// The simulation integrates the lag with the plant: each step is RK4 of the eight states
/// (vessel and lag) together, computed here independently with the plain `rk4` of
/// `Plant::derivative` (one `τ_e` per stage), to rounding — and it is not RK4 with the applied
/// input held at its value at `t_k`, which differs from it by far more than rounding.
#[test]
fn the_lag_is_integrated_with_the_plant() {
    let t_a = 0.3;
    let spec = ActuatorSpec {
        time_constant: t_a,
        ..saturated()
    };
    let plant = supply_plant(PaperCase::Case2);
    let mut sim = Simulation::new(
        plant,
        Circle::PAPER,
        ftordcl(),
        PAPER_INITIAL_STATE,
        SimConfig::new(20.0, STEP),
    )
    .with_actuator(spec.check(STEP).unwrap());
    let mut reference = spec.check(STEP).unwrap();
    let mut largest_hold_difference = 0.0f64;
    for k in 0..1_500 {
        let record = sim.step_with_input(bang_bang(k, 40)).unwrap();
        let (t, s0) = (record.t, record.state);
        let applied = record.actuator.unwrap().applied;
        let target = reference.command(bang_bang(k, 40), STEP).target;
        let y0 = [s0.x, s0.y, s0.phi, s0.u, s0.v, s0.r, applied[0], applied[1]];
        let y = rk4(
            |t, y| {
                let s = VesselState::from_array([y[0], y[1], y[2], y[3], y[4], y[5]]);
                let d = plant.derivative(t, &s, [y[6], y[7]]);
                let lag = [(target[0] - y[6]) / t_a, (target[1] - y[7]) / t_a];
                [d[0], d[1], d[2], d[3], d[4], d[5], lag[0], lag[1]]
            },
            t,
            y0,
            STEP,
        );
        let next = sim.state().to_array();
        for i in 0..6 {
            assert!(
                (next[i] - y[i]).abs() <= 1e-13 * y[i].abs().max(1e-3),
                "k = {k}, state {i}: {} vs {}",
                next[i],
                y[i]
            );
        }
        let next_applied = sim.actuator().unwrap().applied();
        for i in 0..2 {
            assert!((next_applied[i] - y[6 + i]).abs() <= 1e-9 * y[6 + i].abs().max(1.0));
        }
        let held = plant.rk4_step(t, &s0, applied, STEP).to_array();
        largest_hold_difference = largest_hold_difference.max((held[3] - y[3]).abs());
    }
    // A held input changes u by ~ h² Δτ / (2 m11) ≈ 1e-4 · 3e5 / 2.4e5 ~ 1e-4 m/s per step
    // where the lag moves: far above the 1e-13 relative agreement above.
    assert!(
        largest_hold_difference > 1e-7,
        "{largest_hold_difference:e}"
    );
}

/// A chain with every stage off applies the command unchanged: the run is the run without an
/// actuator, bit for bit, in every common column; the applied columns equal the command's.
#[test]
fn every_stage_off_is_bit_identical_to_no_actuator() {
    let run = |actuator: Option<ActuatorSpec>| {
        let mut sim = simulation(actuator, 20.0);
        let world = WorldColumns {
            actuator: actuator.is_some(),
            sensor: false,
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
    };
    let plain = run(None);
    let off = run(Some(ActuatorSpec::default()));
    assert_eq!(plain.rows.len(), 2001);
    for name in plain.names() {
        let (a, b) = (plain.col(name), off.col(name));
        for (p, o) in plain.rows.iter().zip(&off.rows) {
            assert_eq!(p[a].to_bits(), o[b].to_bits(), "column {name}");
        }
    }
    for (input, applied) in [("tau_u", "tau_u_applied"), ("tau_r", "tau_r_applied")] {
        let (a, b) = (off.col(input), off.col(applied));
        assert!(off.rows.iter().all(|r| r[a].to_bits() == r[b].to_bits()));
        // The applied columns come right after the command's.
        assert_eq!(
            b,
            off.col("tau_r") + 1 + usize::from(applied == "tau_r_applied")
        );
    }
}

/// `time_saturated_*`: h for every period `k < N` whose command was clipped; absent (`None`)
/// without an actuator.
#[test]
fn time_saturated_counts_the_clipped_periods() {
    let steps = 400;
    let config = SimConfig::new(steps as f64 * STEP, STEP);
    let mut metrics = MetricsAccumulator::new(&MetricsConfig::default(), STEP, config.steps);
    let mut sim = simulation(Some(saturated()), config.horizon());
    let mut clipped = [0usize; 2];
    for k in 0..=steps {
        // Beyond the surge limit for the first 100 periods, within it after; the yaw command
        // beyond its limit on every third period.
        let u = if k < 100 { 2.0e5 } else { 1.0e5 };
        let r = if k % 3 == 0 { -3.5e6 } else { 1.0e6 };
        let record = sim.step_with_input([u, r]).unwrap();
        metrics.add(&record);
        if k < steps {
            clipped[0] += usize::from(k < 100);
            clipped[1] += usize::from(k % 3 == 0);
        }
    }
    let m = metrics.finish();
    assert_eq!(clipped, [100, 134]);
    assert_eq!(m.time_saturated_u, Some(clipped[0] as f64 * STEP));
    assert_eq!(m.time_saturated_r, Some(clipped[1] as f64 * STEP));
    assert!(m.world().any(|d| d.key == "time_saturated_u"));
    let mut plain = MetricsAccumulator::new(&MetricsConfig::default(), STEP, config.steps);
    let mut sim = simulation(None, config.horizon());
    let record = sim.step_with_input([2.0e5, 0.0]).unwrap();
    plain.add(&record);
    let m = plain.finish();
    assert_eq!(m.time_saturated_u, None);
    assert_eq!(m.world().count(), 0);
    assert_eq!(m.reported().count(), coxswain::metrics::METRICS.len());
}
