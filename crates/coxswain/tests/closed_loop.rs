//! The reference closed loop (SPEC §9) of the library: both cases, both schemes, 300 s.
//!
//! Measured (and matched by the independent implementation): steady-state max |z_e| over the
//! last 100 s is 2.2e-3 / 2.7e-3 m for FT-ORDCL and 0.24 / 0.29 m for FT-NN (Cases 1 / 2);
//! max |θ_e| 1.9e-4 / 2.3e-4 vs 3.3e-3 / 4.0e-3 rad; RMS D_u error after 50 s 25 / 31 vs
//! 2487 / 2999 N. The bands below leave a factor ≥ 1.7 of margin on the worse scheme and
//! assert the paper's ordering with a factor of 10 (SPEC §11 says "two orders of magnitude").

mod common;

use common::{Rows, supply_plant};
use coxswain::prelude::*;

fn run(case: PaperCase, scheme: Scheme) -> (Metrics, Rows) {
    let plant = supply_plant(case);
    let config = SimConfig::new(300.0, 0.01);
    let mut c = FtOrdcl::from_params(FtOrdclParams::reference(scheme), config.step).unwrap();
    let mut m = MetricsAccumulator::new(&MetricsConfig::default(), config.step, config.steps);
    let mut rows = Rows::for_controller(&c);
    let end = simulate(
        &plant,
        &Circle::PAPER,
        &mut c,
        coxswain::PAPER_INITIAL_STATE,
        &config,
        (&mut m, &mut rows),
    )
    .expect("the reference run completes");
    assert_eq!(end, Termination::Completed { observed: 30_001 });
    assert_eq!(rows.rows.len(), 30_001);
    (m.finish(), rows)
}

#[test]
fn both_cases_both_schemes_track_and_ft_ordcl_is_better() {
    for case in [PaperCase::Case1, PaperCase::Case2] {
        let (a, rows_a) = run(case, Scheme::FtOrdcl);
        let (b, _) = run(case, Scheme::FtNn);
        for (label, m) in [("ft-ordcl", &a), ("ft-nn", &b)] {
            let z = m.ss_max_abs_z_e.unwrap();
            let t = m.ss_max_abs_theta_e.unwrap();
            assert!(z < 0.5, "{case:?} {label}: steady max |z_e| = {z}");
            assert!(t < 0.01, "{case:?} {label}: steady max |θ_e| = {t}");
        }
        let (za, zb) = (a.ss_max_abs_z_e.unwrap(), b.ss_max_abs_z_e.unwrap());
        assert!(za * 10.0 < zb, "{case:?}: steady |z_e| {za} vs {zb}");
        let (da, db) = (a.rms_D_u_error.unwrap(), b.rms_D_u_error.unwrap());
        assert!(da * 10.0 < db, "{case:?}: RMS D_u error {da} vs {db}");
        let (ra, rb) = (a.rms_D_r_error.unwrap(), b.rms_D_r_error.unwrap());
        assert!(ra < rb, "{case:?}: RMS D_r error {ra} vs {rb}");
        // FT-ORDCL settles into the ±0.1 m band; SPEC §11: it ends sailing astern at ≈ 4 m/s.
        assert!(a.settling_time_z_e.is_some_and(|t| t < 200.0), "{a:?}");
        let u = rows_a.col("u");
        let last = rows_a.rows.last().unwrap();
        assert!((last[u] + 4.0).abs() < 0.05, "final u = {}", last[u]);
        assert_eq!(rows_a.schema.len(), 25);
        assert!(
            rows_a
                .rows
                .iter()
                .all(|r| r.len() == 25 && r.iter().all(|v| v.is_finite()))
        );
    }
}

#[test]
fn two_runs_are_bit_identical() {
    let (m1, r1) = run(PaperCase::Case2, Scheme::FtOrdcl);
    let (m2, r2) = run(PaperCase::Case2, Scheme::FtOrdcl);
    assert_eq!(m1, m2);
    assert_eq!(r1.names(), r2.names());
    assert_eq!(r1.rows.len(), r2.rows.len());
    for (a, b) in r1.rows.iter().zip(&r2.rows) {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert_eq!(x.to_bits(), y.to_bits());
        }
    }
}

#[test]
fn plant_substeps_refine_the_plant_integration_only() {
    // With the inputs held, n RK4 steps of h/n integrate the same ODE more finely. RK4's
    // global error is O(h⁴): at h = 0.01 s against plant time constants ≥ 1 s it is ~1e-10
    // of the signals, so refining changes z_e by far less than 1e-6 m — but not by nothing,
    // which shows the substeps really run.
    let plant = supply_plant(PaperCase::Case1);
    let run = |substeps: usize| {
        let config = SimConfig {
            plant_substeps: substeps,
            ..SimConfig::new(60.0, 0.01)
        };
        let mut c =
            FtOrdcl::from_params(FtOrdclParams::reference(Scheme::FtOrdcl), config.step).unwrap();
        let mut rows = Rows::for_controller(&c);
        let end = simulate(
            &plant,
            &Circle::PAPER,
            &mut c,
            coxswain::PAPER_INITIAL_STATE,
            &config,
            &mut rows,
        )
        .unwrap();
        assert!(end.is_completed(), "{end:?}");
        rows
    };
    let (one, eight) = (run(1), run(8));
    let z = one.col("z_e");
    let t = one.col("t");
    let (one, eight) = (one.rows, eight.rows);
    assert_eq!(one.len(), eight.len());
    let worst = one
        .iter()
        .zip(&eight)
        .map(|(a, b)| (a[z] - b[z]).abs())
        .fold(0.0, f64::max);
    assert!(worst > 0.0 && worst < 1e-6, "max |Δz_e| = {worst}");
    // The controller still runs at t_k = k h: the time column is unchanged.
    assert!(one.iter().zip(&eight).all(|(a, b)| a[t] == b[t]));
}
