//! The 3-DOF surface-vessel model (SPEC §1, equations (1a)–(1f)).
//!
//! The state is `η = (x, y, φ)` in the earth frame and `ν = (u, v, r)` in the body frame. The
//! model is split into what every diagonal 3-DOF vessel shares (the kinematics (1a)–(1c) and the
//! structure "inertia × acceleration = internal forces + inputs + unknowns") and what a particular
//! vessel defines (its inertia and its internal Coriolis and damping forces), so that another
//! vessel is added by implementing [`VesselModel`] without touching the simulator.

use crate::Violation;

/// The measured rigid-body state `(x, y, φ, u, v, r)`: metres, radians, m/s and rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VesselState {
    /// Earth-frame north-like position `x` (m).
    pub x: f64,
    /// Earth-frame east-like position `y` (m).
    pub y: f64,
    /// Heading `φ` (rad).
    pub phi: f64,
    /// Surge velocity `u` (m/s).
    pub u: f64,
    /// Sway velocity `v` (m/s).
    pub v: f64,
    /// Yaw rate `r` (rad/s).
    pub r: f64,
}

impl VesselState {
    /// The state as the array `[x, y, φ, u, v, r]`.
    pub fn to_array(self) -> [f64; 6] {
        [self.x, self.y, self.phi, self.u, self.v, self.r]
    }

    /// The state from the array `[x, y, φ, u, v, r]`.
    pub fn from_array(a: [f64; 6]) -> Self {
        Self {
            x: a[0],
            y: a[1],
            phi: a[2],
            u: a[3],
            v: a[4],
            r: a[5],
        }
    }

    /// Body-frame velocities `ν = (u, v, r)`.
    pub fn nu(&self) -> [f64; 3] {
        [self.u, self.v, self.r]
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|c| c.is_finite())
    }
}

impl std::fmt::Display for VesselState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            // `{:?}`: shortest round-trip, with an exponent for very large or small values.
            "(x, y, phi, u, v, r) = ({:?}, {:?}, {:?}, {:?}, {:?}, {:?})",
            self.x, self.y, self.phi, self.u, self.v, self.r
        )
    }
}

/// A vessel with diagonal inertia whose body-frame dynamics read
/// `M ν̇ = n(ν) + (τ_u, 0, τ_r) + f + τ_e` (the structure of (1d)–(1f)).
pub trait VesselModel {
    /// The diagonal inertia `(m11, m22, m33)` (kg, kg, kg·m²).
    fn inertia(&self) -> [f64; 3];

    /// The known internal forces `n(ν)`: Coriolis and damping terms of (1d)–(1f) (N, N, N·m).
    fn internal_forces(&self, nu: [f64; 3]) -> [f64; 3];

    /// The time derivative of the state, (1a)–(1f), for the total external body force
    /// `forces = (τ_u + f_u + τ_eu, f_v + τ_ev, τ_r + f_r + τ_er)`.
    fn derivative(&self, s: &VesselState, forces: [f64; 3]) -> [f64; 6] {
        let (sin_phi, cos_phi) = s.phi.sin_cos();
        self.derivative_with_heading_trig(s, forces, sin_phi, cos_phi)
    }

    /// [`VesselModel::derivative`] with `sin φ`, `cos φ` of the state's heading already
    /// computed (the simulator's RK4 stages get them without trigonometry, see
    /// [`crate::sim::Plant::rk4_step`]).
    fn derivative_with_heading_trig(
        &self,
        s: &VesselState,
        forces: [f64; 3],
        sin_phi: f64,
        cos_phi: f64,
    ) -> [f64; 6] {
        let m = self.inertia();
        let n = self.internal_forces(s.nu());
        [
            s.u * cos_phi - s.v * sin_phi, // (1a)
            s.u * sin_phi + s.v * cos_phi, // (1b)
            s.r,                           // (1c)
            (n[0] + forces[0]) / m[0],     // (1d)
            (n[1] + forces[1]) / m[1],     // (1e)
            (n[2] + forces[2]) / m[2],     // (1f)
        ]
    }
}

/// Parameters of the diagonal 3-DOF model (1d)–(1f): inertia and linear damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VesselParams {
    /// Surge inertia `m11` (kg).
    pub m11: f64,
    /// Sway inertia `m22` (kg).
    pub m22: f64,
    /// Yaw inertia `m33` (kg·m²).
    pub m33: f64,
    /// Surge damping `d11` (kg/s).
    pub d11: f64,
    /// Sway damping `d22` (kg/s).
    pub d22: f64,
    /// Yaw damping `d33` (kg·m²/s).
    pub d33: f64,
}

impl VesselParams {
    /// The supply vessel of Do & Pan (2004), as in the paper's Section 4 (SPEC §1 table).
    pub const SUPPLY_VESSEL: Self = Self {
        m11: 120e3,
        m22: 177.9e3,
        m33: 636e5,
        d11: 215e2,
        d22: 147e3,
        d33: 802e4,
    };

    /// The names and values of the parameters, in declaration order.
    pub fn fields(&self) -> [(&'static str, f64); 6] {
        [
            ("m11", self.m11),
            ("m22", self.m22),
            ("m33", self.m33),
            ("d11", self.d11),
            ("d22", self.d22),
            ("d33", self.d33),
        ]
    }

    /// Every rule these parameters break: inertia must be finite and positive, damping finite
    /// and non-negative.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        for (name, value) in self.fields() {
            if name.starts_with('m') {
                Violation::check_positive(&mut out, name, value);
            } else {
                Violation::check_non_negative(&mut out, name, value);
            }
        }
        out
    }
}

impl Default for VesselParams {
    fn default() -> Self {
        Self::SUPPLY_VESSEL
    }
}

/// The paper's vessel: diagonal inertia, linear damping, and the Coriolis terms of (1d)–(1f).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DiagonalVessel {
    /// The model parameters.
    pub params: VesselParams,
}

impl DiagonalVessel {
    /// A vessel with the given parameters.
    pub fn new(params: VesselParams) -> Self {
        Self { params }
    }
}

impl VesselModel for DiagonalVessel {
    fn inertia(&self) -> [f64; 3] {
        [self.params.m11, self.params.m22, self.params.m33]
    }

    fn internal_forces(&self, nu: [f64; 3]) -> [f64; 3] {
        let p = &self.params;
        let [u, v, r] = nu;
        [
            p.m22 * v * r - p.d11 * u,           // (1d)
            -p.m11 * u * r - p.d22 * v,          // (1e)
            (p.m11 - p.m22) * u * v - p.d33 * r, // (1f)
        ]
    }
}
