//! The tracking task and its guidance: the error transformation (SPEC §4, equations
//! (2)–(5), (11), (12), (27)) that every controller is scored on, the smooth sign of SPEC §5,
//! and the virtual controls (13), (28) that FT-ORDCL and the PID baseline share.
//!
//! The simulator owns the [`TrackingTask`]: it computes the [`TrackingError`] of each step
//! once, hands it to the controller as part of its input, and the metrics score that same
//! error, whatever the controller.

use crate::params::Violation;
use crate::reference::ReferenceSample;
use crate::vessel::{Measurement, VesselState};

/// (SPEC §5) `S_ι(x) = x / √(x² + ι²)`, the smooth stand-in for `sign(x)`
/// (Lemma 3: `0 < |x| − x S_ι(x) < ι` for `x ≠ 0`).
#[inline]
pub fn smooth_sign(x: f64, iota: f64) -> f64 {
    x / (x * x + iota * iota).sqrt()
}

/// The tracking task (SPEC §4): bring the vessel to distance `z0` from the desired point, with
/// the desired point straight behind it on its centre line (`z_e → 0`, `θ_e → 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingTask {
    /// The design distance `z0 > 0` of (4a) (m).
    pub z0: f64,
}

impl TrackingTask {
    /// The paper's task: `z0 = 10 m` (SPEC §9).
    pub const PAPER: Self = Self { z0: 10.0 };

    /// The errors of `measurement` relative to `reference`: (2)–(5), (12).
    #[inline(always)]
    pub fn errors(&self, measurement: &Measurement, reference: &ReferenceSample) -> TrackingError {
        TrackingError::with_heading_trig(
            &measurement.state,
            reference,
            self.z0,
            measurement.sin_phi,
            measurement.cos_phi,
        )
    }

    /// Every rule broken: `z0` must be finite and > 0.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        Violation::check_positive(&mut out, "z0", self.z0);
        out
    }
}

impl Default for TrackingTask {
    fn default() -> Self {
        Self::PAPER
    }
}

/// The transformed tracking errors at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackingError {
    /// (2a): `x_e = (x − x_d) cos φ + (y − y_d) sin φ` (m).
    pub x_e: f64,
    /// (2b): `y_e = −(x − x_d) sin φ + (y − y_d) cos φ` (m).
    pub y_e: f64,
    /// (4a): `z_s = √(x_e² + y_e²)` (m).
    pub z_s: f64,
    /// (4a): `z_e = z_s − z0` (m).
    pub z_e: f64,
    /// (4b): `θ_e = atan2(y_e, x_e)` (rad).
    pub theta_e: f64,
    /// `cos θ_e = x_e / z_s` (5a), without trigonometry.
    pub cos_theta_e: f64,
    /// `sin θ_e = y_e / z_s` (5b), without trigonometry.
    pub sin_theta_e: f64,
    /// (12a): `ζ1 = −ẋ_d cos φ − ẏ_d sin φ` (m/s).
    pub zeta1: f64,
    /// (12b): `ζ2 = ẋ_d sin φ − ẏ_d cos φ` (m/s).
    pub zeta2: f64,
}

impl TrackingError {
    /// (2)–(5), (12): the errors of `state` relative to `reference` with design constant `z0`.
    ///
    /// When `z_s = 0` the bearing is undefined: `cos θ_e`, `sin θ_e` are then not finite, and the
    /// caller must treat `z_s ≈ 0` as the singularity it is.
    pub fn new(state: &VesselState, reference: &ReferenceSample, z0: f64) -> Self {
        let (sin_phi, cos_phi) = state.phi.sin_cos();
        Self::with_heading_trig(state, reference, z0, sin_phi, cos_phi)
    }

    /// As [`TrackingError::new`] with `sin φ`, `cos φ` already computed.
    #[inline]
    pub fn with_heading_trig(
        state: &VesselState,
        reference: &ReferenceSample,
        z0: f64,
        sin_phi: f64,
        cos_phi: f64,
    ) -> Self {
        let dx = state.x - reference.x_d;
        let dy = state.y - reference.y_d;
        let x_e = dx * cos_phi + dy * sin_phi; // (2a)
        let y_e = -dx * sin_phi + dy * cos_phi; // (2b)
        let z_s = range(x_e, y_e); // (4a)
        // One division for both bearing terms (z_s = 0 gives 1/z_s = ∞ and x_e·∞ = NaN for
        // x_e = 0, as 0/0 does).
        let inverse_z_s = 1.0 / z_s;
        Self {
            x_e,
            y_e,
            z_s,
            z_e: z_s - z0,                                                     // (4a)
            theta_e: y_e.atan2(x_e),                                           // (4b)
            cos_theta_e: x_e * inverse_z_s,                                    // (5a)
            sin_theta_e: y_e * inverse_z_s,                                    // (5b)
            zeta1: -reference.x_d_dot * cos_phi - reference.y_d_dot * sin_phi, // (12a)
            zeta2: reference.x_d_dot * sin_phi - reference.y_d_dot * cos_phi,  // (12b)
        }
    }

