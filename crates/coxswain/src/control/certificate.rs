//! Theorem 1's certificate (SPEC §13): the constants `a`, `h`, `b` of (67) and the settling-time
//! bound `T` of (70), computed from a controller's gains and from bounds measured on a run, and
//! the Lyapunov function `V` (43) of the proof, step by step.
//!
//! The proof bounds `V̇ ≤ −aV − hV^{1/2} + b` (67) with `a` the smallest of eight rates and `h`
//! the smallest of seven. This module reads each of them off (66) for `V` as (43) defines it
//! (`½ m11 u_e²`, `W̃ᵀW̃ / (2γ)`, `½ d̃²`), which is where the printed (67) has lost its factors
//! (docs/spec.md, "Typos of the paper"):
//!
//! | term | rate in `a` | coefficient in `h` |
//! |---|---|---|
//! | `½ z_e²` | `2k_z2 − 1` | `√2 k_z1` |
//! | `½ θ_e²` | `2k_θ2 − 1` | `√2 k_θ1` |
//! | `½ m11 u_e²` | `(2k_u2 − 1) / m11` | `k_u1 √(2 / m11)` |
//! | `½ m33 r_e²` | `(2k_r2 − 1) / m33` | `k_r1 √(2 / m33)` |
//! | `W̃_uᵀW̃_u / (2γ_u)` | `γ_u (ϑ_u / 2 − 1 / μ_u)` | `ϑ_u √(γ_u / 2)` |
//! | `W̃_rᵀW̃_r / (2γ_r)` | `γ_r (ϑ_r / 2 − 1 / μ_r)` | `ϑ_r √(γ_r / 2)` |
//! | `½ d̃_u²` | `½ − μ_u ϖ_u²` | `1 / √2` |
//! | `½ d̃_r²` | `½ − μ_r ϖ_r²` | (the same) |
//!
//! `μ_u`, `μ_r` are the free constants of Young's inequality (62), (64); the certificate takes
//! the one that maximises the smaller of the two rates it enters, where they are equal. A
//! positive `a` needs `ϖ < √(ϑ / 4)`: only then is there a `μ` with both rates positive.
//!
//! `b = k_z1 ι_z + k_θ1 ι_θ + k_u1 ι_u + k_r1 ι_r + ½ + ϑ_u ‖W_u*‖² / 2 + ϑ_u / 4 + Υ_u² / 2
//! + ϑ_r ‖W_r*‖² / 2 + ϑ_r / 4 + Υ_r² / 2 + k_wu δ_um² / 2 + k_wr δ_rm² / 2`.
//!
//! The bounds come from a run ([`LyapunovMonitor`]): the ideal weights `W*` are unknown, and
//! the weights at the run's end stand for them; with them, the lumped disturbance the observers
//! estimate is `d = D − W*ᵀΦ` and its estimate `d̂ = D̂ − ŴᵀΦ`. `ϖ` is the largest `‖Φ‖` of
//! the run, `Υ` the largest `|ḋ|` by differences of consecutive steps, and `δ_m` bounds the
//! window integral of `d` by `τ_d max |d|`.

use crate::control::ftordcl::FtOrdcl;
use crate::control::ftordcl::params::FtOrdclParams;

/// The share `s` of (68): the certificate's residual set is `V ≤ b / (a s)`.
pub const SHARE: f64 = 0.5;

/// What a run measured for the certificate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunBounds {
    /// `ϖ_u`, `ϖ_r`: the largest `‖Φ_u‖`, `‖Φ_r‖` of the run.
    pub phi_max: [f64; 2],
    /// `‖W_u*‖²`, `‖W_r*‖²`, the weights at the run's end standing for the ideal weights.
    pub w_star_sq: [f64; 2],
    /// `Υ_u`, `Υ_r`: the largest `|ḋ_u|`, `|ḋ_r|` of the run (N/s, N·m/s).
    pub upsilon: [f64; 2],
    /// `δ_um`, `δ_rm`: bounds of the window integrals of `d_u`, `d_r` (N·s, N·m·s).
    pub delta_max: [f64; 2],
    /// `V(0)`, the Lyapunov function (43) at the run's first step.
    pub v0: f64,
}

/// One rate of `a` or coefficient of `h`, with the value the gains and the bounds give it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Term {
    /// The expression, e.g. `(2k_u2 − 1)/m11`.
    pub symbol: &'static str,
    /// Its value.
    pub value: f64,
}

