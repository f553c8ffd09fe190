//! CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772, Table 1 and
//! equations (39)–(47)) as an ask/tell loop over the unit box `[0, 1]ⁿ`, seeded, with no
//! clock and no thread: the same seed and the same objective values give the same candidates,
//! bit for bit. Candidates outside the box are mirrored into it (period 2) and the mirrored
//! point is both evaluated and told, so every evaluated point lies within the bounds.
//!
//! The `cmaes` crate (0.2.2) was measured against this: with `default-features = false` it
//! still pulls in 48 crates (nalgebra, statrs, a second `rand` 0.8 and `rand_chacha` 0.3,
//! rayon) and evaluates a generation through a callback of its own (`next`, or `next_parallel`
//! on rayon's pool) — no ask/tell, so no journal replay and no stop between candidates — and
//! has no bounds. The update below is about 150 lines on `rand_chacha`, which the sweeps
//! already use (docs/tune.md, "Optimizer").

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// The default population `λ = 4 + ⌊3 ln n⌋` of an `n`-dimensional problem (tutorial,
/// Table 1).
pub fn default_population(n: usize) -> usize {
    4 + (3.0 * (n.max(1) as f64).ln()).floor() as usize
}

/// Mirrors `u` into `[0, 1]` (reflection at the bounds, period 2).
pub fn mirror(u: f64) -> f64 {
    let v = u.rem_euclid(2.0);
    if v > 1.0 { 2.0 - v } else { v }
}

/// The state of a CMA-ES run.
#[derive(Debug, Clone)]
pub struct Cmaes {
    n: usize,
    lambda: usize,
    weights: Vec<f64>,
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
    chi_n: f64,
    mean: Vec<f64>,
    sigma: f64,
    /// The covariance matrix `C`, row-major.
    c: Vec<f64>,
    p_sigma: Vec<f64>,
    p_c: Vec<f64>,
    /// The eigenvectors of `C` (columns of `B`, row-major) and the square roots of its
    /// eigenvalues (`D`).
    b: Vec<f64>,
    d: Vec<f64>,
    generation: usize,
    rng: ChaCha8Rng,
}

