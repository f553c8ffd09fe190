//! The library against the independent, naive implementation of SPEC §9 in
//! `common/independent.rs`: every logged signal agrees to 1e-10 relative, on the
//! reference configuration of both cases and schemes and on scenarios that move every choice
//! (initial state, step, case, gains, window, basis, parameter error).
//!
//! The tolerance: both implementations evaluate the same formulas in a different order
//! (factorised vs direct Gaussians, running vs fresh window sums, cos θ_e from x_e/z_s vs
//! from atan2), so they differ by rounding, ~1e-16 relative per operation. The closed loop is
//! contracting, so that difference stays near 1e-12 over 30,000 steps (the worst measured,
//! 1.7e-12, is Case 1's FT-ORDCL); 1e-10 of each column's largest magnitude (the bound the
//! speed work's change of summation order was held to) leaves a factor of about 50 while still
//! catching any wrong sign, order or window boundary (those move signals at 1e-4 or more).

mod common;

use common::Rows;
use common::independent::{self as oracle, IndependentConfig};
use coxswain::environment::{AxisDisturbance, SinusoidalEnvironment};
use coxswain::params::{Field, Parameters};
use coxswain::prelude::*;
use coxswain::rbf::RbfParams;

/// The library's run of the configuration that `cfg` describes: its log schema and rows.
fn library_run(cfg: &IndependentConfig) -> Rows {
    let plant_params = VesselParams {
        m11: cfg.m11,
        m22: cfg.m22,
        m33: cfg.m33,
        d11: cfg.d11,
        d22: cfg.d22,
        d33: cfg.d33,
    };
    let spec = VesselSpec::diagonal(&plant_params);
    let base = SinusoidalEnvironment::case1(&spec);
    let environment = SinusoidalEnvironment {
        drag: [
            base.drag[0] * cfg.f_scale[0],
            base.drag[1] * cfg.f_scale[1],
            base.drag[2] * cfg.f_scale[2],
        ],
        disturbance: base
            .disturbance
            .map(|d: AxisDisturbance| d.scaled(cfg.dist_scale)),
    };
    let plant = Plant::new(spec.check().expect("valid vessel"), environment);
    let mut p = FtOrdclParams::reference(Scheme::FtOrdcl);
    let mut set = Vec::new();
    for param in <FtOrdclParams as Parameters>::params() {
        let Field::Number { set: set_value, .. } = &param.field else {
            continue;
        };
        let v = match param.key {
            "k_z1" => cfg.k_z1,
            "k_z2" => cfg.k_z2,
            "iota_z" => cfg.iota_z,
            "k_theta1" => cfg.k_theta1,
            "k_theta2" => cfg.k_theta2,
            "iota_theta" => cfg.iota_theta,
            "k_u1" => cfg.k_u1,
            "k_u2" => cfg.k_u2,
            "iota_u" => cfg.iota_u,
            "k_r1" => cfg.k_r1,
            "k_r2" => cfg.k_r2,
            "iota_r" => cfg.iota_r,
            "gamma_u" => cfg.gamma_u,
            "gamma_r" => cfg.gamma_r,
            "k_wu" => cfg.k_wu,
            "k_wr" => cfg.k_wr,
            "vartheta_u" => cfg.vartheta_u,
            "vartheta_r" => cfg.vartheta_r,
            "tau_d" => cfg.tau_d,
            "t_f" => cfg.t_f,
            "m11" => cfg.ctrl_m11,
            "m33" => cfg.ctrl_m33,
            _ => continue,
        };
        set_value(&mut p, v);
        set.push(param.key);
    }
    // Every number of the oracle's controller reached a key (none silently missing).
    assert_eq!(set.len(), 22, "keys set: {set:?}");
    p.rbf = RbfParams {
        input_scale: cfg.input_scale,
        centers: cfg.centers.clone(),
        width: cfg.width,
    };
    let mut config = SimConfig::new(cfg.duration, cfg.step);
    config.task.z0 = cfg.z0;
    let mut controller = FtOrdcl::from_params(p, config.step).expect("valid parameters");
    let reference = Circle {
        radius: cfg.radius,
        angular_rate: cfg.angular_rate,
    };
    let mut rows = Rows::for_controller(&controller);
    let end = simulate(
        &plant,
        &reference,
        &mut controller,
        VesselState::from_array(cfg.initial),
        &config,
        &mut rows,
    )
    .expect("the run completes");
    assert!(end.is_completed(), "{end:?}");
    rows
}

