//! Binomial probabilities, the Clopper–Pearson interval and the exact McNemar test.
//!
//! The probabilities are Loader's (C. Loader, *Fast and accurate computation of binomial
//! probabilities*, 2000; the algorithm of R's `dbinom`): a term is
//! `exp(δ(n) − δ(k) − δ(n−k) − D(k, np) − D(n−k, nq)) / √(2π k (1 − k/n))`, with `δ` the
//! error of Stirling's formula and `D(x, μ) = x ln(x/μ) + μ − x` summed as a series when
//! `x ≈ μ`, so that no large logarithm of a factorial is formed: the relative error stays
//! near 1e-15 for any `n`. A tail is summed from its first term away from the mode by the
//! ratio of successive terms and stops once the terms no longer change the sum.
//!
//! Why not a crate's regularized incomplete beta function (the usual route to the interval):
//! `statrs` 0.19's `Beta::cdf` loses accuracy beyond shapes of about 10⁴ (relative error
//! 6e-7 at 10⁵, 2e-2 at 10⁶: statrs issue 434) and its inverse can fail to return
//! (issue 435), while a sweep's `n` reaches 10⁷. The interval is instead found from its
//! definition, by bisection over the binary64 numbers on the binomial tails above, to the
//! last bit.

/// The normal quantile Φ⁻¹(0.975) of the 95 % intervals' normal approximations.
pub const Z_975: f64 = 1.959_963_984_540_054;

/// Input outside a statistic's domain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StatsError {
    /// `k` failures out of `n` with `n = 0` or `k > n`.
    #[error("k = {k} failures of n = {n} draws: needs 0 <= k <= n and n >= 1")]
    Count {
        /// The failures.
        k: u64,
        /// The draws.
        n: u64,
    },
    /// Paired samples of different lengths.
    #[error("paired samples of {0} and {1} values: they must have the same length")]
    Lengths(usize, usize),
    /// A value that is not finite.
    #[error("value {0} at index {1}: every value must be finite")]
    NotFinite(f64, usize),
}

/// A two-sided interval `[lo, hi]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// The lower bound.
    pub lo: f64,
    /// The upper bound.
    pub hi: f64,
}

/// The error of Stirling's formula, `δ(n) = ln n! − (n + ½) ln n + n − ln √(2π)`.
fn stirlerr(n: u64) -> f64 {
    const LN_SQRT_2PI: f64 = 0.918_938_533_204_672_8;
    if n == 0 {
        return 0.0; // unused: the terms of k = 0 and k = n take their own forms
    }
    let x = n as f64;
    if n <= 15 {
        // n! ≤ 15! < 2⁵³ is exact; each term is near 30 at most, so the difference is
        // good to about 1e-14 absolute, which is the relative error it gives a probability.
        let factorial: f64 = (1..=n).map(|i| i as f64).product();
        return factorial.ln() - (x + 0.5) * x.ln() + x - LN_SQRT_2PI;
    }
    // Stirling's series; the first omitted term, 691 / (360360 n¹¹), is below 2e-16.
    let x2 = x * x;
    (1.0 / 12.0
        - (1.0 / 360.0 - (1.0 / 1260.0 - (1.0 / 1680.0 - 1.0 / (1188.0 * x2)) / x2) / x2) / x2)
        / x
}

/// The deviance term `D(x, μ) = x ln(x/μ) + μ − x`, summed as a series when `x ≈ μ`.
fn bd0(x: f64, mu: f64) -> f64 {
    if (x - mu).abs() < 0.1 * (x + mu) {
        let v = (x - mu) / (x + mu);
        let v2 = v * v;
        let mut s = (x - mu) * v;
        let mut ej = 2.0 * x * v;
        for j in 1..1000 {
            ej *= v2;
            let next = s + ej / f64::from(2 * j + 1);
            if next == s {
                return next;
            }
            s = next;
        }
        s
    } else {
        x * (x / mu).ln() + mu - x
    }
}

