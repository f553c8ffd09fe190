//! Sanity tests of the independent oracle (`tests/common/independent.rs`) itself: it must
//! reproduce what SPEC §10–§11 say the reference configuration does before the library is
//! compared against it.
//!
//! Measured with the oracle (Case 1 / Case 2, last 100 s unless said):
//!
//! | quantity | FT-ORDCL | FT-NN |
//! |---|---|---|
//! | max abs z_e (m) | 2.213e-3 / 2.656e-3 | 2.416e-1 / 2.920e-1 |
//! | max abs θ_e (rad) | 1.900e-4 / 2.281e-4 | 3.325e-3 / 3.990e-3 |
//! | RMS(D_u − D̂_u), t > 50 s (N) | 2.547e1 / 3.054e1 | 2.487e3 / 2.999e3 |
//! | RMS(D_r − D̂_r), t > 50 s (N·m) | 2.636e3 / 3.163e3 | 3.412e4 / 4.095e4 |
//! | u(300 s) (m/s) | −3.9967 / −3.9964 | −3.9528 / −3.9434 |

mod common;

use common::independent::{COLUMNS, IndependentConfig, col, simulate};
use std::f64::consts::PI;
use std::sync::OnceLock;

type Rows = Vec<[f64; 25]>;

fn case1_ordcl() -> &'static Rows {
    static R: OnceLock<Rows> = OnceLock::new();
    R.get_or_init(|| simulate(&IndependentConfig::case1()))
}

fn case1_nn() -> &'static Rows {
    static R: OnceLock<Rows> = OnceLock::new();
    R.get_or_init(|| simulate(&IndependentConfig::case1().ft_nn()))
}

fn case2_ordcl() -> &'static Rows {
    static R: OnceLock<Rows> = OnceLock::new();
    R.get_or_init(|| simulate(&IndependentConfig::case2()))
}

fn case2_nn() -> &'static Rows {
    static R: OnceLock<Rows> = OnceLock::new();
    R.get_or_init(|| simulate(&IndependentConfig::case2().ft_nn()))
}

/// Rows of the last 100 s of the 300 s horizon (SPEC §12's steady-state window).
fn steady(rows: &Rows) -> impl Iterator<Item = &[f64; 25]> {
    rows.iter().filter(|r| r[col::T] >= 200.0)
}

fn steady_max_abs(rows: &Rows, c: usize) -> f64 {
    steady(rows).map(|r| r[c].abs()).fold(0.0, f64::max)
}