impl Term {
    /// Whether the premise on this term (a positive value) holds.
    pub fn holds(&self) -> bool {
        self.value > 0.0
    }
}

/// What Theorem 1 concludes when its premises hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    /// The residual set's level `b / (a s)` of `V`.
    pub residual: f64,
    /// The radius `√(2b / (a s))` of `|z_e|` (and of `|θ_e|`) in the residual set (m, rad).
    pub z_e_radius: f64,
    /// The settling-time bound `T` of (70) (s); `None` when `h = 0` (no finite-time term:
    /// the residual set is reached only asymptotically).
    pub settling_time: Option<f64>,
}

/// Theorem 1's constants for one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Certificate {
    /// The eight rates whose smallest is `a`.
    pub a_terms: [Term; 8],
    /// The seven coefficients whose smallest is `h`.
    pub h_terms: [Term; 7],
    /// The Young constants `μ_u`, `μ_r` chosen.
    pub mu: [f64; 2],
    /// `√(ϑ_u / 4)`, `√(ϑ_r / 4)`: the largest `ϖ` for which `a` can be positive.
    pub phi_limit: [f64; 2],
    /// The bounds measured on the run.
    pub bounds: RunBounds,
    /// `a` of (67) (1/s).
    pub a: f64,
    /// `h` of (67).
    pub h: f64,
    /// `b` of (67).
    pub b: f64,
    /// The share `s` of (68).
    pub s: f64,
    /// The conclusion, when `a > 0` (`None`: a premise fails).
    pub bound: Option<Bound>,
}

impl Certificate {
    /// The terms whose premise fails (a value not above zero), `a`'s then `h`'s.
    pub fn failures(&self) -> impl Iterator<Item = &Term> + '_ {
        self.a_terms
            .iter()
            .chain(&self.h_terms)
            .filter(|t| !t.holds())
    }

    /// Whether every premise holds: `a > 0` and `h > 0`, so that (70) bounds a finite time.
    pub fn holds(&self) -> bool {
        self.failures().next().is_none()
    }
}

/// The Young constant `μ` of (62) that maximises `min{γ(ϑ/2 − 1/μ), ½ − μϖ²}`: where the
/// two are equal, the positive root of `ϖ²μ² + (γϑ/2 − ½)μ − γ = 0`; with `ϖ = 0` the second
/// rate is ½ whatever `μ`, and `μ = 4/ϑ` gives the first `γϑ/4`.
pub fn young_constant(gamma: f64, vartheta: f64, phi_max: f64) -> f64 {
    let p = phi_max * phi_max;
    if p == 0.0 {
        return 4.0 / vartheta;
    }
    let b = gamma * vartheta / 2.0 - 0.5;
    (-b + (b * b + 4.0 * p * gamma).sqrt()) / (2.0 * p)
}

