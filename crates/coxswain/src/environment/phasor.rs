//! The rotations the wave and gust sums advance their phases by, instead of a `sin_cos` per
//! component per step, and their error bound.
//!
//! A component `a cos(θ)` is kept as its phasor `a (cos θ, sin θ)`. Its phase advances by
//! `ω h` each step: a rotation by the constant `(cos ω h, sin ω h)` computed once per run.
//! A wave's phase also changes with the vessel's position, `−(k_x Δx + k_y Δy)`, a small angle
//! per step (the vessel moves a small part of a wave length in one step): a rotation by
//! [`small_rotation`], a short series. Each rotation rounds by about one ulp of the amplitude,
//! in modulus and in phase, and the series truncates by [`small_rotation_error`]; after
//! [`REANCHOR_STEPS`] steps (or at any step that does not follow the last) the phasors are
//! computed afresh from their phases by `sin_cos`, so the error stays below
//! `REANCHOR_STEPS · (4 ulp + truncation)` of the amplitude ([`chain_error_bound`]).

/// Steps between fresh evaluations of the phasors.
pub const REANCHOR_STEPS: usize = 128;

/// The largest angle [`small_rotation`] takes; a larger one is a jump, and the caller starts
/// afresh.
pub const SMALL_ANGLE: f64 = 0.125;

/// `(cos ε, sin ε)` by their Taylor series to `ε⁶` and `ε⁷` (truncation at most
/// [`small_rotation_error`]`(ε)`), for `|ε| ≤` [`SMALL_ANGLE`].
#[inline(always)]
pub fn small_rotation(eps: f64) -> (f64, f64) {
    const S3: f64 = -1.0 / 6.0;
    const S5: f64 = 1.0 / 120.0;
    const S7: f64 = -1.0 / 5040.0;
    const C4: f64 = 1.0 / 24.0;
    const C6: f64 = -1.0 / 720.0;
    let e2 = eps * eps;
    let s = eps + eps * e2 * (S3 + e2 * (S5 + e2 * S7));
    let c = 1.0 + e2 * (-0.5 + e2 * (C4 + e2 * C6));
    (c, s)
}

/// The truncation bound of [`small_rotation`]: the first omitted terms, `ε⁸/8! + ε⁹/9!`.
pub fn small_rotation_error(eps: f64) -> f64 {
    let e = eps.abs();
    e.powi(8) / 40320.0 + e.powi(9) / 362_880.0
}

/// The bound on a chained phasor's error relative to its amplitude after `steps` steps (at
/// most [`REANCHOR_STEPS`] between fresh evaluations), each rotated by the constant step
/// rotation and by a small angle of at most `max_eps`: four roundings of `f64::EPSILON / 2`
/// per complex product, two products per step, plus the series' truncation.
pub fn chain_error_bound(steps: usize, max_eps: f64) -> f64 {
    steps as f64 * (2.0 * 4.0 * 0.5 * f64::EPSILON * 2.0 + small_rotation_error(max_eps))
}

/// `(re, im) · (c + i s)`.
#[inline(always)]
pub fn rotate(re: f64, im: f64, c: f64, s: f64) -> (f64, f64) {
    (re * c - im * s, re * s + im * c)
}

/// The most steps between two nodes of a term evaluated at nodes ([`node_weights`]).
pub const MAX_NODE_STEPS: usize = 16;

/// Steps per node for steps of `h` when the fastest component has the angular frequency
/// `omega_max`: the most (up to [`MAX_NODE_STEPS`]) with `ω_max Δ ≤ 0.3`, at least 1. The
/// cubic's error is then at most `0.3⁴/24 ≈ 3.4·10⁻⁴` of the fastest component's load for a
/// vessel at rest (more in motion, by `(1 + k|ṗ|/ω)⁴`: `Waves::stage_error_bound`), and
/// `(ω/ω_max)⁴` of that for a slower one: `1/81` of it at a JONSWAP sea's peak, whose
/// components carry the load.
pub fn node_steps(omega_max: f64, h: f64) -> usize {
    let m = (0.3 / (omega_max * h)).floor();
    if m.is_finite() && m >= 1.0 {
        (m as usize).min(MAX_NODE_STEPS)
    } else {
        1
    }
}

/// The weights of the cubic through the values at the nodes `−2, −1, 0, 1` (in units of the
/// node spacing) at `x ∈ [0, 1]`: Lagrange's, `w₋₂ = −(x+1)x(x−1)/6`, `w₋₁ = (x+2)x(x−1)/2`,
/// `w₀ = −(x+2)(x+1)(x−1)/2`, `w₁ = (x+2)(x+1)x/6`. For a smooth `g` the interpolant's error
/// is at most `Δ⁴/24 · max|g⁗| · max|(x+2)(x+1)x(x−1)|`, and the last factor is at most 1 on
/// `[0, 1]` (with `y = x² + x ∈ [0, 2]` it is `|y (y − 2)|`).
#[inline]
pub fn node_weights(x: f64) -> [f64; 4] {
    let (a, b, c, d) = (x + 2.0, x + 1.0, x, x - 1.0);
    [
        -b * c * d / 6.0,
        a * c * d / 2.0,
        -a * b * d / 2.0,
        a * b * c / 6.0,
    ]
}

