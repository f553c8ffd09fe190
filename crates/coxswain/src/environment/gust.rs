//! Gusts (WORLD §7): the NORSOK N-003 (Frøya) spectrum of the longitudinal wind speed and a
//! seeded realisation as a sum of harmonics, added to the mean wind speed.
//!
//! `S(f) = 320 (V₁₀/10)² (z/10)^0.45 / (1 + x^n)^(5/(3n))`, `x = 172 f (z/10)^(2/3) (V₁₀/10)^(−3/4)`,
//! `n = 0.468`, `f` in Hz, `S` in (m/s)²/Hz (Fossen 2021 §10.1.2; NORSOK N-003). The
//! realisation: [`GUST_COMPONENTS`] frequencies, one drawn uniformly inside each of as many
//! equal bins of `log f` over [[`GUST_F_MIN`], [`GUST_F_MAX`]], amplitude `√(2 S(f) Δf)` with
//! `Δf` the bin's width, phase uniform; `v_g(t) = Σ a_j cos(2π f_j t + φ_j)`.

use std::f64::consts::TAU;

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};

use super::phasor::{F2, REANCHOR_STEPS};

/// The number of gust harmonics.
pub const GUST_COMPONENTS: usize = 32;
/// The lowest gust frequency (Hz): one cycle per ten minutes, the mean wind's averaging time.
pub const GUST_F_MIN: f64 = 1.0 / 600.0;
/// The highest gust frequency (Hz): above it the spectrum holds under 1 % of the variance for
/// the winds of the Beaufort scale.
pub const GUST_F_MAX: f64 = 0.5;
/// The height the mean wind and the gusts refer to (m).
pub const GUST_HEIGHT: f64 = 10.0;

/// The NORSOK spectrum `S(f)` ((m/s)²/Hz) at `f` (Hz) for the mean speed `v10` (m/s) at
/// height `z` (m).
pub fn norsok(f: f64, v10: f64, z: f64) -> f64 {
    if f <= 0.0 || v10 <= 0.0 {
        return 0.0;
    }
    let n = 0.468;
    let x = 172.0 * f * (z / 10.0).powf(2.0 / 3.0) * (v10 / 10.0).powf(-0.75);
    320.0 * (v10 / 10.0).powi(2) * (z / 10.0).powf(0.45) / (1.0 + x.powf(n)).powf(5.0 / (3.0 * n))
}

/// A uniform draw in `[0, 1)` from the top 53 bits of the stream.
pub(crate) fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// The harmonics in lanes of two ([`F2`], structure of arrays), so that the step's loop
/// vectorises (as the waves' loops, [`super::waves`]).
const LANES: usize = 2;

/// A seeded gust realisation for a mean speed, evaluated at the stage times of consecutive
/// RK4 steps by rotating each harmonic's phasor (see [`super::phasor`]).
#[derive(Debug, Clone)]
pub struct Gust {
    omega: Vec<f64>,
    amplitude: Vec<f64>,
    phase: Vec<f64>,
    /// Phasors `a (cos θ, sin θ)` at the end of the last step (padded to the lanes).
    re: Vec<f64>,
    im: Vec<f64>,
    /// The half- and full-step rotations `(cos, sin)`.
    half: [Vec<f64>; 2],
    full: [Vec<f64>; 2],
    h: f64,
    chain: Option<(f64, usize)>,
    /// `v_g` at the last step's three times.
    values: [f64; 3],
}

impl Gust {
    /// The realisation for the mean speed `v10` (m/s) drawn from `seed` (ChaCha8, stream 1).
    pub fn new(v10: f64, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(1);
        let n = GUST_COMPONENTS;
        let (lo, hi) = (GUST_F_MIN.ln(), GUST_F_MAX.ln());
        let mut omega = Vec::with_capacity(n);
        let mut amplitude = Vec::with_capacity(n);
        let mut phase = Vec::with_capacity(n);
        for j in 0..n {
            let a = (lo + (hi - lo) * j as f64 / n as f64).exp();
            let b = (lo + (hi - lo) * (j + 1) as f64 / n as f64).exp();
            let f = a + (b - a) * uniform(&mut rng);
            omega.push(TAU * f);
            amplitude.push((2.0 * norsok(f, v10, GUST_HEIGHT) * (b - a)).sqrt());
            phase.push(TAU * uniform(&mut rng));
        }
        let padded = n.div_ceil(LANES) * LANES;
        let lanes = || vec![0.0; padded];
        Self {
            re: lanes(),
            im: lanes(),
            half: [lanes(), lanes()],
            full: [lanes(), lanes()],
            omega,
            amplitude,
            phase,
            h: 0.0,
            chain: None,
            values: [0.0; 3],
        }
    }

    /// `v_g(t)` evaluated directly.
    pub fn at(&self, t: f64) -> f64 {
        self.omega
            .iter()
            .zip(&self.amplitude)
            .zip(&self.phase)
            .map(|((w, a), p)| a * (w * t + p).cos())
            .sum()
    }