    /// (11): `ż_e = u cos θ_e + v sin θ_e + ζ1 cos θ_e + ζ2 sin θ_e`.
    pub fn z_e_rate(&self, state: &VesselState) -> f64 {
        let (c, s) = (self.cos_theta_e, self.sin_theta_e);
        state.u * c + state.v * s + self.zeta1 * c + self.zeta2 * s
    }

    /// The bracket of (27) and (28): `−u sin θ_e + v cos θ_e − ζ1 sin θ_e + ζ2 cos θ_e`.
    pub fn bearing_rate_numerator(&self, state: &VesselState) -> f64 {
        let (c, s) = (self.cos_theta_e, self.sin_theta_e);
        -state.u * s + state.v * c - self.zeta1 * s + self.zeta2 * c
    }

    /// (27): `θ̇_e = −r + (−u sin θ_e + v cos θ_e − ζ1 sin θ_e + ζ2 cos θ_e) / z_s`.
    pub fn theta_e_rate(&self, state: &VesselState) -> f64 {
        -state.r + self.bearing_rate_numerator(state) / self.z_s
    }
}

/// `√(x² + y²)`: by the plain formula (one rounding more than `hypot`, at a fraction of its
/// cost) while the sum of squares is far from under- and overflow, else by `hypot`.
#[inline]
fn range(x: f64, y: f64) -> f64 {
    let sum = x * x + y * y;
    if sum > 1e-280 && sum < 1e280 {
        sum.sqrt()
    } else {
        x.hypot(y)
    }
}

/// A singularity of the virtual controls: the guidance cannot go on from this state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GuidanceError {
    /// `cos θ_e ≈ 0`: α_u of (13) is singular.
    #[error(
        "t = {t} s: singularity of alpha_u (13): |cos(theta_e)| = {cos_theta_e:e} is below {limit:e} (theta_e = {theta_e} rad); state {state}"
    )]
    BearingSingularity {
        /// Time (s).
        t: f64,
        /// The value of `cos θ_e`.
        cos_theta_e: f64,
        /// The value of `θ_e` (rad).
        theta_e: f64,
        /// The configured bound.
        limit: f64,
        /// The measured state.
        state: VesselState,
    },
    /// `z_s ≈ 0`: α_r of (28) is singular.
    #[error(
        "t = {t} s: singularity of alpha_r (28): z_s = {z_s:e} m is below {limit:e} m; state {state}"
    )]
    RangeSingularity {
        /// Time (s).
        t: f64,
        /// The value of `z_s` (m).
        z_s: f64,
        /// The configured bound (m).
        limit: f64,
        /// The measured state.
        state: VesselState,
    },
}

impl GuidanceError {
    /// The time of the fault (s).
    pub fn time(&self) -> f64 {
        match self {
            Self::BearingSingularity { t, .. } | Self::RangeSingularity { t, .. } => *t,
        }
    }
}

/// The gains of the virtual controls (13), (28) and the bounds at which they are declared
/// singular.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VirtualControlGains {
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
    /// The step fails when `|cos θ_e|` falls below this (α_u of (13)).
    pub min_cos_theta_e: f64,
    /// The step fails when `z_s` falls below this (m; α_r of (28)).
    pub min_z_s: f64,
}

impl VirtualControlGains {
    /// SPEC §9's reference gains.
    pub const PAPER: Self = Self {
        k_z1: 0.02,
        k_z2: 0.55,
        iota_z: 0.2,
        k_theta1: 0.001,
        k_theta2: 0.8,
        iota_theta: 0.3,
        min_cos_theta_e: 1e-6,
        min_z_s: 1e-6,
    };