impl Cmaes {
    /// A run in `n` dimensions from `mean` (in `[0, 1]ⁿ`) with step size `sigma`, population
    /// `lambda` (≥ 2) and `seed`.
    pub fn new(mean: Vec<f64>, sigma: f64, lambda: usize, seed: u64) -> Self {
        let n = mean.len();
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=mu)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln())
            .collect();
        let total: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / total).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let nf = n as f64;
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let c_1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
        let c_mu =
            (1.0 - c_1).min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff));
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        let mut identity = vec![0.0; n * n];
        for i in 0..n {
            identity[i * n + i] = 1.0;
        }
        Self {
            n,
            lambda,
            weights,
            mu_eff,
            c_sigma,
            d_sigma,
            c_c,
            c_1,
            c_mu,
            chi_n,
            mean,
            sigma,
            c: identity.clone(),
            p_sigma: vec![0.0; n],
            p_c: vec![0.0; n],
            b: identity,
            d: vec![1.0; n],
            generation: 0,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// The population size λ.
    pub fn population(&self) -> usize {
        self.lambda
    }

    /// The generations told so far.
    pub fn generation(&self) -> usize {
        self.generation
    }

    /// The step size σ.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The distribution's mean.
    pub fn mean(&self) -> &[f64] {
        &self.mean
    }

    /// The next generation's λ candidates `m + σ B D z`, `z ~ N(0, I)`, mirrored into
    /// `[0, 1]ⁿ` (tutorial, (39)–(40)).
    pub fn ask(&mut self) -> Vec<Vec<f64>> {
        let n = self.n;
        (0..self.lambda)
            .map(|_| {
                let z: Vec<f64> = (0..n)
                    .map(|_| self.rng.sample::<f64, _>(StandardNormal))
                    .collect();
                (0..n)
                    .map(|i| {
                        let y: f64 = (0..n).map(|j| self.b[i * n + j] * self.d[j] * z[j]).sum();
                        mirror(self.mean[i] + self.sigma * y)
                    })
                    .collect()
            })
            .collect()
    }

    /// Tells the objective values `f` of the candidates `x` of the last [`Cmaes::ask`]
    /// (lower is better; ties keep the candidates' order) and updates mean, paths, covariance
    /// and step size (tutorial, (41)–(47)).
    pub fn tell(&mut self, x: &[Vec<f64>], f: &[f64]) {
        let n = self.n;
        let mut order: Vec<usize> = (0..x.len()).collect();
        order.sort_by(|&a, &b| f[a].total_cmp(&f[b]).then(a.cmp(&b)));
        let old = self.mean.clone();
        let y: Vec<Vec<f64>> = order
            .iter()
            .take(self.weights.len())
            .map(|&k| (0..n).map(|i| (x[k][i] - old[i]) / self.sigma).collect())
            .collect();
        let y_w: Vec<f64> = (0..n)
            .map(|i| self.weights.iter().zip(&y).map(|(w, yk)| w * yk[i]).sum())
            .collect();
        for i in 0..n {
            self.mean[i] = old[i] + self.sigma * y_w[i];
        }
        // C^{-1/2} y_w = B D^{-1} Bᵀ y_w.
        let bt_y: Vec<f64> = (0..n)
            .map(|j| (0..n).map(|i| self.b[i * n + j] * y_w[i]).sum::<f64>() / self.d[j])
            .collect();
        let whitened: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| self.b[i * n + j] * bt_y[j]).sum())
            .collect();
        let cs = (self.c_sigma * (2.0 - self.c_sigma) * self.mu_eff).sqrt();
        for (p, w) in self.p_sigma.iter_mut().zip(&whitened) {
            *p = (1.0 - self.c_sigma) * *p + cs * w;
        }
        let norm = self.p_sigma.iter().map(|p| p * p).sum::<f64>().sqrt();
        let g = (self.generation + 1) as f64;
        let h_sigma = norm / (1.0 - (1.0 - self.c_sigma).powf(2.0 * g)).sqrt()
            < (1.4 + 2.0 / (n as f64 + 1.0)) * self.chi_n;
        let h = if h_sigma { 1.0 } else { 0.0 };
        let cc = (self.c_c * (2.0 - self.c_c) * self.mu_eff).sqrt();
        for (p, y) in self.p_c.iter_mut().zip(&y_w) {
            *p = (1.0 - self.c_c) * *p + h * cc * y;
        }
        let keep = 1.0 - self.c_1 - self.c_mu + (1.0 - h) * self.c_1 * self.c_c * (2.0 - self.c_c);
        for i in 0..n {
            for j in 0..n {
                let rank_mu: f64 = self
                    .weights
                    .iter()
                    .zip(&y)
                    .map(|(w, yk)| w * yk[i] * yk[j])
                    .sum();
                self.c[i * n + j] = keep * self.c[i * n + j]
                    + self.c_1 * self.p_c[i] * self.p_c[j]
                    + self.c_mu * rank_mu;
            }
        }
        self.sigma *= ((self.c_sigma / self.d_sigma) * (norm / self.chi_n - 1.0)).exp();
        // The box is [0, 1]ⁿ: a step size beyond it only mirrors.
        self.sigma = self.sigma.min(1.0);
        let (b, eig) = jacobi_eigen(&self.c, n);
        self.b = b;
        self.d = eig.iter().map(|&e| e.max(1e-20).sqrt()).collect();
        self.generation += 1;
    }
}

