//! The paired comparisons of a sweep's variants on the same draws: which pairs are compared
//! ([`pair_list`]: every variant against the baseline, or every pair on request), the exact
//! McNemar test of their failures ([`failure_test`]) and, per metric, the win rates and the
//! median ratio of the runs both completed, with, for the main metrics, the paired tests of
//! [`crate::statistics`] ([`PairedTest`]).
//!
//! Memory: a pair's failure test walks the two variants' failed-run lists; a paired test of
//! one metric holds that pair's differences, 8 bytes per run both completed (8 MB per million
//! runs), one pair and metric at a time, sorted in place; the Walsh averages are selected,
//! never listed.

use super::spill::{Column, IN_MEMORY, order_statistics, quantile_of, quantile_ranks};
use crate::statistics::signed_rank::signed_rank_sorted;
use crate::statistics::walsh::hodges_lehmann_sorted;
use crate::statistics::{HodgesLehmann, McNemar, SignedRank, mcnemar};

/// The paired tests of one main metric on the runs both variants completed with it defined.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairedTest {
    /// Those runs.
    pub n: usize,
    /// The median of the differences A − B.
    pub median_difference: f64,
    /// The Hodges–Lehmann estimate of A − B and its 95 % interval.
    pub hodges_lehmann: HodgesLehmann,
    /// The Wilcoxon signed-rank test of A − B.
    pub wilcoxon: SignedRank,
}

/// A paired comparison of two variants on one metric.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairStat {
    /// Runs where both completed with the metric defined.
    pub n: usize,
    /// Fraction of those where A's value is lower than B's.
    pub win_rate_a: Option<f64>,
    /// Fraction of those where B's value is lower than A's.
    pub win_rate_b: Option<f64>,
    /// Median of A/B over those (with B ≠ 0).
    pub median_ratio: Option<f64>,
    /// The paired tests (for the main metrics, when at least one run is shared).
    pub test: Option<PairedTest>,
}

/// The pairs `(a, b)`, `a < b` in variant order, that a sweep compares: every pair with
/// `all`, else those with the baseline in them (`nv − 1` pairs).
pub fn pair_list(nv: usize, baseline: usize, all: bool) -> Vec<(usize, usize)> {
    (0..nv)
        .flat_map(|a| (a + 1..nv).map(move |b| (a, b)))
        .filter(|&(a, b)| all || a == baseline || b == baseline)
        .collect()
}

/// The exact McNemar test of A's and B's failures, from their failed runs (ascending):
/// `b` counts the runs A failed and B completed, `c` the reverse.
pub fn failure_test(failed_a: &[usize], failed_b: &[usize]) -> McNemar {
    let (mut i, mut j) = (0, 0);
    let (mut only_a, mut only_b) = (0u64, 0u64);
    while i < failed_a.len() || j < failed_b.len() {
        match (failed_a.get(i), failed_b.get(j)) {
            (Some(x), Some(y)) if x == y => {
                i += 1;
                j += 1;
            }
            (Some(x), Some(y)) if x < y => {
                only_a += 1;
                i += 1;
            }
            (Some(_), None) => {
                only_a += 1;
                i += 1;
            }
            _ => {
                only_b += 1;
                j += 1;
            }
        }
    }
    mcnemar(only_a, only_b)
}

/// The paired tests of the differences `d` (sorted here; `None` when empty).
pub fn paired_test(d: &mut [f64]) -> Option<PairedTest> {
    d.sort_by(f64::total_cmp);
    let hodges_lehmann = hodges_lehmann_sorted(d)?;
    let (lo, hi) = quantile_ranks(d.len(), 0.5);
    Some(PairedTest {
        n: d.len(),
        median_difference: quantile_of(d.len(), 0.5, d[lo], d[hi]),
        hodges_lehmann,
        wilcoxon: signed_rank_sorted(d),
    })
}