/// Theorem 1's certificate for `params` on a run that measured `bounds`, with the share
/// [`SHARE`].
pub fn certificate(params: &FtOrdclParams, bounds: &RunBounds) -> Certificate {
    let g = &params.guidance;
    let s = SHARE;
    let mu = [
        young_constant(params.gamma_u, params.vartheta_u, bounds.phi_max[0]),
        young_constant(params.gamma_r, params.vartheta_r, bounds.phi_max[1]),
    ];
    let term = |symbol, value| Term { symbol, value };
    let a_terms = [
        term("2k_z2 − 1", 2.0 * g.k_z2 - 1.0),
        term("2k_θ2 − 1", 2.0 * g.k_theta2 - 1.0),
        term("(2k_u2 − 1)/m11", (2.0 * params.k_u2 - 1.0) / params.m11),
        term("(2k_r2 − 1)/m33", (2.0 * params.k_r2 - 1.0) / params.m33),
        term(
            "γ_u(ϑ_u/2 − 1/μ_u)",
            params.gamma_u * (params.vartheta_u / 2.0 - 1.0 / mu[0]),
        ),
        term(
            "γ_r(ϑ_r/2 − 1/μ_r)",
            params.gamma_r * (params.vartheta_r / 2.0 - 1.0 / mu[1]),
        ),
        term(
            "1/2 − μ_u ϖ_u²",
            0.5 - mu[0] * bounds.phi_max[0] * bounds.phi_max[0],
        ),
        term(
            "1/2 − μ_r ϖ_r²",
            0.5 - mu[1] * bounds.phi_max[1] * bounds.phi_max[1],
        ),
    ];
    let h_terms = [
        term("√2 k_z1", std::f64::consts::SQRT_2 * g.k_z1),
        term("√2 k_θ1", std::f64::consts::SQRT_2 * g.k_theta1),
        term("k_u1 √(2/m11)", params.k_u1 * (2.0 / params.m11).sqrt()),
        term("k_r1 √(2/m33)", params.k_r1 * (2.0 / params.m33).sqrt()),
        term(
            "ϑ_u √(γ_u/2)",
            params.vartheta_u * (params.gamma_u / 2.0).sqrt(),
        ),
        term(
            "ϑ_r √(γ_r/2)",
            params.vartheta_r * (params.gamma_r / 2.0).sqrt(),
        ),
        term("1/√2", std::f64::consts::FRAC_1_SQRT_2),
    ];
    let a = a_terms
        .iter()
        .map(|t| t.value)
        .fold(f64::INFINITY, f64::min);
    let h = h_terms
        .iter()
        .map(|t| t.value)
        .fold(f64::INFINITY, f64::min);
    let sq = |x: f64| x * x;
    let b = g.k_z1 * g.iota_z
        + g.k_theta1 * g.iota_theta
        + params.k_u1 * params.iota_u
        + params.k_r1 * params.iota_r
        + 0.5
        + params.vartheta_u * bounds.w_star_sq[0] / 2.0
        + params.vartheta_u / 4.0
        + sq(bounds.upsilon[0]) / 2.0
        + params.vartheta_r * bounds.w_star_sq[1] / 2.0
        + params.vartheta_r / 4.0
        + sq(bounds.upsilon[1]) / 2.0
        + params.k_wu * sq(bounds.delta_max[0]) / 2.0
        + params.k_wr * sq(bounds.delta_max[1]) / 2.0;
    let bound = (a > 0.0).then(|| {
        let residual = b / (a * s);
        let rate = a * (1.0 - s);
        Bound {
            residual,
            z_e_radius: (2.0 * residual).sqrt(),
            settling_time: (h > 0.0).then(|| 2.0 / rate * ((rate * bounds.v0.sqrt() + h) / h).ln()),
        }
    });
    Certificate {
        a_terms,
        h_terms,
        mu,
        phi_limit: [
            (params.vartheta_u / 4.0).sqrt(),
            (params.vartheta_r / 4.0).sqrt(),
        ],
        bounds: *bounds,
        a,
        h,
        b,
        s,
        bound,
    }
}

/// The errors and unknowns of one step, as the simulator records them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepValues {
    /// `z_e` (m).
    pub z_e: f64,
    /// `θ_e` (rad).
    pub theta_e: f64,
    /// `u_e` (m/s).
    pub u_e: f64,
    /// `r_e` (rad/s).
    pub r_e: f64,
    /// The true lumped unknowns `(D_u, D_r)` (42).
    pub lumped: [f64; 2],
    /// The controller's estimate `(D̂_u, D̂_r)`.
    pub estimate: [f64; 2],
}

/// The Lyapunov function (43) at one step, in its three parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovValue {
    /// `½(z_e² + θ_e² + m11 u_e² + m33 r_e²)`: the tracking errors.
    pub tracking: f64,
    /// `W̃_uᵀW̃_u / (2γ_u) + W̃_rᵀW̃_r / (2γ_r)`: the weights' distance from `W*`.
    pub weights: f64,
    /// `½(d̃_u² + d̃_r²)`: the observers' errors.
    pub observers: f64,
}

impl LyapunovValue {
    /// `V`.
    pub fn total(&self) -> f64 {
        self.tracking + self.weights + self.observers
    }
}

/// `V` (43) step by step along a run of an [`FtOrdcl`], with given weights `W*` (those at
/// the end of an earlier, identical run), and the bounds the certificate needs.
///
/// Per step: [`LyapunovMonitor::start`] before the controller's step (it copies the weights
/// `Ŵ_k`), then [`LyapunovMonitor::finish`] with the step's record. Nothing is allocated
/// after construction.
#[derive(Debug, Clone)]
pub struct LyapunovMonitor {
    params: FtOrdclParams,
    step: f64,
    /// `[W_u*, W_r*]` per node.
    w_star: Vec<[f64; 2]>,
    /// `[Ŵ_u, Ŵ_r]` per node at the start of the step.
    w: Vec<[f64; 2]>,
    phi_max: f64,
    d_prev: Option<[f64; 2]>,
    d_max: [f64; 2],
    upsilon: [f64; 2],
    v0: Option<f64>,
}

