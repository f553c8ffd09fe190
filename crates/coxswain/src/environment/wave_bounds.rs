//! The waves' stage error bound ([`Waves::stage_error_bound`], [`super::waves`]): what a
//! stage's load, interpolated between nodes, may be off the direct sums by.

use super::phasor::{
    REANCHOR_STEPS, SMALL_ANGLE, chain_error_bound, fourth_derivative_bound, node_lebesgue,
    step_lebesgue,
};
use super::rao::ComponentLoads;
use super::spectrum::G;
use super::waves::Waves;

/// The bound on a node phasor's error relative to its amplitude over a chain of at most
/// [`REANCHOR_STEPS`]` + 1` advances: per advance the constant rotation's, the two squarings'
/// and the quarter-angle rotation's roundings (eight complex products' worth, as
/// [`chain_error_bound`] counts two) and four times the series' truncation at `SMALL_ANGLE`
/// (each squaring doubles it).
pub fn node_chain_error_bound() -> f64 {
    4.0 * chain_error_bound(REANCHOR_STEPS + 1, SMALL_ANGLE)
}

/// Bounds on a vessel's path over the ground, each the largest `|·_x| + |·_y|` of its
/// derivatives (m/s, m/s², m/s³, m/s⁴), for [`Waves::stage_error_bound`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathBounds {
    /// Velocity.
    pub speed: f64,
    /// Acceleration.
    pub accel: f64,
    /// Jerk.
    pub jerk: f64,
    /// Snap.
    pub snap: f64,
}

impl Waves {
    /// The bounds `[first order, drift]` on a stage's load error (each of X, Y, N) for a
    /// vessel whose path keeps within `path` and whose heading stays where the RAOs were
    /// interpolated, for steps of `h` (after [`ForceTerm::start`](super::ForceTerm::start)); `fresh`: within the first
    /// four node intervals after a fresh start (whose nodes are extrapolated linearly, up to
    /// two intervals back).
    ///
    /// First order, per component of `A |F|` (the largest of the three loads' RAOs) with the
    /// phase rates `Φ′ ≤ ω + k v`, `Φ″ ≤ k a`, `Φ‴ ≤ k j`, `Φ⁗ ≤ k s`:
    /// `A |F| (Δ⁴/24 · D₄ + Λ (k e + c))`, `D₄` the fourth-derivative bound of
    /// [`fourth_derivative_bound`], `Λ` the largest Lebesgue sum of the stages' weights, `e`
    /// the nodes' position error (`5/12 Δ³ j` for the prediction `p + Δ ṗ + Δ²/2 â` with the
    /// acceleration `â` from the last two nodes' velocities; `2 Δ² a` when fresh), `c` the
    /// phasor chain's relative rounding ([`chain_error_bound`]). The drift is a sum over the
    /// pairs of components with the phases `Φ_i − Φ_j`: the same with `c_i c_j`, the
    /// differences of the rates, and twice the chain's rounding.
    pub fn stage_error_bound(&self, path: &PathBounds, fresh: bool) -> [f64; 2] {
        let delta = self.m as f64 * self.h;
        let lebesgue = step_lebesgue(&self.weights, self.m).max(node_lebesgue(0.0));
        let chain = node_chain_error_bound() + 64.0 * f64::EPSILON;
        let position = if fresh {
            2.0 * delta * delta * path.accel
        } else {
            5.0 / 12.0 * delta.powi(3) * path.jerk
        };
        let term = |dw: f64, dk: f64| {
            let d4 = fourth_derivative_bound([
                dw + dk * path.speed,
                dk * path.accel,
                dk * path.jerk,
                dk * path.snap,
            ]);
            (delta.powi(4) / 24.0 * d4, lebesgue * dk * position)
        };
        let mut first = 0.0;
        let mut roots = Vec::with_capacity(self.components.len());
        for (i, c) in self.components.iter().enumerate() {
            let k = c.omega * c.omega / G;
            let l = self.current_loads(i);
            let f = (0..3)
                .map(|o| l[2 * o].hypot(l[2 * o + 1]))
                .fold(0.0, f64::max);
            let (interp, node) = term(c.omega, k);
            first += c.amplitude * f * (interp + node + lebesgue * chain);
            roots.push((c.omega, k, c.amplitude * l[6].max(l[8])));
        }
        let mut drift = 0.0;
        for &(wi, ki, ci) in &roots {
            for &(wj, kj, cj) in &roots {
                let (interp, node) = term((wi - wj).abs(), (ki - kj).abs());
                drift += ci * cj * (interp + node + 2.0 * lebesgue * chain);
            }
        }
        [first, drift]
    }

    /// Component `i`'s loads at the held heading.
    pub(super) fn current_loads(&self, i: usize) -> ComponentLoads {
        if self.groups.len() == 1 {
            return self.interpolated(i, self.heading);
        }
        std::array::from_fn(|j| self.loads[j][i])
    }
}
