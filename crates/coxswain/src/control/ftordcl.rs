//! FT-ORDCL: the finite-time composite neural controller driven by online recorded data
//! (SPEC §5–9), and its baseline FT-NN (the same controller with `k_wu = k_wr = 0`).

use super::filter::DerivativeFilter;
use super::observer::DisturbanceObserver;
use super::window::{RecordedWindow, WindowSample};
use super::{ControlError, ControlOutput, Controller, Signals, smooth_sign};
use crate::Violation;
use crate::guidance::TrackingError;
use crate::rbf::{RbfBasis, RbfParams};
use crate::reference::ReferenceSample;
use crate::vessel::{VesselParams, VesselState};

/// The two schemes of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Scheme {
    /// FT-ORDCL: weights learn from tracking errors and recorded-data prediction errors.
    FtOrdcl,
    /// FT-NN: weights learn from tracking errors alone (`k_wu = k_wr = 0`).
    FtNn,
}

impl Scheme {
    /// Both schemes, FT-ORDCL first.
    pub const ALL: [Self; 2] = [Self::FtOrdcl, Self::FtNn];

    /// The scheme's name in files and on the command line: `ft-ordcl` or `ft-nn`.
    pub fn name(self) -> &'static str {
        match self {
            Self::FtOrdcl => "ft-ordcl",
            Self::FtNn => "ft-nn",
        }
    }

    /// The scheme of a name, if it is one.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The display label: `FT-ORDCL` or `FT-NN`.
    pub fn label(self) -> &'static str {
        match self {
            Self::FtOrdcl => "FT-ORDCL",
            Self::FtNn => "FT-NN",
        }
    }
}

impl std::fmt::Display for Scheme {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Every number of the controller, with SPEC §9's reference values as defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct FtOrdclParams {
    /// Design distance `z0 > 0` of (4a) (m).
    pub z0: f64,
    /// Finite-time gain `k_z1` of (13).
    pub k_z1: f64,
    /// Linear gain `k_z2` of (13).
    pub k_z2: f64,
    /// Smoothing `ι_z` of `S_ιz` in (13).
    pub iota_z: f64,
    /// Finite-time gain `k_θ1` of (28).
    pub k_theta1: f64,
    /// Linear gain `k_θ2` of (28).
    pub k_theta2: f64,
    /// Smoothing `ι_θ` of `S_ιθ` in (28).
    pub iota_theta: f64,
    /// Finite-time gain `k_u1` of (18).
    pub k_u1: f64,
    /// Linear gain `k_u2` of (18).
    pub k_u2: f64,
    /// Smoothing `ι_u` of `S_ιu` in (18).
    pub iota_u: f64,
    /// Finite-time gain `k_r1` of (33).
    pub k_r1: f64,
    /// Linear gain `k_r2` of (33).
    pub k_r2: f64,
    /// Smoothing `ι_r` of `S_ιr` in (33).
    pub iota_r: f64,
    /// Learning rate `γ_u` of (24).
    pub gamma_u: f64,
    /// Learning rate `γ_r` of (39).
    pub gamma_r: f64,
    /// Weight of the recorded-data term `k_wu` of (24); 0 gives FT-NN.
    pub k_wu: f64,
    /// Weight of the recorded-data term `k_wr` of (39); 0 gives FT-NN.
    pub k_wr: f64,
    /// Leakage `ϑ_u` of (24) (the paper's ϑ_u1).
    pub vartheta_u: f64,
    /// Leakage `ϑ_r` of (39) (the paper's ϑ_r1).
    pub vartheta_r: f64,
    /// Recorded-data window `τ_d` of (21), (22) (s).
    pub tau_d: f64,
    /// Time constant `T_f` of the α̇ filters (s).
    pub t_f: f64,
    /// The controller's nominal surge inertia `m11` (kg): the only model data it knows.
    pub m11: f64,
    /// The controller's nominal yaw inertia `m33` (kg·m²).
    pub m33: f64,
    /// The RBF basis shared by both networks (`Φ_u = Φ_r = Φ(X)`).
    pub rbf: RbfParams,
    /// Whether the disturbance observers (25), (40) run; when off, `d̂_u = d̂_r = 0`.
    pub observer: bool,
    /// The run stops with a singularity error when `|cos θ_e|` falls below this (α_u of (13)).
    pub min_cos_theta_e: f64,
    /// The run stops with a singularity error when `z_s` falls below this (m; α_r of (28)).
    pub min_z_s: f64,
    /// The run stops when `h γ k_w ‖p‖²` reaches this (forward Euler of (24), (39) is stable
    /// below 2).
    pub stability_limit: f64,
    /// `Ŵ_u(0)`, one value per RBF node; empty for SPEC §9's zero weights.
    pub initial_weights_u: Vec<f64>,
    /// `Ŵ_r(0)`, one value per RBF node; empty for SPEC §9's zero weights.
    pub initial_weights_r: Vec<f64>,
    /// `d̂_u(0)` (N): the observer starts at `σ_u(0) = m11 u(0) − d̂_u(0)` (SPEC §9: 0).
    pub initial_d_u_hat: f64,
    /// `d̂_r(0)` (N·m): `σ_r(0) = m33 r(0) − d̂_r(0)` (SPEC §9: 0).
    pub initial_d_r_hat: f64,
}

