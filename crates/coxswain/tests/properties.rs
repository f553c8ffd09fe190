//! Property tests: the controller never panics and returns finite outputs or a typed error;
//! the vessel model conserves what it must (speed under rotation, energy without inputs).

use coxswain::control::ftordcl::CHANNELS;
use coxswain::control::{
    ControlError, ControlInput, ControlOutput, Controller, FtOrdcl, FtOrdclParams, Scheme,
};
use coxswain::environment::SinusoidalEnvironment;
use coxswain::guidance::{GuidanceError, TrackingError, TrackingTask};
use coxswain::reference::ReferenceSample;
use coxswain::sim::Plant;
use coxswain::vessel::{Measurement, Vessel, VesselParams, VesselSpec, VesselState};
use proptest::prelude::*;

const EPS: f64 = f64::EPSILON;

/// Valid controller parameters around the reference ones, a valid step for them, and the
/// tracking task (its `z0`).
fn params() -> impl Strategy<Value = (FtOrdclParams, f64, TrackingTask)> {
    (
        (0.1f64..100.0, 0.0f64..1.0, 0.0f64..5.0, 0.01f64..2.0),
        (0.0f64..0.1, 0.0f64..5.0, 0.01f64..2.0),
        (0.0f64..50.0, 0.0f64..1e5, 0.0f64..10.0, 0.0f64..1e7),
        (0.0f64..200.0, 0.0f64..200.0, 0.0f64..100.0, 0.0f64..100.0),
        (
            1e-3f64..0.05,
            1usize..8,
            0.6f64..5.0,
            any::<bool>(),
            any::<bool>(),
        ),
    )
        .prop_map(
            |((z0, k_z1, k_z2, iota_z), (k_t1, k_t2, iota_t), (k_u1, k_u2, k_r1, k_r2), g, w)| {
                let (gamma_u, gamma_r, k_wu, k_wr) = g;
                let (h, m, tf_factor, observer, ft_nn) = w;
                let mut p =
                    FtOrdclParams::reference(if ft_nn { Scheme::FtNn } else { Scheme::FtOrdcl });
                p.guidance.k_z1 = k_z1;
                p.guidance.k_z2 = k_z2;
                p.guidance.iota_z = iota_z;
                p.guidance.k_theta1 = k_t1;
                p.guidance.k_theta2 = k_t2;
                p.guidance.iota_theta = iota_t;
                p.k_u1 = k_u1;
                p.k_u2 = k_u2;
                p.k_r1 = k_r1;
                p.k_r2 = k_r2;
                p.gamma_u = gamma_u;
                p.gamma_r = gamma_r;
                if !ft_nn {
                    p.k_wu = k_wu;
                    p.k_wr = k_wr;
                }
                p.tau_d = m as f64 * h;
                p.t_f = tf_factor * h;
                p.observer = observer;
                (p, h, TrackingTask { z0 })
            },
        )
}

/// A finite state: mostly of a vessel's magnitudes, sometimes anything finite.
fn state() -> impl Strategy<Value = VesselState> {
    let moderate = (
        -1e3f64..1e3,
        -1e3f64..1e3,
        -10.0f64..10.0,
        -20.0f64..20.0,
        -5.0f64..5.0,
        -2.0f64..2.0,
    )
        .prop_map(|(x, y, phi, u, v, r)| VesselState { x, y, phi, u, v, r });
    let wild = proptest::array::uniform6(finite()).prop_map(VesselState::from_array);
    prop_oneof![4 => moderate, 1 => wild]
}

/// Any finite `f64`, zero and subnormals included.
fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO,
        -1e3f64..1e3,
    ]
}

fn reference() -> impl Strategy<Value = ReferenceSample> {
    let moderate = proptest::array::uniform6(-300.0f64..300.0);
    let wild = proptest::array::uniform6(finite());
    prop_oneof![4 => moderate, 1 => wild].prop_map(|a| ReferenceSample {
        x_d: a[0],
        y_d: a[1],
        x_d_dot: a[2] / 30.0,
        y_d_dot: a[3] / 30.0,
        x_d_ddot: a[4] / 300.0,
        y_d_ddot: a[5] / 300.0,
    })
}

