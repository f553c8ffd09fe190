//! The envelope's statistics: each failure count's exact Clopper–Pearson interval (the shared
//! one of `statistics`), the logistic fit of failure against the key (Newton's method on the
//! binomial likelihood of the counts at every level), its crossing of p*, a monotone
//! (pool-adjacent-violators) check of that crossing, and the percentile bootstrap over whole
//! draws that gives its interval.
//!
//! The fit's variable is `z`, the key mapped onto [−1, 1] over the levels' range, in `ln x`
//! when the range is positive and in `x` otherwise ([`Transform`]), so that the two
//! parameters are of order one whatever the key's unit.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The confidence of every interval: 95 %.
pub const CONFIDENCE: f64 = 0.95;

/// The exact (Clopper–Pearson) 95 % interval of a rate of `k` events in `n` trials
/// ([`crate::statistics::binomial::clopper_pearson`], the one every count is shown with);
/// `(0, 1)` for `n = 0`.
pub fn clopper_pearson(k: usize, n: usize) -> (f64, f64) {
    crate::statistics::binomial::clopper_pearson(k as u64, n as u64)
        .map_or((0.0, 1.0), |i| (i.lo, i.hi))
}

/// The map from the key to the fit's variable `z`: `ln x` (when `log`) or `x`, then onto
/// [−1, 1] over the levels' range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Whether `z` is affine in `ln x` (the range is positive) rather than in `x`.
    pub log: bool,
    mid: f64,
    half: f64,
}

impl Transform {
    /// The map of the range `[lo, hi]` (`lo < hi`) onto [−1, 1]; in `ln x` when `lo > 0`.
    pub fn new(lo: f64, hi: f64) -> Self {
        let log = lo > 0.0;
        let t = |x: f64| if log { x.ln() } else { x };
        Self {
            log,
            mid: 0.5 * (t(lo) + t(hi)),
            half: 0.5 * (t(hi) - t(lo)),
        }
    }

    /// `z` of a key value `x`.
    pub fn z(&self, x: f64) -> f64 {
        let t = if self.log { x.ln() } else { x };
        (t - self.mid) / self.half
    }

    /// The key value at `z`.
    pub fn x(&self, z: f64) -> f64 {
        let t = self.mid + self.half * z;
        if self.log { t.exp() } else { t }
    }

    /// `levels` values evenly spaced in `z` from −1 to 1 (the ends exactly `lo` and `hi`).
    pub fn levels(&self, lo: f64, hi: f64, levels: usize) -> Vec<f64> {
        (0..levels)
            .map(|i| match i {
                0 => lo,
                i if i + 1 == levels => hi,
                i => self.x(-1.0 + 2.0 * i as f64 / (levels - 1) as f64),
            })
            .collect()
    }
}

/// One level's count: `failures` of `runs` at `z`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Count {
    /// The fit's variable of the level.
    pub z: f64,
    /// Runs at the level.
    pub runs: f64,
    /// Failed runs at the level.
    pub failures: f64,
}

/// A fitted curve `p(z) = 1 / (1 + exp(−(a + b z)))`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Logistic {
    /// The intercept (the log-odds of failure at the middle of the range).
    pub a: f64,
    /// The slope per unit of `z` (half the range).
    pub b: f64,
}

impl Logistic {
    /// The failure probability at `z`.
    pub fn p(&self, z: f64) -> f64 {
        1.0 / (1.0 + (-(self.a + self.b * z)).exp())
    }
}

/// The outcome of a fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fit {
    /// The likelihood's maximum, found in `iterations` Newton steps; `deviance` against the
    /// saturated model (one rate per level).
    Converged {
        /// The curve.
        curve: Logistic,
        /// Newton steps taken.
        iterations: usize,
        /// The deviance `2 Σ (k ln(k/(n p)) + (n−k) ln((n−k)/(n(1−p))))`.
        deviance: f64,
    },
    /// No run failed: no curve to fit.
    NoFailures,
    /// Every run failed.
    AllFailures,
    /// The slope grows without bound (the failures separate the levels: a step, no finite
    /// maximum), or the steps did not settle in 200 iterations.
    NotConverged,
}

/// `ln(1 + e^x)` without overflow.
fn softplus(x: f64) -> f64 {
    if x > 0.0 {
        x + (-x).exp().ln_1p()
    } else {
        x.exp().ln_1p()
    }
}

/// The binomial log-likelihood of `(a, b)`.
fn log_likelihood(c: &[Count], a: f64, b: f64) -> f64 {
    c.iter()
        .map(|l| {
            let eta = a + b * l.z;
            -l.failures * softplus(-eta) - (l.runs - l.failures) * softplus(eta)
        })
        .sum()
}