impl Default for FtOrdclParams {
    fn default() -> Self {
        Self::reference(Scheme::FtOrdcl)
    }
}

impl FtOrdclParams {
    /// The reference gains of SPEC §9 for `scheme`.
    pub fn reference(scheme: Scheme) -> Self {
        let nominal = VesselParams::SUPPLY_VESSEL;
        let mut p = Self {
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
            vartheta_u: 1e-4,
            vartheta_r: 1e-4,
            tau_d: 0.05,
            t_f: 0.05,
            m11: nominal.m11,
            m33: nominal.m33,
            rbf: RbfParams::default(),
            observer: true,
            min_cos_theta_e: 1e-6,
            min_z_s: 1e-6,
            stability_limit: 2.0,
            initial_weights_u: Vec::new(),
            initial_weights_r: Vec::new(),
            initial_d_u_hat: 0.0,
            initial_d_r_hat: 0.0,
        };
        p.apply_scheme(scheme);
        p
    }

    /// Makes the parameters those of `scheme`: FT-NN sets `k_wu = k_wr = 0`.
    pub fn apply_scheme(&mut self, scheme: Scheme) {
        if scheme == Scheme::FtNn {
            self.k_wu = 0.0;
            self.k_wr = 0.0;
        }
    }

    /// The scalar parameters by their scenario-file names, for reading and writing by name.
    pub fn scalars_mut(&mut self) -> [(&'static str, &mut f64); 28] {
        [
            ("z0", &mut self.z0),
            ("k_z1", &mut self.k_z1),
            ("k_z2", &mut self.k_z2),
            ("iota_z", &mut self.iota_z),
            ("k_theta1", &mut self.k_theta1),
            ("k_theta2", &mut self.k_theta2),
            ("iota_theta", &mut self.iota_theta),
            ("k_u1", &mut self.k_u1),
            ("k_u2", &mut self.k_u2),
            ("iota_u", &mut self.iota_u),
            ("k_r1", &mut self.k_r1),
            ("k_r2", &mut self.k_r2),
            ("iota_r", &mut self.iota_r),
            ("gamma_u", &mut self.gamma_u),
            ("gamma_r", &mut self.gamma_r),
            ("k_wu", &mut self.k_wu),
            ("k_wr", &mut self.k_wr),
            ("vartheta_u", &mut self.vartheta_u),
            ("vartheta_r", &mut self.vartheta_r),
            ("tau_d", &mut self.tau_d),
            ("t_f", &mut self.t_f),
            ("m11", &mut self.m11),
            ("m33", &mut self.m33),
            ("min_cos_theta_e", &mut self.min_cos_theta_e),
            ("min_z_s", &mut self.min_z_s),
            ("stability_limit", &mut self.stability_limit),
            ("initial_d_u_hat", &mut self.initial_d_u_hat),
            ("initial_d_r_hat", &mut self.initial_d_r_hat),
        ]
    }

    /// The rule each scalar of [`FtOrdclParams::scalars_mut`] obeys.
    pub fn scalar_rule(name: &str) -> ScalarRule {
        match name {
            "z0" | "iota_z" | "iota_theta" | "iota_u" | "iota_r" | "tau_d" | "t_f" | "m11"
            | "m33" | "min_cos_theta_e" | "min_z_s" | "stability_limit" => ScalarRule::Positive,
            "initial_d_u_hat" | "initial_d_r_hat" => ScalarRule::Finite,
            _ => ScalarRule::NonNegative,
        }
    }

    /// Number of window intervals `M = round(τ_d / h)` for controller period `step`.
    pub fn window_intervals(&self, step: f64) -> usize {
        (self.tau_d / step).round() as usize
    }

    /// Every rule these parameters break for controller period `step`.
    pub fn violations(&self, step: f64) -> Vec<Violation> {
        let mut out = Vec::new();
        let mut copy = self.clone();
        for (name, value) in copy.scalars_mut() {
            match Self::scalar_rule(name) {
                ScalarRule::Positive => Violation::check_positive(&mut out, name, *value),
                ScalarRule::NonNegative => Violation::check_non_negative(&mut out, name, *value),
                ScalarRule::Finite => Violation::check_finite(&mut out, name, *value),
            }
        }
        let nodes = self.rbf.len();
        for (name, weights) in [
            ("initial_weights_u", &self.initial_weights_u),
            ("initial_weights_r", &self.initial_weights_r),
        ] {
            if !weights.is_empty() && weights.len() != nodes {
                out.push(Violation::new(
                    name,
                    weights.len() as f64,
                    format!("must list one value per RBF node ({nodes}), or none for zeros"),
                ));
            }
            for &w in weights {
                Violation::check_finite(&mut out, name, w);
            }
        }
        if self.stability_limit.is_finite() && self.stability_limit > 2.0 {
            out.push(Violation::new(
                "stability_limit",
                self.stability_limit,
                "must be at most 2 (forward Euler of the weight update is unstable beyond 2)",
            ));
        }
        if self.min_cos_theta_e.is_finite() && self.min_cos_theta_e >= 1.0 {
            out.push(Violation::new(
                "min_cos_theta_e",
                self.min_cos_theta_e,
                "must be below 1",
            ));
        }
        if step > 0.0 && self.tau_d.is_finite() && self.tau_d > 0.0 && self.tau_d < step {
            out.push(Violation::new(
                "tau_d",
                self.tau_d,
                format!(
                    "must be at least one step (step = {step} s): the window needs one interval"
                ),
            ));
        }
        if step > 0.0 && self.t_f.is_finite() && self.t_f > 0.0 && step >= 2.0 * self.t_f {
            out.push(Violation::new(
                "t_f",
                self.t_f,
                format!(
                    "must exceed step / 2 = {} s (forward Euler of the α̇ filter is unstable otherwise)",
                    step / 2.0
                ),
            ));
        }
        for mut v in self.rbf.violations() {
            v.field = format!("rbf.{}", v.field);
            out.push(v);
        }
        // Sizes: the basis and the window are allocated once, at construction.
        let nodes: f64 = self.rbf.centers.iter().map(|c| c.len() as f64).product();
        if nodes > MAX_RBF_NODES as f64 {
            out.push(Violation::new(
                "rbf",
                nodes,
                format!("the centre grid len(centers_u) * len(centers_v) * len(centers_r) must have at most {MAX_RBF_NODES} nodes"),
            ));
        } else if step > 0.0 && self.tau_d.is_finite() && self.tau_d >= step {
            let values = ((self.tau_d / step).round() + 1.0) * nodes;
            if values > MAX_WINDOW_VALUES as f64 {
                out.push(Violation::new(
                    "tau_d",
                    self.tau_d,
                    format!("the recorded-data window (round(tau_d / step) + 1) * nodes = {values} values must hold at most {MAX_WINDOW_VALUES}: use a shorter tau_d or a coarser grid"),
                ));
            }
        }
        out
    }
}

/// The most RBF nodes a controller may have (`len(centers_u) · len(centers_v) · len(centers_r)`;
/// the reference grid has 45): bounds the memory and time of a step.
pub const MAX_RBF_NODES: usize = 100_000;

/// The most values the recorded-data window may hold, `(round(τ_d / h) + 1) · N` (the reference
/// configuration holds 270): 2²⁴ values, 128 MiB. Larger windows are refused rather than left to
/// overflow or exhaust memory at construction.
pub const MAX_WINDOW_VALUES: usize = 1 << 24;

/// The range rule of one scalar parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScalarRule {
    /// Finite and > 0.
    Positive,
    /// Finite and ≥ 0.
    NonNegative,
    /// Finite.
    Finite,
}

