//! The numbers of the sea figure's spectrum panel: the realised elevation's band-averaged
//! periodogram, and what a record of the target spectrum can say about H_s.
//!
//! **The periodogram.** A record `ζ_0 … ζ_{N−1}` sampled every `Δt` (its mean removed) has the
//! one-sided periodogram `Ŝ(ω_j) = Δt |Z_j|² / (π N)` at `ω_j = j Δω`, `Δω = 2π / (N Δt)`,
//! `Z_j = Σ_i ζ_i e^{−2πi j i / N}`; by Parseval `Σ_{j=1}^{⌊(N−1)/2⌋} Ŝ(ω_j) Δω` is the record's
//! variance `(1/N) Σ ζ_i²` (exactly for odd `N`; an even `N` adds half its Nyquist bin).
//! Averaging `K` neighbouring bins into a band keeps the sum, so the drawn curve's area is the
//! variance the record holds below the panel's upper frequency; each band has `2K` degrees of
//! freedom (a raw bin two, whatever the record's length).
//!
//! **The standard error of 4·std(ζ).** For a stationary Gaussian sea of one-sided spectrum
//! `S(ω)`, the variance estimate `m̂₀` of a record `T` long has `Var m̂₀ ≈ (2/T) ∫ R(τ)² dτ`
//! (`R` its autocovariance, the integral over all τ; Bendat and Piersol, *Random Data*, §8.2),
//! and `∫ R² dτ = π ∫₀^∞ S(ω)² dω` (Parseval). With the correlation time
//! `τ_c = π ∫ S² dω / m₀²` the record holds `T / τ_c` independent samples, and
//! `Var m̂₀ / m₀² = 2 τ_c / T`, as `T / τ_c` independent Gaussian samples would give. Then
//! `Ĥ_s = 4 √m̂₀` has the relative standard error `½ √(2 τ_c / T) = √(τ_c / (2T))`, and a
//! relative error `ε` needs `T = τ_c / (2 ε²)`: `200 τ_c` for 5 %. (A band of width `B` of
//! white noise has `τ_c = π / B`: `T B / π` samples, the classical `2 B_Hz T`.)

use std::f64::consts::{PI, TAU};

use coxswain::environment::WaveSpec;
use coxswain::environment::waves::realise;

/// A record's band-averaged periodogram.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Periodogram {
    /// The bands: (lower edge, upper edge, mean Ŝ over the band) in rad/s and m²·s/rad.
    pub bands: Vec<(f64, f64, f64)>,
    /// Bins per band, `K`.
    pub bins_per_band: usize,
    /// The bin spacing `Δω = 2π / (N Δt)` (rad/s).
    pub bin: f64,
    /// The record's variance `(1/N) Σ (ζ_i − ζ̄)²`.
    pub variance: f64,
}

impl Periodogram {
    /// The area under the band curve, `Σ Ŝ_band · K Δω`: the variance the bands hold.
    pub(crate) fn area(&self) -> f64 {
        self.bands.iter().map(|&(lo, hi, s)| s * (hi - lo)).sum()
    }
}

