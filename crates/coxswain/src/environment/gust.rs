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

use crate::integrate::follows;

use super::phasor::{
    F2, MAX_NODE_STEPS, REANCHOR_STEPS, chain_error_bound, node_steps, step_lebesgue, step_weights,
};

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
/// RK4 steps from *nodes* `Δ = m h` apart ([`node_steps`]), as the waves' loads are
/// ([`super::waves`]): at the step that starts at node `t_j` the harmonics' phasors are
/// rotated on to `t_j + Δ` (by the constant `e^{iωΔ}`, [`super::phasor`]; `sin_cos` afresh
/// every [`REANCHOR_STEPS`] nodes or at a step that does not follow the last) and summed, and
/// each of a step's three times takes the cubic through the nodes `t_j − 2Δ … t_j + Δ`
/// ([`node_weights`](super::phasor::node_weights)). Its error is at most [`Gust::node_error_bound`].
#[derive(Debug, Clone)]
pub struct Gust {
    omega: Vec<f64>,
    amplitude: Vec<f64>,
    phase: Vec<f64>,
    /// Phasors `a (cos θ, sin θ)` at the newest node (padded to the lanes).
    re: Vec<f64>,
    im: Vec<f64>,
    /// The node rotation `(cos ω Δ, sin ω Δ)`.
    rot: [Vec<f64>; 2],
    h: f64,
    /// Steps per node, `m`.
    m: usize,
    /// The expected next step's time, the step's place between nodes, the node advances
    /// since the phasors were evaluated afresh.
    chain: Option<(f64, usize, usize)>,
    /// `v_g` at the nodes `t_j − 2Δ, t_j − Δ, t_j, t_j + Δ`.
    nodes: [f64; 4],
    /// The cubic's weights per step within a node interval and the step's three times.
    weights: [[[f64; 4]; 3]; MAX_NODE_STEPS],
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
            rot: [lanes(), lanes()],
            omega,
            amplitude,
            phase,
            h: 0.0,
            m: 1,
            chain: None,
            nodes: [0.0; 4],
            weights: [[[0.0; 4]; 3]; MAX_NODE_STEPS],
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

    /// Steps per node of the current run ([`node_steps`]).
    pub fn steps_per_node(&self) -> usize {
        self.m
    }

    /// Fresh for RK4 steps of `h`.
    pub fn start(&mut self, h: f64) {
        self.h = h;
        let omega_max = self.omega.iter().copied().fold(0.0, f64::max);
        self.m = node_steps(omega_max, h);
        let delta = self.m as f64 * h;
        for (i, w) in self.omega.iter().enumerate() {
            let (s, c) = (w * delta).sin_cos();
            (self.rot[0][i], self.rot[1][i]) = (c, s);
        }
        self.weights = step_weights(self.m);
        self.chain = None;
    }

    /// The bound on [`Gust::at_step`]'s error (m/s) after [`Gust::start`]: per harmonic, the
    /// cubic's `(ω Δ)⁴/24` of its amplitude ([`node_weights`](super::phasor::node_weights)) plus the nodes' chain rounding
    /// ([`chain_error_bound`]) times the largest Lebesgue sum of the step's weights.
    pub fn node_error_bound(&self) -> f64 {
        let delta = self.m as f64 * self.h;
        let lebesgue = step_lebesgue(&self.weights, self.m);
        let chain = chain_error_bound(REANCHOR_STEPS + 1, 0.0) + 64.0 * f64::EPSILON;
        self.omega
            .iter()
            .zip(&self.amplitude)
            .map(|(w, a)| a * ((w * delta).powi(4) / 24.0 + lebesgue * chain))
            .sum()
    }

    /// `[v_g(t), v_g(t + h/2), v_g(t + h)]` for the step from `t`: the chain of nodes
    /// followed when `t` is the last step's end (to rounding), a node evaluated when one is
    /// due, else the nodes afresh by `sin_cos`.
    #[inline(always)]
    pub fn at_step(&mut self, t: f64) -> [f64; 3] {
        let (step, passes) = match self.chain {
            Some((next, step, passes)) if step + 1 < self.m && follows(t, next) => {
                (step + 1, passes)
            }
            _ => (0, self.node(t)),
        };
        self.chain = Some((t + self.h, step, passes));
        let w = &self.weights[step];
        let n = &self.nodes;
        let v = w.map(|w| (w[0] * n[0] + w[1] * n[1]) + (w[2] * n[2] + w[3] * n[3]));
        self.values = v;
        v
    }

