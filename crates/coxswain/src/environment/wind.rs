//! Wind (WORLD §7; Fossen 2021 §10.1, Blendermann 1994 as in MSS `blendermann94.m`).
//!
//! Mean speed `V_w` at 10 m towards `β_w` (the direction the wind blows **to**, as the
//! current's), optionally plus NORSOK gusts ([`super::gust`]). In the body frame
//! `(u_w, v_w) = R(ψ)ᵀ V_w (cos β_w, sin β_w)`; with `ν` over ground, `u_rw = u − u_w`,
//! `v_rw = v − v_w`, `V_rw = √(u_rw² + v_rw²)`, `γ_rw = −atan2(v_rw, u_rw)` (0: head wind,
//! +π/2: from port, ±π: following). The loads, `q = ½ ρ_a V_rw²`:
//!
//! ```text
//! X_w = q C_X(γ) A_F,   Y_w = q C_Y(γ) A_L,   N_w = q C_N(γ) A_L L_oa
//! C_Dl = C_Dl,AF A_F / A_L,   den = 1 − ½ δ (1 − C_Dl / C_Dt) sin²(2γ)
//! C_X = −C_Dl,AF cos γ / den,   C_Y = C_Dt sin γ / den,   C_N = (s_L / L_oa − 0.18 (γ − π/2)) C_Y
//! ```
//!
//! for `γ ∈ [0, π]` (`C_Dl,AF` the bow value for `γ ≤ π/2`, the stern's beyond), and by
//! port–starboard symmetry for `γ < 0`: `C_X(−γ) = C_X(γ)`, `C_Y(−γ) = −C_Y(γ)`,
//! `C_N(−γ) = −C_N(γ)`.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use crate::integrate::follows;
use crate::params::Violation;

use super::force::{ForceTerm, LoadChannel, StagePoint};
use super::gust::Gust;
use super::phasor::REANCHOR_STEPS;
use super::wind_expansion::Expansion;
pub use super::wind_expansion::{EXPANSION_REACH, WIND_REFRESH_STEPS};

/// Air density `ρ_a` (kg/m³), as WORLD §7.
pub const RHO_AIR: f64 = 1.224;

/// Blendermann's coefficients for one vessel type (WORLD §7's table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blendermann {
    /// Transverse drag `C_Dt`.
    pub c_dt: f64,
    /// Longitudinal drag on the frontal area, bow wind: `C_Dl,AF(bow)`.
    pub c_dl_bow: f64,
    /// The same, stern wind.
    pub c_dl_stern: f64,
    /// Cross-force parameter `δ`.
    pub delta: f64,
    /// Rolling-moment factor `κ` (unused in 3 DOF; kept with the table).
    pub kappa: f64,
}

/// A vessel type of Blendermann's table: its name in vessel files and its coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VesselType {
    /// The name (vessel files' `wind.type`).
    pub name: &'static str,
    /// The coefficients.
    pub coefficients: Blendermann,
}

macro_rules! vessel_type {
    ($name:literal, $c_dt:expr, $bow:expr, $stern:expr, $delta:expr, $kappa:expr) => {
        VesselType {
            name: $name,
            coefficients: Blendermann {
                c_dt: $c_dt,
                c_dl_bow: $bow,
                c_dl_stern: $stern,
                delta: $delta,
                kappa: $kappa,
            },
        }
    };
}

/// WORLD §7's table of Blendermann's coefficients by vessel type, in its order.
#[rustfmt::skip]
pub static VESSEL_TYPES: &[VesselType] = &[
    vessel_type!("car carrier", 0.95, 0.55, 0.60, 0.80, 1.2),
    vessel_type!("cargo vessel, loaded", 0.85, 0.65, 0.55, 0.40, 1.7),
    vessel_type!("cargo vessel, container on deck", 0.85, 0.55, 0.50, 0.40, 1.4),
    vessel_type!("container ship, loaded", 0.90, 0.55, 0.55, 0.40, 1.4),
    vessel_type!("destroyer", 0.85, 0.60, 0.65, 0.65, 1.1),
    vessel_type!("diving support vessel", 0.90, 0.60, 0.80, 0.55, 1.7),
    vessel_type!("drilling vessel", 1.00, 0.85, 0.925, 0.10, 1.7),
    vessel_type!("ferry", 0.90, 0.45, 0.50, 0.80, 1.1),
    vessel_type!("fishing vessel", 0.95, 0.70, 0.70, 0.40, 1.1),
    vessel_type!("LNG tanker", 0.70, 0.60, 0.65, 0.50, 1.1),
    vessel_type!("offshore supply vessel", 0.90, 0.55, 0.80, 0.55, 1.2),
    vessel_type!("passenger liner", 0.90, 0.40, 0.40, 0.80, 1.2),
    vessel_type!("research vessel", 0.85, 0.55, 0.65, 0.60, 1.4),
    vessel_type!("speed boat", 0.90, 0.55, 0.60, 0.60, 1.1),
    vessel_type!("tanker, loaded", 0.70, 0.90, 0.55, 0.40, 3.1),
    vessel_type!("tanker, in ballast", 0.70, 0.75, 0.55, 0.40, 2.2),
    vessel_type!("tender", 0.85, 0.55, 0.55, 0.65, 1.1),
];