/// The paired comparison of variants `a` and `b` on one column (`nv` values per run); `main`
/// adds the paired tests.
pub fn pair_stat(
    column: &mut Column,
    nv: usize,
    (a, b): (usize, usize),
    main: bool,
) -> std::io::Result<PairStat> {
    // Each run's (a, b) values, in run order, to `f`.
    let pairs = |column: &mut Column, f: &mut dyn FnMut(f64, f64)| {
        let (mut j, mut ma) = (0usize, f64::NAN);
        column.for_each(|x| {
            if j % nv == a {
                ma = x;
            } else if j % nv == b && !ma.is_nan() && !x.is_nan() {
                f(ma, x);
            }
            if j % nv == nv - 1 {
                ma = f64::NAN;
            }
            j += 1;
        })
    };
    let (mut n, mut wa, mut wb, mut finite) = (0usize, 0usize, 0usize, 0usize);
    let mut differences = Vec::new();
    pairs(column, &mut |ma, mb| {
        n += 1;
        wa += usize::from(ma < mb);
        wb += usize::from(mb < ma);
        finite += usize::from(mb != 0.0 && (ma / mb).is_finite());
        if main {
            differences.push(ma - mb);
        }
    })?;
    let median_ratio = if finite == 0 {
        None
    } else {
        let (lo, hi) = quantile_ranks(finite, 0.5);
        let at = order_statistics(finite, &[lo, hi], IN_MEMORY, |f| {
            pairs(column, &mut |ma, mb| {
                let r = ma / mb;
                if mb != 0.0 && r.is_finite() {
                    f(r);
                }
            })
        })?;
        Some(quantile_of(finite, 0.5, at[0], at[1]))
    };
    // A difference of two finite metrics can overflow only past 1.8e308: left out then.
    differences.retain(|d| d.is_finite());
    Ok(PairStat {
        n,
        win_rate_a: (n > 0).then(|| wa as f64 / n as f64),
        win_rate_b: (n > 0).then(|| wb as f64 / n as f64),
        median_ratio,
        test: paired_test(&mut differences),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn baseline_pairs_keep_the_variant_order() {
        assert_eq!(pair_list(4, 0, false), [(0, 1), (0, 2), (0, 3)]);
        assert_eq!(pair_list(4, 2, false), [(0, 2), (1, 2), (2, 3)]);
        assert_eq!(pair_list(3, 1, true), [(0, 1), (0, 2), (1, 2)]);
        assert!(pair_list(1, 0, false).is_empty());
        // Eleven variants: 10 against the baseline, 55 in all.
        assert_eq!(pair_list(11, 0, false).len(), 10);
        assert_eq!(pair_list(11, 0, true).len(), 55);
    }

    #[test]
    fn discordant_failures_are_counted_each_way() {
        // A fails on 1, 4, 7, 9; B on 4, 5, 9, 12, 13: A alone on 1 and 7, B alone on 5,
        // 12 and 13.
        let t = failure_test(&[1, 4, 7, 9], &[4, 5, 9, 12, 13]);
        assert_eq!((t.b, t.c), (2, 3));
        // 2 P(X ≤ 2 | 5, ½) = 2 (1 + 5 + 10) / 32 = 1: capped.
        assert_eq!(t.p, 1.0);
        assert_eq!(failure_test(&[], &[]).p, 1.0);
        let t = failure_test(&[0, 1, 2, 3, 4, 5, 6, 7], &[]);
        assert_eq!((t.b, t.c), (8, 0));
        assert!((t.p - 2.0 / 256.0).abs() < 1e-17, "{}", t.p);
    }

    #[test]
    fn a_column_gives_the_paired_differences_of_shared_runs() {
        // Two variants, four runs: A = 1, 2, NaN (failed), 4; B = 2, 2, 3, NaN.
        let mut c = Column::Memory(vec![1.0, 2.0, 2.0, 2.0, f64::NAN, 3.0, 4.0, f64::NAN]);
        let st = pair_stat(&mut c, 2, (0, 1), true).unwrap();
        assert_eq!(st.n, 2);
        assert_eq!((st.win_rate_a, st.win_rate_b), (Some(0.5), Some(0.0)));
        let t = st.test.unwrap();
        // Differences −1 and 0: median −0.5; Walsh averages −1, −0.5, 0: estimate −0.5.
        assert_eq!((t.n, t.median_difference), (2, -0.5));
        assert_eq!(t.hodges_lehmann.estimate, -0.5);
        assert_eq!(t.wilcoxon.nonzero, 1);
        let not_main = pair_stat(&mut c, 2, (0, 1), false).unwrap();
        assert_eq!(not_main.test, None);
    }
}