/// The error of building a controller from parameters that break rules.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid controller parameters: {}", crate::join_violations(.0))]
pub struct InvalidParams(pub Vec<Violation>);

/// The state that (24), (25), (39), (40) and the filters advance, set from the first measurement.
#[derive(Debug, Clone, Copy)]
struct Channels {
    filter_u: DerivativeFilter,
    filter_r: DerivativeFilter,
    observer_u: DisturbanceObserver,
    observer_r: DisturbanceObserver,
}

/// The FT-ORDCL controller (FT-NN when `k_wu = k_wr = 0`).
///
/// Call [`Controller::step`] once per period `h` at `t_k = k h`; the first call initialises the
/// filters (`a(0) = α(0)`) and observers (`d̂(0) = 0`) from the measurement. One step allocates
/// nothing: the basis, the window and both weight vectors are sized at construction.
#[derive(Debug, Clone)]
pub struct FtOrdcl {
    params: FtOrdclParams,
    step: f64,
    basis: RbfBasis,
    window: RecordedWindow,
    phi: Vec<f64>,
    p: Vec<f64>,
    w_u: Vec<f64>,
    w_r: Vec<f64>,
    channels: Option<Channels>,
}

impl FtOrdcl {
    /// A controller with period `step` (s). Fails, listing every broken rule, when the
    /// parameters are invalid.
    pub fn new(params: FtOrdclParams, step: f64) -> Result<Self, InvalidParams> {
        let mut violations = params.violations(step);
        if !(step.is_finite() && step > 0.0) {
            violations.push(Violation::new("step", step, "must be finite and > 0"));
        }
        if !violations.is_empty() {
            return Err(InvalidParams(violations));
        }
        let basis = RbfBasis::new(params.rbf.clone());
        let n = basis.len();
        let window = RecordedWindow::new(params.window_intervals(step), n);
        let mut controller = Self {
            params,
            step,
            basis,
            window,
            phi: vec![0.0; n],
            p: vec![0.0; n],
            w_u: vec![0.0; n],
            w_r: vec![0.0; n],
            channels: None,
        };
        controller.load_initial_weights();
        Ok(controller)
    }

