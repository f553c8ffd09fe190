//! The PID baseline: tracking of the paper's cases with the defaults, the control law against
//! the formula, anti-windup, parameter checks, allocation-freedom and reset.
//!
//! This file is its own test binary, so its counting global allocator (`counting/`) affects
//! nobody else.

use std::hint::black_box;
use std::ops::ControlFlow;

use coxswain::control::pid::{CHANNELS, Pid, PidParams};
use coxswain::control::{ControlError, InvalidParams};
use coxswain::guidance::{GuidanceError, VirtualControlGains};
use coxswain::params::{Field, Parameters};
use coxswain::prelude::*;
use coxswain::sim::Discard;

mod counting;

use counting::allocations_in;

// ---------------------------------------------------------------------------------------------
// Helpers.

const STEP: f64 = 0.01;

fn plant(case: PaperCase) -> Plant<SinusoidalEnvironment> {
    let vessel = Vessel::supply();
    Plant::new(vessel, SinusoidalEnvironment::paper(case, vessel.spec()))
}

fn default_pid() -> Pid {
    Pid::from_params(PidParams::default(), STEP).expect("the defaults are valid")
}

/// The channel index of `name`.
fn channel(name: &str) -> usize {
    CHANNELS
        .iter()
        .position(|c| c.name == name)
        .unwrap_or_else(|| panic!("no channel {name}"))
}

/// A run of the defaults over `duration` seconds of `case`, its metrics and its termination.
fn run_case(case: PaperCase, duration: f64) -> (Result<Termination, SimError>, Metrics) {
    let config = SimConfig::new(duration, STEP);
    let mut controller = default_pid();
    let mut metrics = MetricsAccumulator::new(&MetricsConfig::default(), STEP, config.steps);
    let end = simulate(
        &plant(case),
        &Circle::PAPER,
        &mut controller,
        PAPER_INITIAL_STATE,
        &config,
        &mut metrics,
    );
    (end, metrics.finish())
}

/// Every step's inputs and diagnostics, as bits.
#[derive(Default)]
struct Recorder {
    rows: Vec<Vec<u64>>,
}

impl StepObserver for Recorder {
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        let mut row = vec![record.output.tau_u.to_bits(), record.output.tau_r.to_bits()];
        row.extend(record.diagnostics.iter().map(|v| v.to_bits()));
        self.rows.push(row);
        ControlFlow::Continue(())
    }
}

fn record_run(controller: &mut Pid, case: PaperCase, steps: usize) -> Vec<Vec<u64>> {
    let config = SimConfig::new(steps as f64 * STEP, STEP);
    let mut recorder = Recorder::default();
    let end = simulate(
        &plant(case),
        &Circle::PAPER,
        controller,
        PAPER_INITIAL_STATE,
        &config,
        &mut recorder,
    )
    .expect("the run completes");
    assert!(end.is_completed());
    assert_eq!(recorder.rows.len(), steps + 1);
    recorder.rows
}

/// The input of one step for a vessel in `state` and a reference at `reference`.
fn input_at(t: f64, state: VesselState, reference: ReferenceSample) -> ControlInput {
    let measurement = Measurement::new(state);
    ControlInput {
        t,
        measurement,
        reference,
        tracking: TrackingTask::PAPER.errors(&measurement, &reference),
        path: None,
    }
}

// ---------------------------------------------------------------------------------------------
// Tracking.