/// The controller's input at `t`, as the simulator builds it: the measurement of `state` and
/// the task's errors relative to `reference`.
fn control_input(
    task: &TrackingTask,
    t: f64,
    state: &VesselState,
    reference: &ReferenceSample,
) -> ControlInput {
    let measurement = Measurement::new(*state);
    ControlInput {
        t,
        measurement,
        reference: *reference,
        tracking: task.errors(&measurement, reference),
        path: None,
    }
}

/// Everything a step that succeeded gives or was given: the tracking errors it accepted, its
/// inputs, its estimate `D̂ = Ŵᵀ Φ + d̂` (42), its diagnostics (u_e, r_e, α_u, α_r, ‖Ŵ_u‖, ‖Ŵ_r‖,
/// E_u, E_r, the weight-update stability number) and the state it advanced to (weights, basis,
/// window integral).
fn step_finite(
    t: &TrackingError,
    out: &ControlOutput,
    diagnostics: &[f64],
    controller: &FtOrdcl,
) -> bool {
    let estimate = out.estimate.unwrap_or([f64::NAN; 2]);
    [
        t.x_e,
        t.y_e,
        t.z_s,
        t.z_e,
        t.theta_e,
        t.cos_theta_e,
        t.sin_theta_e,
        t.zeta1,
        t.zeta2,
        out.tau_u,
        out.tau_r,
        estimate[0],
        estimate[1],
    ]
    .iter()
    .chain(diagnostics)
    .chain(controller.basis_values())
    .chain(controller.window_basis_integral())
    .copied()
    .chain(controller.weights_u())
    .chain(controller.weights_r())
    .all(|v| v.is_finite())
}

