//! The Wilcoxon signed-rank test of paired differences (F. Wilcoxon, *Biometrics Bulletin*
//! 1, 1945), with the rules of scipy.stats.wilcoxon 1.17's defaults (`zero_method =
//! "wilcox"`, `correction = False`, `method = "auto"`):
//!
//! - zero differences are dropped; the others are ranked by their absolute value, ties
//!   sharing their average rank; the statistic is `R⁺`, the sum of the positive ones' ranks;
//! - with `N` the number of pairs (zeros included): for `N > 50`, the normal approximation;
//!   for `N ≤ 50` with no tie and no zero, the exact null distribution (every one of the `2ⁿ`
//!   sign patterns equally likely), `p = min(1, 2 min(P(R⁺ ≥ r), P(R⁺ ≤ r)))`; for `N ≤ 13`
//!   with ties or zeros, the same over the `2ⁿ` sign patterns of the tied ranks themselves
//!   (scipy's exact permutation test); otherwise the normal approximation;
//! - the normal approximation: `z = (R⁺ − n(n+1)/4) / σ`, `σ² = (n(n+1)(2n+1) − Σ(t³ − t)/2)
//!   / 24` over the `n` non-zero differences and their tie groups of sizes `t`, no continuity
//!   correction, `p = 2 Φ(−|z|)`.

use super::binomial::StatsError;

/// How a signed-rank p value was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SignedRankMethod {
    /// The exact null distribution (no ties, no zeros, at most 50 pairs).
    Exact,
    /// Every sign pattern of the tied ranks (ties or zeros, at most 13 pairs).
    Permutation,
    /// The normal approximation with the tie correction.
    Normal,
}

impl SignedRankMethod {
    /// `exact`, `permutation` or `normal`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Exact => "exact",
            Self::Permutation => "permutation",
            Self::Normal => "normal",
        }
    }
}

/// A signed-rank test's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignedRank {
    /// Pairs, zero differences included.
    pub n: usize,
    /// Pairs with a non-zero difference (the ones ranked).
    pub nonzero: usize,
    /// The sum of the ranks of the positive differences.
    pub r_plus: f64,
    /// The sum of the ranks of the negative differences.
    pub r_minus: f64,
    /// The two-sided p value (`None` when every difference is zero and `N > 13`: no
    /// statistic has a spread).
    pub p: Option<f64>,
    /// How `p` was found.
    pub method: SignedRankMethod,
}

/// The most pairs for the exact null distribution (scipy's rule).
pub const EXACT_MAX: usize = 50;
/// The most pairs for the permutation test when there are ties or zeros (scipy's rule: its
/// `2ⁿ` sign patterns are fewer than the 9999 resamples it would draw).
pub const PERMUTATION_MAX: usize = 13;

/// The null distribution of `R⁺` for `n` untied non-zero differences: `P(R⁺ = s)` for
/// `s = 0 ..= n(n+1)/2`, by adding one rank at a time (each halves the weights; exact in
/// binary64 up to `n = 50`, whose counts are below 2⁵³).
pub fn null_pmf(n: usize) -> Vec<f64> {
    let m = n * (n + 1) / 2;
    let mut pmf = vec![0.0; m + 1];
    pmf[0] = 1.0;
    let mut top = 0;
    for rank in 1..=n {
        top += rank;
        for s in (0..=top).rev() {
            let with = if s >= rank { pmf[s - rank] } else { 0.0 };
            pmf[s] = 0.5 * (pmf[s] + with);
        }
    }
    pmf
}

/// The paired differences `x − y`, sorted: the input of the signed-rank test and of the
/// Hodges–Lehmann estimate. Pairs of unequal length, or a difference that is not finite, are
/// an error.
pub fn sorted_differences(x: &[f64], y: &[f64]) -> Result<Vec<f64>, StatsError> {
    if x.len() != y.len() {
        return Err(StatsError::Lengths(x.len(), y.len()));
    }
    let mut d = Vec::with_capacity(x.len());
    for (i, (a, b)) in x.iter().zip(y).enumerate() {
        let v = a - b;
        if !v.is_finite() {
            return Err(StatsError::NotFinite(v, i));
        }
        d.push(v);
    }
    d.sort_by(f64::total_cmp);
    Ok(d)
}

