//! Waves (WORLD §8; Fossen 2021 §10.2): a seeded realisation of a spectrum, the elevation at
//! the vessel, first-order loads by force RAOs and the mean and slowly varying drift.
//!
//! **Realisation.** `N` frequencies per direction, one drawn uniformly inside each of `N` equal
//! bins over `[ω_min, ω_max] = [0.5 ω₀, 3 ω₀]` (seeded, so the record does not repeat), each with
//! amplitude `A = √(2 S(ω) Δω D_m)`, phase uniform, wave number `k = ω²/g` (deep water). With
//! `spreading = M > 1` the directions are the centres of `M` equal bins of `β − β_wave` over
//! `[−π/2, π/2]`, weighted by `D_m ∝ (2/π) cos²(β_m − β_wave)` normalised to sum 1 (so the
//! variance is the spectrum's), each with its own frequencies and phases: `N M` components.
//! `ζ(x, y, t) = Σ A_k cos(Φ_k)`, `Φ_k = ω_k t − k_k (x cos β_k + y sin β_k) + φ_k`.
//!
//! **Loads** at `(x, y, ψ)`: first order `τ_i = Re Σ A_k F_i(ω_k, β_k − ψ) e^{iΦ_k}` with the
//! box RAOs of [`super::rao`] (Froude–Krylov), and drift by Newman's approximation in its
//! difference-frequency form, `F_i = Re[(Σ σ_ik c_ik e^{iΦ_k}) conj(Σ c_ik e^{iΦ_k})]`,
//! `c_ik = A_k √|T_i(ω_k, β_k − ψ)|`, `σ_ik = sign T_i`: its mean is the mean drift
//! `Σ A_k² T_i` and its fluctuation the slowly varying drift (for one sign, Newman's
//! `σ |Σ c_k e^{iΦ_k}|²`).
//!
//! **Cost** (see [`super::phasor`]). At each step's stage 0 one pass over the components:
//! the phasors `A_k e^{iΦ_k}` advanced from the last step's end by the vessel's displacement,
//! a rotation by the small angle `k_x Δx + k_y Δy` (re-anchored by `sin_cos` every
//! [`REANCHOR_STEPS`] steps), then the sums of `Re`, `ω Im`, `ω² Re`, `ω³ Im` of `F e^{iΦ}` per
//! load and of `k_x Im`, `k_y Im`. The stages' loads are then a cubic in the stage's time offset
//! `τ` plus a first-order correction for its displacement `(δx, δy)` from the step's start:
//! `τ_i ≈ R0 − τ I1 − τ²/2 R2 + τ³/6 I3 + δx Sx + δy Sy`, with an error per component of at most
//! `A |F| ((k d)²/2 + ω τ k d + (ω τ)⁴/24)`, `d = |δx| + |δy|` ([`Waves::stage_error_bound`]).
//! The RAOs are interpolated at the heading when it has moved more than
//! [`HEADING_TOLERANCE`] since they last were, and the drift is held over the step.

use std::f64::consts::{PI, TAU};

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;

use crate::params::Violation;

use super::force::{ForceTerm, LoadChannel, StagePoint};
use super::gust::uniform;
use super::phasor::{REANCHOR_STEPS, SMALL_ANGLE, rotate, small_rotation};
use super::rao::{ComponentLoads, HEADING_BINS, RaoSource, component_table};
use super::spectrum::{G, Spectrum};

/// How far the heading may move (rad) before the RAOs are interpolated again.
pub const HEADING_TOLERANCE: f64 = 1e-3;

/// The `[waves]` of a scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveSpec {
    /// The spectrum.
    pub spectrum: Spectrum,
    /// Significant wave height `H_s` (m).
    pub hs: f64,
    /// Peak period `T_p` (s).
    pub tp: f64,
    /// The direction the waves travel to, `β_wave` (rad), from the x axis towards y.
    pub direction: f64,
    /// Frequencies per direction, `N`.
    pub components: usize,
    /// Directions `M` (1: long-crested).
    pub spreading: usize,
    /// The realisation's seed.
    pub seed: u64,
}