/// The eigen-decomposition of the symmetric `n × n` matrix `a` (row-major) by cyclic Jacobi
/// rotations: (the eigenvectors as the columns of a row-major matrix, the eigenvalues).
/// Deterministic: a fixed sweep order and a fixed stopping rule.
pub fn jacobi_eigen(a: &[f64], n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut a = a.to_vec();
    // Symmetrise (rounding may leave C a last bit off).
    for i in 0..n {
        for j in 0..i {
            let m = 0.5 * (a[i * n + j] + a[j * n + i]);
            a[i * n + j] = m;
            a[j * n + i] = m;
        }
    }
    let mut v = vec![0.0; n * n];
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i * n + j] * a[i * n + j])
            .sum();
        let diag: f64 = (0..n).map(|i| a[i * n + i] * a[i * n + i]).sum();
        if off <= 1e-30 * diag || off == 0.0 {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[p * n + q];
                if apq == 0.0 {
                    continue;
                }
                let theta = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
                let sign = if theta >= 0.0 { 1.0 } else { -1.0 };
                let t = sign / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k * n + p], a[k * n + q]);
                    a[k * n + p] = c * akp - s * akq;
                    a[k * n + q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p * n + k], a[q * n + k]);
                    a[p * n + k] = c * apk - s * aqk;
                    a[q * n + k] = s * apk + c * aqk;
                }
                for k in 0..n {
                    let (vkp, vkq) = (v[k * n + p], v[k * n + q]);
                    v[k * n + p] = c * vkp - s * vkq;
                    v[k * n + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    let eig = (0..n).map(|i| a[i * n + i]).collect();
    (v, eig)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirroring_keeps_points_in_the_box() {
        assert_eq!(mirror(0.25), 0.25);
        assert_eq!(mirror(1.25), 0.75);
        assert_eq!(mirror(-0.25), 0.25);
        assert_eq!(mirror(2.5), 0.5);
        assert_eq!(mirror(1.0), 1.0);
    }

    #[test]
    fn jacobi_diagonalises_a_symmetric_matrix() {
        // [[2, 1], [1, 2]] has eigenvalues 1 and 3 with eigenvectors (1, ∓1)/√2.
        let (v, e) = jacobi_eigen(&[2.0, 1.0, 1.0, 2.0], 2);
        let mut sorted = e.clone();
        sorted.sort_by(f64::total_cmp);
        assert!((sorted[0] - 1.0).abs() < 1e-12 && (sorted[1] - 3.0).abs() < 1e-12);
        // A v_k = e_k v_k for each column.
        for k in 0..2 {
            let (x, y) = (v[k], v[2 + k]);
            assert!((2.0 * x + y - e[k] * x).abs() < 1e-12);
            assert!((x + 2.0 * y - e[k] * y).abs() < 1e-12);
        }
    }

    /// A shifted, ill-conditioned quadratic with its minimum inside the box: the best point
    /// found after 60 generations lies within 1e-3 of it (CMA-ES converges linearly on
    /// quadratics; the conditioning 100 costs it a learning phase for C of about n² / c_μ
    /// evaluations, well within 60 × 7).
    #[test]
    fn converges_on_an_ellipsoid_and_repeats_itself() {
        let optimum = [0.3, 0.7, 0.55];
        let f = |x: &[f64]| {
            x.iter()
                .zip(optimum)
                .enumerate()
                .map(|(i, (a, b))| 10f64.powi(i as i32) * (a - b) * (a - b))
                .sum::<f64>()
        };
        let run = || {
            let mut es = Cmaes::new(vec![0.5; 3], 0.3, default_population(3), 11);
            let mut best = (f64::INFINITY, vec![]);
            for _ in 0..60 {
                let xs = es.ask();
                let fs: Vec<f64> = xs.iter().map(|x| f(x)).collect();
                for (x, v) in xs.iter().zip(&fs) {
                    if *v < best.0 {
                        best = (*v, x.clone());
                    }
                }
                es.tell(&xs, &fs);
            }
            best
        };
        let (a, b) = (run(), run());
        assert_eq!(a.0.to_bits(), b.0.to_bits());
        for (x, o) in a.1.iter().zip(optimum) {
            assert!((x - o).abs() < 1e-3, "{x} vs {o}");
        }
    }
}