/// Each step's weights within a node interval of `m` steps: the cubic's ([`node_weights`]) at
/// the step's three times `t`, `t + h/2`, `t + h`, that is at `(step + time/2) / m` of the
/// interval (the steps beyond `m` unused).
pub fn step_weights(m: usize) -> [[[f64; 4]; 3]; MAX_NODE_STEPS] {
    std::array::from_fn(|step| {
        std::array::from_fn(|time| node_weights((step as f64 + 0.5 * time as f64) / m as f64))
    })
}

/// The largest `Σ |w_i|` of the first `m` steps' weights ([`step_weights`]): how much the
/// nodes' own errors can grow at a stage.
pub fn step_lebesgue(weights: &[[[f64; 4]; 3]; MAX_NODE_STEPS], m: usize) -> f64 {
    weights
        .iter()
        .take(m)
        .flatten()
        .map(|w| w.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// `Σ |w_i|` of [`node_weights`] at `x`: how much the nodes' own errors can grow in the
/// interpolant (at most 1.632, near `x = 0.55`; 1.625 at `x = 1/2`).
pub fn node_lebesgue(x: f64) -> f64 {
    node_weights(x).iter().map(|w| w.abs()).sum()
}

/// A bound on `|d⁴/dt⁴ cos Φ(t)|` from bounds `d = [|Φ′|, |Φ″|, |Φ‴|, |Φ⁗|]` (Faà di Bruno:
/// `Φ′⁴ + 6 Φ′² Φ″ + 4 Φ′ Φ‴ + 3 Φ″² + Φ⁗`).
pub fn fourth_derivative_bound(d: [f64; 4]) -> f64 {
    let [d1, d2, d3, d4] = d;
    d1.powi(4) + 6.0 * d1 * d1 * d2 + 4.0 * d1 * d3 + 3.0 * d2 * d2 + d4
}

/// Two `f64` lanes, one SSE2 register of every x86-64: the component loops are written in
/// these, each operation lane by lane (so that the compiler packs the two lanes of one sum
/// together, rather than lanes of different sums with shuffles), with no fused operations.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(16))]
pub struct F2(pub [f64; 2]);

impl F2 {
    /// Both lanes `v`.
    #[inline(always)]
    pub const fn splat(v: f64) -> Self {
        Self([v, v])
    }

    /// The lanes' sum.
    #[inline(always)]
    pub fn total(self) -> f64 {
        self.0[0] + self.0[1]
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl std::ops::$trait for F2 {
            type Output = F2;
            #[inline(always)]
            fn $method(self, o: F2) -> F2 {
                F2([self.0[0] $op o.0[0], self.0[1] $op o.0[1]])
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);

impl std::ops::AddAssign for F2 {
    #[inline(always)]
    fn add_assign(&mut self, o: F2) {
        *self = *self + o;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_rotation_is_within_its_truncation_bound() {
        for i in -1000..=1000 {
            let eps = SMALL_ANGLE * i as f64 / 1000.0;
            let (c, s) = small_rotation(eps);
            let (s_ref, c_ref) = eps.sin_cos();
            let bound = small_rotation_error(eps) + 2.0 * f64::EPSILON;
            assert!((c - c_ref).abs() <= bound, "cos {eps}");
            assert!((s - s_ref).abs() <= bound, "sin {eps}");
        }
    }

    /// The weights reproduce cubics exactly and sum to 1; the Lebesgue sum stays below 1.632.
    #[test]
    fn node_weights_interpolate_cubics() {
        let cubic = |x: f64| 0.3 - 1.2 * x + 0.7 * x * x - 0.45 * x * x * x;
        for i in 0..=64 {
            let x = i as f64 / 64.0;
            let w = node_weights(x);
            let got: f64 = w
                .iter()
                .zip([-2.0, -1.0, 0.0, 1.0])
                .map(|(w, n)| w * cubic(n))
                .sum();
            assert!((got - cubic(x)).abs() < 1e-14, "x = {x}");
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
            assert!(node_lebesgue(x) <= 1.632);
        }
        assert_eq!(node_weights(0.0), [0.0, 0.0, 1.0, 0.0]);
        assert_eq!(node_weights(1.0), [0.0, 0.0, 0.0, 1.0]);
    }
}
