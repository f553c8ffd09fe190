//! A deliberately naive, self-contained implementation of the SPEC §9 closed loop
//! (FT-ORDCL and FT-NN driving the supply vessel of SPEC §1), used by the tests as an
//! oracle that the optimised library must agree with.
//!
//! It depends on nothing but `std` and on nothing in the `coxswain` library. It is written
//! for readability, not speed:
//!
//! * the RBF basis is evaluated with one `exp` per node of the full squared distance
//!   (no factorisation per dimension);
//! * the whole history of recorded samples is kept and the recorded-data window (21), (22)
//!   is re-summed from scratch by the trapezoid rule at every step (O(M·N), no ring buffer,
//!   no running sums);
//! * time is never accumulated: t_k = k·h.
//!
//! Equation numbers `(n)` are the paper's, as reconstructed in SPEC.md.

use std::f64::consts::PI;

/// Names of the columns of one row returned by [`simulate`], in order.
pub const COLUMNS: [&str; 25] = [
    "t", "x", "y", "phi", "u", "v", "r", "x_d", "y_d", "z_e", "theta_e", "u_e", "r_e", "alpha_u",
    "alpha_r", "tau_u", "tau_r", "D_u", "D_u_hat", "D_r", "D_r_hat", "W_u_norm", "W_r_norm", "E_u",
    "E_r",
];

/// Column indices of a row returned by [`simulate`] (same order as [`COLUMNS`]).
pub mod col {
    /// Time t_k = k·h (s).
    pub const T: usize = 0;
    /// Earth-frame x (m).
    pub const X: usize = 1;
    /// Earth-frame y (m).
    pub const Y: usize = 2;
    /// Heading φ (rad).
    pub const PHI: usize = 3;
    /// Surge velocity u (m/s).
    pub const U: usize = 4;
    /// Sway velocity v (m/s).
    pub const V: usize = 5;
    /// Yaw rate r (rad/s).
    pub const R: usize = 6;
    /// Desired x_d (m).
    pub const X_D: usize = 7;
    /// Desired y_d (m).
    pub const Y_D: usize = 8;
    /// Distance error z_e = z_s − z0 (m).
    pub const Z_E: usize = 9;
    /// Bearing error θ_e (rad).
    pub const THETA_E: usize = 10;
    /// Surge velocity error u_e = u − α_u.
    pub const U_E: usize = 11;
    /// Yaw-rate error r_e = r − α_r.
    pub const R_E: usize = 12;
    /// Virtual surge control α_u (13).
    pub const ALPHA_U: usize = 13;
    /// Virtual yaw-rate control α_r (28).
    pub const ALPHA_R: usize = 14;
    /// Surge force τ_u (18).
    pub const TAU_U: usize = 15;
    /// Yaw moment τ_r (33).
    pub const TAU_R: usize = 16;
    /// True lumped surge unknown D_u (42a).
    pub const D_U: usize = 17;
    /// Estimate Ŵ_uᵀΦ + d̂_u.
    pub const D_U_HAT: usize = 18;
    /// True lumped yaw unknown D_r (42b).
    pub const D_R: usize = 19;
    /// Estimate Ŵ_rᵀΦ + d̂_r.
    pub const D_R_HAT: usize = 20;
    /// ‖Ŵ_u‖ (Euclidean).
    pub const W_U_NORM: usize = 21;
    /// ‖Ŵ_r‖ (Euclidean).
    pub const W_R_NORM: usize = 22;
    /// Prediction error E_u (20).
    pub const E_U: usize = 23;
    /// Prediction error E_r (35).
    pub const E_R: usize = 24;
}

/// Every number the closed loop uses. Units as in SPEC §1 and §9.
#[derive(Debug, Clone, PartialEq)]
pub struct IndependentConfig {
    // ---- plant (SPEC §1) ----
    /// Plant surge mass m11 (kg).
    pub m11: f64,
    /// Plant sway mass m22 (kg).
    pub m22: f64,
    /// Plant yaw inertia m33 (kg·m²).
    pub m33: f64,
    /// Plant surge damping d11 (kg/s).
    pub d11: f64,
    /// Plant sway damping d22 (kg/s).
    pub d22: f64,
    /// Plant yaw damping d33 (kg·m²/s).
    pub d33: f64,