/// Case 1 with the defaults (measured: steady max |z_e| 6.14e-2 m, |θ_e| 1.52e-3 rad, settling
/// 14.97 s and 19.31 s, max |τ_u| 3.38e5 N, |τ_r| 1.29e7 N·m): each bound is about twice the
/// measured value.
#[test]
fn case1_with_the_defaults_completes_and_tracks() {
    let (end, m) = run_case(PaperCase::Case1, 300.0);
    assert_eq!(end, Ok(Termination::Completed { observed: 30_001 }));
    let ss_z = m.ss_max_abs_z_e.expect("a steady window");
    let ss_theta = m.ss_max_abs_theta_e.expect("a steady window");
    assert!(ss_z < 0.125, "steady max |z_e| = {ss_z} m");
    assert!(ss_theta < 3e-3, "steady max |θ_e| = {ss_theta} rad");
    let settle_z = m.settling_time_z_e.expect("z_e settles within 0.1 m");
    let settle_theta = m
        .settling_time_theta_e
        .expect("θ_e settles within 0.01 rad");
    assert!(settle_z < 30.0, "z_e settles at {settle_z} s");
    assert!(settle_theta < 40.0, "θ_e settles at {settle_theta} s");
    assert!(m.iae_z_e < 64.0, "IAE of z_e = {}", m.iae_z_e);
    // Inputs of the order of FT-ORDCL's (2.8e5 N, 4.7e6 N·m).
    assert!(m.max_abs_tau_u < 7e5, "max |τ_u| = {}", m.max_abs_tau_u);
    assert!(m.max_abs_tau_r < 2.6e7, "max |τ_r| = {}", m.max_abs_tau_r);
    // A PID gives no estimate of the unknowns, so nothing is scored against D.
    assert_eq!(m.rms_D_u_error, None);
    assert_eq!(m.rms_D_r_error, None);
}

/// Case 2 (10 % more uncertainty, 20 % more disturbance) with the same gains (measured: steady
/// max |z_e| 7.37e-2 m, settling 15.05 s).
#[test]
fn case2_with_the_defaults_completes_and_tracks() {
    let (end, m) = run_case(PaperCase::Case2, 300.0);
    assert!(end.expect("the run completes").is_completed());
    let ss_z = m.ss_max_abs_z_e.expect("a steady window");
    assert!(ss_z < 0.15, "steady max |z_e| = {ss_z} m");
    assert!(m.settling_time_z_e.expect("z_e settles") < 30.0);
    assert!(m.settling_time_theta_e.expect("θ_e settles") < 40.0);
}

// ---------------------------------------------------------------------------------------------
// The control law.

/// Recomputes every step of a Case 1 run by hand from what the simulator records (the measured
/// state, the task's errors): the virtual controls (13), (28), a filter and two integrators of
/// the test's own, and the law; the controller's inputs and diagnostics must match.
struct HandLaw {
    p: PidParams,
    /// Filter states `(a_u, a_r)`, set at the first step.
    filters: Option<(f64, f64)>,
    int_u: f64,
    int_r: f64,
    steps: usize,
    clamped: [bool; 2],
}