impl Default for WaveSpec {
    fn default() -> Self {
        Self {
            spectrum: Spectrum::Jonswap { gamma: 3.3 },
            hs: 0.0,
            tp: 8.0,
            direction: 0.0,
            components: 64,
            spreading: 1,
            seed: 0,
        }
    }
}

impl WaveSpec {
    /// Every rule broken (WORLD §8): `H_s ≥ 0`, `T_p > 0`, `γ ∈ [1, 7]`, the direction finite,
    /// at least one component and one direction.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        Violation::check_non_negative(&mut out, "hs", self.hs);
        Violation::check_positive(&mut out, "tp", self.tp);
        Violation::check_finite(&mut out, "direction", self.direction);
        if let Spectrum::Jonswap { gamma } = self.spectrum
            && !(1.0..=7.0).contains(&gamma)
        {
            out.push(Violation::new(
                "gamma",
                gamma,
                "must be in [1, 7] (WORLD §8)",
            ));
        }
        if self.components < 1 {
            out.push(Violation::new(
                "components",
                self.components as f64,
                "must be >= 1",
            ));
        }
        if self.spreading < 1 {
            out.push(Violation::new(
                "spreading",
                self.spreading as f64,
                "must be >= 1",
            ));
        }
        out
    }

    /// `[ω_min, ω_max] = [0.5 ω₀, 3 ω₀]` (rad/s).
    pub fn omega_range(&self) -> (f64, f64) {
        let w0 = TAU / self.tp;
        (0.5 * w0, 3.0 * w0)
    }
}

/// One component of a realisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveComponent {
    /// Angular frequency `ω` (rad/s).
    pub omega: f64,
    /// Amplitude `A` (m).
    pub amplitude: f64,
    /// Phase `φ` (rad).
    pub phase: f64,
    /// Direction of travel `β` (rad).
    pub direction: f64,
}

/// The components of `spec`'s realisation (ChaCha8 from `seed`, stream 2).
pub fn realise(spec: &WaveSpec) -> Vec<WaveComponent> {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    rng.set_stream(2);
    let (lo, hi) = spec.omega_range();
    let n = spec.components;
    let m = spec.spreading;
    let dw = (hi - lo) / n as f64;
    let directions: Vec<(f64, f64)> = if m == 1 {
        vec![(spec.direction, 1.0)]
    } else {
        let raw: Vec<(f64, f64)> = (0..m)
            .map(|j| {
                let rel = -PI / 2.0 + PI * (j as f64 + 0.5) / m as f64;
                (spec.direction + rel, 2.0 / PI * rel.cos().powi(2))
            })
            .collect();
        let total: f64 = raw.iter().map(|d| d.1).sum();
        raw.into_iter().map(|(b, w)| (b, w / total)).collect()
    };
    let mut out = Vec::with_capacity(n * m);
    for (beta, weight) in directions {
        for i in 0..n {
            let omega = lo + dw * (i as f64 + uniform(&mut rng));
            let s = spec.spectrum.density(omega, spec.hs, spec.tp);
            out.push(WaveComponent {
                omega,
                amplitude: (2.0 * s * dw * weight).sqrt(),
                phase: TAU * uniform(&mut rng),
                direction: beta,
            });
        }
    }
    out
}

/// The waves' channels: `wave_zeta wave_X wave_Y wave_N`.
pub static WAVE_CHANNELS: [LoadChannel; 4] = [
    LoadChannel {
        name: "wave_zeta",
        unit: "m",
        doc: "Wave elevation ζ at the vessel's position at t_k (WORLD §8).",
    },
    LoadChannel {
        name: "wave_X",
        unit: "N",
        doc: "Wave surge force at t_k: first order (box Froude–Krylov RAOs) plus drift (Newman).",
    },
    LoadChannel {
        name: "wave_Y",
        unit: "N",
        doc: "Wave sway force at t_k.",
    },
    LoadChannel {
        name: "wave_N",
        unit: "N·m",
        doc: "Wave yaw moment at t_k (first order; the box's drift moment is 0).",
    },
];

const LANES: usize = 4;

/// What one step's pass over the components gives the stages.
#[derive(Debug, Clone, Copy, Default)]
struct StepSums {
    /// Per load: `R0, I1, R2, I3, Sx, Sy`.
    first: [[f64; 6]; 3],
    drift: [f64; 3],
    zeta: f64,
    x0: f64,
    y0: f64,
}