/// The vessel type called `name`.
pub fn vessel_type(name: &str) -> Option<&'static VesselType> {
    VESSEL_TYPES.iter().find(|t| t.name == name)
}

/// A vessel's wind geometry (its vessel file's `[wind]` table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindGeometry {
    /// The type's coefficients.
    pub coefficients: Blendermann,
    /// Frontal projected area `A_F` (m²).
    pub a_f: f64,
    /// Lateral projected area `A_L` (m²).
    pub a_l: f64,
    /// Length overall `L_oa` (m).
    pub l_oa: f64,
    /// The lateral area's centroid ahead of the main section `s_L` (m).
    pub s_l: f64,
}

impl WindGeometry {
    /// Every rule broken: the areas and the length > 0, `s_L` finite.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        Violation::check_positive(&mut out, "A_F", self.a_f);
        Violation::check_positive(&mut out, "A_L", self.a_l);
        Violation::check_positive(&mut out, "L_oa", self.l_oa);
        Violation::check_finite(&mut out, "s_L", self.s_l);
        out
    }

    /// `(C_X, C_Y, C_N)` at `γ ∈ [−π, π]` (WORLD §7, with port–starboard symmetry).
    pub fn coefficients(&self, gamma: f64) -> [f64; 3] {
        let g = gamma.abs();
        let (sin_g, cos_g) = g.sin_cos();
        self.coefficients_at(g, cos_g, sin_g, gamma < 0.0)
    }

    /// [`WindGeometry::coefficients`] at `|γ| = g` with `cos g`, `sin g ≥ 0` given, mirrored
    /// for a wind from starboard.
    #[inline]
    fn coefficients_at(&self, g: f64, cos_g: f64, sin_g: f64, starboard: bool) -> [f64; 3] {
        let b = &self.coefficients;
        let c_dl_af = if g <= FRAC_PI_2 {
            b.c_dl_bow
        } else {
            b.c_dl_stern
        };
        let c_dl = c_dl_af * self.a_f / self.a_l;
        let sin2 = 2.0 * sin_g * cos_g;
        let den = 1.0 - 0.5 * b.delta * (1.0 - c_dl / b.c_dt) * sin2 * sin2;
        let cx = -c_dl_af * cos_g / den;
        let cy = b.c_dt * sin_g / den;
        let cn = (self.s_l / self.l_oa - 0.18 * (g - FRAC_PI_2)) * cy;
        if starboard {
            [cx, -cy, -cn]
        } else {
            [cx, cy, cn]
        }
    }
}

/// The `[wind]` of a scenario: mean speed, direction, gusts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WindSpec {
    /// Mean speed `V_w` at 10 m (m/s).
    pub speed: f64,
    /// The direction it blows to, `β_w` (rad), from the x axis towards y.
    pub direction: f64,
    /// The NORSOK gusts' seed, when there are gusts.
    pub gust_seed: Option<u64>,
}

impl WindSpec {
    /// Every rule broken: the speed finite and ≥ 0, the direction finite.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        Violation::check_non_negative(&mut out, "speed", self.speed);
        Violation::check_finite(&mut out, "direction", self.direction);
        out
    }
}

