//! SPEC §4–6 identities checked on the library along a simulated closed-loop trajectory:
//! (5), (11) and (27) against central finite differences of z_e and θ_e, and (14), (29) from
//! the virtual controls.
//!
//! Central differences over ±h of a C² signal have error h²/6·|f'''|; along the reference
//! run (h = 0.01 s, signals with time scales ≥ 1 s) that is ≲ 1e-5 of the rate's magnitude, so
//! residuals are bounded by 1e-4 × (1 + the largest rate) — loose enough for the difference
//! error, five orders tighter than any sign or factor slip (which moves rates by O(1)).
//! The first second is skipped: the α̇ filter's start-up makes ż_e steep there.

mod common;

use common::{Keep, KeptRecord, supply_plant};
use coxswain::control::smooth_sign;
use coxswain::guidance::TrackingError;
use coxswain::prelude::*;

fn trajectory(case: PaperCase, duration: f64) -> (Keep, FtOrdclParams, f64) {
    let plant = supply_plant(case);
    let config = SimConfig::new(duration, 0.01);
    assert_eq!(config.task.z0, 10.0);
    let params = FtOrdclParams::reference(Scheme::FtOrdcl);
    let mut c = FtOrdcl::from_params(params.clone(), config.step).unwrap();
    let mut keep = Keep::for_controller(&c);
    let end = simulate(
        &plant,
        &Circle::PAPER,
        &mut c,
        coxswain::PAPER_INITIAL_STATE,
        &config,
        &mut keep,
    )
    .unwrap();
    assert!(end.is_completed(), "{end:?}");
    (keep, params, config.step)
}

#[test]
fn polar_form_5_reconstructs_body_frame_errors() {
    let (keep, _, _) = trajectory(PaperCase::Case1, 60.0);
    for r in &keep.records {
        let te = r.tracking;
        let (s, c) = te.theta_e.sin_cos();
        // (5a), (5b): x_e = z_s cos θ_e, y_e = z_s sin θ_e; z_s ~ 10–30 m here.
        assert!(
            (te.x_e - te.z_s * c).abs() < 1e-12 * (1.0 + te.z_s),
            "{te:?}"
        );
        assert!(
            (te.y_e - te.z_s * s).abs() < 1e-12 * (1.0 + te.z_s),
            "{te:?}"
        );
        assert!((te.z_e - (te.z_s - 10.0)).abs() < 1e-12 * te.z_s);
        // (2): the body-frame error is the earth-frame error rotated by −φ (norm preserved).
        let d = (r.state.x - r.reference.x_d).hypot(r.state.y - r.reference.y_d);
        assert!((d - te.z_s).abs() < 1e-12 * (1.0 + d));
    }
}

fn central_rate(records: &[KeptRecord], k: usize, h: f64, f: impl Fn(&KeptRecord) -> f64) -> f64 {
    (f(&records[k + 1]) - f(&records[k - 1])) / (2.0 * h)
}

#[test]
fn error_dynamics_11_and_27_match_finite_differences() {
    for case in [PaperCase::Case1, PaperCase::Case2] {
        let (keep, _, h) = trajectory(case, 120.0);
        let records = &keep.records;
        let mut worst = [0.0_f64; 2];
        let mut scale = [0.0_f64; 2];
        for k in 100..records.len() - 1 {
            let r = &records[k];
            let te = TrackingError::new(&r.state, &r.reference, 10.0);
            let fd_z = central_rate(records, k, h, |r| r.tracking.z_e);
            let fd_t = central_rate(records, k, h, |r| r.tracking.theta_e);
            let z_dot = te.z_e_rate(&r.state); // (11)
            let t_dot = te.theta_e_rate(&r.state); // (27)
            worst[0] = worst[0].max((fd_z - z_dot).abs());
            worst[1] = worst[1].max((fd_t - t_dot).abs());
            scale[0] = scale[0].max(z_dot.abs());
            scale[1] = scale[1].max(t_dot.abs());
        }
        assert!(
            worst[0] < 1e-4 * (1.0 + scale[0]),
            "(11) {case:?}: {worst:?} {scale:?}"
        );
        assert!(
            worst[1] < 1e-4 * (1.0 + scale[1]),
            "(27) {case:?}: {worst:?} {scale:?}"
        );
    }
}

#[test]
fn closed_loop_error_equations_14_and_29_hold_with_the_virtual_controls() {
    let (keep, p, _) = trajectory(PaperCase::Case1, 60.0);
    let g = &p.guidance;
    let (u_e, r_e) = (keep.channel("u_e"), keep.channel("r_e"));
    for r in &keep.records {
        let (u_e, r_e) = (r.diagnostics[u_e], r.diagnostics[r_e]);
        let te = r.tracking;
        let (c, _) = (te.cos_theta_e, te.sin_theta_e);
        // (14): ż_e = −k_z1 S(z_e) − k_z2 z_e + u_e cos θ_e, with ż_e from (11).
        let lhs = te.z_e_rate(&r.state);
        let rhs = -g.k_z1 * smooth_sign(te.z_e, g.iota_z) - g.k_z2 * te.z_e + u_e * c;
        assert!(
            (lhs - rhs).abs() < 1e-9 * (1.0 + lhs.abs()),
            "(14): {lhs} vs {rhs}"
        );
        // (29): θ̇_e = −r_e − k_θ1 S(θ_e) − k_θ2 θ_e, with θ̇_e from (27).
        let lhs = te.theta_e_rate(&r.state);
        let rhs =
            -r_e - g.k_theta1 * smooth_sign(te.theta_e, g.iota_theta) - g.k_theta2 * te.theta_e;
        assert!(
            (lhs - rhs).abs() < 1e-9 * (1.0 + lhs.abs()),
            "(29): {lhs} vs {rhs}"
        );
    }
}

#[test]
fn the_error_transformation_of_a_known_configuration() {
    // Vessel at the origin heading along +x, desired point 3 m behind and 4 m to port:
    // x − x_d = 3, y − y_d = −4 ⇒ x_e = 3, y_e = −4, z_s = 5, θ_e = atan2(−4, 3).
    let state = VesselState::default();
    let reference = ReferenceSample {
        x_d: -3.0,
        y_d: 4.0,
        x_d_dot: 1.0,
        y_d_dot: 2.0,
        ..Default::default()
    };
    let te = TrackingError::new(&state, &reference, 2.0);
    assert_eq!((te.x_e, te.y_e, te.z_s, te.z_e), (3.0, -4.0, 5.0, 3.0));
    assert!((te.theta_e - (-4.0_f64).atan2(3.0)).abs() < 1e-15);
    // (12) with φ = 0: ζ1 = −ẋ_d, ζ2 = −ẏ_d.
    assert_eq!((te.zeta1, te.zeta2), (-1.0, -2.0));
}