/// The waves as a [`ForceTerm`].
#[derive(Debug, Clone)]
pub struct Waves {
    spec: WaveSpec,
    components: Vec<WaveComponent>,
    /// Per component (padded to a multiple of 4 with zero amplitude): `ω`, `ω²`, `ω³`,
    /// `k cos β`, `k sin β`, the step rotation `(cos ωh, sin ωh)`.
    omega: [Vec<f64>; 3],
    kx: Vec<f64>,
    ky: Vec<f64>,
    full: [Vec<f64>; 2],
    /// Per component its loads per unit amplitude by relative direction ([`HEADING_BINS`]
    /// each; the phasors carry the amplitudes).
    table: Vec<ComponentLoads>,
    /// The loads at the heading `heading`, one array per entry of [`ComponentLoads`].
    loads: [Vec<f64>; 10],
    heading: f64,
    /// Phasors `A e^{iΦ}` at the last step's end (at its start position).
    re: Vec<f64>,
    im: Vec<f64>,
    k_max: f64,
    h: f64,
    /// The expected next start time, the chain's length, the last start position.
    chain: Option<(f64, usize, f64, f64)>,
    sums: StepSums,
    last: [f64; 4],
}

impl Waves {
    /// The waves of `spec` with the force RAOs and drift of `hull`: a hull's main dimensions
    /// (the box approximations) or a vessel's own table.
    pub fn new(spec: &WaveSpec, hull: &dyn RaoSource) -> Self {
        let components = realise(spec);
        let n = components.len().div_ceil(LANES) * LANES;
        let mut omega = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let (mut kx, mut ky) = (vec![0.0; n], vec![0.0; n]);
        let mut table = vec![[0.0; 10]; n * HEADING_BINS];
        for (i, c) in components.iter().enumerate() {
            omega[0][i] = c.omega;
            omega[1][i] = c.omega * c.omega;
            omega[2][i] = c.omega * c.omega * c.omega;
            let k = c.omega * c.omega / G;
            let (s, co) = c.direction.sin_cos();
            kx[i] = k * co;
            ky[i] = k * s;
            for (b, row) in component_table(hull, c.omega).into_iter().enumerate() {
                table[i * HEADING_BINS + b] = row;
            }
        }
        let k_max = components
            .iter()
            .map(|c| c.omega * c.omega / G)
            .fold(0.0, f64::max);
        Self {
            spec: *spec,
            components,
            omega,
            kx,
            ky,
            full: [vec![1.0; n], vec![0.0; n]],
            table,
            loads: std::array::from_fn(|_| vec![0.0; n]),
            heading: f64::NAN,
            re: vec![0.0; n],
            im: vec![0.0; n],
            k_max,
            h: 0.0,
            chain: None,
            sums: StepSums::default(),
            last: [0.0; 4],
        }
    }

    /// The spec.
    pub fn spec(&self) -> &WaveSpec {
        &self.spec
    }

    /// The realisation's components.
    pub fn components(&self) -> &[WaveComponent] {
        &self.components
    }

    /// `ζ(x, y, t)` by the direct sum.
    pub fn elevation(&self, t: f64, x: f64, y: f64) -> f64 {
        self.components
            .iter()
            .enumerate()
            .map(|(i, c)| c.amplitude * self.phase(i, t, x, y).cos())
            .sum()
    }

    fn phase(&self, i: usize, t: f64, x: f64, y: f64) -> f64 {
        self.omega[0][i] * t - (self.kx[i] * x + self.ky[i] * y) + self.components[i].phase
    }

    /// The loads of component `i` at relative heading `ψ`, interpolated in the table.
    fn interpolated(&self, i: usize, psi: f64) -> ComponentLoads {
        let rel = (self.components.get(i).map_or(0.0, |c| c.direction) - psi).rem_euclid(TAU);
        let u = rel / TAU * HEADING_BINS as f64;
        let b = (u.floor() as usize).min(HEADING_BINS - 1);
        let w = u - b as f64;
        let (lo, hi) = (
            &self.table[i * HEADING_BINS + b],
            &self.table[i * HEADING_BINS + (b + 1) % HEADING_BINS],
        );
        std::array::from_fn(|j| lo[j] + w * (hi[j] - lo[j]))
    }