/// RMS of column `c_true` − column `c_hat` over t > 50 s (SPEC §12's default transient).
fn rms_err_after_50(rows: &Rows, c_true: usize, c_hat: usize) -> f64 {
    let e: Vec<f64> = rows
        .iter()
        .filter(|r| r[col::T] > 50.0)
        .map(|r| r[c_true] - r[c_hat])
        .collect();
    (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt()
}

fn smooth_sign(x: f64, iota: f64) -> f64 {
    x / (x * x + iota * iota).sqrt()
}

#[test]
fn first_row_has_no_learning_yet() {
    let cfg = IndependentConfig::case1();
    for rows in [case1_ordcl(), case1_nn()] {
        let r0 = &rows[0];
        assert_eq!(r0[col::T], 0.0);
        assert_eq!(&r0[col::X..=col::R], &cfg.initial[..]);
        assert_eq!(r0[col::E_U], 0.0);
        assert_eq!(r0[col::E_R], 0.0);
        assert_eq!(r0[col::W_U_NORM], 0.0);
        assert_eq!(r0[col::W_R_NORM], 0.0);
        assert_eq!(r0[col::D_U_HAT], 0.0);
        assert_eq!(r0[col::D_R_HAT], 0.0);
        // Desired point (0, 200); the rotation keeps the distance: z_s = √(20² + 10²).
        assert_eq!((r0[col::X_D], r0[col::Y_D]), (0.0, 200.0));
        assert!((r0[col::Z_E] - (500.0f64.sqrt() - 10.0)).abs() < 1e-12);
        // At rest, D_u(0) = τ_eu(0) = 2·10⁴ and D_r(0) = τ_er(0) = 10⁵(½ + √2/2) − 3·10⁵.
        assert!((r0[col::D_U] - 2.0e4).abs() < 1e-9);
        let d_r0 = 1.0e5 * (0.5 + 0.5 * 2.0f64.sqrt()) - 3.0e5;
        assert!((r0[col::D_R] - d_r0).abs() < 1e-8);
        // α̇(0) = 0 (filter starts at α(0)) and no estimate yet, so (18), (33) reduce to the
        // feedback terms.
        let u_e = r0[col::U_E];
        let r_e = r0[col::R_E];
        let tau_u = -cfg.k_u1 * smooth_sign(u_e, cfg.iota_u) - cfg.k_u2 * u_e;
        let tau_r = -cfg.k_r1 * smooth_sign(r_e, cfg.iota_r) - cfg.k_r2 * r_e;
        assert!((r0[col::TAU_U] - tau_u).abs() <= 1e-12 * tau_u.abs());
        assert!((r0[col::TAU_R] - tau_r).abs() <= 1e-12 * tau_r.abs());
        // u = r = 0, so u_e = −α_u and r_e = −α_r.
        assert_eq!(u_e, -r0[col::ALPHA_U]);
        assert_eq!(r_e, -r0[col::ALPHA_R]);
    }
}

#[test]
fn row_layout_and_time_grid() {
    assert_eq!(COLUMNS.len(), 25);
    assert_eq!(COLUMNS[col::E_R], "E_r");
    assert_eq!(COLUMNS[col::D_U_HAT], "D_u_hat");
    let cfg = IndependentConfig::case1();
    let rows = case1_ordcl();
    assert_eq!(rows.len(), 30_001);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[col::T], k as f64 * cfg.step);
        let w = cfg.angular_rate * r[col::T];
        assert_eq!(r[col::X_D], cfg.radius * w.sin());
        assert_eq!(r[col::Y_D], cfg.radius * w.cos());
    }
    assert!((rows.last().unwrap()[col::T] - 300.0).abs() < 1e-9);
}

#[test]
fn everything_stays_finite() {
    for rows in [case1_ordcl(), case1_nn(), case2_ordcl(), case2_nn()] {
        for r in rows {
            assert!(r.iter().all(|x| x.is_finite()), "non-finite row {r:?}");
        }
    }
}

/// Measured: Case 1 FT-ORDCL max |z_e| = 2.21e-3 m, max |θ_e| = 1.90e-4 rad over the last
/// 100 s. The bounds leave a factor ≈ 4.5–5 (a deterministic run only moves at rounding level),
/// are 10× inside SPEC §12's default settling bands (0.1 m, 0.01 rad), and are still below what
/// FT-NN reaches (0.24 m, 3.3e-3 rad), so the test would catch losing the recorded-data term.
#[test]
fn ft_ordcl_case1_converges() {
    let rows = case1_ordcl();
    let z = steady_max_abs(rows, col::Z_E);
    let th = steady_max_abs(rows, col::THETA_E);
    assert!(z < 1e-2, "steady max |z_e| = {z}");
    assert!(th < 1e-3, "steady max |theta_e| = {th}");
}

/// SPEC §11: the vessel settles sailing astern. The desired point travels a 200 m circle at
/// ω = 0.02 rad/s, i.e. Rω = 4 m/s; the vessel follows it z0 = 10 m away on a circle of
/// nearly the same radius (measured 199.83–199.89 m, so ω·199.86 ≈ 3.997 m/s), almost
/// without sideslip (|v| ≈ 0.04 m/s). Measured over the last 100 s: mean u = −3.9970 m/s,
/// u ∈ [−3.9978, −3.9962], mean r = −0.01998 rad/s (clockwise at ω).
#[test]
fn settles_sailing_astern_at_circle_speed() {
    for rows in [case1_ordcl(), case2_ordcl()] {
        let n = steady(rows).count() as f64;
        let mean_u = steady(rows).map(|r| r[col::U]).sum::<f64>() / n;
        let mean_r = steady(rows).map(|r| r[col::R]).sum::<f64>() / n;
        assert!((mean_u + 4.0).abs() < 0.02, "mean u = {mean_u}");
        assert!((mean_r + 0.02).abs() < 1e-3, "mean r = {mean_r}");
        for r in steady(rows) {
            assert!(
                (r[col::U] + 4.0).abs() < 0.05,
                "u = {} at t = {}",
                r[col::U],
                r[col::T]
            );
            let dist = (r[col::X].powi(2) + r[col::Y].powi(2)).sqrt();
            assert!(
                (dist - 200.0).abs() < 1.0,
                "|p| = {dist} at t = {}",
                r[col::T]
            );
        }
        let u_end = rows.last().unwrap()[col::U];
        assert!((u_end + 4.0).abs() < 0.01, "final u = {u_end}");
    }
}