impl LyapunovMonitor {
    /// A monitor for `controller`'s runs with `W*` = (`w_star_u`, `w_star_r`), one value per
    /// node.
    ///
    /// # Panics
    /// If the weights do not have one value per node of the controller's basis.
    pub fn new(controller: &FtOrdcl, w_star_u: &[f64], w_star_r: &[f64]) -> Self {
        let n = controller.basis_values().len();
        assert!(
            w_star_u.len() == n && w_star_r.len() == n,
            "W* needs {n} weights per network"
        );
        Self {
            params: controller.params().clone(),
            step: controller.period(),
            w_star: w_star_u
                .iter()
                .zip(w_star_r)
                .map(|(&u, &r)| [u, r])
                .collect(),
            w: vec![[0.0; 2]; n],
            phi_max: 0.0,
            d_prev: None,
            d_max: [0.0; 2],
            upsilon: [0.0; 2],
            v0: None,
        }
    }

    /// Before `controller`'s step: keeps its weights `Ŵ_k`.
    pub fn start(&mut self, controller: &FtOrdcl) {
        for ((w, u), r) in self
            .w
            .iter_mut()
            .zip(controller.weights_u())
            .zip(controller.weights_r())
        {
            *w = [u, r];
        }
    }

    /// After `controller`'s step that recorded `values`: `V` at the step.
    pub fn finish(&mut self, controller: &FtOrdcl, values: &StepValues) -> LyapunovValue {
        let phi = controller.basis_values();
        let (mut phi_sq, mut w_star_phi, mut w_phi, mut tilde_sq) =
            (0.0, [0.0; 2], [0.0; 2], [0.0; 2]);
        for ((p, ws), w) in phi.iter().zip(&self.w_star).zip(&self.w) {
            phi_sq += p * p;
            let tilde = [ws[0] - w[0], ws[1] - w[1]];
            w_star_phi = [w_star_phi[0] + ws[0] * p, w_star_phi[1] + ws[1] * p];
            w_phi = [w_phi[0] + w[0] * p, w_phi[1] + w[1] * p];
            tilde_sq = [
                tilde_sq[0] + tilde[0] * tilde[0],
                tilde_sq[1] + tilde[1] * tilde[1],
            ];
        }
        self.phi_max = self.phi_max.max(phi_sq.sqrt());
        // d = D − W*ᵀΦ, d̂ = D̂ − ŴᵀΦ.
        let d = [
            values.lumped[0] - w_star_phi[0],
            values.lumped[1] - w_star_phi[1],
        ];
        let d_hat = [values.estimate[0] - w_phi[0], values.estimate[1] - w_phi[1]];
        self.d_max = [self.d_max[0].max(d[0].abs()), self.d_max[1].max(d[1].abs())];
        if let Some(prev) = self.d_prev {
            let rate = |j: usize| (d[j] - prev[j]).abs() / self.step;
            self.upsilon = [self.upsilon[0].max(rate(0)), self.upsilon[1].max(rate(1))];
        }
        self.d_prev = Some(d);
        let p = &self.params;
        let value = LyapunovValue {
            tracking: 0.5
                * (values.z_e * values.z_e
                    + values.theta_e * values.theta_e
                    + p.m11 * values.u_e * values.u_e
                    + p.m33 * values.r_e * values.r_e),
            weights: tilde_sq[0] / (2.0 * p.gamma_u) + tilde_sq[1] / (2.0 * p.gamma_r),
            observers: 0.5 * ((d[0] - d_hat[0]).powi(2) + (d[1] - d_hat[1]).powi(2)),
        };
        if self.v0.is_none() {
            self.v0 = Some(value.total());
        }
        value
    }

