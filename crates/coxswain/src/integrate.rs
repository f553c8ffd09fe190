//! Fixed-step integration: classical RK4 (SPEC §9's plant integration) and the heading
//! trigonometry the simulator shares between its stages.
//!
//! This module depends on nothing else of the crate, so the environment (which needs the RK4
//! stage times) and the simulator (which needs the steps) both depend on it and not on each
//! other.

/// The distinct stage times of a classical RK4 step over `[t, t + h]`: `[t, t + h/2, t + h]`,
/// computed exactly as [`rk4`] computes them (`t + 0.5 h` and `t + h`).
#[inline]
pub fn rk4_distinct_times(t: f64, h: f64) -> [f64; 3] {
    [t, t + 0.5 * h, t + h]
}

/// Whether a step starting at `t` follows, to rounding, the one expected to start at
/// `expected` (the last step's end): what the evaluators that share work between steps
/// (the disturbance's sines, the gusts' and waves' phasors, the wind's history) chain on.
#[inline(always)]
pub fn follows(t: f64, expected: f64) -> bool {
    (t - expected).abs() <= 4.0 * f64::EPSILON * t.abs()
}

/// Which of [`rk4_distinct_times`] each of the four RK4 stages uses.
pub const RK4_STAGE_TIME: [usize; 4] = [0, 1, 1, 2];

/// One classical fourth-order Runge–Kutta step of `ẏ = f(t, y)` from `(t, y)` over `h`.
pub fn rk4<const N: usize>(
    mut f: impl FnMut(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: [f64; N],
    h: f64,
) -> [f64; N] {
    let times = rk4_distinct_times(t, h);
    rk4_staged(|stage, y| f(times[RK4_STAGE_TIME[stage]], y), y, h)
}

/// The RK4 step of [`rk4`] with the right-hand side given per stage (`0..4`) instead of per
/// time: `f(stage, y)`, stage `i` at time `rk4_distinct_times(t, h)[RK4_STAGE_TIME[i]]`.
#[inline(always)]
pub fn rk4_staged<const N: usize>(
    mut f: impl FnMut(usize, &[f64; N]) -> [f64; N],
    y: [f64; N],
    h: f64,
) -> [f64; N] {
    let offset = |y: &[f64; N], k: &[f64; N], c: f64| -> [f64; N] {
        let mut out = *y;
        for i in 0..N {
            out[i] += c * k[i];
        }
        out
    };
    let k1 = f(0, &y);
    let k2 = f(1, &offset(&y, &k1, 0.5 * h));
    let k3 = f(2, &offset(&y, &k2, 0.5 * h));
    let k4 = f(3, &offset(&y, &k3, h));
    let mut out = y;
    for i in 0..N {
        out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

/// `(sin φ, cos φ)` from `(sin φ0, cos φ0)` for an angle `φ` near `φ0`: with `δ = φ − φ0`,
/// `sin φ = sin φ0 + (sin φ0 (cos δ − 1) + cos φ0 sin δ)` and
/// `cos φ = cos φ0 + (cos φ0 (cos δ − 1) − sin φ0 sin δ)`, where `sin δ` and `cos δ − 1` are
/// their Taylor series to `δ⁷` and `δ⁸` (truncation below 10⁻¹⁹ relative for `|δ| ≤ 1/32`).
/// The result agrees with `φ.sin_cos()` to about one ulp; for `|δ| > 1/32` (or a non-finite
/// `δ`) it is `φ.sin_cos()`.
#[inline]
pub fn sin_cos_near(phi0: f64, sin0: f64, cos0: f64, phi: f64) -> (f64, f64) {
    let delta = phi - phi0;
    if delta.is_nan() || delta.abs() > 1.0 / 32.0 {
        return phi.sin_cos();
    }
    // Horner in δ² with the coefficients 1/3!, 1/5!, … as constants (no division).
    const S3: f64 = -1.0 / 6.0;
    const S5: f64 = 1.0 / 120.0;
    const S7: f64 = -1.0 / 5040.0;
    const C4: f64 = 1.0 / 24.0;
    const C6: f64 = -1.0 / 720.0;
    const C8: f64 = 1.0 / 40320.0;
    let d2 = delta * delta;
    let sin_d = delta + delta * d2 * (S3 + d2 * (S5 + d2 * S7));
    let cos_d_m1 = d2 * (-0.5 + d2 * (C4 + d2 * (C6 + d2 * C8)));
    (
        sin0 + (sin0 * cos_d_m1 + cos0 * sin_d),
        cos0 + (cos0 * cos_d_m1 - sin0 * sin_d),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_near_agrees_with_sin_cos_to_an_ulp() {
        let mut worst = 0.0_f64;
        for i in 0..2_000 {
            let phi0 = -7.0 + 0.007 * i as f64;
            let (sin0, cos0) = phi0.sin_cos();
            for delta in [
                0.0,
                1e-9,
                -3e-5,
                2e-4,
                -1e-3,
                0.01,
                -0.03,
                1.0 / 32.0,
                0.05,
                -0.4,
            ] {
                let phi = phi0 + delta;
                let (s, c) = sin_cos_near(phi0, sin0, cos0, phi);
                let (s_ref, c_ref) = phi.sin_cos();
                worst = worst.max((s - s_ref).abs()).max((c - c_ref).abs());
            }
        }
        // |sin|, |cos| ≤ 1: an ulp of 1 is 2.2e-16; allow two.
        assert!(worst <= 4.5e-16, "worst {worst:e}");
        assert!(sin_cos_near(0.0, 0.0, 1.0, f64::NAN).0.is_nan());
    }
}