/// The signed-rank test of `x − y`.
pub fn wilcoxon(x: &[f64], y: &[f64]) -> Result<SignedRank, StatsError> {
    Ok(signed_rank_sorted(&sorted_differences(x, y)?))
}

/// The signed-rank test of the differences `sorted` (ascending, finite).
pub fn signed_rank_sorted(sorted: &[f64]) -> SignedRank {
    let n = sorted.len();
    let z0 = sorted.partition_point(|&v| v < 0.0);
    let z1 = sorted.partition_point(|&v| v <= 0.0);
    let nonzero = n - (z1 - z0);
    let small = n <= PERMUTATION_MAX;
    // The absolute values in ascending order: the negatives from zero outwards, merged with
    // the positives. Tie groups share their average rank; for a small N the doubled ranks
    // (integers) and signs are kept for the permutation test.
    let (mut i_neg, mut i_pos) = (z0, z1);
    let mut rank = 1usize;
    let (mut r_plus, mut r_minus, mut ties) = (0.0, 0.0, 0.0);
    let mut has_ties = false;
    let mut doubled: Vec<(u64, bool)> = Vec::new();
    while i_neg > 0 || i_pos < n {
        let next_neg = (i_neg > 0).then(|| -sorted[i_neg - 1]);
        let next_pos = (i_pos < n).then(|| sorted[i_pos]);
        let a = match (next_neg, next_pos) {
            (Some(u), Some(v)) => u.min(v),
            (Some(u), None) => u,
            (None, Some(v)) => v,
            (None, None) => unreachable!(),
        };
        let (mut neg, mut pos) = (0usize, 0usize);
        while i_neg > 0 && -sorted[i_neg - 1] == a {
            i_neg -= 1;
            neg += 1;
        }
        while i_pos < n && sorted[i_pos] == a {
            i_pos += 1;
            pos += 1;
        }
        let t = neg + pos;
        // Ranks rank ..= rank + t − 1; twice their average is 2 rank + t − 1.
        let twice = (2 * rank + t - 1) as u64;
        let average = twice as f64 / 2.0;
        r_plus += average * pos as f64;
        r_minus += average * neg as f64;
        if t > 1 {
            has_ties = true;
            let tf = t as f64;
            ties += tf * tf * tf - tf;
        }
        if small {
            doubled.extend(std::iter::repeat_n((twice, true), pos));
            doubled.extend(std::iter::repeat_n((twice, false), neg));
        }
        rank += t;
    }
    let zeros = nonzero < n;
    let (method, p) = if n <= EXACT_MAX && !has_ties && !zeros {
        (SignedRankMethod::Exact, Some(exact_p(nonzero, r_plus)))
    } else if small {
        (SignedRankMethod::Permutation, Some(permutation_p(&doubled)))
    } else {
        (SignedRankMethod::Normal, normal_p(nonzero, r_plus, ties))
    };
    SignedRank {
        n,
        nonzero,
        r_plus,
        r_minus,
        p,
        method,
    }
}

/// `min(1, 2 min(P(R⁺ ≥ r), P(R⁺ ≤ r)))` under the exact null distribution of `n` ranks.
fn exact_p(n: usize, r_plus: f64) -> f64 {
    let pmf = null_pmf(n);
    let r = r_plus as usize; // an integer: no ties
    let below: f64 = pmf[..=r].iter().sum();
    let above: f64 = pmf[r..].iter().sum();
    (2.0 * below.min(above)).min(1.0)
}

/// The same over every sign pattern of the given doubled ranks (`true`: positive).
fn permutation_p(doubled: &[(u64, bool)]) -> f64 {
    let total: u64 = doubled.iter().map(|d| d.0).sum();
    let observed: u64 = doubled.iter().filter(|d| d.1).map(|d| d.0).sum();
    // Counts of each doubled R⁺ over the 2ᵐ patterns.
    let mut counts = vec![0u64; total as usize + 1];
    counts[0] = 1;
    for &(r, _) in doubled {
        for s in (r as usize..=total as usize).rev() {
            counts[s] += counts[s - r as usize];
        }
    }
    let patterns = 1u64 << doubled.len();
    let below: u64 = counts[..=observed as usize].iter().sum();
    let above: u64 = counts[observed as usize..].iter().sum();
    (2.0 * below.min(above) as f64 / patterns as f64).min(1.0)
}