/// SPEC §11: FT-ORDCL's steady z_e is about two orders of magnitude below FT-NN's.
/// Measured ratios of max |z_e| over the last 100 s: 109 (Case 1), 110 (Case 2); of
/// max |θ_e|: 17.5 and 17.5. Asserted: ≥ 10 for z_e, ≥ 5 for θ_e.
#[test]
fn ft_ordcl_tracks_far_better_than_ft_nn() {
    for (ordcl, nn) in [(case1_ordcl(), case1_nn()), (case2_ordcl(), case2_nn())] {
        let z_ratio = steady_max_abs(nn, col::Z_E) / steady_max_abs(ordcl, col::Z_E);
        let th_ratio = steady_max_abs(nn, col::THETA_E) / steady_max_abs(ordcl, col::THETA_E);
        assert!(z_ratio >= 10.0, "z_e ratio {z_ratio}");
        assert!(th_ratio >= 5.0, "theta_e ratio {th_ratio}");
    }
}

/// SPEC §11: the D̂_u error after the transient is about two orders of magnitude smaller with
/// FT-ORDCL. Measured RMS(D_u − D̂_u) for t > 50 s: 25.5 N vs 2487 N (ratio 98, Case 1) and
/// 30.5 N vs 2999 N (98, Case 2); RMS(D_r − D̂_r): 2.64e3 vs 3.41e4 N·m (12.9) and 3.16e3 vs
/// 4.09e4 N·m (12.9). Asserted: ≥ 10 for D_u, ≥ 5 for D_r.
#[test]
fn ft_ordcl_estimates_lumped_unknowns_better() {
    for (ordcl, nn) in [(case1_ordcl(), case1_nn()), (case2_ordcl(), case2_nn())] {
        let u_ratio = rms_err_after_50(nn, col::D_U, col::D_U_HAT)
            / rms_err_after_50(ordcl, col::D_U, col::D_U_HAT);
        let r_ratio = rms_err_after_50(nn, col::D_R, col::D_R_HAT)
            / rms_err_after_50(ordcl, col::D_R, col::D_R_HAT);
        assert!(u_ratio >= 10.0, "D_u RMS error ratio {u_ratio}");
        assert!(r_ratio >= 5.0, "D_r RMS error ratio {r_ratio}");
    }
}

/// The logged D and τ are what drives the plant: m11 u̇ = D_u + τ_u (1d), m33 ṙ = D_r + τ_r (1f).
/// Over one step τ is held, so (u_{k+1} − u_k)/h = [½(D_u(k) + D_u(k+1)) + τ_u(k)]/m11 up to
/// the O(h²) trapezoid error. Measured worst residual: 1.7e-6 of max |u̇| (at t = 0.06 s),
/// 1.9e-7 of max |ṙ|; asserted 2e-5.
#[test]
fn logged_lumped_unknowns_and_inputs_drive_the_plant() {
    let cfg = IndependentConfig::case1();
    let h = cfg.step;
    for rows in [case1_ordcl(), case1_nn()] {
        let mut res = [0.0f64; 2];
        let mut scale = [0.0f64; 2];
        for pair in rows.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            for (i, (c, cd, ct, m)) in [
                (col::U, col::D_U, col::TAU_U, cfg.m11),
                (col::R, col::D_R, col::TAU_R, cfg.m33),
            ]
            .into_iter()
            .enumerate()
            {
                let fd = (b[c] - a[c]) / h;
                let model = (0.5 * (a[cd] + b[cd]) + a[ct]) / m;
                res[i] = res[i].max((fd - model).abs());
                scale[i] = scale[i].max(model.abs());
            }
        }
        assert!(
            res[0] < 2e-5 * scale[0],
            "surge residual {} of {}",
            res[0],
            scale[0]
        );
        assert!(
            res[1] < 2e-5 * scale[1],
            "yaw residual {} of {}",
            res[1],
            scale[1]
        );
    }
}

