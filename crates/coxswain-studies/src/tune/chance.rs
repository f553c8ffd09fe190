//! The chance constraint `P(fail) ≤ ε` (docs/tune.md, "Chance-constrained tuning"): during the
//! search a candidate may fail `⌊ε n⌋` of its `n` training draws without paying; after it, the
//! winner is **certified** on fresh draws (`certify_runs` of `certify_seed`, drawn as a sweep
//! with that seed draws them): its Clopper–Pearson one-sided 95 % upper bound on the failure
//! rate must be at most ε.
//!
//! The certification is a race ([`certify`](super::certify::certify)): the best candidates of the search (by training objective,
//! at most `certify_candidates`) are run in that order, in chunks of [`CHUNK`] draws; a
//! candidate is dropped as soon as its failures exceed the most that `certify_runs` draws can
//! hold with the bound at most ε ([`most_failures`]), so that no draw is spent once its outcome
//! is decided; the first to finish its draws within that number is the certified winner and
//! the race stops.
//!
//! The one-sided 95 % upper bound is the upper end of the two-sided 90 % Clopper–Pearson
//! interval ([`clopper_pearson_at`]): for 0 failures in `n` draws it is `1 − 0.05^(1/n)`, so
//! ε = 5 % needs at least 59 draws ([`fewest_draws`]).

use super::journal::Evaluation;
use crate::statistics::binomial::clopper_pearson_at;

/// Certification draws run between two decisions of the race (fixed, so that the draws run
/// and the result do not depend on the thread count).
pub const CHUNK: usize = 16;

/// The chance constraint of a tune file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chance {
    /// The largest failure probability allowed, 0 < ε < 1.
    pub epsilon: f64,
    /// The fresh draws the winner is certified on.
    pub certify_runs: usize,
    /// Their seed (not the training's, not the validation's).
    pub certify_seed: u64,
    /// The most candidates the certification race runs.
    pub candidates: usize,
}

impl Chance {
    /// The training failures of `n` draws that pay no penalty: `⌊ε n⌋`.
    pub fn allowed(&self, n: usize) -> usize {
        // ε n within a rounding error of an integer counts as that integer.
        ((self.epsilon * n as f64) * (1.0 + 1e-12)).floor() as usize
    }
}

/// The one-sided 95 % Clopper–Pearson upper bound on a failure rate of `k` in `n` draws (the
/// upper end of the two-sided 90 % interval); 1 for `n = 0`.
pub fn upper_bound(k: u64, n: u64) -> f64 {
    clopper_pearson_at(k, n, 0.90).map_or(1.0, |i| i.hi)
}

/// The fewest draws whose bound with no failure is at most `epsilon` (0 < ε < 1): the least
/// `n` with `1 − 0.05^(1/n) ≤ ε`, i.e. `⌈ln 0.05 / ln(1 − ε)⌉` checked on [`upper_bound`].
pub fn fewest_draws(epsilon: f64) -> u64 {
    let mut n = ((0.05f64.ln() / (-epsilon).ln_1p()).ceil() as u64).max(1);
    while n > 1 && upper_bound(0, n - 1) <= epsilon {
        n -= 1;
    }
    while upper_bound(0, n) > epsilon {
        n += 1;
    }
    n
}

/// The most failures of `n` draws whose bound is at most `epsilon` (`None`: not even 0).
pub fn most_failures(epsilon: f64, n: u64) -> Option<u64> {
    (0..=n).take_while(|&k| upper_bound(k, n) <= epsilon).last()
}

/// One candidate of the certification race.
#[derive(Debug, Clone, PartialEq)]
pub struct Raced {
    /// Its index in the history (the history's length for the defaults).
    pub index: usize,
    /// Whether it is the defaults (the base scenario's values).
    pub defaults: bool,
    /// The certification draws it ran (all of them when certified).
    pub draws: usize,
    /// Its failures on them.
    pub failures: usize,
    /// Whether it finished within the failures allowed.
    pub certified: bool,
}

/// The certificate of a chance-constrained tune.
#[derive(Debug, Clone, PartialEq)]
pub struct Certificate {
    /// The constraint.
    pub chance: Chance,
    /// The most failures of `certify_runs` draws that certify ε.
    pub most_failures: Option<u64>,
    /// The candidates raced, in order.
    pub raced: Vec<Raced>,
    /// The winner's position in `raced`: the certified one, else the search's best.
    pub winner: usize,
}