/// Asserts that every column agrees to `1e-10` of its largest magnitude (see the module doc).
fn assert_agree(label: &str, cfg: &IndependentConfig) {
    let expected = oracle::simulate(cfg);
    let run = library_run(cfg);
    let names = run.names();
    assert_eq!(names, oracle::COLUMNS, "column order");
    let actual = &run.rows;
    assert_eq!(expected.len(), actual.len(), "{label}: row count");
    let mut worst = 0.0_f64;
    for c in 0..25 {
        let scale = expected
            .iter()
            .map(|r| r[c].abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        for (k, (e, a)) in expected.iter().zip(actual).enumerate() {
            assert_eq!(a.len(), 25, "{label}: row {k} length");
            let rel = (e[c] - a[c]).abs() / scale;
            worst = worst.max(rel);
            assert!(
                rel <= 1e-10,
                "{label}: column {} at row {k} (t = {}): oracle {} vs library {} (relative {rel:e})",
                names[c],
                e[0],
                e[c],
                a[c]
            );
        }
    }
    eprintln!("{label}: worst relative difference {worst:e}");
}

#[test]
fn reference_case1_both_schemes_agree() {
    assert_agree("case1 ft-ordcl", &IndependentConfig::case1());
    assert_agree("case1 ft-nn", &IndependentConfig::case1().ft_nn());
}

#[test]
fn reference_case2_both_schemes_agree() {
    assert_agree("case2 ft-ordcl", &IndependentConfig::case2());
    assert_agree("case2 ft-nn", &IndependentConfig::case2().ft_nn());
}

#[test]
fn other_initial_states_steps_and_windows_agree() {
    let mut cfg = IndependentConfig::case1();
    cfg.initial = [10.0, 205.0, 0.1, -0.5, 0.1, 0.005];
    cfg.step = 0.02;
    cfg.t_f = 0.2;
    cfg.duration = 120.0;
    // M = 2 at h = 0.02 (τ_d = 0.1 would make h γ k_w ‖p‖² pass 2: the update diverges).
    cfg.tau_d = 0.04;
    assert_agree("h = 0.02, other start", &cfg);

    let mut cfg = IndependentConfig::case2();
    cfg.step = 0.005;
    cfg.duration = 60.0;
    cfg.tau_d = 0.08; // M = 16
    cfg.t_f = 0.1;
    assert_agree("h = 0.005, M = 16", &cfg);
}

#[test]
fn other_gains_basis_and_parameter_error_agree() {
    let mut cfg = IndependentConfig::case1();
    cfg.duration = 150.0;
    cfg.z0 = 6.0;
    cfg.k_z1 = 0.1;
    cfg.k_z2 = 0.4;
    cfg.k_theta1 = 0.01;
    cfg.k_theta2 = 1.0;
    cfg.gamma_u = 50.0;
    cfg.k_wu = 20.0;
    cfg.k_wr = 80.0;
    cfg.vartheta_u = 1e-3;
    cfg.width = 2.0;
    cfg.input_scale = [3.0, 0.4, 0.15];
    cfg.centers = [vec![-1.5, 0.0, 1.5], vec![-1.0, 1.0], vec![-1.0, 0.0, 1.0]];
    // Plant differs from the controller's nominal model: +8 % m11, −5 % m33, stronger drag.
    cfg.m11 *= 1.08;
    cfg.m33 *= 0.95;
    cfg.f_scale = [1.3, 0.7, 2.0];
    cfg.dist_scale = 0.6;
    cfg.radius = 150.0;
    cfg.angular_rate = 0.025;
    assert_agree("other gains and basis", &cfg);
}