    /// The variance of the realisation, `Σ a²/2` ((m/s)²).
    pub fn variance(&self) -> f64 {
        self.amplitude.iter().map(|a| 0.5 * a * a).sum()
    }

    /// Fresh for RK4 steps of `h`.
    pub fn start(&mut self, h: f64) {
        self.h = h;
        for (i, w) in self.omega.iter().enumerate() {
            let (s, c) = (0.5 * w * h).sin_cos();
            (self.half[0][i], self.half[1][i]) = (c, s);
            let (s, c) = (w * h).sin_cos();
            (self.full[0][i], self.full[1][i]) = (c, s);
        }
        self.chain = None;
    }

    /// `[v_g(t), v_g(t + h/2), v_g(t + h)]` for the step from `t`: the phasors of the last
    /// step's end when `t` is that end (to rounding) and fewer than [`REANCHOR_STEPS`] steps
    /// have chained, else afresh by `sin_cos`.
    pub fn at_step(&mut self, t: f64) -> [f64; 3] {
        let chained = match self.chain {
            Some((end, n))
                if n < REANCHOR_STEPS && (t - end).abs() <= 4.0 * f64::EPSILON * t.abs() =>
            {
                self.chain = Some((t + self.h, n + 1));
                true
            }
            _ => {
                self.chain = Some((t + self.h, 0));
                false
            }
        };
        if !chained {
            for i in 0..self.omega.len() {
                let (s, c) = (self.omega[i] * t + self.phase[i]).sin_cos();
                self.re[i] = self.amplitude[i] * c;
                self.im[i] = self.amplitude[i] * s;
            }
        }
        let v = self.advance().map(F2::total);
        self.values = v;
        v
    }

    /// The lanes of `[v_g(t), v_g(t + h/2), v_g(t + h)]` from the phasors at `t`, which it
    /// advances to `t + h`. The lanes are returned unsummed, so that the compiler packs the two
    /// lanes of each sum together.
    #[inline(never)]
    fn advance(&mut self) -> [F2; 3] {
        let (re, im) = (
            self.re.as_chunks_mut::<LANES>().0,
            self.im.as_chunks_mut::<LANES>().0,
        );
        let n = re.len();
        fn l(v: &[f64], n: usize) -> &[[f64; LANES]] {
            &v.as_chunks::<LANES>().0[..n]
        }
        let (im, hc, hs, fc, fs) = (
            &mut im[..n],
            l(&self.half[0], n),
            l(&self.half[1], n),
            l(&self.full[0], n),
            l(&self.full[1], n),
        );
        let mut v = [F2::default(); 3];
        for i in 0..n {
            let (r, q) = (F2(re[i]), F2(im[i]));
            v[0] += r;
            v[1] += r * F2(hc[i]) - q * F2(hs[i]);
            let (fc, fs) = (F2(fc[i]), F2(fs[i]));
            let (er, ei) = (r * fc - q * fs, r * fs + q * fc);
            v[2] += er;
            (re[i], im[i]) = (er.0, ei.0);
        }
        v
    }

    /// The values of the last [`Gust::at_step`].
    pub fn values(&self) -> [f64; 3] {
        self.values
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::phasor::chain_error_bound;

    /// The spectrum against its formula evaluated independently at a few points.
    #[test]
    fn norsok_equals_its_formula() {
        for (f, v, z) in [(0.01, 10.0, 10.0), (0.1, 15.0, 10.0), (0.002, 5.0, 20.0)] {
            let x: f64 = 172.0 * f * (z / 10.0_f64).powf(2.0 / 3.0) * (v / 10.0_f64).powf(-0.75);
            let want = 320.0 * (v / 10.0_f64).powi(2) * (z / 10.0_f64).powf(0.45)
                / (1.0 + x.powf(0.468)).powf(5.0 / (3.0 * 0.468));
            assert!((norsok(f, v, z) - want).abs() <= 1e-14 * want);
        }
    }

    /// The chained values agree with the direct sum within the phasor chain's bound (times the
    /// sum of the amplitudes), over ten re-anchoring periods.
    #[test]
    fn chained_values_are_within_the_bound() {
        let mut gust = Gust::new(12.0, 7);
        let h = 0.01;
        gust.start(h);
        let total: f64 = gust.amplitude.iter().sum();
        let bound = chain_error_bound(REANCHOR_STEPS + 1, 0.0) * total + 1e-13 * total;
        for k in 0..(10 * REANCHOR_STEPS) {
            let t = k as f64 * h;
            let got = gust.at_step(t);
            for (g, time) in got.iter().zip(crate::integrate::rk4_distinct_times(t, h)) {
                assert!((g - gust.at(time)).abs() <= bound, "t = {t}");
            }
        }
    }
}
