//! The MPC baseline (CONTROL §3): its prediction model's Jacobian against finite differences,
//! the reference extrapolation against the circle, a closed loop that keeps every limit, and
//! what a solve allocates (this file is its own test binary, so its counting allocator affects
//! nobody else).

use std::hint::black_box;

use coxswain::control::mpc::model::{NominalModel, ReferencePrediction};
use coxswain::control::mpc::{Mpc, MpcParams};
use coxswain::prelude::*;
use coxswain::vessel::VesselParams;

mod counting;

use counting::allocations_in;

const STEP: f64 = 0.01;

fn model() -> NominalModel {
    NominalModel {
        vessel: VesselParams::SUPPLY_VESSEL,
        disturbance: [1e3, -2e3, 5e4],
    }
}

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
fn the_step_jacobian_matches_central_differences() {
    let m = model();
    let x = [3.0, -2.0, 0.7, 3.5, -0.4, 0.03];
    let tau = [8e4, -2e6];
    let h = 0.1;
    let (next, jac) = m.step_with_jacobian(&x, tau, h);
    assert_eq!(next, m.step(&x, tau, h));
    for j in 0..8 {
        // Relative steps: the inputs are 1e5 times the states.
        let scale = if j < 6 { 1e-6 } else { 1.0 };
        let perturbed = |d: f64| {
            let (mut xs, mut ts) = (x, tau);
            if j < 6 {
                xs[j] += d;
            } else {
                ts[j - 6] += d;
            }
            m.step(&xs, ts, h)
        };
        let (plus, minus) = (perturbed(scale), perturbed(-scale));
        for i in 0..6 {
            let fd = (plus[i] - minus[i]) / (2.0 * scale);
            // Central differences are O(d²) accurate: 1e-8 relative to the entry's size.
            let tol = 1e-7 * (1.0 + jac[i][j].abs());
            assert!(
                (fd - jac[i][j]).abs() <= tol,
                "∂x{i}/∂({j}): {} vs finite difference {fd}",
                jac[i][j]
            );
        }
    }
}

#[test]
fn the_reference_extrapolation_is_exact_on_the_circle() {
    let now = 37.3;
    let prediction = ReferencePrediction::new(&Circle::PAPER.sample(now));
    for i in 1..=50 {
        let s = 0.1 * i as f64;
        let (p, course) = prediction.at(s);
        let truth = Circle::PAPER.sample(now + s);
        // Exact up to rounding: positions of 200 m to 1e-9 m.
        assert!((p[0] - truth.x_d).abs() < 1e-9 && (p[1] - truth.y_d).abs() < 1e-9);
        let want = truth.y_d_dot.atan2(truth.x_d_dot);
        assert!((course - want).sin().abs() < 1e-12, "course at +{s} s");
    }
}

/// Case 1 for 30 s (the transient, where the limits bind): every command within the box,
/// changing only every T_s / h = 10 steps and by at most ρ T_s.
#[test]
fn a_closed_loop_keeps_every_limit() {
    let params = MpcParams {
        tau_u_min: -1e5,
        tau_u_max: 1.2e5,
        tau_r_max: 2e6,
        rate_u: 5e4,
        rate_r: 1e6,
        ..MpcParams::default()
    };
    let vessel = Vessel::supply();
    let plant = Plant::new(
        vessel,
        SinusoidalEnvironment::paper(PaperCase::Case1, vessel.spec()),
    );
    // Stepped by hand so that every command is seen.
    let mut mpc = Mpc::from_params(params, STEP).unwrap();
    let mut state = PAPER_INITIAL_STATE;
    let mut diag = vec![0.0; mpc.channels().len()];
    let mut prev = [0.0, 0.0];
    let mut at_limit = 0;
    for k in 0..3000 {
        let t = k as f64 * STEP;
        let out = mpc.step(&control_input(t, state), &mut diag).unwrap();
        let tau = [out.tau_u, out.tau_r];
        assert!(
            (-1e5..=1.2e5).contains(&tau[0]) && tau[1].abs() <= 2e6,
            "k = {k}: {tau:?}"
        );
        // ρ T_s plus rounding: the bound τ_prev ± ρ T_s and the difference are each rounded
        // once (an ulp of |τ| ≤ 2e6 is below 1e-9).
        assert!(
            (tau[0] - prev[0]).abs() <= 5e4 * 0.1 + 1e-9
                && (tau[1] - prev[1]).abs() <= 1e6 * 0.1 + 1e-9
        );
        if k % 10 != 0 {
            assert_eq!(tau, prev, "held between solves at k = {k}");
        } else {
            assert_eq!(diag[4], 0.0, "no failed solve by k = {k}");
        }
        if tau[0] == 1.2e5 || tau[0] == -1e5 || tau[1].abs() == 2e6 {
            at_limit += 1;
        }
        prev = tau;
        state = plant.rk4_step(t, &state, tau, STEP);
    }
    assert!(
        at_limit > 10,
        "the limits never bound ({at_limit}): the test would not bite"
    );
}