    /// The parameters.
    pub fn params(&self) -> &FtOrdclParams {
        &self.params
    }

    /// The controller period `h` (s).
    pub fn period(&self) -> f64 {
        self.step
    }

    /// The surge weights `Ŵ_u`.
    pub fn weights_u(&self) -> &[f64] {
        &self.w_u
    }

    /// The yaw weights `Ŵ_r`.
    pub fn weights_r(&self) -> &[f64] {
        &self.w_r
    }

    /// The basis `Φ` of the last step.
    pub fn basis_values(&self) -> &[f64] {
        &self.phi
    }

    /// The window integral `p = ∫ Φ dτ` (21) of the last step.
    pub fn window_basis_integral(&self) -> &[f64] {
        &self.p
    }

    /// The recorded-data window.
    pub fn window(&self) -> &RecordedWindow {
        &self.window
    }

    /// Forgets all learned and recorded state, as at construction.
    pub fn reset(&mut self) {
        self.window = RecordedWindow::new(self.window.intervals(), self.basis.len());
        self.channels = None;
        self.load_initial_weights();
    }

    /// Sets `Ŵ_u`, `Ŵ_r` to their configured initial values (zeros when none are given).
    fn load_initial_weights(&mut self) {
        for (w, initial) in [
            (&mut self.w_u, &self.params.initial_weights_u),
            (&mut self.w_r, &self.params.initial_weights_r),
        ] {
            if initial.is_empty() {
                w.fill(0.0);
            } else {
                w.copy_from_slice(initial);
            }
        }
    }

    fn fault(t: f64, quantity: &'static str, value: f64, state: &VesselState) -> ControlError {
        ControlError::NonFinite {
            t,
            quantity,
            value,
            state: *state,
        }
    }
}

/// The sums over the basis nodes that one step needs.
#[derive(Debug, Clone, Copy, Default)]
struct NodeSums {
    w_u_phi: f64,
    w_r_phi: f64,
    w_u_sq: f64,
    w_r_sq: f64,
    w_u_p: f64,
    w_r_p: f64,
    p_sq: f64,
}

