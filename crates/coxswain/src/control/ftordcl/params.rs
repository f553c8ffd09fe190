//! FT-ORDCL's parameters (SPEC §9's reference values as defaults), their key definitions and
//! their rules, and the two schemes of the paper.

use crate::control::anti_windup::{AntiWindupParams, anti_windup_params};
use crate::control::controller::{InvalidParams, checked_for_period};
use crate::control::front_end::{front_end_violations, key_violations};
use crate::guidance::tracking::{VirtualControlGains, virtual_control_params};
use crate::params::Violation;
use crate::params::{Field, Param, Parameters, Rule};
use crate::rbf::RbfParams;
use crate::vessel::VesselParams;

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
    /// The virtual controls (13), (28).
    pub guidance: VirtualControlGains,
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
    /// The auxiliary anti-windup system (CONTROL §1; off by default).
    pub anti_windup: AntiWindupParams,
}

impl Default for FtOrdclParams {
    fn default() -> Self {
        Self::reference(Scheme::FtOrdcl)
    }
}

/// A number parameter of [`FtOrdclParams`]: `number!(field, unit, rule, doc)`.
macro_rules! number {
    ($($arg:tt)*) => {
        crate::params::number_param!(FtOrdclParams, $($arg)*)
    };
}

/// FT-ORDCL's own keys (after the shared virtual-control keys), in documentation order.
const OWN_PARAMS: &[Param<FtOrdclParams>] = &[
    number!(
        k_u1,
        "N",
        Rule::NonNegative,
        "Finite-time gain k_u1 of the surge law (18)."
    ),
    number!(
        k_u2,
        "N·s/m",
        Rule::NonNegative,
        "Linear gain k_u2 of the surge law (18)."
    ),
    number!(
        iota_u,
        "m/s",
        Rule::Positive,
        "Smoothing ι_u of S_ιu in (18)."
    ),
    number!(
        k_r1,
        "N·m",
        Rule::NonNegative,
        "Finite-time gain k_r1 of the yaw law (33)."
    ),
    number!(
        k_r2,
        "N·m·s",
        Rule::NonNegative,
        "Linear gain k_r2 of the yaw law (33)."
    ),
    number!(
        iota_r,
        "rad/s",
        Rule::Positive,
        "Smoothing ι_r of S_ιr in (33)."
    ),
    number!(
        gamma_u,
        "1",
        Rule::NonNegative,
        "Learning rate γ_u of the surge weight update (24)."
    ),
    number!(
        gamma_r,
        "1",
        Rule::NonNegative,
        "Learning rate γ_r of the yaw weight update (39)."
    ),
    number!(
        k_wu,
        "1",
        Rule::NonNegative,
        "Weight k_wu of the recorded-data term of (24); 0 is FT-NN."
    ),
    number!(
        k_wr,
        "1",
        Rule::NonNegative,
        "Weight k_wr of the recorded-data term of (39); 0 is FT-NN."
    ),
    number!(
        vartheta_u,
        "1",
        Rule::NonNegative,
        "Leakage ϑ_u of (24) (the paper's ϑ_u1)."
    ),
    number!(
        vartheta_r,
        "1",
        Rule::NonNegative,
        "Leakage ϑ_r of (39) (the paper's ϑ_r1)."
    ),
    number!(
        tau_d,
        "s",
        Rule::Positive,
        "Recorded-data window τ_d of (21), (22): M = round(τ_d / step) intervals, at least one."
    ),
    number!(
        t_f,
        "s",
        Rule::Positive,
        "Time constant T_f of the α̇ differentiating filters (SPEC §9); must exceed step / 2."
    ),
    number!(
        m11,
        "kg",
        Rule::Positive,
        "The controller's nominal m11 (the plant's vessel.m11 unless set)."
    ),
    number!(
        m33,
        "kg·m²",
        Rule::Positive,
        "The controller's nominal m33 (the plant's vessel.m33 unless set)."
    ),
    Param {
        key: "observer",
        unit: "",
        doc: "Whether the disturbance observers (25), (40) run; false gives d̂_u = d̂_r = 0.",
        rule: Rule::Any,
        field: Field::Flag {
            get: |p| p.observer,
            set: |p, v| p.observer = v,
        },
    },
    number!(
        stability_limit,
        "1",
        Rule::Positive,
        "The run fails when the weight-update stability number h·γ·k_w·‖p‖² reaches this (at most 2)."
    ),
    Param {
        key: "initial_weights_u",
        unit: "N",
        doc: "Ŵ_u(0), one value per RBF node in grid order (u slowest, r fastest); [] for zeros (SPEC §9).",
        rule: Rule::Finite,
        field: Field::Numbers {
            len: None,
            get: |p| p.initial_weights_u.clone(),
            set: |p, v| p.initial_weights_u = v,
        },
    },
    Param {
        key: "initial_weights_r",
        unit: "N·m",
        doc: "Ŵ_r(0), one value per RBF node; [] for zeros (SPEC §9).",
        rule: Rule::Finite,
        field: Field::Numbers {
            len: None,
            get: |p| p.initial_weights_r.clone(),
            set: |p, v| p.initial_weights_r = v,
        },
    },
    number!(
        initial_d_u_hat,
        "N",
        Rule::Finite,
        "d̂_u(0): the observer starts at σ_u(0) = m11 u(0) − d̂_u(0) (SPEC §9: 0)."
    ),
    number!(
        initial_d_r_hat,
        "N·m",
        Rule::Finite,
        "d̂_r(0): σ_r(0) = m33 r(0) − d̂_r(0) (SPEC §9: 0)."
    ),
    Param {
        key: "rbf.input_scale",
        unit: "m/s, m/s, rad/s",
        doc: "Input scaling (s_u, s_v, s_r) of the network input X = (u / s_u, v / s_v, r / s_r).",
        rule: Rule::Positive,
        field: Field::Numbers {
            len: Some(3),
            get: |p| p.rbf.input_scale.to_vec(),
            set: |p, v| {
                if let Ok(s) = <[f64; 3]>::try_from(v.as_slice()) {
                    p.rbf.input_scale = s;
                }
            },
        },
    },
    Param {
        key: "rbf.centers_u",
        unit: "1",
        doc: "Grid of centre values along X_u (at least one).",
        rule: Rule::Finite,
        field: Field::Numbers {
            len: None,
            get: |p| p.rbf.centers[0].clone(),
            set: |p, v| p.rbf.centers[0] = v,
        },
    },
    Param {
        key: "rbf.centers_v",
        unit: "1",
        doc: "Grid of centre values along X_v (at least one).",
        rule: Rule::Finite,
        field: Field::Numbers {
            len: None,
            get: |p| p.rbf.centers[1].clone(),
            set: |p, v| p.rbf.centers[1] = v,
        },
    },
    Param {
        key: "rbf.centers_r",
        unit: "1",
        doc: "Grid of centre values along X_r (at least one).",
        rule: Rule::Finite,
        field: Field::Numbers {
            len: None,
            get: |p| p.rbf.centers[2].clone(),
            set: |p, v| p.rbf.centers[2] = v,
        },
    },
    Param {
        key: "rbf.width",
        unit: "1",
        doc: "Width b of every Gaussian exp(−‖X − c‖² / b²) (10b).",
        rule: Rule::Positive,
        field: Field::Number {
            get: |p| p.rbf.width,
            set: |p, v| p.rbf.width = v,
        },
    },
];