    // ---- what the controller believes (SPEC §1: it knows m11 and m33 only) ----
    /// Controller's nominal m11, used in (18), (22), (25).
    pub ctrl_m11: f64,
    /// Controller's nominal m33, used in (33), (37), (40).
    pub ctrl_m33: f64,

    /// Initial state (x, y, φ, u, v, r).
    pub initial: [f64; 6],
    /// Step h (s): controller period and RK4 step.
    pub step: f64,
    /// Horizon T (s); N = round(T/h) steps.
    pub duration: f64,

    // ---- reference (SPEC §3): x_d = R sin(ωt), y_d = R cos(ωt) ----
    /// Circle radius R (m).
    pub radius: f64,
    /// Angular rate ω (rad/s).
    pub angular_rate: f64,

    // ---- uncertainty and disturbance (SPEC §2) ----
    /// Multipliers of the Case-1 terms f_u = 0.2 d11|u|u, f_v = 0.2 d22|v|v, f_r = 0.2|r|r.
    pub f_scale: [f64; 3],
    /// Multiplier of every coefficient (biases included) of the Case-1 τ_e.
    pub dist_scale: f64,

    // ---- gains (SPEC §9) ----
    /// Design distance z0 (m).
    pub z0: f64,
    /// k_z1 of (13).
    pub k_z1: f64,
    /// k_z2 of (13).
    pub k_z2: f64,
    /// ι_z of (13).
    pub iota_z: f64,
    /// k_θ1 of (28).
    pub k_theta1: f64,
    /// k_θ2 of (28).
    pub k_theta2: f64,
    /// ι_θ of (28).
    pub iota_theta: f64,
    /// k_u1 of (18).
    pub k_u1: f64,
    /// k_u2 of (18).
    pub k_u2: f64,
    /// ι_u of (18).
    pub iota_u: f64,
    /// k_r1 of (33).
    pub k_r1: f64,
    /// k_r2 of (33).
    pub k_r2: f64,
    /// ι_r of (33).
    pub iota_r: f64,
    /// γ_u of (24).
    pub gamma_u: f64,
    /// γ_r of (39).
    pub gamma_r: f64,
    /// k_wu of (24) (0 for FT-NN).
    pub k_wu: f64,
    /// k_wr of (39) (0 for FT-NN).
    pub k_wr: f64,
    /// Leakage ϑ_u of (24).
    pub vartheta_u: f64,
    /// Leakage ϑ_r of (39).
    pub vartheta_r: f64,
    /// Recorded-data window τ_d (s); M = round(τ_d/h) intervals.
    pub tau_d: f64,
    /// Time constant T_f of the differentiating filters (s).
    pub t_f: f64,

    // ---- RBF network (SPEC §9) ----
    /// X = (u / s0, v / s1, r / s2).
    pub input_scale: [f64; 3],
    /// Per-dimension grid values; the centres are the full tensor grid.
    pub centers: [Vec<f64>; 3],
    /// Width b of Φ_h(X) = exp(−‖X − c_h‖² / b²).
    pub width: f64,
}

impl IndependentConfig {
    /// SPEC Case 1 with FT-ORDCL and the reference configuration of SPEC §9.
    pub fn case1() -> Self {
        let m11 = 120.0e3;
        let m33 = 636.0e5;
        IndependentConfig {
            m11,
            m22: 177.9e3,
            m33,
            d11: 215.0e2,
            d22: 147.0e3,
            d33: 802.0e4,
            ctrl_m11: m11,
            ctrl_m33: m33,
            initial: [20.0, 190.0, -0.02 * PI, 0.0, 0.0, 0.0],
            step: 0.01,
            duration: 300.0,
            radius: 200.0,
            angular_rate: 0.02,
            f_scale: [1.0, 1.0, 1.0],
            dist_scale: 1.0,
            z0: 10.0,
            k_z1: 0.02,
            k_z2: 0.55,
            iota_z: 0.2,
            k_theta1: 0.001,
            k_theta2: 0.8,
            iota_theta: 0.3,
            k_u1: 5.0,
            k_u2: 6.5e3,
            iota_u: 0.2,
            k_r1: 3.0,
            k_r2: 3.18e6,
            iota_r: 0.3,
            gamma_u: 100.0,
            gamma_r: 10.0,
            k_wu: 50.0,
            k_wr: 50.0,
            vartheta_u: 1.0e-4,
            vartheta_r: 1.0e-4,
            tau_d: 0.05,
            t_f: 0.05,
            input_scale: [2.5, 0.5, 0.1],
            centers: [
                vec![-2.0, -1.0, 0.0, 1.0, 2.0],
                vec![-1.0, 0.0, 1.0],
                vec![-1.0, 0.0, 1.0],
            ],
            width: 1.5,
        }
    }