/// The largest slope accepted as finite: over the whole range (Δz = 2) the log-odds may change
/// by 2·10³, i.e. from 5 % to 95 % within 0.3 % of the range.
const MAX_SLOPE: f64 = 1.0e3;

/// Fits the logistic curve to `counts` by maximum likelihood (Newton's method with step
/// halving, from the pooled rate and a flat curve).
pub fn fit_logistic(counts: &[Count]) -> Fit {
    let runs: f64 = counts.iter().map(|c| c.runs).sum();
    let failures: f64 = counts.iter().map(|c| c.failures).sum();
    if failures == 0.0 {
        return Fit::NoFailures;
    }
    if failures == runs {
        return Fit::AllFailures;
    }
    let (mut a, mut b) = (((failures + 0.5) / (runs - failures + 0.5)).ln(), 0.0);
    let mut ll = log_likelihood(counts, a, b);
    for iteration in 1..=200 {
        let (mut g0, mut g1, mut h00, mut h01, mut h11) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for c in counts {
            let p = Logistic { a, b }.p(c.z);
            let r = c.failures - c.runs * p;
            let w = c.runs * p * (1.0 - p);
            g0 += r;
            g1 += r * c.z;
            h00 += w;
            h01 += w * c.z;
            h11 += w * c.z * c.z;
        }
        let det = h00 * h11 - h01 * h01;
        if !(det > 0.0 && det.is_finite()) {
            return Fit::NotConverged;
        }
        let (mut da, mut db) = ((h11 * g0 - h01 * g1) / det, (h00 * g1 - h01 * g0) / det);
        let mut accepted = false;
        for _ in 0..40 {
            let next = log_likelihood(counts, a + da, b + db);
            if next >= ll {
                ll = next;
                accepted = true;
                break;
            }
            da *= 0.5;
            db *= 0.5;
        }
        if !accepted {
            return Fit::NotConverged;
        }
        a += da;
        b += db;
        if b.abs() > MAX_SLOPE {
            return Fit::NotConverged;
        }
        if da.abs() <= 1e-10 * (1.0 + a.abs()) && db.abs() <= 1e-10 * (1.0 + b.abs()) {
            let curve = Logistic { a, b };
            return Fit::Converged {
                curve,
                iterations: iteration,
                deviance: deviance(counts, &curve),
            };
        }
    }
    Fit::NotConverged
}

/// The deviance of `curve` on `counts` (against one rate per level).
fn deviance(counts: &[Count], curve: &Logistic) -> f64 {
    let term = |k: f64, e: f64| if k > 0.0 { k * (k / e).ln() } else { 0.0 };
    2.0 * counts
        .iter()
        .map(|c| {
            let p = curve.p(c.z);
            term(c.failures, c.runs * p) + term(c.runs - c.failures, c.runs * (1.0 - p))
        })
        .sum::<f64>()
}

/// Where a curve meets p*.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Crossing {
    /// At `z` inside the range [−1, 1].
    At(f64),
    /// The curve stays below p* over the whole range.
    Below,
    /// The curve stays above p* over the whole range.
    Above,
}

/// The `z` where `curve` equals `p_star`, unbounded (`None` for a flat curve).
pub fn solve(curve: &Logistic, p_star: f64) -> Option<f64> {
    let z = ((p_star / (1.0 - p_star)).ln() - curve.a) / curve.b;
    z.is_finite().then_some(z)
}

/// Where `curve` meets `p_star` within the range: no extrapolation beyond it.
pub fn crossing(curve: &Logistic, p_star: f64) -> Crossing {
    match solve(curve, p_star) {
        Some(z) if (-1.0..=1.0).contains(&z) => Crossing::At(z),
        _ if curve.p(-1.0).max(curve.p(1.0)) < p_star => Crossing::Below,
        _ if curve.p(-1.0).min(curve.p(1.0)) > p_star => Crossing::Above,
        // A flat curve at p* exactly: say where it is, at the middle.
        _ => Crossing::At(0.0),
    }
}