impl StepObserver for HandLaw {
    fn observe(&mut self, rec: &StepRecord<'_>) -> ControlFlow<()> {
        let p = &self.p;
        let s = &rec.state;
        let (alpha_u, alpha_r) = p
            .guidance
            .evaluate(rec.t, s, &rec.tracking)
            .expect("no singularity");
        let (a_u, a_r) = *self.filters.get_or_insert((alpha_u, alpha_r));
        let (alpha_u_dot, alpha_r_dot) = ((alpha_u - a_u) / p.t_f, (alpha_r - a_r) / p.t_f);
        let (u_e, r_e) = (s.u - alpha_u, s.r - alpha_r);
        let tau_u = p.m11 * alpha_u_dot - p.k_pu * u_e - p.k_iu * self.int_u;
        let tau_r = p.m33 * alpha_r_dot - p.k_pr * r_e - p.k_ir * self.int_r;
        if rec.k == 0 {
            // First step: α̇ = 0 and zero integrators leave the proportional terms alone.
            assert_eq!(rec.output.tau_u, -p.k_pu * u_e);
            assert_eq!(rec.output.tau_r, -p.k_pr * r_e);
        }
        let close = |got: f64, want: f64, scale: f64, what: &str| {
            assert!(
                (got - want).abs() <= 1e-12 * scale,
                "k = {}: {what} = {got}, by hand {want}",
                rec.k
            );
        };
        let scale_u =
            (p.m11 * alpha_u_dot).abs() + (p.k_pu * u_e).abs() + (p.k_iu * self.int_u).abs();
        let scale_r =
            (p.m33 * alpha_r_dot).abs() + (p.k_pr * r_e).abs() + (p.k_ir * self.int_r).abs();
        close(rec.output.tau_u, tau_u, scale_u.max(1.0), "tau_u");
        close(rec.output.tau_r, tau_r, scale_r.max(1.0), "tau_r");
        assert_eq!(rec.output.estimate, None);
        let d = rec.diagnostics;
        close(
            d[channel("alpha_u")],
            alpha_u,
            alpha_u.abs().max(1.0),
            "alpha_u",
        );
        close(
            d[channel("alpha_r")],
            alpha_r,
            alpha_r.abs().max(1.0),
            "alpha_r",
        );
        close(d[channel("u_e")], u_e, u_e.abs().max(1.0), "u_e");
        close(d[channel("r_e")], r_e, r_e.abs().max(1.0), "r_e");
        close(d[channel("int_u_e")], self.int_u, 1.0, "int_u_e");
        close(d[channel("int_r_e")], self.int_r, 1.0, "int_r_e");

        // Advance the hand-made states as SPEC §9 orders: forward Euler, after the inputs.
        let h = STEP;
        self.filters = Some((a_u + h * alpha_u_dot, a_r + h * alpha_r_dot));
        let (iu, ir) = (self.int_u + h * u_e, self.int_r + h * r_e);
        self.clamped[0] |= iu.abs() > p.i_max_u;
        self.clamped[1] |= ir.abs() > p.i_max_r;
        self.int_u = iu.clamp(-p.i_max_u, p.i_max_u);
        self.int_r = ir.clamp(-p.i_max_r, p.i_max_r);
        self.steps += 1;
        ControlFlow::Continue(())
    }
}