    /// SPEC Case 2: f 10 % larger, every τ_e coefficient ×1.2; otherwise Case 1.
    pub fn case2() -> Self {
        IndependentConfig {
            f_scale: [1.1, 1.1, 1.1],
            dist_scale: 1.2,
            ..Self::case1()
        }
    }

    /// The FT-NN baseline (SPEC §8): the same controller with k_wu = k_wr = 0.
    pub fn ft_nn(mut self) -> Self {
        self.k_wu = 0.0;
        self.k_wr = 0.0;
        self
    }
}

/// S_ι(x) = x / √(x² + ι²), SPEC §5.
fn smooth_sign(x: f64, iota: f64) -> f64 {
    x / (x * x + iota * iota).sqrt()
}

/// Desired trajectory and its first two derivatives at t, SPEC §3:
/// returns (x_d, y_d, ẋ_d, ẏ_d, ẍ_d, ÿ_d).
fn reference(cfg: &IndependentConfig, t: f64) -> [f64; 6] {
    let rad = cfg.radius;
    let w = cfg.angular_rate;
    let s = (w * t).sin();
    let c = (w * t).cos();
    [
        rad * s,          // x_d = R sin(ωt)
        rad * c,          // y_d = R cos(ωt)
        rad * w * c,      // ẋ_d
        -rad * w * s,     // ẏ_d
        -rad * w * w * s, // ẍ_d
        -rad * w * w * c, // ÿ_d
    ]
}

/// Uncertain dynamics f = (f_u, f_v, f_r), SPEC §2 (Case 1 terms times `f_scale`).
fn uncertainty(cfg: &IndependentConfig, s: &[f64; 6]) -> [f64; 3] {
    let (u, v, r) = (s[3], s[4], s[5]);
    [
        cfg.f_scale[0] * 0.2 * cfg.d11 * u.abs() * u, // f_u = 0.2 d11 |u| u
        cfg.f_scale[1] * 0.2 * cfg.d22 * v.abs() * v, // f_v = 0.2 d22 |v| v
        cfg.f_scale[2] * 0.2 * r.abs() * r,           // f_r = 0.2 |r| r (as printed)
    ]
}

/// External disturbance τ_e = (τ_eu, τ_ev, τ_er) at t, SPEC §2 (every Case 1 coefficient
/// times `dist_scale`).
fn disturbance(cfg: &IndependentConfig, t: f64) -> [f64; 3] {
    let k = cfg.dist_scale;
    [
        // τ_eu = 10⁴ sin(0.3t − π/4) + 10⁴ cos(0.2t + π/4) + 2·10⁴
        k * 1.0e4 * (0.3 * t - PI / 4.0).sin() + k * 1.0e4 * (0.2 * t + PI / 4.0).cos() + k * 2.0e4,
        // τ_ev = 10³ sin(0.2t − π/4) + 10³ cos(0.3t − π/4) + 3·10³
        k * 1.0e3 * (0.2 * t - PI / 4.0).sin() + k * 1.0e3 * (0.3 * t - PI / 4.0).cos() + k * 3.0e3,
        // τ_er = 10⁵ sin(0.2t + π/6) + 10⁵ cos(0.5t − π/4) − 3·10⁵
        k * 1.0e5 * (0.2 * t + PI / 6.0).sin() + k * 1.0e5 * (0.5 * t - PI / 4.0).cos() - k * 3.0e5,
    ]
}