/// The normal approximation's two-sided p, `erfc(|z| / √2)`; `None` when `σ = 0`.
fn normal_p(n: usize, r_plus: f64, ties: f64) -> Option<f64> {
    let nf = n as f64;
    let mean = nf * (nf + 1.0) / 4.0;
    let var = (nf * (nf + 1.0) * (2.0 * nf + 1.0) - ties / 2.0) / 24.0;
    if var <= 0.0 {
        return None;
    }
    let z = (r_plus - mean) / var.sqrt();
    Some(libm::erfc(z.abs() / std::f64::consts::SQRT_2))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn test(d: &[f64]) -> SignedRank {
        let zeros = vec![0.0; d.len()];
        wilcoxon(d, &zeros).unwrap()
    }

    #[test]
    fn the_null_distribution_counts_subsets_of_ranks() {
        // n = 3: the subsets of {1, 2, 3} have sums 0, 1, 2, 3, 3, 4, 5, 6.
        let pmf = null_pmf(3);
        let want = [1.0, 1.0, 1.0, 2.0, 1.0, 1.0, 1.0].map(|c| c / 8.0);
        assert_eq!(pmf, want);
        for n in [1, 10, 50] {
            assert!((null_pmf(n).iter().sum::<f64>() - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn all_positive_differences_give_the_smallest_exact_p() {
        // Five positive untied differences: R⁺ = 15, the largest of 2⁵ patterns, so
        // p = 2 / 32.
        let t = test(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(t.method, SignedRankMethod::Exact);
        assert_eq!((t.r_plus, t.r_minus), (15.0, 0.0));
        assert_eq!(t.p, Some(2.0 / 32.0));
        // One negative at rank 1: R⁺ = 14, P(R⁺ ≥ 14) = 2 / 32, p = 4 / 32.
        let t = test(&[-1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!((t.r_plus, t.r_minus), (14.0, 1.0));
        assert_eq!(t.p, Some(4.0 / 32.0));
    }

    #[test]
    fn ties_and_zeros_switch_to_the_permutation_and_normal_forms() {
        // A zero (dropped) and a tie: the permutation test over the three doubled ranks
        // {3, 3, 6} (ranks 1.5, 1.5, 3): R⁺ doubled = 12 is the largest of 8 patterns.
        let t = test(&[0.0, 1.0, 1.0, 2.0]);
        assert_eq!(t.method, SignedRankMethod::Permutation);
        assert_eq!((t.nonzero, t.r_plus), (3, 6.0));
        assert_eq!(t.p, Some(2.0 / 8.0));
        // 51 pairs: the normal form. 1..=51 all positive: R⁺ = 51·52/2 = 1326, mean 663,
        // σ² = 51·52·103/24.
        let d: Vec<f64> = (1..=51).map(f64::from).collect();
        let t = test(&d);
        assert_eq!(t.method, SignedRankMethod::Normal);
        let z = (1326.0 - 663.0) / (51.0f64 * 52.0 * 103.0 / 24.0).sqrt();
        let p = t.p.unwrap();
        assert!((p - libm::erfc(z / std::f64::consts::SQRT_2)).abs() < 1e-18);
        // Every difference zero, more than 13 pairs: no spread, no p.
        assert_eq!(test(&[0.0; 20]).p, None);
    }

    #[test]
    fn the_statistic_is_symmetric_in_the_sign() {
        let d = [0.3, -1.2, 2.5, 0.7, -0.1, 4.0, 1.1, -2.2];
        let neg: Vec<f64> = d.iter().map(|x| -x).collect();
        let (a, b) = (test(&d), test(&neg));
        assert_eq!((a.r_plus, a.r_minus), (b.r_minus, b.r_plus));
        assert_eq!(a.p, b.p);
        assert!(wilcoxon(&[1.0], &[1.0, 2.0]).is_err());
    }
}