    /// The virtual controls `(α_u, α_r)` of (13), (28) for the errors `te` of the measured
    /// state `s` at time `t`, or the singularity met (`z_s` checked first, then `cos θ_e`).
    #[inline]
    pub fn evaluate(
        &self,
        t: f64,
        s: &VesselState,
        te: &TrackingError,
    ) -> Result<(f64, f64), GuidanceError> {
        // NaN counts as below the limit (the limits are finite: checked with the parameters).
        if te.z_s.is_nan() || te.z_s < self.min_z_s {
            return Err(GuidanceError::RangeSingularity {
                t,
                z_s: te.z_s,
                limit: self.min_z_s,
                state: *s,
            });
        }
        let (cos_t, sin_t) = (te.cos_theta_e, te.sin_theta_e);
        if cos_t.is_nan() || cos_t.abs() < self.min_cos_theta_e {
            return Err(GuidanceError::BearingSingularity {
                t,
                cos_theta_e: cos_t,
                theta_e: te.theta_e,
                limit: self.min_cos_theta_e,
                state: *s,
            });
        }
        // (13): surge virtual control.
        let alpha_u = (-self.k_z1 * smooth_sign(te.z_e, self.iota_z)
            - self.k_z2 * te.z_e
            - s.v * sin_t
            - te.zeta1 * cos_t
            - te.zeta2 * sin_t)
            / cos_t;
        // (28): yaw virtual control.
        let alpha_r = self.k_theta1 * smooth_sign(te.theta_e, self.iota_theta)
            + self.k_theta2 * te.theta_e
            + te.bearing_rate_numerator(s) / te.z_s;
        Ok((alpha_u, alpha_r))
    }
}

/// The key definitions of the [`VirtualControlGains`] held in field `$field` of the parameter
/// struct `$P`: `virtual_control_params!(FtOrdclParams, guidance)`. A controller that uses the
/// shared virtual controls lists them as one of its [`crate::params::Parameters::GROUPS`].
macro_rules! virtual_control_params {
    ($P:ty, $field:ident) => {{
        use $crate::params::{Param, Rule};
        const GROUP: &[Param<$P>] = &[
            virtual_control_params!(@n $P, $field, k_z1, "m/s", Rule::NonNegative, "Finite-time gain k_z1 of the surge virtual control (13)."),
            virtual_control_params!(@n $P, $field, k_z2, "1/s", Rule::NonNegative, "Linear gain k_z2 of (13)."),
            virtual_control_params!(@n $P, $field, iota_z, "m", Rule::Positive, "Smoothing ι_z of S_ιz in (13)."),
            virtual_control_params!(@n $P, $field, k_theta1, "rad/s", Rule::NonNegative, "Finite-time gain k_θ1 of the yaw virtual control (28)."),
            virtual_control_params!(@n $P, $field, k_theta2, "1/s", Rule::NonNegative, "Linear gain k_θ2 of (28)."),
            virtual_control_params!(@n $P, $field, iota_theta, "rad", Rule::Positive, "Smoothing ι_θ of S_ιθ in (28)."),
            virtual_control_params!(@n $P, $field, min_cos_theta_e, "1", Rule::Positive, "The run fails with a singularity error when |cos θ_e| falls below this (α_u of (13) divides by cos θ_e); below 1."),
            virtual_control_params!(@n $P, $field, min_z_s, "m", Rule::Positive, "The run fails with a singularity error when z_s falls below this (α_r of (28) divides by z_s)."),
        ];
        GROUP
    }};
    (@n $P:ty, $field:ident, $key:ident, $unit:expr, $rule:expr, $doc:expr) => {
        $crate::params::number_param!($P, $field.$key, $unit, $rule, $doc)
    };
}
pub(crate) use virtual_control_params;

impl Default for VirtualControlGains {
    fn default() -> Self {
        Self::PAPER
    }
}

#[cfg(test)]
mod tests {
    use super::range;

    #[test]
    fn range_is_hypot_to_an_ulp_and_safe_at_the_extremes() {
        for i in 0..1_000 {
            let (x, y) = (0.37 * i as f64 - 150.0, 200.0 - 0.41 * i as f64);
            let (r, h) = (range(x, y), x.hypot(y));
            assert!((r - h).abs() <= 2.3e-16 * h, "{x}, {y}: {r} vs {h}");
        }
        assert_eq!(range(3e200, 4e200), 3e200_f64.hypot(4e200));
        assert_eq!(range(3e-200, 4e-200), 3e-200_f64.hypot(4e-200));
        assert_eq!(range(0.0, 0.0), 0.0);
        assert!(range(f64::NAN, 1.0).is_nan());
        assert_eq!(range(f64::INFINITY, 1.0), f64::INFINITY);
    }
}