/// Right-hand side of the vessel model (1a)–(1f) with the plant's parameters.
fn plant_rhs(cfg: &IndependentConfig, t: f64, s: &[f64; 6], tau_u: f64, tau_r: f64) -> [f64; 6] {
    let (phi, u, v, r) = (s[2], s[3], s[4], s[5]);
    let f = uncertainty(cfg, s);
    let te = disturbance(cfg, t);
    [
        u * phi.cos() - v * phi.sin(), // (1a) ẋ
        u * phi.sin() + v * phi.cos(), // (1b) ẏ
        r,                             // (1c) φ̇
        (cfg.m22 * v * r - cfg.d11 * u + tau_u + f[0] + te[0]) / cfg.m11, // (1d) u̇
        (-cfg.m11 * u * r - cfg.d22 * v + f[1] + te[1]) / cfg.m22, // (1e) v̇
        ((cfg.m11 - cfg.m22) * u * v - cfg.d33 * r + tau_r + f[2] + te[2]) / cfg.m33, // (1f) ṙ
    ]
}

/// True lumped unknowns (D_u, D_r) of (42a), (42b) at (s, t), with the plant's parameters.
fn lumped_unknowns(cfg: &IndependentConfig, t: f64, s: &[f64; 6]) -> (f64, f64) {
    let (u, v, r) = (s[3], s[4], s[5]);
    let f = uncertainty(cfg, s);
    let te = disturbance(cfg, t);
    let d_u = cfg.m22 * v * r - cfg.d11 * u + f[0] + te[0]; // (42a)
    let d_r = (cfg.m11 - cfg.m22) * u * v - cfg.d33 * r + f[2] + te[2]; // (42b)
    (d_u, d_r)
}