    /// The first-order loads and the drift at `(t, x, y, ψ)` by the direct sums (`sin_cos` per
    /// component): what the stages approximate.
    pub fn direct_loads(&self, t: f64, x: f64, y: f64, psi: f64) -> ([f64; 3], [f64; 3]) {
        let mut first = [0.0; 3];
        let mut u = [(0.0, 0.0); 2];
        let mut v = [(0.0, 0.0); 2];
        for i in 0..self.components.len() {
            let (s, c) = self.phase(i, t, x, y).sin_cos();
            let a = self.components[i].amplitude;
            let (s, c) = (a * s, a * c);
            let l = self.interpolated(i, psi);
            for o in 0..3 {
                first[o] += l[2 * o] * c - l[2 * o + 1] * s;
            }
            for d in 0..2 {
                u[d].0 += l[7 + 2 * d] * c;
                u[d].1 += l[7 + 2 * d] * s;
                v[d].0 += l[6 + 2 * d] * c;
                v[d].1 += l[6 + 2 * d] * s;
            }
        }
        let drift = [
            u[0].0 * v[0].0 + u[0].1 * v[0].1,
            u[1].0 * v[1].0 + u[1].1 * v[1].1,
            0.0,
        ];
        (first, drift)
    }

    /// The drift of the last step (held over it).
    pub fn step_drift(&self) -> [f64; 3] {
        self.sums.drift
    }

    /// The bound on a stage's first-order load error (each of X, Y, N) at time offset `tau`
    /// and displacement `d = |δx| + |δy|` from the step's start, at the heading the RAOs were
    /// interpolated at: `Σ_k |A_k F_k| ((k d)²/2 + ω τ k d + (ω τ)⁴/24)`, plus the phasor
    /// chain's rounding.
    pub fn stage_error_bound(&self, tau: f64, d: f64) -> f64 {
        let mut bound = 0.0;
        for (i, c) in self.components.iter().enumerate() {
            let k = c.omega * c.omega / G;
            let l = &self.loads;
            let f = (0..3)
                .map(|o| l[2 * o][i].hypot(l[2 * o + 1][i]))
                .fold(0.0, f64::max);
            let (kd, wt) = (k * d, c.omega * tau);
            bound += c.amplitude * f * (0.5 * kd * kd + wt * kd + wt.powi(4) / 24.0 + 1e-12);
        }
        bound
    }

    fn refresh_loads(&mut self, psi: f64) {
        for i in 0..self.components.len() {
            let l = self.interpolated(i, psi);
            for (j, v) in l.into_iter().enumerate() {
                self.loads[j][i] = v;
            }
        }
        self.heading = psi;
    }

    /// Stage 0 of a step: the phasors at `(t, x, y)` and the step's sums.
    fn begin(&mut self, t: f64, x: f64, y: f64, psi: f64) {
        let chained = match self.chain {
            Some((end, n, x0, y0))
                if n < REANCHOR_STEPS
                    && (t - end).abs() <= 4.0 * f64::EPSILON * t.abs()
                    && self.k_max * ((x - x0).abs() + (y - y0).abs()) <= SMALL_ANGLE =>
            {
                let (dx, dy) = (x - x0, y - y0);
                for i in 0..self.re.len() {
                    let eps = self.kx[i] * dx + self.ky[i] * dy;
                    let (c, s) = small_rotation(eps);
                    (self.re[i], self.im[i]) = rotate(self.re[i], self.im[i], c, -s);
                }
                self.chain = Some((t + self.h, n + 1, x, y));
                true
            }
            _ => {
                for i in 0..self.components.len() {
                    let (s, c) = self.phase(i, t, x, y).sin_cos();
                    let a = self.components[i].amplitude;
                    self.re[i] = a * c;
                    self.im[i] = a * s;
                }
                self.chain = Some((t + self.h, 0, x, y));
                false
            }
        };
        if !chained || (psi - self.heading).abs() > HEADING_TOLERANCE || self.heading.is_nan() {
            self.refresh_loads(psi);
        }
        self.sums = self.sum_components();
        self.sums.x0 = x;
        self.sums.y0 = y;
    }

