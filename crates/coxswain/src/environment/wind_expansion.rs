//! The wind's loads between their exact evaluations (WORLD §7; [`super::wind`]): the
//! first-order expansion about the last, in the relative wind, the heading and the wind
//! speed, with its reach and its error bound.

use std::f64::consts::{PI, TAU};

/// The loads `F(w)` at a step's stage 0, `w = (u_rw, v_rw)`, and their Jacobian `∂F/∂w`: the
/// first-order expansion `F(w₀) + J Δw` the next step's stages take, `Δw` itself to first
/// order in the heading and the wind speed.
///
/// Its error is at most `½ H |Δw|² + |J| (½ V δφ² + |δφ δV|)` per load: `H` the largest
/// norm of the load's Hessian on the segment, which, the loads being homogeneous of degree 2
/// in `w` (`V_rw²` times a coefficient of the angle), is the largest over the angles on
/// `w₀`'s side of `u_rw = 0`; the second term the rotation's remainder. With
/// `|Δw| ≤ |w₀|/32` it is under `10⁻³` of the load (`wind::tests::expansion_is_within_its_bound`
/// computes `H` and checks the bound).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Expansion {
    /// `(u, v, φ)` and the wind's speed there, `V_w + v_g`.
    pub(super) at: [f64; 4],
    /// The relative wind `w₀`, its angle `γ₀` and `1/|w₀|²`.
    pub(super) relative: (f64, f64),
    pub(super) gamma: f64,
    pub(super) inv_s: f64,
    /// `∂w/∂φ = (−v_w, u_w)` and `∂w/∂V = −(u_w, v_w)/V` there (`w = ν − R(φ)ᵀ V (cos β_w,
    /// sin β_w)`).
    pub(super) d_phi: (f64, f64),
    pub(super) d_speed: (f64, f64),
    pub(super) loads: [f64; 3],
    pub(super) jacobian: [[f64; 2]; 3],
    /// Whether `u_rw < 0` (a wind from astern: the stern's coefficient).
    pub(super) stern: bool,
    /// The largest `|Δu| + |Δv|` the expansion is taken for, [`EXPANSION_REACH`] of
    /// `|u_rw| + |v_rw|`.
    pub(super) reach: f64,
}

impl Expansion {
    /// The relative wind's change from `w₀` at the body velocity `(u, v)`, heading `φ` and
    /// wind speed `speed`, to first order in the heading and the speed (the rotation's
    /// remainder is at most `½ V δφ² + |δφ δV|`; see [`Expansion`]): no
    /// trigonometry, so that a stage's loads need not wait for its heading's `sin_cos`.
    #[inline(always)]
    pub(super) fn change(&self, u: f64, v: f64, phi: f64, speed: f64) -> (f64, f64) {
        let (d_phi, d_speed) = (phi - self.at[2], speed - self.at[3]);
        (
            (u - self.at[0]) + (self.d_phi.0 * d_phi + self.d_speed.0 * d_speed),
            (v - self.at[1]) + (self.d_phi.1 * d_phi + self.d_speed.1 * d_speed),
        )
    }

    /// The channels `[V_rw, γ_rw, X, Y, N]` at `(u, v, φ)` and `speed` with the expanded
    /// `loads`: the relative wind to first order ([`Expansion::change`]), its speed from it,
    /// its angle to first order too (`∂γ/∂w = (v, −u)/|w|²`, wrapped into `[−π, π]`).
    #[inline(always)]
    pub(super) fn channels(
        &self,
        u: f64,
        v: f64,
        phi: f64,
        speed: f64,
        loads: [f64; 3],
    ) -> [f64; 5] {
        let (du, dv) = self.change(u, v, phi, speed);
        let (u_rw, v_rw) = (self.relative.0 + du, self.relative.1 + dv);
        let (u0, v0) = self.relative;
        let mut gamma = self.gamma + (v0 * du - u0 * dv) * self.inv_s;
        if gamma > PI {
            gamma -= TAU;
        } else if gamma < -PI {
            gamma += TAU;
        }
        [
            (u_rw * u_rw + v_rw * v_rw).sqrt(),
            gamma,
            loads[0],
            loads[1],
            loads[2],
        ]
    }

    /// The expanded loads at `(u, v, φ)` and the wind speed `speed`, if the relative wind is
    /// within reach and on `w₀`'s side of `u_rw = 0`.
    #[inline(always)]
    pub(super) fn at(&self, u: f64, v: f64, phi: f64, speed: f64) -> Option<[f64; 3]> {
        let (du, dv) = self.change(u, v, phi, speed);
        let j = &self.jacobian;
        ((self.relative.0 + du < 0.0) == self.stern && du.abs() + dv.abs() <= self.reach)
            .then(|| std::array::from_fn(|i| self.loads[i] + (j[i][0] * du + j[i][1] * dv)))
    }
}

/// Steps between the exact evaluations of the wind's loads (and their Jacobian): the steps
/// between log the first-order expansion about the last (docs/world.md, "How the stages are
/// evaluated").
pub const WIND_REFRESH_STEPS: usize = 4;

/// How far from stage 0's relative wind `w₀` a stage's may be, as a fraction of `|w₀|₁`, for
/// the expansion; beyond (or on the other side of `u_rw = 0`, where the bow's coefficient
/// gives way to the stern's) the stage's loads are evaluated exactly.
pub const EXPANSION_REACH: f64 = 1.0 / 32.0;