/// The rates of `counts` made monotone (pool adjacent violators, weighted by the runs),
/// non-increasing in `z` when `decreasing`, non-decreasing otherwise.
pub fn monotone_rates(counts: &[Count], decreasing: bool) -> Vec<f64> {
    // Blocks of (rate sum, weight, levels), merged while they violate the order.
    let mut blocks: Vec<(f64, f64, usize)> = Vec::new();
    for c in counts {
        let rate = if c.runs > 0.0 {
            c.failures / c.runs
        } else {
            0.0
        };
        let rate = if decreasing { -rate } else { rate };
        blocks.push((rate * c.runs, c.runs.max(f64::MIN_POSITIVE), 1));
        while blocks.len() > 1 {
            let (s2, w2, n2) = blocks[blocks.len() - 1];
            let (s1, w1, n1) = blocks[blocks.len() - 2];
            if s1 / w1 <= s2 / w2 {
                break;
            }
            blocks.pop();
            *blocks.last_mut().expect("two blocks") = (s1 + s2, w1 + w2, n1 + n2);
        }
    }
    blocks
        .iter()
        .flat_map(|&(s, w, n)| {
            let r = s / w;
            std::iter::repeat_n(if decreasing { -r } else { r }, n)
        })
        .collect()
}

/// The `z` where the monotone rates first reach `p_star`, linearly interpolated between the
/// levels; `None` if they stay on one side of it.
pub fn monotone_crossing(counts: &[Count], p_star: f64, decreasing: bool) -> Option<f64> {
    let r = monotone_rates(counts, decreasing);
    for i in 1..r.len() {
        let (r0, r1) = (r[i - 1], r[i]);
        if (r0 - p_star) * (r1 - p_star) <= 0.0 && r0 != r1 {
            let t = (p_star - r0) / (r1 - r0);
            return Some(counts[i - 1].z + t * (counts[i].z - counts[i - 1].z));
        }
    }
    None
}

/// The `q` quantile of sorted `v` (linear between order statistics, Hyndman–Fan type 7).
pub fn quantile(v: &[f64], q: f64) -> f64 {
    let h = (v.len() - 1) as f64 * q;
    let (i, f) = (h.floor() as usize, h - h.floor());
    if i + 1 < v.len() {
        v[i] + f * (v[i + 1] - v[i])
    } else {
        v[i]
    }
}

/// The counts of `fails` (`fails[level][draw]`, the levels at `zs`) with draw `d` counted
/// `weights[d]` times.
pub fn weighted_counts(fails: &[Vec<bool>], zs: &[f64], weights: &[u32]) -> Vec<Count> {
    let runs = f64::from(weights.iter().sum::<u32>());
    fails
        .iter()
        .zip(zs)
        .map(|(level, &z)| Count {
            z,
            runs,
            failures: f64::from(
                level
                    .iter()
                    .zip(weights)
                    .filter(|(f, _)| **f)
                    .map(|(_, w)| *w)
                    .sum::<u32>(),
            ),
        })
        .collect()
}