/// The periodogram of `zeta` sampled at the uniformly spaced times `t` (at least 16 samples,
/// steps equal to 10⁻⁶ of a step), averaged over bands of `K` bins, `K` the whole number of
/// bins nearest to `band` rad/s (at least one): the whole bands of the bins `ω_j ≤ omega_hi`
/// below the Nyquist frequency; `None` for a record too short or not uniform.
pub(crate) fn periodogram(
    t: &[f64],
    zeta: &[f64],
    omega_hi: f64,
    band: f64,
) -> Option<Periodogram> {
    let n = t.len().min(zeta.len());
    if n < 16 {
        return None;
    }
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    let uniform = t[..n]
        .windows(2)
        .all(|w| ((w[1] - w[0]) - dt).abs() <= 1e-6 * dt);
    if !(dt > 0.0 && uniform) {
        return None;
    }
    let mean = zeta[..n].iter().sum::<f64>() / n as f64;
    let x: Vec<f64> = zeta[..n].iter().map(|z| z - mean).collect();
    let variance = x.iter().map(|v| v * v).sum::<f64>() / n as f64;
    let bin = TAU / (n as f64 * dt);
    let k = ((band / bin).round() as usize).max(1);
    let last_bin = ((omega_hi / bin).floor() as usize).min((n - 1) / 2);
    // The twiddles e^{−2πi m/N}, m = 0 … N−1: bin j's sample i takes m = j i mod N.
    let twiddle: Vec<(f64, f64)> = (0..n)
        .map(|m| (TAU * m as f64 / n as f64).sin_cos())
        .collect();
    let power = |j: usize| {
        let (mut re, mut im) = (0.0, 0.0);
        let mut m = 0usize;
        for &v in &x {
            let (s, c) = twiddle[m];
            re += v * c;
            im -= v * s;
            m += j;
            if m >= n {
                m -= n;
            }
        }
        dt * (re * re + im * im) / (PI * n as f64)
    };
    let bands = (0..last_bin / k)
        .map(|b| {
            let first = 1 + b * k;
            let mean = (first..first + k).map(power).sum::<f64>() / k as f64;
            (
                (first as f64 - 0.5) * bin,
                (first as f64 - 0.5 + k as f64) * bin,
                mean,
            )
        })
        .collect();
    Some(Periodogram {
        bands,
        bins_per_band: k,
        bin,
        variance,
    })
}

/// What a record of `spec`'s sea `duration` seconds long can say about H_s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Record {
    /// `4 √m₀` of the spectrum over the band the realisation draws from, `[0.5, 3] ω_p`.
    pub band_hs: f64,
    /// `4 √(Σ A²/2)`: what the realisation's components hold.
    pub realised_hs: f64,
    /// The correlation time `τ_c = π ∫ S² dω / m₀²` over that band (s).
    pub tau_c: f64,
    /// The standard error of 4·std(ζ) over the record, `band_hs √(τ_c / (2T))` (m).
    pub standard_error: f64,
    /// The record length for a 5 % standard error, `200 τ_c` (s).
    pub five_percent: f64,
}