#[test]
fn the_inputs_are_the_law_computed_by_hand() {
    let p = PidParams::default();
    let mut hand = HandLaw {
        p,
        filters: None,
        int_u: 0.0,
        int_r: 0.0,
        steps: 0,
        clamped: [false; 2],
    };
    let config = SimConfig::new(30.0, STEP);
    let mut controller = default_pid();
    let end = simulate(
        &plant(PaperCase::Case1),
        &Circle::PAPER,
        &mut controller,
        PAPER_INITIAL_STATE,
        &config,
        &mut hand,
    )
    .expect("the run completes");
    assert!(end.is_completed());
    assert_eq!(hand.steps, 3_001);
    // The reference run hits both clamps in its first second: the check above covered them.
    assert_eq!(hand.clamped, [true, true]);
    let [iu, ir] = controller.integrators();
    assert!((iu - hand.int_u).abs() <= 1e-12 && (ir - hand.int_r).abs() <= 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Anti-windup.

/// A vessel held at rest 1.1 km from a desired point that does not move: the errors are huge and
/// constant (u_e ≈ +680 m/s, r_e ≈ −0.37 rad/s), the unclamped integrators would grow without
/// bound; the clamped ones never leave [−i_max, i_max] and sit exactly on the clamp.
#[test]
fn the_integrators_saturate_exactly_at_the_clamps() {
    let p = PidParams::default();
    let mut controller = default_pid();
    let held = VesselState::default();
    let far = ReferenceSample {
        x_d: -1_000.0,
        y_d: -500.0,
        ..ReferenceSample::default()
    };
    let (iu, ir) = (channel("int_u_e"), channel("int_r_e"));
    let mut d = [0.0; 6];
    let mut first_saturated = [None, None];
    for k in 0..2_000 {
        let out = controller
            .step(&input_at(k as f64 * STEP, held, far), &mut d)
            .expect("no fault");
        let (u_e, r_e) = (d[channel("u_e")], d[channel("r_e")]);
        assert!(
            u_e > 500.0 && r_e < -0.3,
            "k = {k}: u_e = {u_e}, r_e = {r_e}"
        );
        assert!(d[iu].abs() <= p.i_max_u, "k = {k}: ∫u_e = {}", d[iu]);
        assert!(d[ir].abs() <= p.i_max_r, "k = {k}: ∫r_e = {}", d[ir]);
        for (i, (value, limit)) in [(d[iu], p.i_max_u), (d[ir], -p.i_max_r)]
            .into_iter()
            .enumerate()
        {
            if value == limit {
                first_saturated[i].get_or_insert(k);
            } else {
                assert!(first_saturated[i].is_none(), "k = {k}: left the clamp");
            }
        }
        // The reference and the vessel are still: α̇ = 0 exactly, and the law is P + clamped I.
        assert_eq!(
            out.tau_u,
            -p.k_pu * u_e - p.k_iu * d[iu],
            "k = {k}: surge law at rest"
        );
        assert_eq!(
            out.tau_r,
            -p.k_pr * r_e - p.k_ir * d[ir],
            "k = {k}: yaw law at rest"
        );
    }
    // Surge saturates after one step (h u_e > i_max_u), yaw after the ~9 steps its
    // h |r_e| ≈ 3.7e-3 rad needs to pass 0.03 rad.
    assert_eq!(first_saturated[0], Some(1));
    let k_r = first_saturated[1].expect("the yaw integrator saturates");
    assert!((5..=15).contains(&k_r), "yaw saturates at step {k_r}");
    assert_eq!(controller.integrators(), [p.i_max_u, -p.i_max_r]);
}

// ---------------------------------------------------------------------------------------------
// Parameters.

#[test]
fn check_rejects_negative_gains_and_a_short_filter_listing_every_problem() {
    let bad = PidParams {
        k_pu: -1.0,
        k_iu: -2.0,
        k_ir: -3.0,
        i_max_r: -0.1,
        t_f: STEP / 2.0,
        ..PidParams::default()
    };
    let err = bad.check(STEP).expect_err("invalid");
    let fields: Vec<&str> = err.0.iter().map(|v| v.field.as_str()).collect();
    assert_eq!(fields, ["k_pu", "k_iu", "k_ir", "i_max_r", "t_f"]);
    let text = err.to_string();
    for field in fields {
        assert!(text.contains(field), "{text}");
    }
    assert!(text.contains("must exceed step / 2"), "{text}");
    assert!(matches!(Pid::from_params(bad, STEP), Err(InvalidParams(v)) if v.len() == 5));

    // k_pr alone; t_f below step / 2 by the cross rule, at step / 2 too; a NaN; a bad step.
    for (params, step, want) in [
        (
            PidParams {
                k_pr: -1e6,
                ..PidParams::default()
            },
            STEP,
            vec!["k_pr"],
        ),
        (
            PidParams {
                t_f: 0.004,
                ..PidParams::default()
            },
            STEP,
            vec!["t_f"],
        ),
        (
            PidParams {
                t_f: 0.0,
                i_max_u: 0.0,
                ..PidParams::default()
            },
            STEP,
            vec!["i_max_u", "t_f"],
        ),
        (
            PidParams {
                k_iu: f64::NAN,
                ..PidParams::default()
            },
            STEP,
            vec!["k_iu"],
        ),
        (PidParams::default(), 0.0, vec!["step"]),
        (PidParams::default(), f64::NAN, vec!["step"]),
        (
            PidParams {
                guidance: VirtualControlGains {
                    k_z2: -0.5,
                    min_cos_theta_e: 1.0,
                    ..VirtualControlGains::PAPER
                },
                ..PidParams::default()
            },
            STEP,
            vec!["k_z2", "min_cos_theta_e"],
        ),
    ] {
        let err = params.check(step).expect_err("invalid");
        let fields: Vec<&str> = err.0.iter().map(|v| v.field.as_str()).collect();
        assert_eq!(fields, want, "{err}");
    }

    // Accepted: the defaults, zero gains (a P-only or I-only law), an unclamped integrator, a
    // filter just above step / 2.
    for params in [
        PidParams::default(),
        PidParams {
            k_iu: 0.0,
            k_ir: 0.0,
            ..PidParams::default()
        },
        PidParams {
            k_pu: 0.0,
            k_pr: 0.0,
            ..PidParams::default()
        },
        PidParams {
            i_max_u: f64::INFINITY,
            i_max_r: f64::INFINITY,
            ..PidParams::default()
        },
        PidParams {
            t_f: 0.0051,
            ..PidParams::default()
        },
    ] {
        let valid = params.check(STEP).expect("valid");
        assert_eq!(*valid.params(), params);
        assert_eq!(valid.step(), STEP);
    }
}

/// Every key is unique, documented, with a unit, and reads and writes its own field.
#[test]
fn the_keys_read_and_write_their_fields() {
    let keys: Vec<&str> = PidParams::params().map(|p| p.key).collect();
    for own in [
        "k_pu", "k_iu", "k_pr", "k_ir", "i_max_u", "i_max_r", "t_f", "m11", "m33",
    ] {
        assert!(keys.contains(&own), "{own} missing from {keys:?}");
    }
    for shared in [
        "k_z1",
        "k_z2",
        "iota_z",
        "k_theta1",
        "k_theta2",
        "iota_theta",
    ] {
        assert!(keys.contains(&shared), "{shared} missing from {keys:?}");
    }
    let mut sorted = keys.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), keys.len(), "duplicate keys in {keys:?}");
    // Every key but the `anti_windup` flag (CONTROL §1, no unit) is a number with a unit.
    let numbers = || PidParams::params().filter(|p| !matches!(p.field, Field::Flag { .. }));
    assert_eq!(numbers().count() + 1, PidParams::params().count());
    for (i, param) in numbers().enumerate() {
        assert!(
            !param.doc.is_empty() && !param.unit.is_empty(),
            "{}",
            param.key
        );
        let Field::Number { get, set } = &param.field else {
            panic!("{} is not a number", param.key);
        };
        let mut p = PidParams::default();
        let value = 1000.0 + i as f64;
        set(&mut p, value);
        assert_eq!(get(&p), value, "{}", param.key);
        // Only that field changed.
        for other in numbers().filter(|o| o.key != param.key) {
            let Field::Number { get: g, .. } = &other.field else {
                unreachable!()
            };
            assert_eq!(
                g(&p),
                g(&PidParams::default()),
                "{} changed {}",
                param.key,
                other.key
            );
        }
        assert!(!p.anti_windup.enabled, "{} changed anti_windup", param.key);
    }
    let Some(Field::Flag { get, set }) = PidParams::param("anti_windup").map(|p| &p.field) else {
        panic!("anti_windup is not a flag");
    };
    let mut p = PidParams::default();
    assert!(!get(&p));
    set(&mut p, true);
    assert!(p.anti_windup.enabled && get(&p));
    assert_eq!(PidParams::param("k_ir").map(|p| p.unit), Some("N·m"));
}