/// The bootstrap's refits: for each of `replicates` resamples of the draws (the same resample
/// for every variant), each variant's fitted curve, or `None` where the refit did not
/// converge. `fails[variant][level][draw]`; the resamples come from `ChaCha8Rng` seeded with
/// `seed` on stream 2⁶⁴ − 1, which no draw of a sweep uses (draw `k` is stream `k`).
pub fn bootstrap(
    fails: &[Vec<Vec<bool>>],
    zs: &[f64],
    replicates: usize,
    seed: u64,
) -> Vec<Vec<Option<Logistic>>> {
    let draws = fails
        .first()
        .and_then(|v| v.first())
        .map_or(0, |level| level.len());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(u64::MAX);
    let mut out = vec![Vec::with_capacity(replicates); fails.len()];
    let mut weights = vec![0u32; draws];
    for _ in 0..replicates {
        weights.fill(0);
        for _ in 0..draws {
            weights[rng.random_range(0..draws)] += 1;
        }
        for (v, variant) in fails.iter().enumerate() {
            let fit = fit_logistic(&weighted_counts(variant, zs, &weights));
            out[v].push(match fit {
                Fit::Converged { curve, .. } => Some(curve),
                _ => None,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `P(X <= k)` for `X ~ Bin(n, p)`, summed term by term (independent of the bisection).
    fn binomial_cdf(k: usize, n: usize, p: f64) -> f64 {
        let mut term = (1.0 - p).powi(n as i32); // P(X = 0)
        let mut sum = term;
        for i in 1..=k {
            term *= (n - i + 1) as f64 / i as f64 * p / (1.0 - p);
            sum += term;
        }
        sum
    }

    #[test]
    fn clopper_pearson_solves_its_two_tail_equations() {
        // The bounds are where each binomial tail holds 2.5 %, summed here term by term.
        for (k, n) in [(3, 10), (8, 100), (15, 300), (1, 2), (50, 60)] {
            let (lo, hi) = clopper_pearson(k, n);
            let rate = k as f64 / n as f64;
            assert!(lo < rate && rate < hi);
            let upper_tail = 1.0 - binomial_cdf(k - 1, n, lo); // P(X >= k | lo)
            assert!((upper_tail - 0.025).abs() < 1e-9, "{k}/{n}: {upper_tail}");
            let lower_tail = binomial_cdf(k, n, hi); // P(X <= k | hi)
            assert!((lower_tail - 0.025).abs() < 1e-9, "{k}/{n}: {lower_tail}");
            // Failures and successes swap the ends.
            let (lo2, hi2) = clopper_pearson(n - k, n);
            assert!((lo - (1.0 - hi2)).abs() < 1e-12 && (hi - (1.0 - lo2)).abs() < 1e-12);
        }
        // No failure in n: [0, 1 − 0.025^(1/n)]; all n: [0.025^(1/n), 1].
        let (lo, hi) = clopper_pearson(0, 100);
        assert_eq!(lo, 0.0);
        assert!((hi - (1.0 - 0.025f64.powf(0.01))).abs() < 1e-12);
        let (lo, hi) = clopper_pearson(20, 20);
        assert!((lo - 0.025f64.powf(0.05)).abs() < 1e-12 && hi == 1.0);
        // The two counts quoted for the realistic study: 15 / 300 is 2.8–8.1 %, 8 / 100
        // 3.5–15.2 % (to the digits quoted).
        let (lo, hi) = clopper_pearson(15, 300);
        assert_eq!(
            (format!("{:.1}", 100.0 * lo), format!("{:.1}", 100.0 * hi)),
            ("2.8".into(), "8.1".into())
        );
        let (lo, hi) = clopper_pearson(8, 100);
        assert_eq!(
            (format!("{:.1}", 100.0 * lo), format!("{:.1}", 100.0 * hi)),
            ("3.5".into(), "15.2".into())
        );
    }

    #[test]
    fn levels_span_the_range_evenly_in_the_fits_variable() {
        let t = Transform::new(3.0e6, 9.4e6);
        assert!(t.log);
        let x = t.levels(3.0e6, 9.4e6, 5);
        assert_eq!((x[0], x[4]), (3.0e6, 9.4e6));
        // Evenly spaced in ln x: a constant ratio, (9.4 / 3)^(1/4).
        let ratio = (9.4f64 / 3.0).powf(0.25);
        for w in x.windows(2) {
            assert!((w[1] / w[0] - ratio).abs() < 1e-12);
        }
        for &v in &x {
            assert!((t.x(t.z(v)) - v).abs() < 1e-6);
        }
        // A range through zero is linear.
        let t = Transform::new(-1.0, 3.0);
        assert!(!t.log);
        assert_eq!(t.levels(-1.0, 3.0, 3), [-1.0, 1.0, 3.0]);
    }

    #[test]
    fn the_fit_recovers_a_curve_from_its_expected_counts() {
        // With the expected counts n p(z) of a logistic curve, the score is zero at that curve:
        // the maximum likelihood is the curve itself.
        let truth = Logistic { a: -1.2, b: -3.5 };
        let counts: Vec<Count> = (0..9)
            .map(|i| {
                let z = -1.0 + 0.25 * i as f64;
                Count {
                    z,
                    runs: 200.0,
                    failures: 200.0 * truth.p(z),
                }
            })
            .collect();
        let Fit::Converged {
            curve, deviance, ..
        } = fit_logistic(&counts)
        else {
            panic!("{:?}", fit_logistic(&counts));
        };
        assert!((curve.a - truth.a).abs() < 1e-8 && (curve.b - truth.b).abs() < 1e-8);
        assert!(deviance.abs() < 1e-9);
        // The crossing of 5 %: logit(0.05) = a + b z.
        let z = ((0.05f64 / 0.95).ln() - truth.a) / truth.b;
        assert_eq!(
            crossing(&curve, 0.05),
            Crossing::At(solve(&curve, 0.05).unwrap())
        );
        assert!((solve(&curve, 0.05).unwrap() - z).abs() < 1e-8);
    }

    /// Failures under common random numbers: draw `d` fails at every level below its own
    /// critical value `c_d`, with `ln c_d = μ + s L` and `L` standard logistic, so that
    /// `P(fail at x) = 1 / (1 + exp((ln x − μ) / s))` exactly: logistic in ln x, decreasing.
    fn latent(levels: &[f64], draws: usize, mu: f64, s: f64, seed: u64) -> Vec<Vec<bool>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let c: Vec<f64> = (0..draws)
            .map(|_| {
                let u: f64 = rng.random_range(1e-12..1.0 - 1e-12);
                (mu + s * (u / (1.0 - u)).ln()).exp()
            })
            .collect();
        levels
            .iter()
            .map(|&x| c.iter().map(|&cd| x < cd).collect())
            .collect()
    }

    #[test]
    fn the_bootstrap_interval_covers_the_true_critical_value() {
        // ln x* = μ − s logit(p*): the 5 % crossing of the latent model above.
        let (mu, s, p_star): (f64, f64, f64) = ((3.2e6f64).ln(), 0.08, 0.05);
        let truth = (mu - s * (p_star / (1.0 - p_star)).ln()).exp();
        let t = Transform::new(3.0e6, 9.4e6);
        let levels = t.levels(3.0e6, 9.4e6, 12);
        let zs: Vec<f64> = levels.iter().map(|&x| t.z(x)).collect();
        // Twenty studies of 200 draws on different seeds: a 95 % interval misses about one;
        // sixteen or more cover it unless the interval is wrong (P(at most 15 of 20) = 0.3 %
        // for a true 95 % interval).
        let mut covered = 0;
        for seed in 0..20 {
            let fails = latent(&levels, 200, mu, s, seed);
            let w = vec![1u32; 200];
            let Fit::Converged { curve, .. } = fit_logistic(&weighted_counts(&fails, &zs, &w))
            else {
                panic!("seed {seed}");
            };
            let Crossing::At(z) = crossing(&curve, p_star) else {
                panic!("seed {seed}")
            };
            let mut reps: Vec<f64> = bootstrap(&[fails], &zs, 400, 1000 + seed)[0]
                .iter()
                .flatten()
                .filter_map(|c| solve(c, p_star))
                .collect();
            reps.sort_by(f64::total_cmp);
            let (lo, hi) = (t.x(quantile(&reps, 0.025)), t.x(quantile(&reps, 0.975)));
            assert!(lo < t.x(z) && t.x(z) < hi, "seed {seed}");
            covered += usize::from(lo <= truth && truth <= hi);
        }
        assert!(
            covered >= 16,
            "{covered} of 20 intervals cover x* = {truth}"
        );
    }

    #[test]
    fn a_flat_curve_never_crosses_and_a_step_does_not_converge() {
        // Failures at 2 % whatever the level (independent draws): the curve stays below 5 %.
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let counts: Vec<Count> = (0..10)
            .map(|i| Count {
                z: -1.0 + 2.0 * i as f64 / 9.0,
                runs: 300.0,
                failures: (0..300).filter(|_| rng.random::<f64>() < 0.02).count() as f64,
            })
            .collect();
        let Fit::Converged { curve, .. } = fit_logistic(&counts) else {
            panic!()
        };
        assert_eq!(crossing(&curve, 0.05), Crossing::Below);
        assert!(matches!(crossing(&curve, 0.001), Crossing::Above));
        let none: Vec<Count> = counts
            .iter()
            .map(|c| Count {
                failures: 0.0,
                ..*c
            })
            .collect();
        assert_eq!(fit_logistic(&none), Fit::NoFailures);
        let all: Vec<Count> = counts
            .iter()
            .map(|c| Count {
                failures: c.runs,
                ..*c
            })
            .collect();
        assert_eq!(fit_logistic(&all), Fit::AllFailures);
        // Every run fails below z = 0 and none above: no finite maximum.
        let step: Vec<Count> = counts
            .iter()
            .map(|c| Count {
                failures: if c.z < 0.0 { c.runs } else { 0.0 },
                ..*c
            })
            .collect();
        assert_eq!(fit_logistic(&step), Fit::NotConverged);
    }

    #[test]
    fn monotone_rates_pool_the_violators() {
        let c = |z: f64, k: f64| Count {
            z,
            runs: 10.0,
            failures: k,
        };
        let counts = [c(-1.0, 5.0), c(-0.5, 3.0), c(0.0, 4.0), c(0.5, 1.0)];
        // 0.3 then 0.4 violates a decrease: both become their mean, 0.35.
        let r = monotone_rates(&counts, true);
        let expected = [0.5, 0.35, 0.35, 0.1];
        for (a, b) in r.iter().zip(expected) {
            assert!((a - b).abs() < 1e-12, "{r:?}");
        }
        // 0.2 is reached between z = 0 (0.35) and z = 0.5 (0.1): 0.15 / 0.25 of the way.
        let z = monotone_crossing(&counts, 0.2, true).unwrap();
        assert!((z - 0.3).abs() < 1e-12, "{z}");
        assert_eq!(monotone_crossing(&counts, 0.05, true), None);
    }
}