/// The wind's channels: `V_rw gamma_rw wind_X wind_Y wind_N`.
pub static WIND_CHANNELS: [LoadChannel; 5] = [
    LoadChannel {
        name: "V_rw",
        unit: "m/s",
        doc: "Relative wind speed V_rw at t_k (WORLD §7; gusts included).",
    },
    LoadChannel {
        name: "gamma_rw",
        unit: "rad",
        doc: "Relative wind angle γ_rw = −atan2(v_rw, u_rw) at t_k: 0 head wind, +π/2 from port.",
    },
    LoadChannel {
        name: "wind_X",
        unit: "N",
        doc: "Wind surge force X_w at t_k (Blendermann, WORLD §7).",
    },
    LoadChannel {
        name: "wind_Y",
        unit: "N",
        doc: "Wind sway force Y_w at t_k.",
    },
    LoadChannel {
        name: "wind_N",
        unit: "N·m",
        doc: "Wind yaw moment N_w at t_k.",
    },
];

/// The wind as a [`ForceTerm`]: Blendermann's loads on a vessel's geometry.
#[derive(Debug, Clone)]
pub struct Wind {
    geometry: WindGeometry,
    speed: f64,
    /// `(cos β_w, sin β_w)`.
    direction: (f64, f64),
    gust: Option<Gust>,
    /// Bow and stern: `½ ρ_a C_Dl,AF A_F`, `2 δ (1 − C_Dl / C_Dt)`.
    sides: [[f64; 2]; 2],
    /// `½ ρ_a C_Dt A_L`.
    y_coefficient: f64,
    /// The last relative wind `(u_rw, v_rw)`, its angle, and the angles since `atan2`.
    angle: Option<(f64, f64, f64, usize)>,
    /// The loads and their Jacobian at the last step's stage 0, which this step's stages
    /// take, and at this step's, which the next step's will.
    expansion: Option<Expansion>,
    pending: Option<Expansion>,
    /// The steps since the loads were last evaluated exactly.
    since: usize,
    /// The RK4 step's length, the last stage 0's time and body velocity `(u, v)`.
    h: f64,
    history: Option<(f64, [f64; 2])>,
    /// The loads of the step's stages 1–3, evaluated at its stage 0 (see [`Wind::load`]).
    staged: Option<[[f64; 3]; 3]>,
    /// `[V_rw, γ_rw, X, Y, N]` at the last stage 0.
    last: [f64; 5],
}

impl Wind {
    /// The wind of `spec` on a vessel of `geometry`.
    pub fn new(spec: &WindSpec, geometry: WindGeometry) -> Self {
        let (s, c) = spec.direction.sin_cos();
        let b = geometry.coefficients;
        let side = |c_dl_af: f64| {
            let c_dl = c_dl_af * geometry.a_f / geometry.a_l;
            [
                0.5 * RHO_AIR * c_dl_af * geometry.a_f,
                2.0 * b.delta * (1.0 - c_dl / b.c_dt),
            ]
        };
        Self {
            sides: [side(b.c_dl_bow), side(b.c_dl_stern)],
            y_coefficient: 0.5 * RHO_AIR * b.c_dt * geometry.a_l,
            geometry,
            speed: spec.speed,
            direction: (c, s),
            gust: spec.gust_seed.map(|seed| Gust::new(spec.speed, seed)),
            angle: None,
            expansion: None,
            pending: None,
            since: 0,
            h: 0.0,
            history: None,
            staged: None,
            last: [0.0; 5],
        }
    }

    /// The geometry.
    pub fn geometry(&self) -> &WindGeometry {
        &self.geometry
    }

    /// The gusts, if any.
    pub fn gust(&self) -> Option<&Gust> {
        self.gust.as_ref()
    }

    /// The relative wind `(u_rw, v_rw)` for the wind speed `speed` over the ground at the body
    /// velocity `(u, v)` and heading trigonometry `(sin ψ, cos ψ)`.
    #[inline(always)]
    fn relative(&self, speed: f64, u: f64, v: f64, sin_phi: f64, cos_phi: f64) -> (f64, f64) {
        let (cb, sb) = self.direction;
        let (wx, wy) = (speed * cb, speed * sb);
        let u_w = wx * cos_phi + wy * sin_phi;
        let v_w = -wx * sin_phi + wy * cos_phi;
        (u - u_w, v - v_w)
    }

    /// `[V_rw, γ_rw, X_w, Y_w, N_w]` for the wind speed `speed` over the ground at the body
    /// velocity `(u, v)` and heading trigonometry `(sin ψ, cos ψ)`.
    #[inline(always)]
    pub fn loads(&self, speed: f64, u: f64, v: f64, sin_phi: f64, cos_phi: f64) -> [f64; 5] {
        let (u_rw, v_rw) = self.relative(speed, u, v, sin_phi, cos_phi);
        self.loads_at(u_rw, v_rw, -v_rw.atan2(u_rw))
    }