    /// The bounds measured over the steps so far.
    pub fn bounds(&self) -> RunBounds {
        let sq = |j: usize| self.w_star.iter().map(|w| w[j] * w[j]).sum::<f64>();
        RunBounds {
            phi_max: [self.phi_max; 2],
            w_star_sq: [sq(0), sq(1)],
            upsilon: self.upsilon,
            delta_max: [
                self.params.tau_d * self.d_max[0],
                self.params.tau_d * self.d_max[1],
            ],
            v0: self.v0.unwrap_or(0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::ftordcl::params::Scheme;

    fn bounds(phi: f64) -> RunBounds {
        RunBounds {
            phi_max: [phi; 2],
            w_star_sq: [4.0, 9.0],
            upsilon: [3.0, 5.0],
            delta_max: [0.1, 0.2],
            v0: 100.0,
        }
    }

    #[test]
    fn young_constant_equalises_the_two_rates_it_enters() {
        for (gamma, vartheta, phi) in [(100.0, 1e-4, 2.5), (10.0, 1e-4, 0.004), (1.0, 0.5, 0.3)] {
            let mu = young_constant(gamma, vartheta, phi);
            let first = gamma * (vartheta / 2.0 - 1.0 / mu);
            let second = 0.5 - mu * phi * phi;
            assert!(
                (first - second).abs() < 1e-9 * (1.0 + first.abs()),
                "{first} {second}"
            );
            // A μ 10 % either side makes the smaller of the two rates smaller.
            for m in [mu * 0.9, mu * 1.1] {
                let worse = (gamma * (vartheta / 2.0 - 1.0 / m)).min(0.5 - m * phi * phi);
                assert!(worse < first);
            }
        }
    }

    #[test]
    fn the_paper_gains_fail_the_weight_premise_and_nothing_else() {
        let p = FtOrdclParams::reference(Scheme::FtOrdcl);
        let c = certificate(&p, &bounds(2.5));
        let failed: Vec<&str> = c.failures().map(|t| t.symbol).collect();
        // ϖ = 2.5 is far above √(ϑ/4) = √(2.5e-5) = 0.005: both networks' W̃/d̃ pairs fail.
        assert_eq!(
            failed,
            [
                "γ_u(ϑ_u/2 − 1/μ_u)",
                "γ_r(ϑ_r/2 − 1/μ_r)",
                "1/2 − μ_u ϖ_u²",
                "1/2 − μ_r ϖ_r²"
            ]
        );
        assert!((c.phi_limit[0] - 0.005).abs() < 1e-15);
        assert!(c.a <= 0.0 && c.bound.is_none() && !c.holds());
        // The gains' rates: 2·0.55 − 1 = 0.1, 2·0.8 − 1 = 0.6, (2·6500 − 1)/120000.
        assert!((c.a_terms[0].value - 0.1).abs() < 1e-12);
        assert!((c.a_terms[1].value - 0.6).abs() < 1e-12);
        assert!((c.a_terms[2].value - 12_999.0 / 120_000.0).abs() < 1e-15);
        // h is the smallest of √2·0.001 and ϑ√(γ/2) = 1e-4·√5 (yaw network): 2.236e-4.
        assert!((c.h - 1e-4 * 5f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn below_the_basis_limit_the_bound_is_the_formula_of_70() {
        let p = FtOrdclParams::reference(Scheme::FtOrdcl);
        let c = certificate(&p, &bounds(0.001));
        assert!(c.holds(), "{:?}", c.failures().collect::<Vec<_>>());
        let bound = c.bound.expect("a > 0");
        assert!((bound.residual - c.b / (c.a * 0.5)).abs() <= 1e-12 * bound.residual);
        let rate = c.a * 0.5;
        let t = 2.0 / rate * ((rate * 10.0 + c.h) / c.h).ln();
        assert_eq!(bound.settling_time, Some(t));
        // b: the gains' k ι terms, ½, the leakage terms and the measured bounds.
        let g = &p.guidance;
        let b = 0.02 * 0.2
            + 0.001 * 0.3
            + 5.0 * 0.2
            + 3.0 * 0.3
            + 0.5
            + 1e-4 * 4.0 / 2.0
            + 1e-4 / 4.0
            + 9.0 / 2.0
            + 1e-4 * 9.0 / 2.0
            + 1e-4 / 4.0
            + 25.0 / 2.0
            + 50.0 * 0.01 / 2.0
            + 50.0 * 0.04 / 2.0;
        assert_eq!(g.k_z1, 0.02);
        assert!((c.b - b).abs() < 1e-12 * b);
    }

    #[test]
    fn without_the_finite_time_gains_the_bound_has_no_settling_time() {
        let mut p = FtOrdclParams::reference(Scheme::FtOrdcl);
        p.guidance.k_z1 = 0.0;
        p.guidance.k_theta1 = 0.0;
        p.k_u1 = 0.0;
        p.k_r1 = 0.0;
        let c = certificate(&p, &bounds(0.001));
        assert_eq!(c.h, 0.0);
        assert!(c.a > 0.0 && !c.holds());
        assert_eq!(c.bound.and_then(|b| b.settling_time), None);
    }
}