// ---------------------------------------------------------------------------------------------
// Channels and faults.

#[test]
fn channels_are_declared_and_no_unknowns_are_estimated() {
    let controller = default_pid();
    assert!(!controller.estimates_unknowns());
    let declared: Vec<(&str, &str, ChannelGroup)> = controller
        .channels()
        .iter()
        .map(|c| (c.name, c.unit, c.group))
        .collect();
    assert_eq!(
        declared,
        [
            ("u_e", "m/s", ChannelGroup::Tracking),
            ("r_e", "rad/s", ChannelGroup::Tracking),
            ("alpha_u", "m/s", ChannelGroup::Tracking),
            ("alpha_r", "rad/s", ChannelGroup::Tracking),
            ("int_u_e", "m", ChannelGroup::Internal),
            ("int_r_e", "rad", ChannelGroup::Internal),
        ]
    );
    // The tracking channels are FT-ORDCL's, name for name and unit for unit.
    for c in &controller.channels()[..4] {
        let f = coxswain::control::ftordcl::CHANNELS
            .iter()
            .find(|f| f.name == c.name)
            .expect("an FT-ORDCL channel");
        assert_eq!((f.unit, f.group), (c.unit, c.group));
    }
}

#[test]
fn faults_are_control_errors() {
    let mut d = [0.0; 6];
    // At the desired point z_s = 0: the singularity of α_r (28) comes from the guidance.
    let at = VesselState {
        x: 3.0,
        y: 4.0,
        ..VesselState::default()
    };
    let here = ReferenceSample {
        x_d: 3.0,
        y_d: 4.0,
        ..ReferenceSample::default()
    };
    let err = default_pid()
        .step(&input_at(0.5, at, here), &mut d)
        .expect_err("singular");
    assert!(
        matches!(
            err,
            ControlError::Guidance(GuidanceError::RangeSingularity { .. })
        ),
        "{err}"
    );
    assert_eq!(err.time(), 0.5);
    // A non-finite measurement.
    let nan = VesselState {
        r: f64::NAN,
        ..PAPER_INITIAL_STATE
    };
    let err = default_pid()
        .step(&input_at(0.0, nan, Circle::PAPER.sample(0.0)), &mut d)
        .expect_err("not finite");
    assert!(
        matches!(
            err,
            ControlError::NonFinite {
                quantity: "measured state",
                ..
            }
        ),
        "{err}"
    );
}