    /// One pass over the components in lanes of four: the step's sums, and the phasors
    /// rotated to the step's end. Every array is sliced to the same length first, so the loop
    /// runs without bounds checks.
    #[inline(never)]
    fn sum_components(&mut self) -> StepSums {
        let mut first = [[[0.0; LANES]; 6]; 3];
        let mut drift = [[[0.0; LANES]; 4]; 2];
        let mut zeta = [0.0; LANES];
        let n = self.re.len();
        let (re, im) = (&mut self.re[..n], &mut self.im[..n]);
        let [w1, w2, w3] = &self.omega;
        let (w1, w2, w3) = (&w1[..n], &w2[..n], &w3[..n]);
        let (kx, ky) = (&self.kx[..n], &self.ky[..n]);
        let (fc, fs) = (&self.full[0][..n], &self.full[1][..n]);
        let l: [&[f64]; 10] = std::array::from_fn(|j| &self.loads[j][..n]);
        for i in 0..n {
            let lane = i % LANES;
            let (pr, pi) = (re[i], im[i]);
            zeta[lane] += pr;
            for o in 0..3 {
                let (gr, gi) = (l[2 * o][i], l[2 * o + 1][i]);
                let r = gr * pr - gi * pi;
                let m = gr * pi + gi * pr;
                let acc = &mut first[o];
                acc[0][lane] += r;
                acc[1][lane] += w1[i] * m;
                acc[2][lane] += w2[i] * r;
                acc[3][lane] += w3[i] * m;
                acc[4][lane] += kx[i] * m;
                acc[5][lane] += ky[i] * m;
            }
            for (d, acc) in drift.iter_mut().enumerate() {
                let (c, sc) = (l[6 + 2 * d][i], l[7 + 2 * d][i]);
                acc[0][lane] += sc * pr;
                acc[1][lane] += sc * pi;
                acc[2][lane] += c * pr;
                acc[3][lane] += c * pi;
            }
            (re[i], im[i]) = rotate(pr, pi, fc[i], fs[i]);
        }
        let total = |a: &[f64; LANES]| (a[0] + a[1]) + (a[2] + a[3]);
        let mut sums = StepSums {
            zeta: total(&zeta),
            ..StepSums::default()
        };
        for (sum, acc) in sums.first.iter_mut().zip(&first) {
            for (s, a) in sum.iter_mut().zip(acc) {
                *s = total(a);
            }
        }
        for (d, acc) in drift.iter().enumerate() {
            let [ur, ui, vr, vi] = acc.each_ref().map(total);
            sums.drift[d] = ur * vr + ui * vi;
        }
        sums
    }
}

impl ForceTerm for Waves {
    fn channels(&self) -> &[LoadChannel] {
        &WAVE_CHANNELS
    }

    fn start(&mut self, h: f64) {
        self.h = h;
        for (i, w) in self.omega[0].iter().enumerate() {
            let (s, c) = (w * h).sin_cos();
            self.full[0][i] = c;
            self.full[1][i] = s;
        }
        self.chain = None;
        self.heading = f64::NAN;
        self.last = [0.0; 4];
    }

    #[inline]
    fn load(&mut self, p: &StagePoint) -> [f64; 3] {
        if p.stage == 0 {
            self.begin(p.t, p.state.x, p.state.y, p.state.phi);
        }
        let tau = [0.0, 0.5, 0.5, 1.0][p.stage] * self.h;
        let s = &self.sums;
        let (dx, dy) = (p.state.x - s.x0, p.state.y - s.y0);
        let (t2, t3) = (0.5 * tau * tau, tau * tau * tau / 6.0);
        let load: [f64; 3] = std::array::from_fn(|o| {
            let [r0, i1, r2, i3, sx, sy] = s.first[o];
            (r0 - tau * i1 - t2 * r2 + t3 * i3) + (dx * sx + dy * sy) + s.drift[o]
        });
        if p.stage == 0 {
            self.last = [s.zeta, load[0], load[1], load[2]];
        }
        load
    }

    fn record(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.last);
    }

    fn clone_box(&self) -> Box<dyn ForceTerm> {
        Box::new(self.clone())
    }
}