/// `P(X = k)` for `X ~ Bin(n, p)`, with `q = 1 − p` given (so that neither loses digits).
pub fn pmf(k: u64, n: u64, p: f64, q: f64) -> f64 {
    if k > n {
        return 0.0;
    }
    if p == 0.0 {
        return if k == 0 { 1.0 } else { 0.0 };
    }
    if q == 0.0 {
        return if k == n { 1.0 } else { 0.0 };
    }
    let nf = n as f64;
    if k == 0 {
        return if p < 0.1 {
            (-bd0(nf, nf * q) - nf * p).exp()
        } else {
            (nf * q.ln()).exp()
        };
    }
    if k == n {
        return if q < 0.1 {
            (-bd0(nf, nf * p) - nf * q).exp()
        } else {
            (nf * p.ln()).exp()
        };
    }
    let x = k as f64;
    let lc = stirlerr(n) - stirlerr(k) - stirlerr(n - k) - bd0(x, nf * p) - bd0(nf - x, nf * q);
    let lf = std::f64::consts::TAU.ln() + x.ln() + (-x / nf).ln_1p();
    (lc - 0.5 * lf).exp()
}

/// The sum of a tail's terms from `first` on, each the previous times `ratio(j)` (`j` the
/// previous term's index), for at most `count` more terms; it stops once the terms, falling,
/// no longer change the sum.
fn tail(first: f64, count: u64, mut ratio: impl FnMut(u64) -> f64, start: u64, up: bool) -> f64 {
    let (mut term, mut sum) = (first, first);
    let mut j = start;
    for _ in 0..count {
        let r = ratio(j);
        term *= r;
        let before = sum;
        sum += term;
        j = if up { j + 1 } else { j - 1 };
        if r < 1.0 && sum == before {
            break;
        }
    }
    sum
}

/// `P(X ≤ k)` for `X ~ Bin(n, p)`, for `p ≥ k/n` (the terms fall away from `k`).
pub fn lower_tail(k: u64, n: u64, p: f64, q: f64) -> f64 {
    if k >= n {
        return 1.0;
    }
    let first = pmf(k, n, p, q);
    let (nf, qp) = (n as f64, q / p);
    // P(X = j − 1) = P(X = j) · j / (n − j + 1) · q / p.
    tail(
        first,
        k,
        |j| j as f64 / (nf - j as f64 + 1.0) * qp,
        k,
        false,
    )
    .min(1.0)
}

/// `P(X ≥ k)` for `X ~ Bin(n, p)`, for `p ≤ k/n` (the terms fall away from `k`).
pub fn upper_tail(k: u64, n: u64, p: f64, q: f64) -> f64 {
    if k == 0 {
        return 1.0;
    }
    let first = pmf(k, n, p, q);
    let (nf, pq) = (n as f64, p / q);
    // P(X = j + 1) = P(X = j) · (n − j) / (j + 1) · p / q.
    tail(
        first,
        n - k,
        |j| (nf - j as f64) / (j as f64 + 1.0) * pq,
        k,
        true,
    )
    .min(1.0)
}

/// The `p` in `[lo, hi]` (non-negative) where the monotone `f` crosses `target`, by
/// bisection over the binary64 numbers (their bit patterns order as the numbers do):
/// `increasing` says whether `f` rises with `p`. The result is within one unit in the last
/// place of the crossing of the computed `f`.
fn solve(lo: f64, hi: f64, target: f64, increasing: bool, f: impl Fn(f64) -> f64) -> f64 {
    let (mut a, mut b) = (lo.to_bits(), hi.to_bits());
    // Invariant: f is on the "below target" side at a and not at b (when increasing).
    while b - a > 1 {
        let m = a + (b - a) / 2;
        let below = f(f64::from_bits(m)) < target;
        if below == increasing {
            a = m;
        } else {
            b = m;
        }
    }
    let (fa, fb) = (f(f64::from_bits(a)), f(f64::from_bits(b)));
    if (fa - target).abs() <= (fb - target).abs() {
        f64::from_bits(a)
    } else {
        f64::from_bits(b)
    }
}