impl Certificate {
    /// Whether the winner is certified.
    pub fn met(&self) -> bool {
        self.raced[self.winner].certified
    }

    /// The winner's one-sided 95 % upper bound on its failure rate.
    pub fn bound(&self) -> f64 {
        let w = &self.raced[self.winner];
        upper_bound(w.failures as u64, w.draws as u64)
    }
}

/// The candidates of the race: the evaluations by training objective (the first of equals),
/// those with a finite objective and distinct values, at most `chance.candidates`.
pub fn contenders(history: &[Evaluation], chance: &Chance) -> Vec<usize> {
    let mut order: Vec<usize> = (0..history.len())
        .filter(|&i| history[i].objective.is_finite())
        .collect();
    order.sort_by(|&a, &b| {
        history[a]
            .objective
            .total_cmp(&history[b].objective)
            .then(a.cmp(&b))
    });
    let mut out: Vec<usize> = Vec::new();
    for i in order {
        if out.len() == chance.candidates {
            break;
        }
        if !out.iter().any(|&j| history[j].values == history[i].values) {
            out.push(i);
        }
    }
    if out.is_empty() {
        out.push(0);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// No failure in n draws bounds the rate by 1 − 0.05^(1/n): 1 − 0.05^(1/59) = 0.0495 ≤ 5 %
    /// and 1 − 0.05^(1/58) = 0.0503 > 5 %, so ε = 5 % needs 59 draws; ε = 1 % needs
    /// ⌈ln 0.05 / ln 0.99⌉ = ⌈298.07⌉ = 299, ε = 10 % ⌈28.43⌉ = 29.
    #[test]
    fn the_fewest_draws_follow_from_the_binomial() {
        assert!(upper_bound(0, 59) <= 0.05 && upper_bound(0, 58) > 0.05);
        assert!((upper_bound(0, 59) - (1.0 - 0.05f64.powf(1.0 / 59.0))).abs() < 1e-12);
        assert_eq!(fewest_draws(0.05), 59);
        assert_eq!(fewest_draws(0.01), 299);
        assert_eq!(fewest_draws(0.10), 29);
    }

    /// The one-sided bound p_U(k) of k failures in n solves P(X ≤ k | n, p_U) = 0.05, and
    /// P(X ≤ k | n, p) falls with p, so p_U(k) ≤ ε exactly when P(X ≤ k | n, ε) ≤ 0.05: the
    /// most failures m of 300 draws at ε = 5 % are the last k with the binomial sum (computed
    /// here term by term) at most 0.05 (m = 8: P(X ≤ 8) = 0.034, P(X ≤ 9) = 0.065). For
    /// k = 0 the sum is (1 − ε)ⁿ, 0.95⁵⁹ = 0.0485 and 0.95⁵⁸ = 0.0510.
    #[test]
    fn the_most_failures_are_the_binomials() {
        let cdf = |k: u64, n: u64, p: f64| -> f64 {
            (0..=k)
                .map(|i| {
                    let ln_choose: f64 = (0..i)
                        .map(|j| ((n - j) as f64).ln() - ((j + 1) as f64).ln())
                        .sum();
                    (ln_choose + i as f64 * p.ln() + (n - i) as f64 * (-p).ln_1p()).exp()
                })
                .sum()
        };
        let m = most_failures(0.05, 300).unwrap();
        assert!(cdf(m, 300, 0.05) <= 0.05, "{m}");
        assert!(cdf(m + 1, 300, 0.05) > 0.05, "{m}");
        assert_eq!(m, 8);
        assert_eq!(most_failures(0.05, 58), None);
        assert_eq!(most_failures(0.05, 59), Some(0));
    }

    #[test]
    fn allowed_training_failures_are_the_floor_of_eps_n() {
        let c = Chance {
            epsilon: 0.05,
            certify_runs: 59,
            certify_seed: 3,
            candidates: 5,
        };
        assert_eq!(c.allowed(20), 1);
        assert_eq!(c.allowed(19), 0);
        assert_eq!(c.allowed(40), 2);
    }
}