/// [`Record`] of `spec` for a record `duration` long (midpoint sums of 4096 intervals over the
/// band: the JONSWAP peak, some 0.05 ω_p wide, spans about 80 of them).
pub(crate) fn record(spec: &WaveSpec, duration: f64) -> Record {
    let (lo, hi) = spec.omega_range();
    let steps = 4096;
    let dw = (hi - lo) / steps as f64;
    let (mut m0, mut s2) = (0.0, 0.0);
    for i in 0..steps {
        let s = spec
            .spectrum
            .density(lo + (i as f64 + 0.5) * dw, spec.hs, spec.tp);
        m0 += s * dw;
        s2 += s * s * dw;
    }
    let tau_c = if m0 > 0.0 { PI * s2 / (m0 * m0) } else { 0.0 };
    let band_hs = 4.0 * m0.sqrt();
    let realised: f64 = realise(spec)
        .iter()
        .map(|c| 0.5 * c.amplitude * c.amplitude)
        .sum();
    Record {
        band_hs,
        realised_hs: 4.0 * realised.sqrt(),
        tau_c,
        standard_error: band_hs * (tau_c / (2.0 * duration)).sqrt(),
        five_percent: tau_c / (2.0 * 0.05 * 0.05),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use coxswain::environment::spectrum::Spectrum;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, StandardNormal};

    fn sea4(seed: u64) -> WaveSpec {
        WaveSpec {
            spectrum: Spectrum::Jonswap { gamma: 3.3 },
            hs: 1.875,
            tp: 8.8,
            direction: 0.5,
            components: 64,
            spreading: 1,
            seed,
        }
    }

    /// Parseval: over every bin up to Nyquist, the bands hold the variance to rounding (odd
    /// `N`, so no Nyquist bin), for bands of one bin and of several (the bins past the last
    /// whole band then left out, so compared with the bins' own sum).
    #[test]
    fn the_periodogram_holds_the_record_s_variance() {
        let n = 1001;
        let t: Vec<f64> = (0..n).map(|i| 0.1 * i as f64).collect();
        // Two lines off the bin grid and a ramp: leakage everywhere.
        let z: Vec<f64> = t
            .iter()
            .map(|&t| 0.7 * (0.73 * t).cos() + 0.3 * (1.91 * t + 1.0).sin() + 0.01 * t)
            .collect();
        let all = periodogram(&t, &z, f64::INFINITY, 0.0).unwrap();
        assert_eq!(all.bins_per_band, 1);
        assert_eq!(all.bands.len(), (n - 1) / 2);
        assert!(
            (all.area() / all.variance - 1.0).abs() < 1e-12,
            "{}",
            all.area()
        );
        let banded = periodogram(&t, &z, f64::INFINITY, 3.0 * all.bin).unwrap();
        assert_eq!(banded.bins_per_band, 3);
        let kept: f64 = all.bands[..3 * banded.bands.len()]
            .iter()
            .map(|b| b.2 * all.bin)
            .sum();
        assert!((banded.area() / kept - 1.0).abs() < 1e-12);
        // The bands are 3 bins wide and stop at the upper frequency asked for.
        let short = periodogram(&t, &z, 2.0, 3.0 * all.bin).unwrap();
        let last = short.bands.last().unwrap();
        assert!(last.1 <= 2.0 + 0.5 * all.bin && last.1 > 2.0 - 3.5 * all.bin);
        assert!((short.bands[0].1 - short.bands[0].0 - 3.0 * all.bin).abs() < 1e-12);
        // A record not sampled uniformly is refused.
        let mut bent = t.clone();
        bent[500] += 0.01;
        assert!(periodogram(&bent, &z, 2.0, 0.1).is_none());
    }

    /// A line on a bin puts its variance a²/2 into that bin alone: Ŝ = a²/(2 Δω) there.
    #[test]
    fn a_line_on_a_bin_lands_in_it() {
        let (n, dt) = (801, 0.25);
        let bin = TAU / (n as f64 * dt);
        let t: Vec<f64> = (0..n).map(|i| dt * i as f64).collect();
        let z: Vec<f64> = t.iter().map(|&t| 1.2 * (40.0 * bin * t).cos()).collect();
        let p = periodogram(&t, &z, 100.0 * bin, 0.0).unwrap();
        let peak = p.bands[39];
        assert!(
            (peak.2 * bin / (0.5 * 1.2 * 1.2) - 1.0).abs() < 1e-9,
            "{peak:?}"
        );
        assert!(
            p.bands
                .iter()
                .enumerate()
                .all(|(i, b)| i == 39 || b.2 < 1e-20)
        );
    }

    /// Band-limited white noise `S = m₀/B` on a band `B` wide: `τ_c = π/B`. The target's
    /// record: its band's H_s just below the target (the tails beyond [0.5, 3] ω_p), its
    /// realisation's within 3 % of that (a Riemann sum with a random node in each of 64
    /// bins), a 5 % error needing 200 τ_c.
    #[test]
    fn the_correlation_time_of_white_noise_and_of_sea_state_4() {
        let r = record(&sea4(1), 300.0);
        assert!(r.band_hs < 1.875 && r.band_hs > 0.98 * 1.875, "{r:?}");
        assert!((r.realised_hs / r.band_hs - 1.0).abs() < 0.03, "{r:?}");
        assert!((r.standard_error / r.band_hs - (r.tau_c / 600.0).sqrt()).abs() < 1e-12);
        assert!((r.five_percent / r.tau_c - 200.0).abs() < 1e-9);
        // White noise: m₀ = 1 over B = 2 rad/s, the integral over the band exact.
        let (b, m0) = (2.0, 1.0);
        let s2 = (m0 / b) * (m0 / b) * b;
        assert!((PI * s2 / (m0 * m0) - PI / b).abs() < 1e-12);
    }

    /// The standard error against a Monte Carlo of the Gaussian sea it is stated for: 400
    /// records of 300 s, each a sum over 256 frequencies on a grid across [0.5, 3] ω_p with
    /// independent Gaussian cosine and sine coefficients of variance S Δω (a Gaussian process
    /// of the spectrum; its period 2π/Δω = 903 s is longer than the record). The spread of
    /// their 4·std(ζ) is the formula's within 12 %: the Monte Carlo's own relative error is
    /// 1/√(2 · 399) = 3.5 % (3 of them 10.6 %), and the formula's T ≫ τ_c leaves out terms of
    /// order τ_c/T ≈ 2 %.
    #[test]
    fn the_standard_error_is_a_gaussian_sea_s_scatter() {
        let spec = sea4(1);
        let r = record(&spec, 300.0);
        let (lo, hi) = spec.omega_range();
        let m = 256;
        let dw = (hi - lo) / m as f64;
        let omegas: Vec<f64> = (0..m).map(|i| lo + (i as f64 + 0.5) * dw).collect();
        let sd: Vec<f64> = omegas
            .iter()
            .map(|&w| (spec.spectrum.density(w, spec.hs, spec.tp) * dw).sqrt())
            .collect();
        let (n, dt) = (600, 0.5);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let estimates: Vec<f64> = (0..400)
            .map(|_| {
                let mut z = vec![0.0; n];
                for (&w, &s) in omegas.iter().zip(&sd) {
                    let a: f64 = StandardNormal.sample(&mut rng);
                    let b: f64 = StandardNormal.sample(&mut rng);
                    let (a, b) = (a * s, b * s);
                    let step = (w * dt).sin_cos();
                    let (mut c, mut si) = (1.0, 0.0);
                    for zi in z.iter_mut() {
                        *zi += a * c + b * si;
                        (c, si) = (c * step.1 - si * step.0, si * step.1 + c * step.0);
                    }
                }
                let mean = z.iter().sum::<f64>() / n as f64;
                4.0 * (z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64).sqrt()
            })
            .collect();
        let mean = estimates.iter().sum::<f64>() / 400.0;
        let spread = (estimates.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / 399.0).sqrt();
        assert!(
            (spread / r.standard_error - 1.0).abs() < 0.12,
            "Monte Carlo {spread} m, formula {} m",
            r.standard_error
        );
    }

    /// The simulator's sea is a sum of 64 components of fixed amplitudes (random phases and
    /// frequencies, `realise`), not a Gaussian sea: at a fixed point its 300-s records scatter
    /// less than the formula says (docs/world.md: about 0.11 m against 0.199 m over 400 seeds).
    /// Checked: below three quarters of it, and centred on the realisations' own H_s within
    /// a standard error of the mean (0.11 / √400 ≈ 0.006 m, three of them 0.02 m).
    #[test]
    fn the_simulated_sea_scatters_less_than_a_gaussian_one() {
        let r = record(&sea4(1), 300.0);
        let (n, dt) = (3001, 0.1);
        let (mut records, mut own) = (Vec::new(), Vec::new());
        for seed in 0..400 {
            let spec = sea4(seed);
            let components = realise(&spec);
            let z: Vec<f64> = (0..n)
                .map(|i| {
                    let t = dt * i as f64;
                    components
                        .iter()
                        .map(|c| c.amplitude * (c.omega * t + c.phase).cos())
                        .sum()
                })
                .collect();
            let mean = z.iter().sum::<f64>() / n as f64;
            let var = z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
            records.push(4.0 * var.sqrt());
            own.push(record(&spec, 300.0).realised_hs);
        }
        let mean = records.iter().sum::<f64>() / 400.0;
        let spread = (records.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / 399.0).sqrt();
        let own_mean = own.iter().sum::<f64>() / 400.0;
        assert!(
            spread < 0.75 * r.standard_error,
            "{spread} against {}",
            r.standard_error
        );
        assert!((mean - own_mean).abs() < 0.02, "{mean} against {own_mean}");
    }
}