/// The Clopper–Pearson exact two-sided interval at `confidence` for a rate of `k` events in
/// `n` draws (C. J. Clopper, E. S. Pearson, *Biometrika* 26, 1934): the `p` with
/// `P(X ≥ k | p) = α/2` and `P(X ≤ k | p) = α/2`, `α = 1 − confidence` (0 for `k = 0`, 1 for
/// `k = n`); equivalently the beta quantiles `B(α/2; k, n − k + 1)` and
/// `B(1 − α/2; k + 1, n − k)`. For `k = 0` the upper bound is `1 − (α/2)^(1/n)`.
pub fn clopper_pearson_at(k: u64, n: u64, confidence: f64) -> Result<Interval, StatsError> {
    if n == 0 || k > n {
        return Err(StatsError::Count { k, n });
    }
    if 2 * k > n {
        // The mirror image: n − k events, so that the bisection works on rates up to ½.
        let m = clopper_pearson_at(n - k, n, confidence)?;
        return Ok(Interval {
            lo: 1.0 - m.hi,
            hi: 1.0 - m.lo,
        });
    }
    let half = (1.0 - confidence) / 2.0;
    let rate = k as f64 / n as f64;
    let lo = if k == 0 {
        0.0
    } else {
        solve(0.0, rate, half, true, |p| upper_tail(k, n, p, 1.0 - p))
    };
    let hi = if k == 0 {
        -(half.ln() / n as f64).exp_m1()
    } else {
        solve(rate, 1.0, half, false, |p| lower_tail(k, n, p, 1.0 - p))
    };
    Ok(Interval { lo, hi })
}

/// [`clopper_pearson_at`] 95 %: the interval every failure count is shown with.
pub fn clopper_pearson(k: u64, n: u64) -> Result<Interval, StatsError> {
    clopper_pearson_at(k, n, 0.95)
}

/// The one-sided 95 % upper bound for `k = 0` events in `n` draws, `1 − 0.05^(1/n)` (the
/// "rule of three" bound): what "no failure in 59 draws bounds the rate by 5 %" refers to.
/// The outputs report the two-sided interval, whose upper bound for `k = 0` is
/// `1 − 0.025^(1/n)`.
pub fn zero_failure_one_sided_bound(n: u64) -> f64 {
    -(0.05f64.ln() / n as f64).exp_m1()
}

/// The exact McNemar test of paired failures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct McNemar {
    /// Draws where A failed and B completed.
    pub b: u64,
    /// Draws where B failed and A completed.
    pub c: u64,
    /// The two-sided exact p value.
    pub p: f64,
}

