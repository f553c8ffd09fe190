//! The rigid-body state, what a controller measures of it, and the paper's diagonal vessel
//! parameters (SPEC §1, §9).

use crate::params::Violation;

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
    #[inline]
    pub fn is_finite(&self) -> bool {
        // `&` over all six, not `all`'s early exit: no branch per component.
        self.to_array()
            .iter()
            .fold(true, |ok, c| ok & c.is_finite())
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

/// What a controller measures at one instant: the state and the trigonometry of its heading,
/// computed once per step and shared by everything that needs it (guidance, controller, the
/// plant's first RK4 stage).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// The measured state.
    pub state: VesselState,
    /// `sin φ` of the measured heading.
    pub sin_phi: f64,
    /// `cos φ` of the measured heading.
    pub cos_phi: f64,
}

impl Measurement {
    /// The measurement of `state`, with its heading's `sin_cos`.
    #[inline]
    pub fn new(state: VesselState) -> Self {
        let (sin_phi, cos_phi) = state.phi.sin_cos();
        Self {
            state,
            sin_phi,
            cos_phi,
        }
    }
}

/// Parameters of the diagonal 3-DOF model (1d)–(1f): inertia and linear damping (the
/// scenario's `[vessel]` keys; [`VesselSpec::diagonal`](super::VesselSpec::diagonal) makes the Fossen-form data).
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

/// The paper's initial state (SPEC §9): `(20, 190, −0.02π, 0, 0, 0)`.
pub const PAPER_INITIAL_STATE: VesselState = VesselState {
    x: 20.0,
    y: 190.0,
    phi: -0.02 * std::f64::consts::PI,
    u: 0.0,
    v: 0.0,
    r: 0.0,
};