/// A case the property below found (shrunk): on a reference velocity of 2.2·10³⁰¹ m/s the
/// yaw network's weight update overflowed while the step's outputs stayed finite. The step
/// must then fail with a typed error rather than succeed and leave its weights infinite.
#[test]
fn an_overflowing_weight_update_is_the_steps_error() {
    let h = 0.024490790407849104;
    let mut p = FtOrdclParams::reference(Scheme::FtOrdcl);
    (p.guidance.k_z1, p.guidance.k_z2, p.guidance.iota_z) = (0.0, 0.0, 0.01);
    (
        p.guidance.k_theta1,
        p.guidance.k_theta2,
        p.guidance.iota_theta,
    ) = (0.0, 0.0, 0.01);
    (p.k_u1, p.k_u2, p.k_r1, p.k_r2) = (0.0, 0.0, 0.0, 0.0);
    (p.gamma_u, p.gamma_r, p.k_wu, p.k_wr) = (0.0, 199.14313555638736, 0.0, 95.4859540099461);
    (p.tau_d, p.t_f, p.observer) = (h, 0.6 * h, false);
    let task = TrackingTask { z0: 0.1 };
    let mut c = FtOrdcl::from_params(p, h).unwrap();
    let mut diagnostics = vec![f64::NAN; CHANNELS.len()];
    let at_rest = VesselState::from_array([0.0; 6]);
    let reference = |x_d: f64, y_d_dot: f64| ReferenceSample {
        x_d,
        y_d: 0.0,
        x_d_dot: 0.0,
        y_d_dot,
        x_d_ddot: 0.0,
        y_d_ddot: 0.0,
    };
    let first = control_input(&task, 0.0, &at_rest, &reference(126.10602525830242, 0.0));
    let out = c.step(&first, &mut diagnostics).unwrap();
    assert!(step_finite(&first.tracking, &out, &diagnostics, &c));
    let away = VesselState {
        x: -971.3253320609508,
        ..at_rest
    };
    let second = control_input(&task, h, &away, &reference(0.0, 2.2202224112806863e301));
    match c.step(&second, &mut diagnostics) {
        Err(ControlError::NonFinite { quantity, .. }) => assert_eq!(quantity, "W_r_norm"),
        other => panic!("{other:?}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 192, failure_persistence: None, ..ProptestConfig::default() })]

    /// For valid parameters and finite measurements, every step returns finite outputs or a
    /// typed error, and never panics; after an error the run would stop, so the test does.
    #[test]
    fn controller_steps_are_finite_or_typed_errors(
        (params, h, task) in params(),
        steps in proptest::collection::vec((state(), reference()), 1..12),
    ) {
        prop_assert!(params.violations(h).is_empty(), "{:?}", params.violations(h));
        prop_assert!(task.violations().is_empty(), "{:?}", task.violations());
        let mut c = FtOrdcl::from_params(params, h).unwrap();
        prop_assert_eq!(c.channels(), CHANNELS);
        let mut diagnostics = vec![f64::NAN; CHANNELS.len()];
        for (k, (s, r)) in steps.iter().enumerate() {
            let input = control_input(&task, k as f64 * h, s, r);
            match c.step(&input, &mut diagnostics) {
                Ok(out) => {
                    prop_assert!(out.tau_u.is_finite() && out.tau_r.is_finite());
                    prop_assert!(
                        step_finite(&input.tracking, &out, &diagnostics, &c),
                        "{:?} {:?} {:?}",
                        input.tracking,
                        out,
                        diagnostics
                    );
                }
                Err(
                    ControlError::Guidance(
                        GuidanceError::BearingSingularity { .. }
                        | GuidanceError::RangeSingularity { .. },
                    )
                    | ControlError::NonFinite { .. }
                    | ControlError::UnstableUpdate { .. },
                ) => break,
            }
        }
    }

    /// (1a)–(1b) rotate `(u, v)` by `φ`: the earth-frame speed equals the body-frame speed.
    /// The rotation's rounding is a few ulps: `|cos²φ + sin²φ − 1| ≤ 2ε` and each product and
    /// sum adds at most ε, so a relative tolerance of 8ε (plus the subnormal floor) is ample.
    #[test]
    fn kinematics_preserve_speed(
        phi in -1e3f64..1e3,
        u in -50.0f64..50.0,
        v in -50.0f64..50.0,
        r in -1.0f64..1.0,
    ) {
        let vessel = Vessel::supply();
        let s = VesselState { x: 1.0, y: 2.0, phi, u, v, r };
        let d = vessel.derivative(&s, [0.0; 3]);
        let earth = d[0].hypot(d[1]);
        let body = u.hypot(v);
        prop_assert!((earth - body).abs() <= 8.0 * EPS * body + 1e-300, "{earth} vs {body}");
        prop_assert_eq!(d[2], r);
    }

    /// The Coriolis terms of (1d)–(1f) do no work:
    /// `u·m22 v r − v·m11 u r + r·(m11 − m22) u v = 0`, and the damping's power is
    /// `−(d11 u² + d22 v² + d33 r²)`. In floating point each of the three products is rounded
    /// (≤ 3ε relative each) and the sum adds 2ε: a tolerance of 8ε times the sum of the terms'
    /// magnitudes.
    #[test]
    fn coriolis_terms_are_energy_neutral(
        (m11, m22, m33) in (1e2f64..1e7, 1e2f64..1e7, 1e3f64..1e9),
        (d11, d22, d33) in (0.0f64..1e6, 0.0f64..1e6, 0.0f64..1e8),
        (u, v, r) in (-20.0f64..20.0, -20.0f64..20.0, -2.0f64..2.0),
    ) {
        let terms = [u * (m22 * v * r), v * (-m11 * u * r), r * ((m11 - m22) * u * v)];
        let scale: f64 = terms.iter().map(|t| t.abs()).sum::<f64>() + (m11 + m22) * (u * v * r).abs();
        prop_assert!((terms[0] + terms[1] + terms[2]).abs() <= 8.0 * EPS * scale);

        let p = VesselParams { m11, m22, m33, d11, d22, d33 };
        let n = VesselSpec::diagonal(&p).check().unwrap().internal_forces([u, v, r]);
        let power = u * n[0] + v * n[1] + r * n[2];
        let damping = -(d11 * u * u + d22 * v * v + d33 * r * r);
        let scale = scale + damping.abs();
        prop_assert!((power - damping).abs() <= 8.0 * EPS * scale, "{power} vs {damping}");
    }

    /// With `τ = f = τ_e = 0` and positive damping, the kinetic energy
    /// `½(m11 u² + m22 v² + m33 r²)` never increases along RK4 steps.
    ///
    /// The exact flow loses energy at the rate `d11 u² + d22 v² + d33 r²` (the Coriolis terms
    /// are energy-neutral, see above). RK4 is not exactly energy-monotone for this quadratic
    /// system: its local error is `O((hΩ)⁵)` relative, `Ω` the largest row sum of the
    /// velocity Jacobian. Steps are drawn with `hΩ ≤ 0.2`, where that error is below
    /// `(hΩ)⁵/120 ≈ 3·10⁻⁶` relative, and the energy may rise by at most that bound plus
    /// rounding (16ε) per step; in practice it falls every step.
    #[test]
    fn energy_never_increases_without_inputs(
        (m11, m22, m33) in (1e3f64..1e6, 1e3f64..1e6, 1e5f64..1e9),
        (fd11, fd22, fd33) in (1e-3f64..1.0, 1e-3f64..1.0, 1e-3f64..1.0),
        (u, v, r) in (-10.0f64..10.0, -5.0f64..5.0, -0.5f64..0.5),
        h_frac in 0.01f64..1.0,
        steps in 1usize..64,
    ) {
        // Damping as a rate d/m in (0.001, 1) 1/s.
        let p = VesselParams { m11, m22, m33, d11: fd11 * m11, d22: fd22 * m22, d33: fd33 * m33 };
        let plant = Plant::new(VesselSpec::diagonal(&p).check().unwrap(), SinusoidalEnvironment::NONE);
        let energy = |s: &VesselState| 0.5 * (m11 * s.u * s.u + m22 * s.v * s.v + m33 * s.r * s.r);
        let mut s = VesselState { x: 0.0, y: 0.0, phi: 0.3, u, v, r };
        for k in 0..steps {
            let (a, b, c) = (s.u.abs(), s.v.abs(), s.r.abs());
            let omega = [
                m22 / m11 * (b + c) + fd11,
                m11 / m22 * (a + c) + fd22,
                (m11 - m22).abs() / m33 * (a + b) + fd33,
            ]
            .into_iter()
            .fold(1e-9, f64::max);
            let h = 0.2 * h_frac / omega;
            let before = energy(&s);
            s = plant.rk4_step(k as f64 * h, &s, [0.0, 0.0], h);
            let after = energy(&s);
            let tolerance = before * ((h * omega).powi(5) / 120.0 + 16.0 * EPS);
            prop_assert!(after <= before + tolerance, "step {k}: {before} -> {after} (h = {h})");
        }
    }
}

/// A non-finite measurement is a typed error, not a panic or a non-finite output.
#[test]
fn non_finite_measurement_is_a_typed_error() {
    let mut c = FtOrdcl::from_params(FtOrdclParams::default(), 0.01).unwrap();
    let mut diagnostics = vec![0.0; CHANNELS.len()];
    let s = VesselState {
        x: f64::NAN,
        ..coxswain::PAPER_INITIAL_STATE
    };
    let r = ReferenceSample {
        y_d: 200.0,
        ..Default::default()
    };
    let input = control_input(&TrackingTask::PAPER, 0.0, &s, &r);
    assert!(matches!(
        c.step(&input, &mut diagnostics),
        Err(ControlError::NonFinite {
            quantity: "measured state",
            ..
        })
    ));
}

/// The vessel on the desired point is the range singularity of (28).
#[test]
fn vessel_on_the_desired_point_is_a_range_singularity() {
    let mut c = FtOrdcl::from_params(FtOrdclParams::default(), 0.01).unwrap();
    let mut diagnostics = vec![0.0; CHANNELS.len()];
    let s = VesselState {
        x: 0.0,
        y: 200.0,
        ..Default::default()
    };
    let r = ReferenceSample {
        y_d: 200.0,
        ..Default::default()
    };
    let input = control_input(&TrackingTask::PAPER, 0.0, &s, &r);
    assert!(matches!(
        c.step(&input, &mut diagnostics),
        Err(ControlError::Guidance(
            GuidanceError::RangeSingularity { .. }
        ))
    ));
}

/// Found while hardening: a huge finite `tau_d` made `M = round(τ_d / h)` saturate to
/// `usize::MAX` and the window's `M + 1` overflow (a panic in debug builds, a wrapped,
/// then out-of-bounds size in release). Now it is a parameter violation, as is a huge grid.
#[test]
fn oversized_window_or_grid_is_invalid_not_a_panic() {
    let p = FtOrdclParams {
        tau_d: 1e300,
        ..FtOrdclParams::default()
    };
    let e = FtOrdcl::from_params(p, 0.01).unwrap_err();
    assert!(e.0.iter().any(|v| v.field == "tau_d"), "{e}");
    let mut p = FtOrdclParams::default();
    p.rbf.centers = [vec![0.0; 100], vec![0.0; 100], vec![0.0; 11]];
    let e = FtOrdcl::from_params(p, 0.01).unwrap_err();
    assert!(e.0.iter().any(|v| v.field == "rbf"), "{e}");
}
