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
//! **Cost: the loads at nodes, the stages interpolated.** The sums over the components are
//! evaluated at *nodes* `Δ = m h` apart (`m` steps, [`node_steps`]), one node ahead: at the
//! step that starts at node `t_j`, the phasors `A_k e^{iΦ_k}` are advanced to `t_j + Δ` and to
//! the position predicted from the step's state, `p_j + Δ ṗ_j + Δ²/2 â` with `â` from the last
//! two nodes' velocities (a rotation by the constant `e^{iω Δ}` and by the small angle of the
//! displacement, [`super::phasor`]; `sin_cos` afresh every [`REANCHOR_STEPS`] nodes, at a
//! jump, or a step that does not follow the last), and one pass sums `ζ`, the three
//! first-order loads and the two drift sums. Every RK4 stage between `t_j` and `t_j + Δ` (the
//! step's own time offsets) takes the cubic through the nodes `t_j − 2Δ … t_j + Δ`
//! ([`node_weights`](super::phasor::node_weights)). The error per stage is bounded by
//! [`Waves::stage_error_bound`]: the interpolation's `Δ⁴/24 · max|g⁗|` per component (its phase rate along the path,
//! `ω + k |ṗ|`, to the fourth power, and the path's acceleration terms), plus the nodes' own
//! position error times `k` and the interpolant's Lebesgue sum (at most 1.632): `5/12 Δ³
//! max|p⃛|` for the prediction, `2 Δ² max|p̈|` in the first four intervals after a fresh start
//! (whose nodes are extrapolated linearly from its state, up to two intervals back). The RAOs
//! are taken at the heading of the node where it last had moved more than
//! [`HEADING_TOLERANCE`]: for long-crested waves (one bin and weight for every component)
//! interpolated in the table within the node's pass itself, for short-crested waves (a bin
//! per direction) interpolated again then into held arrays.

use std::f64::consts::{PI, TAU};

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;

use crate::integrate::follows;
use crate::params::Violation;

use super::force::{ForceTerm, LoadChannel, StagePoint};
use super::gust::uniform;
pub use super::phasor::node_steps;
use super::phasor::{F2, MAX_NODE_STEPS, REANCHOR_STEPS, SMALL_ANGLE, step_weights};
use super::rao::{ComponentLoads, HEADING_BINS, RaoSource, component_table};
use super::spectrum::{G, Spectrum};

/// How far the heading may move (rad) before the RAOs are taken at the heading again.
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

/// The width of the explicit lanes ([`F2`]) the component loops are written in: two, an SSE2
/// register of every x86-64 (with wider lanes the compiler packs lanes of different sums
/// together, with shuffles and spilled accumulators). The per-component arrays are padded to
/// a multiple of it with zero amplitude.
const LANES: usize = 2;

/// The largest phase error (rad) a node's position may have (its prediction against the
/// state's position when the node is reached) before the node is evaluated again at the
/// state's position (so that every node in the cubic is within it; beyond [`NODE_ANGLE`], a
/// jump, the nodes are evaluated afresh).
pub const NODE_TOLERANCE: f64 = 1e-3;

/// The largest displacement phase `ε` (rad) a node's advance rotates by: the series of
/// [`small_rotation`](super::phasor::small_rotation) at `ε/4` (at most [`SMALL_ANGLE`]),
/// squared twice. Beyond it (a vessel fast against the shortest waves) the phasors are evaluated
/// afresh by `sin_cos`.
pub const NODE_ANGLE: f64 = 4.0 * SMALL_ANGLE;

/// `v` in lanes (its length a multiple of [`LANES`]).
fn lanes(v: &[f64]) -> &[[f64; LANES]] {
    v.as_chunks::<LANES>().0
}

/// The chain of nodes: the expected next step, where the step is between nodes, the passes
/// since the phasors were evaluated afresh, the newest node's position, the ground velocity
/// at the last node.
#[derive(Debug, Clone, Copy)]
struct Chain {
    next: f64,
    step: usize,
    passes: usize,
    at: (f64, f64),
    velocity: (f64, f64),
}