    /// [`Wind::loads`] of the relative wind `(u_rw, v_rw)` at the angle `γ_rw` given: WORLD
    /// §7's coefficients with `cos γ = u_rw / V_rw`, `sin |γ| = |v_rw| / V_rw`,
    /// `sin² 2γ = 4 u_rw² v_rw² / V_rw⁴`, so that `q C_X A_F = −½ ρ_a C_Dl,AF A_F u_rw V_rw · V_rw⁴ / d`
    /// with `d = V_rw⁴ − 2 δ (1 − C_Dl/C_Dt) u_rw² v_rw²` (`V_rw⁴ den`), and likewise `Y`: one
    /// square root and one division.
    #[inline(always)]
    fn loads_at(&self, u_rw: f64, v_rw: f64, gamma: f64) -> [f64; 5] {
        let v2 = u_rw * u_rw + v_rw * v_rw;
        let v_rel = v2.sqrt();
        if v2 == 0.0 {
            return [0.0, gamma, 0.0, 0.0, 0.0];
        }
        let g = &self.geometry;
        // Bow or stern: `½ ρ_a C_Dl,AF A_F` and `2 δ (1 − C_Dl / C_Dt)`, computed once.
        let [x_coefficient, cross] = self.sides[usize::from(u_rw < 0.0)];
        let uv = u_rw * v_rw;
        // The division beside the square root, not after it (they are on the RK4 stages'
        // critical path).
        let inv = 1.0 / (v2 * v2 - cross * uv * uv);
        let f = v2 * v2 * inv * v_rel;
        let x = -x_coefficient * u_rw * f;
        let y = self.y_coefficient * v_rw.abs() * f;
        let y = if gamma < 0.0 { -y } else { y };
        // `(s_L / L_oa − 0.18 (|γ| − π/2)) L_oa`, without the division.
        let n = (g.s_l - 0.18 * (gamma.abs() - FRAC_PI_2) * g.l_oa) * y;
        [v_rel, gamma, x, y, n]
    }

    /// `∂(X_w, Y_w, N_w)/∂(u_rw, v_rw)` at `(u, v)` (`γ = γ_rw`, `y = Y_w` there), from
    /// [`Wind::loads_at`]'s form: with `s = u² + v²`, `d = s² − c u² v²` (`c = 2 δ (1 −
    /// C_Dl/C_Dt)`), `f = s^{5/2}/d`, the loads are `X = −a_x u f`, `Y = −a_y v f` and
    /// `N = k(θ) Y`, `θ = |γ| = atan2(|v|, u)`, `k = s_L − 0.18 (θ − π/2) L_oa`; and
    /// `∂ ln f/∂u = u L_u`, `L_u = 5/s − 2 (2s − c v²)/d` (likewise `L_v` with `u²`),
    /// `∂θ/∂u = −|v|/s`, `∂θ/∂v = sgn(v) u/s`.
    fn jacobian(&self, u: f64, v: f64, gamma: f64, y: f64) -> [[f64; 2]; 3] {
        let g = &self.geometry;
        let s = u * u + v * v;
        let [a_x, cross] = self.sides[usize::from(u < 0.0)];
        let uv = u * v;
        // Two divisions.
        let inv_d = 1.0 / (s * s - cross * uv * uv);
        let f = s * s * inv_d * s.sqrt();
        let inv_s = 1.0 / s;
        let l_u = 5.0 * inv_s - 2.0 * (2.0 * s - cross * v * v) * inv_d;
        let l_v = 5.0 * inv_s - 2.0 * (2.0 * s - cross * u * u) * inv_d;
        let a_y = self.y_coefficient;
        let dx = [-a_x * f * (1.0 + u * u * l_u), -a_x * f * uv * l_v];
        let dy = [-a_y * f * uv * l_u, -a_y * f * (1.0 + v * v * l_v)];
        let k = g.s_l - 0.18 * (gamma.abs() - FRAC_PI_2) * g.l_oa;
        let arm = 0.18 * g.l_oa * y * inv_s;
        let dn = [k * dy[0] + arm * v.abs(), k * dy[1] - arm * v.signum() * u];
        [dx, dy, dn]
    }