impl NodeSums {
    /// All seven sums in one pass, each accumulated in node order (so each is rounded exactly
    /// as its own loop would round it). The sums are independent, so their additions overlap
    /// instead of each waiting on the previous one.
    #[inline(always)]
    fn of(phi: &[f64], p: &[f64], w_u: &[f64], w_r: &[f64]) -> Self {
        let mut acc = Self::default();
        for (((&phi, &p), &wu), &wr) in phi.iter().zip(p).zip(w_u).zip(w_r) {
            acc.w_u_phi += wu * phi;
            acc.w_r_phi += wr * phi;
            acc.w_u_sq += wu * wu;
            acc.w_r_sq += wr * wr;
            acc.w_u_p += wu * p;
            acc.w_r_p += wr * p;
            acc.p_sq += p * p;
        }
        acc
    }
}

impl Controller for FtOrdcl {
    fn step(
        &mut self,
        t: f64,
        s: &VesselState,
        reference: &ReferenceSample,
    ) -> Result<ControlOutput, ControlError> {
        let (sin_phi, cos_phi) = s.phi.sin_cos();
        self.step_with_heading_trig(t, s, reference, sin_phi, cos_phi)
    }

    fn step_with_heading_trig(
        &mut self,
        t: f64,
        s: &VesselState,
        reference: &ReferenceSample,
        sin_phi: f64,
        cos_phi: f64,
    ) -> Result<ControlOutput, ControlError> {
        let prm = &self.params;
        let h = self.step;
        if !s.is_finite() {
            let bad = s
                .to_array()
                .into_iter()
                .find(|v| !v.is_finite())
                .unwrap_or(f64::NAN);
            return Err(Self::fault(t, "measured state", bad, s));
        }
        // Step 2: (2)–(5), (12).
        let te = TrackingError::with_heading_trig(s, reference, prm.z0, sin_phi, cos_phi);
        // NaN counts as below the limit (`min_z_s` is finite: checked at construction).
        if te.z_s.is_nan() || te.z_s < prm.min_z_s {
            return Err(ControlError::RangeSingularity {
                t,
                z_s: te.z_s,
                limit: prm.min_z_s,
                state: *s,
            });
        }
        let (cos_t, sin_t) = (te.cos_theta_e, te.sin_theta_e);
        if cos_t.is_nan() || cos_t.abs() < prm.min_cos_theta_e {
            return Err(ControlError::BearingSingularity {
                t,
                cos_theta_e: cos_t,
                theta_e: te.theta_e,
                limit: prm.min_cos_theta_e,
                state: *s,
            });
        }
        // (13): surge virtual control.
        let alpha_u = (-prm.k_z1 * smooth_sign(te.z_e, prm.iota_z)
            - prm.k_z2 * te.z_e
            - s.v * sin_t
            - te.zeta1 * cos_t
            - te.zeta2 * sin_t)
            / cos_t;
        // (28): yaw virtual control.
        let alpha_r = prm.k_theta1 * smooth_sign(te.theta_e, prm.iota_theta)
            + prm.k_theta2 * te.theta_e
            + te.bearing_rate_numerator(s) / te.z_s;
        let ch = self.channels.get_or_insert_with(|| Channels {
            filter_u: DerivativeFilter::new(prm.t_f, alpha_u),
            filter_r: DerivativeFilter::new(prm.t_f, alpha_r),
            observer_u: DisturbanceObserver::with_estimate(prm.m11, s.u, prm.initial_d_u_hat),
            observer_r: DisturbanceObserver::with_estimate(prm.m33, s.r, prm.initial_d_r_hat),
        });
        let alpha_u_dot = ch.filter_u.rate(alpha_u);
        let alpha_r_dot = ch.filter_r.rate(alpha_r);
        let u_e = s.u - alpha_u;
        let r_e = s.r - alpha_r;

        // Step 3: basis, observers (25a), (40a), control laws (18), (33). The basis is recorded
        // in the window at once (step 4), so that one pass over the nodes gives every sum of
        // the step, each accumulated in node order: `Ŵ_uᵀΦ`, `Ŵ_rᵀΦ`, `‖Ŵ_u‖²`, `‖Ŵ_r‖²` (the
        // weights before this step's update), and `Ŵ_uᵀp`, `Ŵ_rᵀp`, `‖p‖²` of (20), (35).
        self.basis.evaluate(s.nu(), &mut self.phi);
        let pending = self.window.push_basis(&self.phi, h, &mut self.p);
        let sums = NodeSums::of(&self.phi, &self.p, &self.w_u, &self.w_r);
        let (network_u, network_r) = (sums.w_u_phi, sums.w_r_phi);
        let (d_u_hat, d_r_hat) = if prm.observer {
            (ch.observer_u.estimate(s.u), ch.observer_r.estimate(s.r))
        } else {
            (0.0, 0.0)
        };
        let s_u = smooth_sign(u_e, prm.iota_u);
        let s_r = smooth_sign(r_e, prm.iota_r);
        // (18): surge control law.
        let tau_u = -prm.k_u1 * s_u - prm.k_u2 * u_e - network_u - d_u_hat + prm.m11 * alpha_u_dot;
        // (33): yaw control law.
        let tau_r = -prm.k_r1 * s_r - prm.k_r2 * r_e - network_r - d_r_hat + prm.m33 * alpha_r_dot;

        // Step 4: record the sample's scalars; (21), (22), (20) and (36), (37), (35) over the
        // window.
        let integrand_u = network_u + d_u_hat + prm.k_u1 * s_u + prm.k_u2 * u_e;
        let integrand_r = network_r + d_r_hat + prm.k_r1 * s_r + prm.k_r2 * r_e;
        let wi = pending.push_scalars(WindowSample {
            integrand_u,
            integrand_r,
            u_e,
            r_e,
        });
        let p_sq = sums.p_sq;
        let a_u = prm.m11 * (u_e - wi.oldest_u_e) + wi.integrand_u; // (22)
        let a_r = prm.m33 * (r_e - wi.oldest_r_e) + wi.integrand_r; // (37)
        let e_u = a_u - sums.w_u_p; // (20)
        let e_r = a_r - sums.w_r_p; // (35)
        let stability_u = h * prm.gamma_u * prm.k_wu * p_sq;
        let stability_r = h * prm.gamma_r * prm.k_wr * p_sq;

        let (w_u_norm, w_r_norm) = (sums.w_u_sq.sqrt(), sums.w_r_sq.sqrt());
        for (quantity, value) in [
            ("alpha_u", alpha_u),
            ("alpha_r", alpha_r),
            ("tau_u", tau_u),
            ("tau_r", tau_r),
            ("E_u", e_u),
            ("E_r", e_r),
            ("W_u_norm", w_u_norm),
            ("W_r_norm", w_r_norm),
        ] {
            if !value.is_finite() {
                return Err(Self::fault(t, quantity, value, s));
            }
        }
        for (network, value, gamma, k_w) in [
            ("W_u", stability_u, prm.gamma_u, prm.k_wu),
            ("W_r", stability_r, prm.gamma_r, prm.k_wr),
        ] {
            if value >= prm.stability_limit {
                return Err(ControlError::UnstableUpdate {
                    t,
                    network,
                    value,
                    limit: prm.stability_limit,
                    step: h,
                    gamma,
                    k_w,
                    tau_d: prm.tau_d,
                    state: *s,
                });
            }
        }

        let signals = Signals {
            tracking: te,
            alpha_u,
            alpha_r,
            alpha_u_dot,
            alpha_r_dot,
            u_e,
            r_e,
            network_u,
            network_r,
            d_u_hat,
            d_r_hat,
            w_u_norm,
            w_r_norm,
            e_u,
            e_r,
            stability_u,
            stability_r,
        };

        // Step 6: forward Euler of (24), (39), (25b), (40b) and the filters.
        let (gu, gr) = (h * prm.gamma_u, h * prm.gamma_r);
        let (k_wu, k_wr, vartheta_u, vartheta_r) =
            (prm.k_wu, prm.k_wr, prm.vartheta_u, prm.vartheta_r);
        for (((wu, wr), phi), p) in self
            .w_u
            .iter_mut()
            .zip(self.w_r.iter_mut())
            .zip(&self.phi)
            .zip(&self.p)
        {
            *wu += gu * (u_e * phi + k_wu * p * e_u - vartheta_u * *wu); // (24)
            *wr += gr * (r_e * phi + k_wr * p * e_r - vartheta_r * *wr); // (39)
        }
        ch.observer_u.advance(h, network_u, d_u_hat, tau_u, u_e); // (25b)
        ch.observer_r.advance(h, network_r, d_r_hat, tau_r, r_e); // (40b)
        ch.filter_u.advance(alpha_u, h);
        ch.filter_r.advance(alpha_r, h);

        Ok(ControlOutput {
            tau_u,
            tau_r,
            signals,
        })
    }
}