/// What one wave component costs in memory (bytes): the component, its wave numbers,
/// rotation, phasor and loads (10 numbers), and its load table over the [`HEADING_BINS`]
/// relative headings with the table's slopes (`2 × 10 × HEADING_BINS` numbers). A sea of
/// `N M` components takes about `N M` times this (`Waves::heap_bytes`, within the padding
/// to an even count).
pub const BYTES_PER_COMPONENT: usize =
    std::mem::size_of::<WaveComponent>() + 8 * (2 + 2 + 2 + 10 + 2 * 10 * HEADING_BINS);

/// The waves as a [`ForceTerm`].
#[derive(Debug, Clone)]
pub struct Waves {
    spec: WaveSpec,
    pub(super) components: Vec<WaveComponent>,
    /// The components' directions, each with the range of components travelling it.
    pub(super) groups: Vec<(f64, usize, usize)>,
    /// Per component (padded): `k cos β`, `k sin β`.
    kx: Vec<f64>,
    ky: Vec<f64>,
    /// The node rotation `(cos ω Δ, sin ω Δ)`.
    rot: [Vec<f64>; 2],
    /// [`ComponentLoads`] per unit amplitude by relative direction: entry `j` of component
    /// `i` at bin `b` is `table[(b · 10 + j) · n + i]`, `n` the padded count.
    table: Vec<f64>,
    /// The table's differences to the next bin, `table[b + 1] − table[b]`, in its layout.
    slopes: Vec<f64>,
    /// The loads at the heading `heading`, one array per entry of [`ComponentLoads`].
    pub(super) loads: [Vec<f64>; 10],
    pub(super) heading: f64,
    /// Phasors `A e^{iΦ}` at the newest node.
    re: Vec<f64>,
    im: Vec<f64>,
    k_max: f64,
    omega_max: f64,
    pub(super) h: f64,
    /// Steps per node, `m`.
    pub(super) m: usize,
    chain: Option<Chain>,
    /// `ζ`, `X`, `Y` (first order plus drift), `N` at the nodes `t_j − 2Δ, t_j − Δ, t_j,
    /// t_j + Δ`, one array per quantity.
    nodes: [[f64; 4]; 4],
    /// The cubic's weights per step within a node interval and the step's three times.
    pub(super) weights: [[[f64; 4]; 3]; MAX_NODE_STEPS],
    last: [f64; 4],
}

impl Waves {
    /// The bytes its components and tables hold on the heap ([`BYTES_PER_COMPONENT`] each).
    pub fn heap_bytes(&self) -> usize {
        let numbers = self.kx.len()
            + self.ky.len()
            + self.rot.iter().map(Vec::len).sum::<usize>()
            + self.table.len()
            + self.slopes.len()
            + self.loads.iter().map(Vec::len).sum::<usize>()
            + self.re.len()
            + self.im.len();
        self.components.len() * std::mem::size_of::<WaveComponent>()
            + 8 * numbers
            + self.groups.len() * std::mem::size_of::<(f64, usize, usize)>()
    }