    /// The expansion about `at = (u, v, φ, V)` (`sin φ`, `cos φ` given) where the relative
    /// wind is `(u_rw, v_rw)` ([`Wind::relative`]), its angle `gamma` and the loads `l`
    /// ([`Wind::loads_at`]); none in a calm.
    #[inline(always)]
    fn expansion_at(
        &self,
        at: [f64; 4],
        sin_phi: f64,
        cos_phi: f64,
        (u_rw, v_rw): (f64, f64),
        gamma: f64,
        l: [f64; 5],
    ) -> Option<Expansion> {
        let speed = at[3];
        let (cb, sb) = self.direction;
        let (wx, wy) = (cb * cos_phi + sb * sin_phi, -cb * sin_phi + sb * cos_phi);
        (l[0] > 0.0 && speed > 0.0).then(|| Expansion {
            at,
            relative: (u_rw, v_rw),
            gamma,
            inv_s: 1.0 / (u_rw * u_rw + v_rw * v_rw),
            d_phi: (-speed * wy, speed * wx),
            d_speed: (-wx, -wy),
            loads: [l[2], l[3], l[4]],
            jacobian: self.jacobian(u_rw, v_rw, gamma, l[3]),
            stern: u_rw < 0.0,
            reach: EXPANSION_REACH * (u_rw.abs() + v_rw.abs()),
        })
    }

    /// `γ_rw = −atan2(v_rw, u_rw)`, from the last angle evaluated by the small angle between
    /// the two relative winds, `atan w`, `w = (u₀ v − v₀ u)/(u₀ u + v₀ v)`, by its series to
    /// `w⁷` when `|w| ≤ 1/32` (truncation `w⁹/9 ≤ 3·10⁻¹⁵`), for at most
    /// [`REANCHOR_STEPS`]` · 4` stages in a row; else (and afresh) by `atan2`.
    #[inline(always)]
    fn gamma(&mut self, u_rw: f64, v_rw: f64) -> f64 {
        if let Some((u0, v0, g0, n)) = self.angle
            && n < 4 * REANCHOR_STEPS
        {
            let dot = u0 * u_rw + v0 * v_rw;
            let w = (u0 * v_rw - v0 * u_rw) / dot;
            if dot > 0.0 && w.abs() <= 1.0 / 32.0 {
                const A3: f64 = -1.0 / 3.0;
                const A5: f64 = 1.0 / 5.0;
                const A7: f64 = -1.0 / 7.0;
                let w2 = w * w;
                let mut g = g0 - (w + w * w2 * (A3 + w2 * (A5 + w2 * A7)));
                if g > PI {
                    g -= TAU;
                } else if g < -PI {
                    g += TAU;
                }
                self.angle = Some((u_rw, v_rw, g, n + 1));
                return g;
            }
        }
        let g = -v_rw.atan2(u_rw);
        self.angle = Some((u_rw, v_rw, g, 0));
        g
    }
}

impl ForceTerm for Wind {
    fn channels(&self) -> &[LoadChannel] {
        &WIND_CHANNELS
    }

    fn start(&mut self, h: f64) {
        if let Some(g) = &mut self.gust {
            g.start(h);
        }
        self.angle = None;
        self.expansion = None;
        self.pending = None;
        self.since = 0;
        self.h = h;
        self.history = None;
        self.staged = None;
        self.last = [0.0; 5];
    }

