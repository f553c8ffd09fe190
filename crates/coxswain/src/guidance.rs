//! The line-of-sight error transformation (SPEC §4, equations (2)–(5), (11), (12), (27)).

use crate::reference::ReferenceSample;
use crate::vessel::VesselState;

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
        Self {
            x_e,
            y_e,
            z_s,
            z_e: z_s - z0,                                                     // (4a)
            theta_e: y_e.atan2(x_e),                                           // (4b)
            cos_theta_e: x_e / z_s,                                            // (5a)
            sin_theta_e: y_e / z_s,                                            // (5b)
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