    /// The waves of `spec` with the force RAOs and drift of `hull`: a hull's main dimensions
    /// (the box approximations) or a vessel's own table.
    pub fn new(spec: &WaveSpec, hull: &dyn RaoSource) -> Self {
        let components = realise(spec);
        let n = components.len().div_ceil(LANES) * LANES;
        let mut kx = vec![0.0; n];
        let mut ky = vec![0.0; n];
        let mut table = vec![0.0; HEADING_BINS * 10 * n];
        let mut groups: Vec<(f64, usize, usize)> = Vec::new();
        for (i, c) in components.iter().enumerate() {
            let k = c.omega * c.omega / G;
            let (s, co) = c.direction.sin_cos();
            kx[i] = k * co;
            ky[i] = k * s;
            for (b, row) in component_table(hull, c.omega).into_iter().enumerate() {
                for (j, v) in row.into_iter().enumerate() {
                    table[(b * 10 + j) * n + i] = v;
                }
            }
            match groups.last_mut() {
                Some(g) if g.0 == c.direction => g.2 = i + 1,
                _ => groups.push((c.direction, i, i + 1)),
            }
        }
        let k_max = components
            .iter()
            .map(|c| c.omega * c.omega / G)
            .fold(0.0, f64::max);
        let omega_max = components.iter().map(|c| c.omega).fold(0.0, f64::max);
        let lanes = || vec![0.0; n];
        Self {
            spec: *spec,
            components,
            groups,
            kx,
            ky,
            rot: [vec![1.0; n], lanes()],
            slopes: (0..table.len())
                .map(|k| {
                    let (b, rest) = (k / (10 * n), k % (10 * n));
                    table[((b + 1) % HEADING_BINS) * 10 * n + rest] - table[k]
                })
                .collect(),
            table,
            loads: std::array::from_fn(|_| lanes()),
            heading: f64::NAN,
            re: lanes(),
            im: lanes(),
            k_max,
            omega_max,
            h: 0.0,
            m: 1,
            chain: None,
            nodes: [[0.0; 4]; 4],
            weights: [[[0.0; 4]; 3]; MAX_NODE_STEPS],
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

    /// Steps per node of the current run ([`node_steps`]).
    pub fn steps_per_node(&self) -> usize {
        self.m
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
        let c = &self.components[i];
        c.omega * t - (self.kx[i] * x + self.ky[i] * y) + c.phase
    }

    /// The table bin and weight of the relative direction `direction − ψ`.
    fn bin(direction: f64, psi: f64) -> (usize, f64) {
        let rel = (direction - psi).rem_euclid(TAU);
        let u = rel / TAU * HEADING_BINS as f64;
        let b = (u.floor() as usize).min(HEADING_BINS - 1);
        (b, u - b as f64)
    }

    /// The loads of component `i` at relative heading `ψ`, interpolated in the table.
    pub(super) fn interpolated(&self, i: usize, psi: f64) -> ComponentLoads {
        let n = self.re.len();
        let (b, w) = Self::bin(self.components[i].direction, psi);
        let b1 = (b + 1) % HEADING_BINS;
        std::array::from_fn(|j| {
            let lo = self.table[(b * 10 + j) * n + i];
            lo + w * (self.table[(b1 * 10 + j) * n + i] - lo)
        })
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

    /// The RAOs at the heading `psi`: kept as the heading for long-crested waves (whose node
    /// pass interpolates the table itself, [`Waves::set_node`]); for short-crested waves one
    /// bin and weight per direction, interpolated into the held arrays.
    #[inline(never)]
    fn refresh_loads(&mut self, psi: f64) {
        let n = self.re.len();
        self.heading = psi;
        if self.groups.len() == 1 {
            return;
        }
        for &(direction, start, end) in &self.groups {
            let (b, w) = Self::bin(direction, psi);
            let b1 = (b + 1) % HEADING_BINS;
            for (j, dest) in self.loads.iter_mut().enumerate() {
                let lo = &self.table[(b * 10 + j) * n..][start..end];
                let hi = &self.table[(b1 * 10 + j) * n..][start..end];
                let dest = &mut dest[start..end];
                for ((d, l), h) in dest.iter_mut().zip(lo).zip(hi) {
                    *d = l + w * (h - l);
                }
            }
        }
    }

    /// The phasors afresh at `(t, x, y)` by `sin_cos`.
    fn anchor(&mut self, t: f64, x: f64, y: f64) {
        for i in 0..self.components.len() {
            let (s, c) = self.phase(i, t, x, y).sin_cos();
            let a = self.components[i].amplitude;
            self.re[i] = a * c;
            self.im[i] = a * s;
        }
    }

    /// The phasors advanced by one node interval (if `TIMED`) and the displacement
    /// `(dx, dy)`: `· e^{iωΔ} · e^{−iε}`, `ε = k_x dx + k_y dy`, `e^{−iε}` by [`small_rotation`](super::phasor::small_rotation)'s series
    /// (the same operations, in lanes).
    #[inline(never)]
    fn advance<const TIMED: bool>(&mut self, dx: f64, dy: f64) {
        const S3: f64 = -1.0 / 6.0;
        const S5: f64 = 1.0 / 120.0;
        const S7: f64 = -1.0 / 5040.0;
        const C4: f64 = 1.0 / 24.0;
        const C6: f64 = -1.0 / 720.0;
        let sp = F2::splat;
        let (kx, ky) = (lanes(&self.kx), lanes(&self.ky));
        let (rc, rs) = (lanes(&self.rot[0]), lanes(&self.rot[1]));
        let (re, im) = (
            self.re.as_chunks_mut::<LANES>().0,
            self.im.as_chunks_mut::<LANES>().0,
        );
        let n = re.len();
        let (im, kx, ky, rc, rs) = (&mut im[..n], &kx[..n], &ky[..n], &rc[..n], &rs[..n]);
        let (hx, hy) = (sp(0.25 * dx), sp(0.25 * dy));
        for i in 0..n {
            // The series at ε/4, squared twice: `e^{−iε} = ((e^{−iε/4})²)²`.
            let eps = F2(kx[i]) * hx + F2(ky[i]) * hy;
            let e2 = eps * eps;
            let s = eps + eps * e2 * (sp(S3) + e2 * (sp(S5) + e2 * sp(S7)));
            let c = sp(1.0) + e2 * (sp(-0.5) + e2 * (sp(C4) + e2 * sp(C6)));
            let (c, s) = (c * c - s * s, sp(2.0) * c * s);
            let (c, s) = (c * c - s * s, sp(2.0) * c * s);
            let (r, q) = (F2(re[i]), F2(im[i]));
            let (a, b) = if TIMED {
                let (fc, fs) = (F2(rc[i]), F2(rs[i]));
                (r * fc - q * fs, r * fs + q * fc)
            } else {
                (r, q)
            };
            re[i] = (a * c + b * s).0;
            im[i] = (b * c - a * s).0;
        }
    }

    /// Node `slot`'s `ζ`, `X`, `Y`, `N` (first order plus drift) from the phasors (the lanes'
    /// sums of [`Waves::sums`]).
    fn set_node(&mut self, slot: usize) {
        let s = if let [(direction, _, _)] = self.groups[..] {
            let n = self.re.len();
            let (b, w) = Self::bin(direction, self.heading);
            fn row(table: &[f64], b: usize, n: usize) -> [&[[f64; LANES]]; 10] {
                std::array::from_fn(|j| lanes(&table[(b * 10 + j) * n..][..n]))
            }
            self.sums::<true>(row(&self.table, b, n), row(&self.slopes, b, n), w)
        } else {
            let l = std::array::from_fn(|j| lanes(&self.loads[j]));
            self.sums::<false>(l, l, 0.0)
        }
        .map(F2::total);
        let drift = [s[4] * s[6] + s[5] * s[7], s[8] * s[10] + s[9] * s[11]];
        let values = [s[0], s[1] + drift[0], s[2] + drift[1], s[3]];
        for (q, v) in self.nodes.iter_mut().zip(values) {
            q[slot] = v;
        }
    }

    /// The running sums of the node's values in lanes ([`F2`]), with the loads per unit
    /// amplitude `lo + w · slope` (`INTERPOLATE`) or `lo`, four per pass over the components:
    /// `ζ, X, Y, N`, then per drift load `Re U, Im U, Re V, Im V`. Every array is
    /// sliced to the same length first, so that the loops run without bounds checks; the lanes
    /// are returned unsummed, so that the compiler packs the two lanes of each sum together
    /// (summing them here makes it pack different sums' lanes, with shuffles).
    #[inline(never)]
    fn sums<const INTERPOLATE: bool>(
        &self,
        lo: [&[[f64; LANES]]; 10],
        slope: [&[[f64; LANES]]; 10],
        w: f64,
    ) -> [F2; 12] {
        let (re, im) = (lanes(&self.re), lanes(&self.im));
        let n = re.len();
        let im = &im[..n];
        let lo: [&[[f64; LANES]]; 10] = std::array::from_fn(|j| &lo[j][..n]);
        let slope: [&[[f64; LANES]]; 10] = std::array::from_fn(|j| &slope[j][..n]);
        let w = F2::splat(w);
        // Entry `j` of component lanes `i`: the table's between the two bins (as
        // `l + w (h − l)`, the difference `h − l` tabulated), or the held loads.
        let f = |j: usize, i: usize| {
            let l = F2(lo[j][i]);
            if INTERPOLATE {
                l + w * F2(slope[j][i])
            } else {
                l
            }
        };
        let mut out = [F2::default(); 12];
        let (mut z, mut x, mut y, mut m) = (out[0], out[1], out[2], out[3]);
        for i in 0..n {
            let (r, q) = (F2(re[i]), F2(im[i]));
            z += r;
            x += f(0, i) * r - f(1, i) * q;
            y += f(2, i) * r - f(3, i) * q;
            m += f(4, i) * r - f(5, i) * q;
        }
        out[..4].copy_from_slice(&[z, x, y, m]);
        for d in 0..2 {
            let zero = F2::default();
            let (mut ur, mut ui, mut vr, mut vi) = (zero, zero, zero, zero);
            for i in 0..n {
                let (r, q, c, sc) = (F2(re[i]), F2(im[i]), f(6 + 2 * d, i), f(7 + 2 * d, i));
                ur += sc * r;
                ui += sc * q;
                vr += c * r;
                vi += c * q;
            }
            out[4 + 4 * d..8 + 4 * d].copy_from_slice(&[ur, ui, vr, vi]);
        }
        out
    }

    /// The nodes afresh for the node at `t` with the position `(x, y)` and the ground
    /// velocity `(xd, yd)`: `t + iΔ`, `i = −2..=1`, each at `p + iΔ ṗ`.
    fn restart(&mut self, t: f64, p: (f64, f64), v: (f64, f64), psi: f64) {
        let delta = self.m as f64 * self.h;
        self.refresh_loads(psi);
        for (slot, i) in [-2.0, -1.0, 0.0, 1.0].into_iter().enumerate() {
            let at = (p.0 + i * delta * v.0, p.1 + i * delta * v.1);
            self.anchor(t + i * delta, at.0, at.1);
            self.set_node(slot);
        }
        self.chain = Some(Chain {
            next: t + self.h,
            step: 0,
            passes: 0,
            at: (p.0 + delta * v.0, p.1 + delta * v.1),
            velocity: v,
        });
    }

    /// A step's stage 0 at `p`: the chain followed between nodes (inlined into the stage), or
    /// [`Waves::node`].
    #[inline(always)]
    fn begin(&mut self, p: &StagePoint) {
        if let Some(chain) = &mut self.chain
            && chain.step + 1 < self.m
            && follows(p.t, chain.next)
        {
            chain.next = p.t + self.h;
            chain.step += 1;
            return;
        }
        self.node(p);
    }

    /// A step's stage 0 at a node, or off the chain: the node evaluated, or the nodes afresh.
    #[inline(never)]
    fn node(&mut self, p: &StagePoint) {
        let s = &p.state;
        let (t, pos) = (p.t, (s.x, s.y));
        let v = (
            s.u * p.cos_phi - s.v * p.sin_phi,
            s.u * p.sin_phi + s.v * p.cos_phi,
        );
        // Between nodes, [`Waves::begin`] has followed the chain: here the step is at a node
        // or off the chain.
        let Some(chain) = self.chain.filter(|c| follows(t, c.next)) else {
            return self.restart(t, pos, v, s.phi);
        };
        // A node: its prediction against the state (beyond the tolerance, the node again at
        // the state's own position; a jump, afresh), then the next node ahead.
        let (ex, ey) = (pos.0 - chain.at.0, pos.1 - chain.at.1);
        let error = self.k_max * (ex.abs() + ey.abs());
        let mut chain = chain;
        if error > NODE_ANGLE || (error > NODE_TOLERANCE && chain.passes >= REANCHOR_STEPS) {
            return self.restart(t, pos, v, s.phi);
        }
        if error > NODE_TOLERANCE {
            self.advance::<false>(ex, ey);
            if (s.phi - self.heading).abs() > HEADING_TOLERANCE {
                self.refresh_loads(s.phi);
            }
            self.set_node(3);
            chain.at = pos;
            chain.passes += 1;
        }
        let delta = self.m as f64 * self.h;
        // `p + Δ ṗ + Δ²/2 â`, `â = (ṗ − ṗ_prev)/Δ`: off the path by at most `5/12 Δ³ max|p⃛|`.
        let w = chain.velocity;
        let at = (
            pos.0 + delta * v.0 + 0.5 * delta * (v.0 - w.0),
            pos.1 + delta * v.1 + 0.5 * delta * (v.1 - w.1),
        );
        let (dx, dy) = (at.0 - chain.at.0, at.1 - chain.at.1);
        let passes =
            if chain.passes < REANCHOR_STEPS && self.k_max * (dx.abs() + dy.abs()) <= NODE_ANGLE {
                self.advance::<true>(dx, dy);
                chain.passes + 1
            } else {
                self.anchor(t + delta, at.0, at.1);
                0
            };
        if (s.phi - self.heading).abs() > HEADING_TOLERANCE {
            self.refresh_loads(s.phi);
        }
        for q in &mut self.nodes {
            q.copy_within(1.., 0);
        }
        self.set_node(3);
        self.chain = Some(Chain {
            next: t + self.h,
            step: 0,
            passes,
            at,
            velocity: v,
        });
    }
}

impl ForceTerm for Waves {
    fn channels(&self) -> &[LoadChannel] {
        &WAVE_CHANNELS
    }

    fn start(&mut self, h: f64) {
        self.h = h;
        self.m = node_steps(self.omega_max, h);
        let delta = self.m as f64 * h;
        for (i, c) in self.components.iter().enumerate() {
            let (s, co) = (c.omega * delta).sin_cos();
            self.rot[0][i] = co;
            self.rot[1][i] = s;
        }
        self.weights = step_weights(self.m);
        self.chain = None;
        self.heading = f64::NAN;
        self.last = [0.0; 4];
    }

    #[inline(always)]
    fn load(&mut self, p: &StagePoint) -> [f64; 3] {
        if p.stage == 0 {
            self.begin(p);
        }
        let step = self.chain.map_or(0, |c| c.step);
        let w = self.weights[step][p.time_index()];
        let v = |q: &[f64; 4]| (w[0] * q[0] + w[1] * q[1]) + (w[2] * q[2] + w[3] * q[3]);
        let [z, x, y, n] = &self.nodes;
        let load = [v(x), v(y), v(n)];
        if p.stage == 0 {
            self.last = [v(z), load[0], load[1], load[2]];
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::rao::HullDimensions;

    /// The stated cost per component is what a sea holds: 64 components (an even count, no
    /// padding) in 4 directions take 256 × [`BYTES_PER_COMPONENT`] plus the 4 directions'
    /// entries.
    #[test]
    fn a_sea_holds_its_stated_bytes_per_component() {
        let spec = WaveSpec {
            hs: 2.0,
            components: 64,
            spreading: 4,
            ..WaveSpec::default()
        };
        let hull = HullDimensions {
            length: 76.2,
            beam: 18.8,
            draft: 6.0,
        };
        let waves = Waves::new(&spec, &hull);
        let groups = 4 * std::mem::size_of::<(f64, usize, usize)>();
        assert_eq!(waves.heap_bytes(), 256 * BYTES_PER_COMPONENT + groups);
    }
}
