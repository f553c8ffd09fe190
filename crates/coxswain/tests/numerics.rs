//! The numerical building blocks: S_ι and Lemma 3, the RBF basis, the recorded-data window,
//! RK4's order and the zero-order hold.

mod common;

use coxswain::control::ftordcl::window::{RecordedWindow, WindowSample};
use coxswain::control::smooth_sign;
use coxswain::environment::{Environment, SinusoidalEnvironment};
use coxswain::integrate::rk4;
use coxswain::rbf::{RbfBasis, RbfParams};
use coxswain::sim::Plant;
use coxswain::vessel::{Vessel, VesselParams, VesselState};

#[test]
fn smooth_sign_is_odd_bounded_and_obeys_lemma_3() {
    for iota in [0.01, 0.2, 0.3, 5.0] {
        assert_eq!(smooth_sign(0.0, iota), 0.0);
        for i in -400..=400 {
            let x = i as f64 * 0.05;
            let s = smooth_sign(x, iota);
            assert!(s.abs() < 1.0);
            assert_eq!(smooth_sign(-x, iota), -s);
            if x != 0.0 {
                // Lemma 3: 0 < |x| − x S_ι(x) < ι.
                let gap = x.abs() - x * s;
                assert!(gap > 0.0 && gap < iota, "x = {x}, ι = {iota}: gap {gap}");
            }
        }
        // Exact value: S_ι(ι) = 1/√2.
        assert!((smooth_sign(iota, iota) - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15);
    }
}

#[test]
fn rbf_basis_values_at_known_points() {
    let params = RbfParams::default();
    let mut basis = RbfBasis::new(params.clone());
    assert_eq!(basis.len(), 45);
    let mut phi = vec![0.0; 45];
    // At ν = 0, X = 0: Φ_h = exp(−‖c_h‖²/b²), b = 1.5.
    basis.evaluate([0.0, 0.0, 0.0], &mut phi);
    for (h, value) in phi.iter().enumerate() {
        let c = basis.center(h);
        let d2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        assert!((value - (-d2 / 2.25).exp()).abs() < 1e-15, "node {h}");
    }
    // The centre node (0, 0, 0) is node (2·3 + 1)·3 + 1 = 22 and equals 1 at X = 0.
    assert_eq!(basis.center(22), [0.0, 0.0, 0.0]);
    assert!((phi[22] - 1.0).abs() < 1e-15);
    // ν = (2.5, −0.5, 0.1) ⇒ X = (1, −1, 1): node (1, −1, 1) is (3·3 + 0)·3 + 2 = 29 and is 1.
    basis.evaluate([2.5, -0.5, 0.1], &mut phi);
    assert_eq!(basis.center(29), [1.0, -1.0, 1.0]);
    assert!((phi[29] - 1.0).abs() < 1e-15);
    // and node (−2, 1, −1) = index 0·9 + 2·3 + 0 = 6 at distance² 9 + 4 + 4 = 17.
    assert_eq!(basis.center(6), [-2.0, 1.0, -1.0]);
    assert!((phi[6] - (-17.0 / 2.25_f64).exp()).abs() < 1e-15);
}

fn push_signal(w: &mut RecordedWindow, t: f64) {
    // Φ = (t, t²), integrand_u = sin t, integrand_r = 3, u_e = t, r_e = −t.
    w.push(
        &[t, t * t],
        WindowSample {
            integrand_u: t.sin(),
            integrand_r: 3.0,
            u_e: t,
            r_e: -t,
        },
    );
}

#[test]
fn window_integrals_match_exact_integrals_including_start_up() {
    let h = 0.01;
    let m = 5; // τ_d = 0.05 s
    let mut w = RecordedWindow::new(m, 2);
    let mut p = [0.0; 2];
    for k in 0..3000_usize {
        let t = k as f64 * h;
        push_signal(&mut w, t);
        let wi = w.integrals(h, &mut p);
        let t0 = (k.saturating_sub(m)) as f64 * h;
        // Exact: ∫t = (t²−t0²)/2 (trapezoid exact for linear), ∫t² = (t³−t0³)/3 (trapezoid
        // error (t−t0) h²/6 ≤ 0.05·1e-4/6), ∫3 = 3 (t − t0), ∫sin = cos t0 − cos t (error ≤
        // (t−t0) h²/12 · max|sin''| ≤ 0.05 · 1e-4 / 12 ≈ 4.2e-7).
        assert!((p[0] - (t * t - t0 * t0) / 2.0).abs() < 1e-12, "k = {k}");
        assert!((p[1] - (t.powi(3) - t0.powi(3)) / 3.0).abs() < 1e-6 + 1e-12 * t * t * t);
        assert!((wi.integrand_r - 3.0 * (t - t0)).abs() < 1e-12);
        assert!((wi.integrand_u - (t0.cos() - t.cos())).abs() < 4.2e-7);
        // The oldest sample is the one at t0 (t − τ_d once full; t = 0 before).
        assert!((wi.oldest_u_e - t0).abs() < 1e-12 && (wi.oldest_r_e + t0).abs() < 1e-12);
        if k == 0 {
            assert_eq!((p, wi.integrand_u, wi.integrand_r), ([0.0; 2], 0.0, 0.0));
        }
    }
    assert_eq!(w.len(), m + 1);
}

#[test]
fn window_running_sums_do_not_drift() {
    // After many pushes (several exact re-summations), the running-sum integral equals a
    // fresh one of the same samples to rounding.
    let h = 0.01;
    let mut w = RecordedWindow::new(7, 2);
    let mut fresh = RecordedWindow::new(7, 2);
    let mut p = [0.0; 2];
    let mut q = [0.0; 2];
    for k in 0..20_000 {
        push_signal(&mut w, 1e3 + k as f64 * h);
    }
    for k in 20_000 - 8..20_000 {
        push_signal(&mut fresh, 1e3 + k as f64 * h);
    }
    let a = w.integrals(h, &mut p);
    let b = fresh.integrals(h, &mut q);
    assert!((p[1] - q[1]).abs() < 1e-9 * q[1].abs());
    assert!((a.integrand_u - b.integrand_u).abs() < 1e-12);
}

#[test]
fn rk4_is_fourth_order_on_a_known_solution() {
    // A forced, time-varying system ẏ1 = y2 + cos t, ẏ2 = −y1 (so stage times matter); its
    // reference solution is RK4 with 2¹⁴ steps, whose own error (~(2/2¹⁴)⁴) is negligible.
    let f = |t: f64, y: &[f64; 2]| [y[1] + t.cos(), -y[0]];
    let integrate = |n: usize| {
        let h = 2.0 / n as f64;
        let mut y = [1.0, 0.0];
        for k in 0..n {
            y = rk4(f, k as f64 * h, y, h);
        }
        y
    };
    let reference = integrate(1 << 14);
    let err = |n: usize| {
        let y = integrate(n);
        (y[0] - reference[0]).hypot(y[1] - reference[1])
    };
    let (e1, e2, e3) = (err(16), err(32), err(64));
    // Halving h divides the error by 2⁴ = 16 for a fourth-order method.
    for ratio in [e1 / e2, e2 / e3] {
        assert!(
            (13.0..19.0).contains(&ratio),
            "ratio {ratio} ({e1}, {e2}, {e3})"
        );
    }
    // And against the closed form of the pure rotation ẏ = (y2, −y1): y = (cos t, −sin t).
    let g = |_: f64, y: &[f64; 2]| [y[1], -y[0]];
    let h = 0.01;
    let mut y = [1.0, 0.0];
    for k in 0..200 {
        y = rk4(g, k as f64 * h, y, h);
    }
    // Global error ~ T h⁴/120 ≈ 2·1e-8/120.
    assert!((y[0] - 2.0_f64.cos()).abs() < 1e-9 && (y[1] + 2.0_f64.sin()).abs() < 1e-9);
}

#[test]
fn zero_order_hold_keeps_the_input_constant_over_a_step() {
    // A vessel at rest with no unknown forces and τ_u held: over one RK4 step of (1d),
    // u̇ = (−d11 u + τ_u)/m11 is linear, and RK4 applied to a linear ODE with a constant
    // input gives exactly the degree-4 Taylor polynomial of the solution
    // u(h) = τ_u/d11 (1 − e^{−a h}), a = d11/m11: u_rk4 = τ_u/d11 (x − x²/2 + x³/6 − x⁴/24),
    // x = a h. That identity holds only if all four stages see the same τ_u.
    let params = VesselParams::SUPPLY_VESSEL;
    let plant = Plant::new(Vessel::supply(), SinusoidalEnvironment::NONE);
    let tau_u = 1e5;
    let h = 0.5;
    let s = plant.rk4_step(0.0, &VesselState::default(), [tau_u, 0.0], h);
    let a = params.d11 / params.m11;
    let x = a * h;
    let taylor = tau_u / params.d11 * (x - x * x / 2.0 + x.powi(3) / 6.0 - x.powi(4) / 24.0);
    assert!((s.u - taylor).abs() < 1e-13 * taylor, "{} vs {taylor}", s.u);
    // …which is the exact solution to within the Taylor remainder x⁵/120 · τ_u/d11.
    let exact = tau_u / params.d11 * (1.0 - (-x).exp());
    assert!((s.u - exact).abs() < x.powi(5) / 120.0 * tau_u / params.d11);
    assert_eq!((s.v, s.r, s.phi), (0.0, 0.0, 0.0));
    // Mid-step (a stage time), the derivative still sees the held τ_u.
    let plant_derivative = plant.derivative(0.25, &VesselState::default(), [tau_u, 0.0]);
    assert!((plant_derivative[3] - tau_u / params.m11).abs() < 1e-15);
    assert_eq!(plant.environment.disturbance(0.25), [0.0; 3]);
    assert_eq!(
        plant.vessel.mass(),
        &[
            [params.m11, 0.0, 0.0],
            [0.0, params.m22, 0.0],
            [0.0, 0.0, params.m33]
        ]
    );
}

#[test]
fn initial_weights_and_observer_estimates_are_configurable() {
    use common::ftordcl_channel;
    use coxswain::control::{ControlInput, ControlOutput, Controller, FtOrdcl, FtOrdclParams};
    use coxswain::control::{Scheme, ftordcl::CHANNELS};
    use coxswain::guidance::TrackingTask;
    use coxswain::reference::{Circle, Reference};
    use coxswain::vessel::Measurement;
    let measurement = Measurement::new(coxswain::PAPER_INITIAL_STATE);
    let reference = Circle::PAPER.sample(0.0);
    let input = ControlInput {
        t: 0.0,
        measurement,
        reference,
        tracking: TrackingTask::PAPER.errors(&measurement, &reference),
        path: None,
    };
    let first_step = |c: &mut FtOrdcl| -> (ControlOutput, Vec<f64>) {
        let mut diagnostics = vec![f64::NAN; CHANNELS.len()];
        let out = c.step(&input, &mut diagnostics).unwrap();
        (out, diagnostics)
    };
    let (w_u_norm, w_r_norm) = (ftordcl_channel("W_u_norm"), ftordcl_channel("W_r_norm"));
    let h = 0.01;
    let mut reference_params = FtOrdclParams::reference(Scheme::FtOrdcl);
    let (default, default_diagnostics) =
        first_step(&mut FtOrdcl::from_params(reference_params.clone(), h).unwrap());
    // SPEC §9: Ŵ(0) = 0 and d̂(0) = 0, so D̂(0) = 0.
    assert_eq!(
        (default.estimate, default_diagnostics[w_u_norm]),
        (Some([0.0, 0.0]), 0.0)
    );

    // d̂_u(0) = 500 N, d̂_r(0) = −7 N·m alone: with Ŵ(0) = 0, D̂(0) = Ŵᵀ Φ + d̂ = d̂ exactly.
    let mut observer_params = reference_params.clone();
    observer_params.initial_d_u_hat = 500.0;
    observer_params.initial_d_r_hat = -7.0;
    let (observer_only, _) = first_step(&mut FtOrdcl::from_params(observer_params, h).unwrap());
    assert_eq!(observer_only.estimate, Some([500.0, -7.0]));

    // Ŵ_u(0) = 1 on every node: ‖Ŵ_u‖ = √45 and Ŵ_uᵀΦ = ΣΦ; with d̂_u(0) = 500 N,
    // d̂_r(0) = −7 N·m too, D̂_u(0) = ΣΦ + 500 and D̂_r(0) = 0 + (−7).
    reference_params.initial_weights_u = vec![1.0; 45];
    reference_params.initial_d_u_hat = 500.0;
    reference_params.initial_d_r_hat = -7.0;
    let mut c = FtOrdcl::from_params(reference_params.clone(), h).unwrap();
    let (out, diagnostics) = first_step(&mut c);
    let phi_sum: f64 = c.basis_values().iter().sum();
    assert!((diagnostics[w_u_norm] - 45f64.sqrt()).abs() < 1e-12);
    assert_eq!(diagnostics[w_r_norm], 0.0);
    let [d_u_estimate, d_r_estimate] = out.estimate.unwrap();
    assert!(((d_u_estimate - 500.0) - phi_sum).abs() < 1e-12);
    assert_eq!(d_r_estimate, -7.0);
    // Both lower τ by exactly what they add to the estimate, (18) and (33).
    assert!((out.tau_u - (default.tau_u - phi_sum - 500.0)).abs() < 1e-9);
    assert!((out.tau_r - (default.tau_r + 7.0)).abs() < 1e-6);
    // reset() returns to the configured initial weights.
    c.reset();
    assert_eq!(c.weights_u().collect::<Vec<_>>(), [1.0; 45]);

    // A weight vector of the wrong length is rejected with its rule.
    reference_params.initial_weights_r = vec![0.0; 3];
    let err = FtOrdcl::from_params(reference_params, h).unwrap_err();
    assert!(err.to_string().contains("initial_weights_r"), "{err}");
}