    /// Every stage of a step takes the first-order expansion about the last step's stage 0
    /// (within [`EXPANSION_REACH`] and on the same side of `u_rw = 0`; else the loads
    /// exactly). Stage 0 takes it at its own state, and evaluates, at once, stages 1–3's at
    /// their states as predicted from the step's start: the heading `φ + c h r` and the
    /// velocity `ν + c h (ν − ν₋₁)/h` (the last step's start `ν₋₁`; `c = ½, ½, 1`), off by at
    /// most `c²h²/2 max|ṙ|` and `c(c + 1)/2 h² max|ν̈|`. Stage 0 also evaluates the loads
    /// exactly, with their Jacobian, for its channels and the next step. So the stages'
    /// serial chain carries none of the wind's work: the exact loads (a square root, two
    /// divisions, the angle) are needed a step later, the stages' loads at the step's start.
    /// A step that does not follow the last (a run's first) takes each stage's own state.
    #[inline(always)]
    fn load(&mut self, p: &StagePoint) -> [f64; 3] {
        if p.stage != 0
            && let Some(staged) = &self.staged
        {
            return staged[p.stage - 1];
        }
        let gusts = match &mut self.gust {
            None => [0.0; 3],
            Some(g) if p.stage == 0 => g.at_step(p.t),
            Some(g) => g.values(),
        };
        let speed = self.speed + gusts[p.time_index()];
        let (u, v, phi) = (p.state.u, p.state.v, p.state.phi);
        if p.stage == 0
            && let Some(next) = self.pending.take()
        {
            self.expansion = Some(next);
        }
        let expanded = self.expansion.as_ref().and_then(|e| e.at(u, v, phi, speed));
        if p.stage != 0
            && let Some(loads) = expanded
        {
            return loads;
        }
        if p.stage == 0 {
            let h = self.h;
            let follows = self.history.filter(|&(t, _)| follows(p.t, t + h));
            self.staged = match (&self.expansion, follows) {
                (Some(e), Some((_, [u1, v1]))) => {
                    let (du, dv, dphi) = (u - u1, v - v1, h * p.state.r);
                    let at = |c: f64, time: usize| {
                        let speed = self.speed + gusts[time];
                        e.at(u + c * du, v + c * dv, phi + c * dphi, speed)
                    };
                    match (at(0.5, 1), at(1.0, 2)) {
                        (Some(half), Some(end)) => Some([half, half, end]),
                        _ => None,
                    }
                }
                _ => None,
            };
            self.history = Some((p.t, [u, v]));
            // Between the exact evaluations: the channels from the expansion too.
            if self.since + 1 < WIND_REFRESH_STEPS
                && let (Some(e), Some(loads)) = (&self.expansion, expanded)
            {
                self.since += 1;
                self.last = e.channels(u, v, phi, speed, loads);
                return loads;
            }
        }
        let (u_rw, v_rw) = self.relative(speed, u, v, p.sin_phi, p.cos_phi);
        let gamma = self.gamma(u_rw, v_rw);
        let l = self.loads_at(u_rw, v_rw, gamma);
        if p.stage == 0 {
            self.since = 0;
            self.last = l;
            let (at, relative) = ([u, v, phi, speed], (u_rw, v_rw));
            self.pending = self.expansion_at(at, p.sin_phi, p.cos_phi, relative, gamma, l);
        }
        expanded.unwrap_or([l[2], l[3], l[4]])
    }

