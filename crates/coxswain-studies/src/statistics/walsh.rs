//! The Hodges–Lehmann estimate of a paired difference and its distribution-free interval
//! (J. L. Hodges, E. L. Lehmann, *Ann. Math. Statist.* 34, 1963; M. Hollander, D. A. Wolfe,
//! E. Chicken, *Nonparametric Statistical Methods*, 3rd ed., 2014, §3.2–3.3).
//!
//! Over the `n` differences `d` (zeros included) there are `M = n(n+1)/2` Walsh averages
//! `(dᵢ + dⱼ)/2, i ≤ j`. The estimate is their median; the 95 % interval is
//! `[W₍ₖ₎, W₍M+1−k₎]`, with `k` the largest integer such that `P(R⁺ ≤ k − 1) ≤ 2.5 %` under
//! the signed-rank null distribution: exact for `n ≤ 300`, from the normal approximation with
//! a continuity correction beyond (`k = ⌊M/2 + ½ − 1.96 σ⌋`, `σ² = n(n+1)(2n+1)/24`). Fewer
//! than 6 differences give no 95 % interval (`P(R⁺ = 0) = 2⁻ⁿ > 2.5 %`).
//!
//! The averages are never listed: a Walsh average of a given order is found by bisection over
//! the binary64 numbers, counting the sums `dᵢ + dⱼ ≤ s` of the sorted differences with two
//! pointers (floating-point addition is monotone, so the count is exact): `O(64 n)` time and
//! no memory beyond the sorted differences.

use super::binomial::{Interval, Z_975};
use super::signed_rank::{null_pmf, sorted_differences};

/// The most differences whose interval ranks come from the exact null distribution.
pub const EXACT_RANKS_MAX: usize = 300;

/// The Hodges–Lehmann estimate and interval of a paired difference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HodgesLehmann {
    /// The differences.
    pub n: usize,
    /// The median of the Walsh averages.
    pub estimate: f64,
    /// The 95 % interval (`None` for fewer than 6 differences).
    pub interval: Option<Interval>,
}

/// A key whose unsigned order is the order of the numbers (for finite and infinite values).
fn key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 { !b } else { b | 1 << 63 }
}