/// The exact McNemar test (Q. McNemar, *Psychometrika* 12, 1947; the exact form of
/// A. L. Edwards 1948): with `b` and `c` the discordant counts, under the null hypothesis of
/// equal failure rates `b ~ Bin(b + c, ½)`, and the two-sided p value is
/// `min(1, 2 P(X ≤ min(b, c)))`, 1 when `b + c = 0`. It equals scipy's
/// `binomtest(b, b + c, 0.5).pvalue`.
pub fn mcnemar(b: u64, c: u64) -> McNemar {
    let n = b + c;
    let p = if n == 0 {
        1.0
    } else {
        (2.0 * lower_tail(b.min(c), n, 0.5, 0.5)).min(1.0)
    };
    McNemar { b, c, p }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `C(n, k)` exactly, as f64 (for small n).
    fn choose(n: u64, k: u64) -> f64 {
        (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
    }

    #[test]
    fn stirling_errors_meet_at_the_switch_and_match_the_definition() {
        // δ(1) = ln 1! − 1.5 ln 1 + 1 − ln √(2π) = 1 − ln √(2π).
        assert!((stirlerr(1) - (1.0 - 0.5 * std::f64::consts::TAU.ln())).abs() < 1e-15);
        // At 16 the series and the direct form (16! < 2⁵³ still exact) agree.
        let x = 16.0f64;
        let factorial: f64 = (1..=16).map(|i| i as f64).product();
        let direct = factorial.ln() - (x + 0.5) * x.ln() + x - 0.5 * std::f64::consts::TAU.ln();
        assert!(
            (stirlerr(16) - direct).abs() < 1e-13,
            "{}",
            stirlerr(16) - direct
        );
    }

    #[test]
    fn binomial_terms_are_the_counts_over_the_powers() {
        for (n, p) in [(7u64, 0.5f64), (20, 0.3), (40, 0.02), (12, 0.97)] {
            let mut total = 0.0;
            for k in 0..=n {
                let exact = choose(n, k) * p.powi(k as i32) * (1.0 - p).powi((n - k) as i32);
                let got = pmf(k, n, p, 1.0 - p);
                assert!(
                    (got - exact).abs() <= 1e-13 * exact.max(1e-300),
                    "n {n} k {k} p {p}: {got} vs {exact}"
                );
                total += got;
            }
            assert!((total - 1.0).abs() < 1e-13, "n {n} p {p}: {total}");
        }
    }

    #[test]
    fn zero_failures_bound_the_rate_by_the_closed_form() {
        // P(X = 0 | p) = (1 − p)ⁿ = α/2 gives p = 1 − (α/2)^(1/n): 0.0606… for n = 59.
        let i = clopper_pearson(0, 59).unwrap();
        assert_eq!(i.lo, 0.0);
        let want = 1.0 - 0.025f64.powf(1.0 / 59.0);
        assert!(
            (i.hi - want).abs() < 1e-15 && (i.hi - 0.0606).abs() < 1e-4,
            "{i:?}"
        );
        // The one-sided 95 % bound 1 − 0.05^(1/n) gives "at least 59 draws to certify 5 %".
        assert!(zero_failure_one_sided_bound(59) < 0.05);
        assert!(zero_failure_one_sided_bound(58) > 0.05);
    }

    #[test]
    fn all_failures_mirror_no_failure() {
        for n in [1, 5, 59, 1000] {
            let none = clopper_pearson(0, n).unwrap();
            let all = clopper_pearson(n, n).unwrap();
            assert_eq!(all.hi, 1.0);
            assert!((all.lo - (1.0 - none.hi)).abs() < 1e-15, "n {n}");
            // (α/2)^(1/n) directly.
            assert!((all.lo - 0.025f64.powf(1.0 / n as f64)).abs() < 1e-14);
        }
    }

    #[test]
    fn interval_bounds_solve_the_tail_equations() {
        // Each bound is where its tail equals 2.5 %, and it brackets the observed rate; k and
        // n − k give mirror images.
        for (k, n) in [
            (1u64, 10u64),
            (3, 100),
            (15, 300),
            (8, 100),
            (50, 100),
            (500, 1_000_000),
        ] {
            let i = clopper_pearson(k, n).unwrap();
            let rate = k as f64 / n as f64;
            assert!(i.lo < rate && rate < i.hi, "{k}/{n}: {i:?}");
            let lo_tail = upper_tail(k, n, i.lo, 1.0 - i.lo);
            let hi_tail = lower_tail(k, n, i.hi, 1.0 - i.hi);
            assert!((lo_tail - 0.025).abs() < 1e-12, "{k}/{n}: {lo_tail}");
            assert!((hi_tail - 0.025).abs() < 1e-12, "{k}/{n}: {hi_tail}");
            let m = clopper_pearson(n - k, n).unwrap();
            assert!((m.lo - (1.0 - i.hi)).abs() < 1e-15 && (m.hi - (1.0 - i.lo)).abs() < 1e-15);
        }
        // n = 1, k = 0: the upper bound is 1 − 0.025 = 0.975.
        assert!((clopper_pearson(0, 1).unwrap().hi - 0.975).abs() < 1e-15);
        assert!(clopper_pearson(2, 1).is_err() && clopper_pearson(0, 0).is_err());
    }

    #[test]
    fn small_tails_are_sums_of_binomial_coefficients() {
        // P(X ≤ 2 | n = 7, ½) = (1 + 7 + 21) / 128.
        assert!((lower_tail(2, 7, 0.5, 0.5) - 29.0 / 128.0).abs() < 1e-15);
        // P(X ≥ 3 | n = 10, 0.2) = 1 − (0.8¹⁰ + 10·0.2·0.8⁹ + 45·0.04·0.8⁸).
        let want = 1.0 - (0.8f64.powi(10) + 2.0 * 0.8f64.powi(9) + 1.8 * 0.8f64.powi(8));
        assert!((upper_tail(3, 10, 0.2, 0.8) - want).abs() < 1e-15);
    }

    #[test]
    fn mcnemar_is_the_doubled_binomial_tail() {
        // b = 5, c = 2: 2 P(X ≤ 2 | 7, ½) = 2 · 29 / 128 = 0.453125.
        let t = mcnemar(5, 2);
        assert_eq!((t.b, t.c), (5, 2));
        assert!((t.p - 0.453125).abs() < 1e-15, "{}", t.p);
        assert_eq!(mcnemar(2, 5).p, t.p);
        assert_eq!(mcnemar(0, 0).p, 1.0);
        // b = c: the doubled tail exceeds 1, so 1.
        assert_eq!(mcnemar(4, 4).p, 1.0);
        // b = 10, c = 0: 2 / 2¹⁰.
        assert!((mcnemar(10, 0).p - 2.0 / 1024.0).abs() < 1e-18);
    }
}