/// Case 1 for its 300 s with the defaults (`scenarios/case1-mpc.toml`'s values): the course
/// term asks for the reference's course over ground, which the vessel keeps sailing astern as
/// FT-ORDCL does (SPEC §11: the task's own equilibrium), so its predicted cost is far below
/// the course term's maximum. (With a heading term `q_ψ (1 − cos(ψ − ψ_d))`, stationary at
/// `π`, it also sailed astern, its cost ≈ 600 = N · 2 q_ψ, the maximum of that term.)
#[test]
fn case1_keeps_the_reference_course_far_below_the_course_terms_maximum() {
    let params = MpcParams::default();
    let vessel = Vessel::supply();
    let plant = Plant::new(
        vessel,
        SinusoidalEnvironment::paper(PaperCase::Case1, vessel.spec()),
    );
    let mut mpc = Mpc::from_params(params, STEP).unwrap();
    let mut state = PAPER_INITIAL_STATE;
    let mut diag = vec![0.0; mpc.channels().len()];
    let (mut sum_u, mut worst_course, mut worst_cost, mut n) = (0.0, 0.0_f64, 0.0_f64, 0);
    for k in 0..=30_000 {
        let t = k as f64 * STEP;
        let out = mpc.step(&control_input(t, state), &mut diag).unwrap();
        // The last 100 s: the metrics' steady window.
        if t >= 200.0 {
            let r = Circle::PAPER.sample(t);
            let course = state.phi + state.v.atan2(state.u);
            let wanted = r.y_d_dot.atan2(r.x_d_dot);
            sum_u += state.u;
            worst_course = worst_course.max((course - wanted).sin().abs());
            worst_cost = worst_cost.max(diag[2]);
            n += 1;
        }
        state = plant.rk4_step(t, &state, [out.tau_u, out.tau_r], STEP);
    }
    let mean_u = sum_u / n as f64;
    // Astern at the reference's 200 m × 0.02 rad/s = 4 m/s, nearly all of it in surge.
    assert!(mean_u < -3.5, "mean surge {mean_u} m/s over the last 100 s");
    // The course over ground within 0.01 rad of the geometry's: the vessel sails z0 = 10 m
    // off the desired point along its centre line, so on a circle of R = 200 m its course
    // differs from the point's by atan(z0 / R) = 0.050 rad.
    let offset = (10.0_f64 / 200.0).atan().sin();
    assert!(
        worst_course < offset + 0.01,
        "course error: sin = {worst_course}"
    );
    // The old heading term's maximum, N · 2 q_ψ = 600, and the course term's at the
    // reference's speed, N · ½ q_ψ π² ≈ 1480: the steady cost is below 1 % of either.
    let old_ceiling = 2.0 * params.horizon as f64 * params.q_psi;
    assert!(
        worst_cost < 0.01 * old_ceiling,
        "steady cost {worst_cost} against the heading term's maximum {old_ceiling}"
    );
}

/// What one solve allocates once the solver is built (the first solve builds it): measured,
/// and stated in docs/mpc.md; a held step allocates nothing.
#[test]
fn held_steps_allocate_nothing_and_solves_reuse_the_solver() {
    let mut mpc = Mpc::from_params(MpcParams::default(), STEP).unwrap();
    let mut diag = vec![0.0; mpc.channels().len()];
    let state = PAPER_INITIAL_STATE;
    // The first solve builds the solver.
    mpc.step(&control_input(0.0, state), &mut diag).unwrap();
    let (held, _) = allocations_in(|| {
        for k in 1..10 {
            black_box(
                mpc.step(&control_input(k as f64 * STEP, state), &mut diag)
                    .unwrap(),
            );
        }
    });
    assert_eq!(held, 0, "a held step allocated");
    let (solve, _) = allocations_in(|| {
        black_box(mpc.step(&control_input(0.1, state), &mut diag).unwrap());
    });
    println!("allocations in one solve after the first: {solve}");
    // The bound documented in docs/mpc.md.
    // Measured: one (inside clarabel's solve), whatever the step.
    assert!(solve <= 1, "a solve allocated {solve} times");
}
