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
}
