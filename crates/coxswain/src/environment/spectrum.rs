//! Wave spectra (WORLD §8; Fossen 2021 §10.2.1, MSS `waveSpectrum.m`): `S(ω)` in m²·s/rad for
//! `ω` in rad/s, with `ω₀ = 2π / T_p` the peak frequency.

/// Gravity `g` (m/s²), as WORLD §8.
pub const G: f64 = 9.81;

/// The JONSWAP spectrum (WORLD §8):
/// `S(ω) = (1 − 0.287 ln γ) (5/16) H_s² ω₀⁴ ω⁻⁵ exp(−1.25 (ω₀/ω)⁴) γ^exp(−(ω − ω₀)² / (2 σ² ω₀²))`,
/// `σ = 0.07` for `ω < ω₀`, else `0.09`. `S = 0` for `ω ≤ 0`.
pub fn jonswap(omega: f64, hs: f64, tp: f64, gamma: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    let w0 = 2.0 * std::f64::consts::PI / tp;
    let sigma = if omega < w0 { 0.07 } else { 0.09 };
    let peak = (-(omega - w0).powi(2) / (2.0 * sigma * sigma * w0 * w0)).exp();
    (1.0 - 0.287 * gamma.ln())
        * (5.0 / 16.0)
        * hs
        * hs
        * w0.powi(4)
        * omega.powi(-5)
        * (-1.25 * (w0 / omega).powi(4)).exp()
        * gamma.powf(peak)
}

/// The ITTC-modified Pierson–Moskowitz spectrum (WORLD §8):
/// `S(ω) = 487 H_s² / T_p⁴ · ω⁻⁵ · exp(−1949 / (T_p⁴ ω⁴))`. `S = 0` for `ω ≤ 0`.
pub fn pierson_moskowitz(omega: f64, hs: f64, tp: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    let tp4 = tp.powi(4);
    487.0 * hs * hs / tp4 * omega.powi(-5) * (-1949.0 / (tp4 * omega.powi(4))).exp()
}

/// DNV's rule for JONSWAP's `γ` (WORLD §8): `k = 2π / (ω₀ √H_s) = T_p / √H_s`;
/// `γ = 5` for `k ≤ 3.6`, `exp(5.75 − 1.15 k)` for `k ≤ 5`, else 1.
pub fn dnv_gamma(hs: f64, tp: f64) -> f64 {
    let k = tp / hs.sqrt();
    if k <= 3.6 {
        5.0
    } else if k <= 5.0 {
        (5.75 - 1.15 * k).exp()
    } else {
        1.0
    }
}

/// A spectrum kind with its parameters beyond `H_s`, `T_p`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spectrum {
    /// JONSWAP with peak enhancement `γ ∈ [1, 7]`.
    Jonswap {
        /// The peak enhancement factor.
        gamma: f64,
    },
    /// ITTC-modified Pierson–Moskowitz.
    PiersonMoskowitz,
}

impl Spectrum {
    /// The density `S(ω)` (m²·s/rad) for `H_s` (m) and `T_p` (s).
    pub fn density(&self, omega: f64, hs: f64, tp: f64) -> f64 {
        match *self {
            Self::Jonswap { gamma } => jonswap(omega, hs, tp, gamma),
            Self::PiersonMoskowitz => pierson_moskowitz(omega, hs, tp),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ITTC spectrum's constants are those of a PM spectrum in `H_s`, `T_p`:
    /// `487 ≈ (5/16) (2π)⁴ = 487.05` and `1949 ≈ 1.25 (2π)⁴ = 1948.2`; JONSWAP with γ = 1
    /// is the same spectrum to those roundings.
    #[test]
    fn jonswap_with_gamma_one_is_pierson_moskowitz() {
        let peak = (1..400)
            .map(|i| pierson_moskowitz(0.01 * i as f64, 3.0, 9.0))
            .fold(0.0, f64::max);
        for i in 1..400 {
            let w = 0.01 * i as f64;
            let (j, p) = (jonswap(w, 3.0, 9.0, 1.0), pierson_moskowitz(w, 3.0, 9.0));
            // The constants differ by 1e-4 and 4e-4 relative: well within 1e-3 of the peak.
            assert!((j - p).abs() <= 1e-3 * peak, "ω = {w}: {j} vs {p}");
        }
    }

    #[test]
    fn dnv_gamma_follows_its_three_ranges() {
        assert_eq!(dnv_gamma(4.0, 7.0), 5.0); // k = 3.5
        assert!((dnv_gamma(4.0, 8.0) - (5.75f64 - 1.15 * 4.0).exp()).abs() < 1e-15);
        assert_eq!(dnv_gamma(1.0, 12.0), 1.0);
    }
}