/// One classical RK4 step of the plant over [t, t + h] with τ held constant (SPEC §9).
fn rk4_step(cfg: &IndependentConfig, t: f64, s: &[f64; 6], tau_u: f64, tau_r: f64) -> [f64; 6] {
    let h = cfg.step;
    let add = |a: &[f64; 6], b: &[f64; 6], c: f64| -> [f64; 6] {
        let mut out = [0.0; 6];
        for i in 0..6 {
            out[i] = a[i] + c * b[i];
        }
        out
    };
    let k1 = plant_rhs(cfg, t, s, tau_u, tau_r);
    let k2 = plant_rhs(cfg, t + 0.5 * h, &add(s, &k1, 0.5 * h), tau_u, tau_r);
    let k3 = plant_rhs(cfg, t + 0.5 * h, &add(s, &k2, 0.5 * h), tau_u, tau_r);
    let k4 = plant_rhs(cfg, t + h, &add(s, &k3, h), tau_u, tau_r);
    let mut out = [0.0; 6];
    for i in 0..6 {
        out[i] = s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

/// All RBF centres: the full tensor grid of the per-dimension values, the first dimension
/// (u) varying slowest, the last (r) fastest.
fn grid_centres(cfg: &IndependentConfig) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for &c0 in &cfg.centers[0] {
        for &c1 in &cfg.centers[1] {
            for &c2 in &cfg.centers[2] {
                out.push([c0, c1, c2]);
            }
        }
    }
    out
}

/// Φ_h(X) = exp(−‖X − c_h‖² / b²) for every centre, X = (u/2.5, v/0.5, r/0.1) (SPEC §9).
/// One `exp` per node of the summed squared distance.
fn basis(cfg: &IndependentConfig, centres: &[[f64; 3]], u: f64, v: f64, r: f64) -> Vec<f64> {
    let x = [
        u / cfg.input_scale[0],
        v / cfg.input_scale[1],
        r / cfg.input_scale[2],
    ];
    let b2 = cfg.width * cfg.width;
    centres
        .iter()
        .map(|c| {
            let d0 = x[0] - c[0];
            let d1 = x[1] - c[1];
            let d2 = x[2] - c[2];
            (-(d0 * d0 + d1 * d1 + d2 * d2) / b2).exp()
        })
        .collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// What is recorded at each step for the window integrals (21), (22), (36), (37).
struct Sample {
    /// Φ(X) at that instant.
    phi: Vec<f64>,
    /// Integrand of (22): Ŵ_uᵀΦ + d̂_u + k_u1 S_ιu(u_e) + k_u2 u_e, that instant's values.
    g_u: f64,
    /// Integrand of (37): Ŵ_rᵀΦ + d̂_r + k_r1 S_ιr(r_e) + k_r2 r_e, that instant's values.
    g_r: f64,
    /// u_e at that instant.
    u_e: f64,
    /// r_e at that instant.
    r_e: f64,
}

/// Runs the SPEC §9 closed loop and returns one row per step k = 0..=N (columns as in
/// [`COLUMNS`]). Row k holds the state s_k and everything the controller computes from it;
/// at k = N the controller runs but the plant is not advanced.
pub fn simulate(cfg: &IndependentConfig) -> Vec<[f64; 25]> {
    let h = cfg.step;
    let n_steps = (cfg.duration / h).round() as usize; // N = round(T/h)
    let m_window = (cfg.tau_d / h).round() as usize; // M = round(τ_d/h) intervals
    let centres = grid_centres(cfg);
    let n_nodes = centres.len();
    let cm11 = cfg.ctrl_m11;
    let cm33 = cfg.ctrl_m33;

    // Plant state s = (x, y, φ, u, v, r).
    let mut s = cfg.initial;
    // Controller state: weights, observer states, filter states.
    let mut w_u = vec![0.0; n_nodes]; // Ŵ_u(0) = 0
    let mut w_r = vec![0.0; n_nodes]; // Ŵ_r(0) = 0
    let mut sigma_u = cm11 * s[3]; // σ_u(0) = m11 u(0), so d̂_u(0) = 0
    let mut sigma_r = cm33 * s[5]; // σ_r(0) = m33 r(0), so d̂_r(0) = 0
    let mut filter_u: Option<f64> = None; // a_u, set to α_u(0) at k = 0
    let mut filter_r: Option<f64> = None; // a_r, set to α_r(0) at k = 0

    let mut history: Vec<Sample> = Vec::with_capacity(n_steps + 1);
    let mut rows: Vec<[f64; 25]> = Vec::with_capacity(n_steps + 1);

    for k in 0..=n_steps {
        // ---- (1) measure s_k and the reference at t_k ----
        let t = k as f64 * h; // never accumulated
        let [x, y, phi, u, v, r] = s;
        let [x_d, y_d, xd_dot, yd_dot, _xd_ddot, _yd_ddot] = reference(cfg, t);

        // ---- (2) error transformation (2)–(5), feed-forward terms, virtual controls ----
        let (sin_phi, cos_phi) = (phi.sin(), phi.cos());
        let x_e = (x - x_d) * cos_phi + (y - y_d) * sin_phi; // (2)
        let y_e = -(x - x_d) * sin_phi + (y - y_d) * cos_phi; // (2)
        let z_s = (x_e * x_e + y_e * y_e).sqrt(); // (3)
        let z_e = z_s - cfg.z0; // (4)
        let theta_e = y_e.atan2(x_e); // (5)
        let zeta1 = -xd_dot * cos_phi - yd_dot * sin_phi; // ζ1, below (11)
        let zeta2 = xd_dot * sin_phi - yd_dot * cos_phi; // ζ2, below (11)
        let (sin_th, cos_th) = (theta_e.sin(), theta_e.cos());

        // (13)
        let alpha_u = (-cfg.k_z1 * smooth_sign(z_e, cfg.iota_z)
            - cfg.k_z2 * z_e
            - v * sin_th
            - zeta1 * cos_th
            - zeta2 * sin_th)
            / cos_th;
        // (28)
        let alpha_r = cfg.k_theta1 * smooth_sign(theta_e, cfg.iota_theta)
            + cfg.k_theta2 * theta_e
            + (-u * sin_th + v * cos_th - zeta1 * sin_th + zeta2 * cos_th) / z_s;

        // α̇ from the first-order differentiating filters (SPEC §9): a(0) = α(0),
        // α̇ ≈ (α − a)/T_f.
        let a_u = *filter_u.get_or_insert(alpha_u);
        let a_r = *filter_r.get_or_insert(alpha_r);
        let alpha_u_dot = (alpha_u - a_u) / cfg.t_f;
        let alpha_r_dot = (alpha_r - a_r) / cfg.t_f;

        let u_e = u - alpha_u; // SPEC §6
        let r_e = r - alpha_r; // SPEC §6

        // ---- (3) basis, observers, control laws ----
        let phi_x = basis(cfg, &centres, u, v, r); // Φ_u = Φ_r = Φ(X)
        let d_hat_u = cm11 * u - sigma_u; // (25a)
        let d_hat_r = cm33 * r - sigma_r; // (40a)
        let nn_u = dot(&w_u, &phi_x); // Ŵ_uᵀΦ_u
        let nn_r = dot(&w_r, &phi_x); // Ŵ_rᵀΦ_r

        // (18)
        let tau_u = -cfg.k_u1 * smooth_sign(u_e, cfg.iota_u) - cfg.k_u2 * u_e - nn_u - d_hat_u
            + cm11 * alpha_u_dot;
        // (33)
        let tau_r = -cfg.k_r1 * smooth_sign(r_e, cfg.iota_r) - cfg.k_r2 * r_e - nn_r - d_hat_r
            + cm33 * alpha_r_dot;

        // ---- (4) record the sample; p, A, E over the window ----
        history.push(Sample {
            phi: phi_x.clone(),
            // integrand of (22)
            g_u: nn_u + d_hat_u + cfg.k_u1 * smooth_sign(u_e, cfg.iota_u) + cfg.k_u2 * u_e,
            // integrand of (37), the yaw counterpart of (22)
            g_r: nn_r + d_hat_r + cfg.k_r1 * smooth_sign(r_e, cfg.iota_r) + cfg.k_r2 * r_e,
            u_e,
            r_e,
        });
        // The last M + 1 samples (current included), or all of them while fewer exist.
        let first = k.saturating_sub(m_window);
        let window = &history[first..=k];
        let mut p = vec![0.0; n_nodes]; // p_u = p_r, (21), (36)
        let mut int_g_u = 0.0;
        let mut int_g_r = 0.0;
        for pair in window.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            for (i, p_i) in p.iter_mut().enumerate() {
                *p_i += 0.5 * h * (a.phi[i] + b.phi[i]); // trapezoid
            }
            int_g_u += 0.5 * h * (a.g_u + b.g_u);
            int_g_r += 0.5 * h * (a.g_r + b.g_r);
        }
        let oldest = &window[0];
        let big_a_u = cm11 * (u_e - oldest.u_e) + int_g_u; // (22)
        let big_a_r = cm33 * (r_e - oldest.r_e) + int_g_r; // (37)
        let e_u = big_a_u - dot(&w_u, &p); // (20)
        let e_r = big_a_r - dot(&w_r, &p); // (35)

        // ---- (5) log step k ----
        let (d_u, d_r) = lumped_unknowns(cfg, t, &s);
        rows.push([
            t,
            x,
            y,
            phi,
            u,
            v,
            r,
            x_d,
            y_d,
            z_e,
            theta_e,
            u_e,
            r_e,
            alpha_u,
            alpha_r,
            tau_u,
            tau_r,
            d_u,
            nn_u + d_hat_u, // D̂_u = Ŵ_uᵀΦ + d̂_u
            d_r,
            nn_r + d_hat_r, // D̂_r = Ŵ_rᵀΦ + d̂_r
            norm(&w_u),
            norm(&w_r),
            e_u,
            e_r,
        ]);

        if k == n_steps {
            break; // the plant is not advanced past the last step
        }

        // ---- (6) forward Euler for the controller states, RK4 for the plant ----
        // (24) and (39), using the values at t_k
        let w_u_next: Vec<f64> = (0..n_nodes)
            .map(|i| {
                w_u[i]
                    + h * cfg.gamma_u
                        * (u_e * phi_x[i] + cfg.k_wu * p[i] * e_u - cfg.vartheta_u * w_u[i])
            })
            .collect();
        let w_r_next: Vec<f64> = (0..n_nodes)
            .map(|i| {
                w_r[i]
                    + h * cfg.gamma_r
                        * (r_e * phi_x[i] + cfg.k_wr * p[i] * e_r - cfg.vartheta_r * w_r[i])
            })
            .collect();
        // (25b) and (40b) with the sign of (26): − u_e, − r_e
        sigma_u += h * (nn_u + d_hat_u + tau_u - u_e);
        sigma_r += h * (nn_r + d_hat_r + tau_r - r_e);
        // filters: a_{k+1} = a_k + h (α_k − a_k)/T_f
        filter_u = Some(a_u + h * (alpha_u - a_u) / cfg.t_f);
        filter_r = Some(a_r + h * (alpha_r - a_r) / cfg.t_f);
        w_u = w_u_next;
        w_r = w_r_next;
        // plant: RK4 over [t_k, t_k + h] with τ_k held
        s = rk4_step(cfg, t, &s, tau_u, tau_r);
    }
    rows
}