    fn record(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.last);
    }

    fn clone_box(&self) -> Box<dyn ForceTerm> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::gust::uniform;
    use rand_chacha::ChaCha8Rng;
    use rand_chacha::rand_core::SeedableRng;
    use std::f64::consts::PI;

    fn osv() -> WindGeometry {
        WindGeometry {
            coefficients: vessel_type("offshore supply vessel").unwrap().coefficients,
            a_f: 38.0,
            a_l: 110.0,
            l_oa: 32.0,
            s_l: 3.2,
        }
    }

    /// WORLD §7's formulas written out again, for `γ ∈ [0, π]`.
    fn formula(g: &WindGeometry, gamma: f64) -> [f64; 3] {
        let b = g.coefficients;
        let c_dl_af = if gamma <= PI / 2.0 {
            b.c_dl_bow
        } else {
            b.c_dl_stern
        };
        let c_dl = c_dl_af * g.a_f / g.a_l;
        let den = 1.0 - 0.5 * b.delta * (1.0 - c_dl / b.c_dt) * (2.0 * gamma).sin().powi(2);
        let cy = b.c_dt * gamma.sin() / den;
        [
            -c_dl_af * gamma.cos() / den,
            cy,
            (g.s_l / g.l_oa - 0.18 * (gamma - PI / 2.0)) * cy,
        ]
    }

    #[test]
    fn coefficients_equal_the_formulas_with_port_starboard_symmetry() {
        for t in VESSEL_TYPES {
            let g = WindGeometry {
                coefficients: t.coefficients,
                ..osv()
            };
            for i in 0..=3600 {
                let gamma = -PI + 2.0 * PI * i as f64 / 3600.0;
                let got = g.coefficients(gamma);
                let mut want = formula(&g, gamma.abs());
                if gamma < 0.0 {
                    want[1] = -want[1];
                    want[2] = -want[2];
                }
                for (a, b) in got.iter().zip(want) {
                    assert!(
                        (a - b).abs() <= 1e-14,
                        "{} γ = {gamma}: {got:?} vs {want:?}",
                        t.name
                    );
                }
                let mirror = g.coefficients(-gamma);
                assert_eq!(mirror[0], got[0]);
                assert_eq!(mirror[1], -got[1]);
                assert_eq!(mirror[2], -got[2]);
            }
        }
    }

    /// The loads from a relative wind: `q C A`, with `γ` from the velocities.
    #[test]
    fn loads_follow_the_relative_wind() {
        let spec = WindSpec {
            speed: 10.0,
            direction: 0.4,
            gust_seed: None,
        };
        let wind = Wind::new(&spec, osv());
        for i in 0..=720 {
            let psi = -PI + 2.0 * PI * i as f64 / 720.0;
            let (s, c) = psi.sin_cos();
            let [v_rel, gamma, x, y, n] = wind.loads(10.0, 3.0, 0.2, s, c);
            // The relative wind by the earth-frame velocities.
            let (wx, wy) = (10.0 * 0.4f64.cos(), 10.0 * 0.4f64.sin());
            let (gx, gy) = (3.0 * c - 0.2 * s, 3.0 * s + 0.2 * c);
            let (rx, ry) = (gx - wx, gy - wy);
            let (u_rw, v_rw) = (rx * c + ry * s, -rx * s + ry * c);
            assert!((v_rel - u_rw.hypot(v_rw)).abs() < 1e-12);
            assert!((gamma + v_rw.atan2(u_rw)).abs() < 1e-12);
            let q = 0.5 * RHO_AIR * v_rel * v_rel;
            let cf = osv().coefficients(gamma);
            let g = osv();
            assert!((x - q * cf[0] * g.a_f).abs() < 1e-9 * q * g.a_l);
            assert!((y - q * cf[1] * g.a_l).abs() < 1e-9 * q * g.a_l);
            assert!((n - q * cf[2] * g.a_l * g.l_oa).abs() < 1e-9 * q * g.a_l * g.l_oa);
        }
        // Heading into the wind (ψ = β_w + π), at rest: a head wind (γ = 0) pushing astern.
        let (s, c) = (0.4 + PI).sin_cos();
        let head = wind.loads(10.0, 0.0, 0.0, s, c);
        assert!(head[1].abs() < 1e-12 && head[2] < 0.0 && head[3].abs() < 1e-9);
        // ψ = β_w − π/2: the air moves to starboard, a wind from port (γ = π/2), pushing to
        // starboard (Y > 0).
        let (s, c) = (0.4 - PI / 2.0).sin_cos();
        let port = wind.loads(10.0, 0.0, 0.0, s, c);
        assert!((port[1] - PI / 2.0).abs() < 1e-12 && port[3] > 0.0);
    }

    /// The expansion the stages take against the exact loads, for stage-0 states all round
    /// the wind and stage changes of up to twice a step's: within
    /// `½ H |Δw|² + |J| (½ V δφ² + |δφ δV|)` ([`Expansion`]), `H` the largest Hessian norm of
    /// each load over the side's angles by central differences on the unit circle (the loads
    /// are homogeneous of degree 2, their Hessian of degree 0). The loads held without the
    /// Jacobian break the bound: it is second order, not first.
    #[test]
    fn expansion_is_within_its_bound() {
        let spec = WindSpec {
            speed: 10.0,
            direction: 0.4,
            gust_seed: None,
        };
        let wind = Wind::new(&spec, osv());
        let exact = |u: f64, v: f64| {
            let l = wind.loads_at(u, v, -v.atan2(u));
            [l[2], l[3], l[4]]
        };
        let e = 1e-4;
        let mut hessian = [[0.0f64; 3]; 2];
        for i in 0..7200 {
            let a = -PI + TAU * (i as f64 + 0.5) / 7200.0;
            let (u, v) = (a.cos(), a.sin());
            if u.abs() < 2.0 * e {
                continue;
            }
            let f = |du: f64, dv: f64| exact(u + du, v + dv);
            let (c, up, um, vp, vm) = (f(0.0, 0.0), f(e, 0.0), f(-e, 0.0), f(0.0, e), f(0.0, -e));
            let (pp, pm, mp, mm) = (f(e, e), f(e, -e), f(-e, e), f(-e, -e));
            for k in 0..3 {
                let uu = (up[k] - 2.0 * c[k] + um[k]) / (e * e);
                let vv = (vp[k] - 2.0 * c[k] + vm[k]) / (e * e);
                let uv = (pp[k] - pm[k] - mp[k] + mm[k]) / (4.0 * e * e);
                let norm = (uu * uu + vv * vv + 2.0 * uv * uv).sqrt();
                let side = &mut hessian[usize::from(u < 0.0)][k];
                *side = side.max(norm);
            }
        }
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut draw = || uniform(&mut rng);
        let (mut inside, mut held_broke) = (0, false);
        for _ in 0..20_000 {
            let phi = TAU * draw() - PI;
            let (u, v, speed) = (4.0 * draw() - 1.0, draw() - 0.5, 2.0 + 13.0 * draw());
            let (sin_phi, cos_phi) = phi.sin_cos();
            let (u_rw, v_rw) = wind.relative(speed, u, v, sin_phi, cos_phi);
            let gamma = -v_rw.atan2(u_rw);
            let l = wind.loads_at(u_rw, v_rw, gamma);
            let at = [u, v, phi, speed];
            let Some(x) = wind.expansion_at(at, sin_phi, cos_phi, (u_rw, v_rw), gamma, l) else {
                continue;
            };
            // Twice a 0.01-s step's change: accelerations to 1 m/s², a yaw rate to 0.1
            // rad/s, a gust rate to 2 m/s².
            let scale = draw();
            let (du, dv) = (
                0.02 * scale * (2.0 * draw() - 1.0),
                0.02 * scale * (2.0 * draw() - 1.0),
            );
            let (d_phi, d_speed) = (
                2e-3 * scale * (2.0 * draw() - 1.0),
                0.04 * scale * (2.0 * draw() - 1.0),
            );
            let (u1, v1, phi1, speed1) = (u + du, v + dv, phi + d_phi, speed + d_speed);
            let Some(got) = x.at(u1, v1, phi1, speed1) else {
                continue;
            };
            inside += 1;
            let (s1, c1) = phi1.sin_cos();
            let w1 = wind.relative(speed1, u1, v1, s1, c1);
            let want = exact(w1.0, w1.1);
            let dist = (w1.0 - u_rw).hypot(w1.1 - v_rw);
            let rotation = 0.5 * speed.max(speed1) * d_phi * d_phi + (d_phi * d_speed).abs();
            for k in 0..3 {
                let h = hessian[usize::from(x.stern)][k];
                let j = x.jacobian[k][0].hypot(x.jacobian[k][1]);
                let bound =
                    0.5 * h * dist * dist * 1.01 + j * rotation + 1e-12 * want[k].abs().max(1.0);
                let err = (got[k] - want[k]).abs();
                assert!(
                    err <= bound,
                    "load {k}: {err} > {bound} at {u}, {v}, {phi}, {speed}"
                );
                held_broke |= (x.loads[k] - want[k]).abs() > bound;
            }
        }
        assert!(inside > 15_000, "{inside}");
        assert!(held_broke);
    }

    /// The chained angle against `atan2` for a relative wind turning slowly through every
    /// direction (across ±π) with a jump now and then: within the chain's bound, per link the
    /// series' truncation `w⁹/9 ≤ 3·10⁻¹⁵` and the rounding of the sum (an ulp of π), over at
    /// most `4 REANCHOR_STEPS + 1` links.
    #[test]
    fn chained_angle_is_atan2_within_its_bound() {
        let spec = WindSpec {
            speed: 10.0,
            direction: 0.4,
            gust_seed: None,
        };
        let mut wind = Wind::new(&spec, osv());
        let links = 4.0 * REANCHOR_STEPS as f64 + 1.0;
        let bound = links * (3e-15 + 2.0 * f64::EPSILON * PI);
        for i in 0..20_000 {
            let a = 0.0013 * i as f64 + if i % 5000 == 4999 { 1.0 } else { 0.0 };
            let (u, v) = (5.0 * a.cos(), 5.0 * a.sin());
            let got = wind.gamma(u, v);
            let want = -v.atan2(u);
            let err = (got - want).abs();
            assert!(got.abs() <= PI, "{got}");
            assert!(err.min(TAU - err) <= bound, "i = {i}: {got} vs {want}");
        }
    }
}