// ---------------------------------------------------------------------------------------------
// Allocations.

#[test]
fn the_counter_sees_allocations() {
    // Without this, a broken counter would pass the tests below.
    let (n, v) = allocations_in(|| black_box(vec![1.0_f64; 64]));
    assert_eq!(v.len(), 64);
    assert!(n >= 1, "an allocation went uncounted");
}

/// Runs of 1,000 and 10,000 steps allocate the same number of times (the simulator's per-run
/// buffers, once), and 3,000 steps by hand allocate nothing at all.
#[test]
fn a_step_allocates_nothing() {
    let plant = plant(PaperCase::Case1);
    let mut counts = Vec::new();
    for steps in [1_000, 10_000] {
        let config = SimConfig::new(steps as f64 * STEP, STEP);
        let mut controller = default_pid();
        let mut metrics = MetricsAccumulator::new(&MetricsConfig::default(), STEP, config.steps);
        let (n, end) = allocations_in(|| {
            simulate(
                &plant,
                &Circle::PAPER,
                &mut controller,
                PAPER_INITIAL_STATE,
                &config,
                (&mut metrics, Discard),
            )
            .map(|t| t.observed())
            .map_err(|e| e.time())
        });
        assert_eq!(end, Ok(steps + 1));
        counts.push(n);
    }
    assert_eq!(counts[0], counts[1], "allocations of 1,000 vs 10,000 steps");

    let mut controller = default_pid();
    let mut d = [0.0; 6];
    let mut state = PAPER_INITIAL_STATE;
    let (n, ()) = allocations_in(|| {
        for k in 0..3_000 {
            let t = k as f64 * STEP;
            let out = controller
                .step(&input_at(t, state, Circle::PAPER.sample(t)), &mut d)
                .expect("no fault");
            state = plant.rk4_step(t, &state, [out.tau_u, out.tau_r], STEP);
        }
    });
    assert_eq!(n, 0, "{n} allocations in 3,000 controller steps");
    assert!(state.is_finite());
}

// ---------------------------------------------------------------------------------------------
// Reset.

#[test]
fn reset_makes_the_next_run_a_fresh_controllers() {
    let fresh = record_run(&mut default_pid(), PaperCase::Case1, 1_000);
    let mut used = default_pid();
    // Leave it mid-run in another case: filters set, integrators far from zero.
    let _ = record_run(&mut used, PaperCase::Case2, 700);
    assert!(used.integrators().iter().all(|i| *i != 0.0));
    used.reset();
    assert_eq!(used.integrators(), [0.0, 0.0]);
    let again = record_run(&mut used, PaperCase::Case1, 1_000);
    for (k, (a, b)) in fresh.iter().zip(&again).enumerate() {
        assert_eq!(a, b, "step {k} differs after reset");
    }
    // And without the reset the same run differs (so the comparison above can fail).
    let not_reset = record_run(&mut used, PaperCase::Case1, 1_000);
    assert_ne!(fresh, not_reset);
}