/// The inverse of [`key`].
fn from_key(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

/// The number of pairs `i ≤ j` of `sorted` with `dᵢ + dⱼ ≤ s`.
fn count_at_most(sorted: &[f64], s: f64) -> u64 {
    let mut j = sorted.len(); // one past the last partner of the current i
    let mut count = 0u64;
    for (i, &a) in sorted.iter().enumerate() {
        while j > 0 && a + sorted[j - 1] > s {
            j -= 1;
        }
        if j <= i {
            break;
        }
        count += (j - i) as u64;
    }
    count
}

/// The pair sum of order `r` (0-based, ascending) among the `M` sums `dᵢ + dⱼ, i ≤ j`.
fn pair_sum(sorted: &[f64], r: u64) -> f64 {
    let n = sorted.len();
    let (mut lo, mut hi) = (
        key(sorted[0] + sorted[0]),
        key(sorted[n - 1] + sorted[n - 1]),
    );
    // The smallest key whose count reaches r + 1.
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if count_at_most(sorted, from_key(mid)) > r {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    from_key(lo)
}

/// The Walsh average of order `r` (0-based).
fn walsh(sorted: &[f64], r: u64) -> f64 {
    pair_sum(sorted, r) / 2.0
}

/// `k` of the interval (1-based rank of its lower bound), 0 when none reaches 95 %.
fn interval_rank(n: usize) -> u64 {
    let m = (n * (n + 1) / 2) as u64;
    if n <= EXACT_RANKS_MAX {
        let mut below = 0.0;
        let mut k = 0u64;
        for p in null_pmf(n) {
            below += p;
            if below > 0.025 {
                break;
            }
            k += 1;
        }
        k.min(m / 2)
    } else {
        let nf = n as f64;
        let sigma = (nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0).sqrt();
        (m as f64 / 2.0 + 0.5 - Z_975 * sigma).floor().max(0.0) as u64
    }
}

/// The Hodges–Lehmann estimate and 95 % interval of the differences `sorted` (ascending,
/// finite; `None` when empty).
pub fn hodges_lehmann_sorted(sorted: &[f64]) -> Option<HodgesLehmann> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let m = (n * (n + 1) / 2) as u64;
    let estimate = if m % 2 == 1 {
        walsh(sorted, m / 2)
    } else {
        let (a, b) = (walsh(sorted, m / 2 - 1), walsh(sorted, m / 2));
        a + (b - a) / 2.0
    };
    let k = interval_rank(n);
    let interval = (k >= 1).then(|| Interval {
        lo: walsh(sorted, k - 1),
        hi: walsh(sorted, m - k),
    });
    Some(HodgesLehmann {
        n,
        estimate,
        interval,
    })
}

/// The Hodges–Lehmann estimate and 95 % interval of `x − y` (paired; `None` when empty).
pub fn hodges_lehmann(
    x: &[f64],
    y: &[f64],
) -> Result<Option<HodgesLehmann>, super::binomial::StatsError> {
    Ok(hodges_lehmann_sorted(&sorted_differences(x, y)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every Walsh average, sorted (the definition, for checking).
    fn listed(d: &[f64]) -> Vec<f64> {
        let mut w = Vec::new();
        for i in 0..d.len() {
            for j in i..d.len() {
                w.push((d[i] + d[j]) / 2.0);
            }
        }
        w.sort_by(f64::total_cmp);
        w
    }

    #[test]
    fn selection_finds_each_listed_walsh_average() {
        // A spread with ties, zeros and both signs (an LCG, values in quarters).
        let mut state = 7u64;
        let mut d: Vec<f64> = (0..40)
            .map(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
                ((state >> 33) % 41) as f64 / 4.0 - 4.0
            })
            .collect();
        d.sort_by(f64::total_cmp);
        let w = listed(&d);
        for (r, &want) in w.iter().enumerate() {
            assert_eq!(walsh(&d, r as u64), want, "rank {r}");
        }
    }

    #[test]
    fn the_estimate_is_the_median_of_the_walsh_averages() {
        // d = 1, 2, 3: averages 1, 1.5, 2, 2, 2.5, 3: median (2 + 2)/2 = 2.
        let h = hodges_lehmann(&[1.0, 2.0, 3.0], &[0.0; 3])
            .unwrap()
            .unwrap();
        assert_eq!(h.estimate, 2.0);
        assert_eq!(h.interval, None, "3 differences: 2⁻³ > 2.5 %");
        // A shift moves the estimate and the interval by as much.
        let d: Vec<f64> = (0..30).map(|i| f64::from(i * i % 17)).collect();
        let zeros = vec![0.0; 30];
        let shifted: Vec<f64> = d.iter().map(|x| x + 10.0).collect();
        let a = hodges_lehmann(&d, &zeros).unwrap().unwrap();
        let b = hodges_lehmann(&shifted, &zeros).unwrap().unwrap();
        assert_eq!(b.estimate, a.estimate + 10.0);
        let (ia, ib) = (a.interval.unwrap(), b.interval.unwrap());
        assert_eq!((ib.lo, ib.hi), (ia.lo + 10.0, ia.hi + 10.0));
        assert!(ia.lo <= a.estimate && a.estimate <= ia.hi);
    }

    #[test]
    fn interval_ranks_follow_the_null_distribution() {
        // n = 6: P(R⁺ ≤ 0) = 1/64 ≤ 2.5 % < P(R⁺ ≤ 1) = 2/64, so k = 1: the extreme averages.
        assert_eq!(interval_rank(5), 0);
        assert_eq!(interval_rank(6), 1);
        let d = [1.0, 2.0, 4.0, 8.0, 16.0, 32.0];
        let h = hodges_lehmann(&d, &[0.0; 6]).unwrap().unwrap();
        assert_eq!(h.interval, Some(Interval { lo: 1.0, hi: 32.0 }));
        // n = 10: the tabled critical value (Hollander & Wolfe, Table A.4): P(R⁺ ≤ 8) =
        // 0.0244, P(R⁺ ≤ 9) = 0.0322, so k = 9.
        assert_eq!(interval_rank(10), 9);
        // The normal form continues the exact one at the switch within a rank.
        let nf = 300.0f64;
        let m = nf * (nf + 1.0) / 2.0;
        let approx = (m / 2.0 + 0.5 - Z_975 * (nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0).sqrt())
            .floor() as i64;
        assert!((approx - interval_rank(300) as i64).abs() <= 1);
    }
}