impl Parameters for FtOrdclParams {
    const GROUPS: &'static [&'static [Param<Self>]] = &[
        virtual_control_params!(FtOrdclParams, guidance),
        OWN_PARAMS,
        anti_windup_params!(FtOrdclParams, anti_windup),
    ];
}

impl FtOrdclParams {
    /// The reference gains of SPEC §9 for `scheme`.
    pub fn reference(scheme: Scheme) -> Self {
        let nominal = VesselParams::SUPPLY_VESSEL;
        let mut p = Self {
            guidance: VirtualControlGains::PAPER,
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
            stability_limit: 2.0,
            initial_weights_u: Vec::new(),
            initial_weights_r: Vec::new(),
            initial_d_u_hat: 0.0,
            initial_d_r_hat: 0.0,
            anti_windup: AntiWindupParams::OFF,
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

    /// Number of window intervals `M = round(τ_d / h)` for controller period `step`.
    pub fn window_intervals(&self, step: f64) -> usize {
        (self.tau_d / step).round() as usize
    }

    /// Every rule these parameters break for controller period `step`: the range rule of
    /// every key, then the cross-field rules.
    pub fn violations(&self, step: f64) -> Vec<Violation> {
        let mut out = key_violations(self);
        front_end_violations(&self.guidance, self.t_f, step, &mut out);
        self.anti_windup.violations(step, &mut out);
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
        }
        if self.stability_limit.is_finite() && self.stability_limit > 2.0 {
            out.push(Violation::new(
                "stability_limit",
                self.stability_limit,
                "must be at most 2 (forward Euler of the weight update is unstable beyond 2)",
            ));
        }
        if step > 0.0 && self.tau_d.is_finite() && self.tau_d > 0.0 && self.tau_d < step {
            out.push(Violation::new(
                "tau_d",
                self.tau_d,
                format!(
                    "must be at least one step (step = {} s): the window needs one interval",
                    crate::params::show(step)
                ),
            ));
        }
        for (name, c) in ["rbf.centers_u", "rbf.centers_v", "rbf.centers_r"]
            .into_iter()
            .zip(&self.rbf.centers)
        {
            if c.is_empty() {
                out.push(Violation::new(name, 0.0, "must list at least one centre"));
            }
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
                    format!("the recorded-data window (round(tau_d / step) + 1) * nodes = {} values must hold at most {MAX_WINDOW_VALUES}: use a shorter tau_d or a coarser grid", crate::params::show(values)),
                ));
            }
        }
        out
    }

    /// Checks the parameters for controller period `step`: the only way to make a
    /// [`ValidFtOrdclParams`], and so an [`FtOrdcl`](crate::control::FtOrdcl).
    pub fn check(self, step: f64) -> Result<ValidFtOrdclParams, InvalidParams> {
        checked_for_period(self.violations(step), step, || ValidFtOrdclParams {
            params: self,
            step,
        })
    }
}

/// [`FtOrdclParams`] that passed [`FtOrdclParams::check`] for a controller period.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidFtOrdclParams {
    params: FtOrdclParams,
    step: f64,
}

impl ValidFtOrdclParams {
    /// The parameters.
    pub fn params(&self) -> &FtOrdclParams {
        &self.params
    }

    /// The controller period `h` (s) they were checked for.
    pub fn step(&self) -> f64 {
        self.step
    }
}

/// The most RBF nodes a controller may have (`len(centers_u) · len(centers_v) · len(centers_r)`;
/// the reference grid has 45): bounds the memory and time of a step.
pub const MAX_RBF_NODES: usize = 100_000;

/// The most values the recorded-data window may hold, `(round(τ_d / h) + 1) · N` (the reference
/// configuration holds 270): 2²⁴ values, 128 MiB. Larger windows are refused rather than left to
/// overflow or exhaust memory at construction.
pub const MAX_WINDOW_VALUES: usize = 1 << 24;