/// The closed-loop error dynamics (14) ż_e = −k_z1 S(z_e) − k_z2 z_e + u_e cos θ_e and
/// (29) θ̇_e = −r_e − k_θ1 S(θ_e) − k_θ2 θ_e, checked by central differences of the logged
/// z_e, θ_e for t > 1 s. Measured worst residuals: 1.1e-5 m/s and 7.4e-7 rad/s (ż_e reaches
/// several m/s in the transient); asserted 1e-4 and 1e-5.
#[test]
fn error_dynamics_14_and_29_hold() {
    let cfg = IndependentConfig::case1();
    let h = cfg.step;
    for rows in [case1_ordcl(), case1_nn()] {
        let mut res_z = 0.0f64;
        let mut res_th = 0.0f64;
        for w in rows.windows(3) {
            let (prev, cur, next) = (&w[0], &w[1], &w[2]);
            if cur[col::T] <= 1.0 {
                continue;
            }
            let z = cur[col::Z_E];
            let th = cur[col::THETA_E];
            assert!(th.abs() < PI / 2.0, "theta_e = {th}");
            let z_dot = (next[col::Z_E] - prev[col::Z_E]) / (2.0 * h);
            let th_dot = (next[col::THETA_E] - prev[col::THETA_E]) / (2.0 * h);
            let z_model =
                -cfg.k_z1 * smooth_sign(z, cfg.iota_z) - cfg.k_z2 * z + cur[col::U_E] * th.cos(); // (14)
            let th_model =
                -cur[col::R_E] - cfg.k_theta1 * smooth_sign(th, cfg.iota_theta) - cfg.k_theta2 * th; // (29)
            res_z = res_z.max((z_dot - z_model).abs());
            res_th = res_th.max((th_dot - th_model).abs());
        }
        assert!(res_z < 1e-4, "(14) residual {res_z}");
        assert!(res_th < 1e-5, "(29) residual {res_th}");
    }
}

/// The k = 0 window is empty (p = A = E = 0); from k = 1 on E is non-zero with FT-ORDCL, and
/// the recorded-data term makes the weights grow far beyond FT-NN's (measured max ‖Ŵ_u‖:
/// 2.47e5 vs 6.00e3; max ‖Ŵ_r‖: 3.62e6 vs 97.5). SPEC §10: weights and inputs stay bounded;
/// measured, none of ‖Ŵ_u‖, ‖Ŵ_r‖, |τ_u|, |τ_r| has a larger maximum over [200, 300] s than
/// over [100, 200) s by more than 0.005 % (τ_u, FT-ORDCL); asserted ≤ 5 %.
#[test]
fn recorded_data_term_is_active_and_bounded() {
    let o = case1_ordcl();
    let n = case1_nn();
    assert!(o[1][col::E_U] != 0.0 && o[1][col::E_R] != 0.0);
    let max = |rows: &Rows, c: usize| rows.iter().map(|r| r[c]).fold(0.0, f64::max);
    assert!(max(o, col::W_U_NORM) > 10.0 * max(n, col::W_U_NORM));
    assert!(max(o, col::W_R_NORM) > 10.0 * max(n, col::W_R_NORM));
    for rows in [case1_ordcl(), case1_nn(), case2_ordcl(), case2_nn()] {
        for c in [col::W_U_NORM, col::W_R_NORM, col::TAU_U, col::TAU_R] {
            let middle = rows
                .iter()
                .filter(|r| r[col::T] >= 100.0 && r[col::T] < 200.0)
                .map(|r| r[c].abs())
                .fold(0.0, f64::max);
            let last = steady_max_abs(rows, c);
            assert!(
                last <= 1.05 * middle,
                "{}: {last} after {middle}",
                COLUMNS[c]
            );
        }
    }
}