    /// The step from `t` at a node (the next node ahead) or off the chain (the nodes afresh);
    /// the node advances since the phasors were evaluated afresh.
    #[inline(never)]
    fn node(&mut self, t: f64) -> usize {
        let delta = self.m as f64 * self.h;
        match self.chain {
            Some((next, _, passes)) if follows(t, next) => {
                let passes = if passes < REANCHOR_STEPS {
                    self.advance();
                    passes + 1
                } else {
                    self.anchor(t + delta);
                    0
                };
                self.nodes.copy_within(1.., 0);
                self.nodes[3] = self.sum();
                passes
            }
            _ => {
                for (slot, i) in [-2.0, -1.0, 0.0, 1.0].into_iter().enumerate() {
                    self.anchor(t + i * delta);
                    self.nodes[slot] = self.sum();
                }
                0
            }
        }
    }

    /// The phasors afresh at `t` by `sin_cos`.
    fn anchor(&mut self, t: f64) {
        for i in 0..self.omega.len() {
            let (s, c) = (self.omega[i] * t + self.phase[i]).sin_cos();
            self.re[i] = self.amplitude[i] * c;
            self.im[i] = self.amplitude[i] * s;
        }
    }

    /// The phasors rotated on by one node interval, in lanes.
    fn advance(&mut self) {
        let (re, im) = (
            self.re.as_chunks_mut::<LANES>().0,
            self.im.as_chunks_mut::<LANES>().0,
        );
        let n = re.len();
        let (rc, rs) = (
            &self.rot[0].as_chunks::<LANES>().0[..n],
            &self.rot[1].as_chunks::<LANES>().0[..n],
        );
        let im = &mut im[..n];
        for i in 0..n {
            let (r, q, c, s) = (F2(re[i]), F2(im[i]), F2(rc[i]), F2(rs[i]));
            (re[i], im[i]) = ((r * c - q * s).0, (r * s + q * c).0);
        }
    }

    /// `Σ Re` of the phasors: `v_g` at the newest node.
    fn sum(&self) -> f64 {
        let mut v = F2::default();
        for r in self.re.as_chunks::<LANES>().0 {
            v += F2(*r);
        }
        v.total()
    }

    /// The values of the last [`Gust::at_step`].
    pub fn values(&self) -> [f64; 3] {
        self.values
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    /// The values at the stage times agree with the direct sum within
    /// [`Gust::node_error_bound`], over ten re-anchoring periods of nodes, with a restart
    /// (a step that does not follow the last) in between; and the bound is small: under
    /// 10⁻³ m/s for a 12 m/s wind (the harmonics' `(ω Δ)⁴/24 ≤ 0.3⁴/24` of their amplitudes).
    #[test]
    fn node_values_are_within_the_bound() {
        let mut gust = Gust::new(12.0, 7);
        let h = 0.01;
        gust.start(h);
        // The fastest harmonic is below 0.5 Hz: at least `0.3 / (π h) = 9.5` steps per node.
        assert!((9..=16).contains(&gust.steps_per_node()));
        let bound = gust.node_error_bound();
        assert!(bound < 1e-3, "{bound}");
        let mut worst: f64 = 0.0;
        let steps = 10 * REANCHOR_STEPS * gust.steps_per_node();
        for k in 0..steps {
            let t = if k < steps / 2 { k } else { k + 17 } as f64 * h;
            let got = gust.at_step(t);
            for (g, time) in got.iter().zip(crate::integrate::rk4_distinct_times(t, h)) {
                let err = (g - gust.at(time)).abs();
                assert!(err <= bound, "t = {t}: {err} > {bound}");
                worst = worst.max(err);
            }
        }
        // The bound is not loose by orders of magnitude: the cubic's error is reached within
        // a factor of 100.
        assert!(worst > bound / 100.0, "{worst} against {bound}");
    }
}
