"""coxswain.stats, the statistics `coxswain sweep` reports, against scipy.stats on fixed inputs:
the Clopper–Pearson interval against the beta quantiles and binomtest's exact interval, the
McNemar test against binomtest, the signed-rank test against scipy.stats.wilcoxon's
defaults (every branch of its rule: exact, permutation, normal), and the Hodges–Lehmann
estimate and interval against the Walsh averages listed here, ranked with the signed-rank
null distribution counted here."""

import itertools

import numpy as np
import pytest

import coxswain.stats as cs

scipy_stats = pytest.importorskip("scipy.stats")

COUNTS = [
    (0, 1),
    (0, 59),
    (1, 10),
    (3, 100),
    (8, 100),
    (15, 300),
    (50, 100),
    (99, 100),
    (100, 100),
    (37, 1000),
    (5, 100_000),
    (4_567, 1_000_000),
]


@pytest.mark.parametrize("k,n", COUNTS)
def test_clopper_pearson_is_the_beta_quantiles(k, n):
    lo, hi = cs.clopper_pearson(k, n)
    want_lo = 0.0 if k == 0 else scipy_stats.beta.ppf(0.025, k, n - k + 1)
    want_hi = 1.0 if k == n else scipy_stats.beta.ppf(0.975, k + 1, n - k)
    assert lo == pytest.approx(want_lo, rel=1e-9, abs=1e-300)
    assert hi == pytest.approx(want_hi, rel=1e-9)
    # binomtest solves the tail equations by brentq (absolute tolerance 2e-12).
    ci = scipy_stats.binomtest(k, n).proportion_ci(method="exact")
    assert lo == pytest.approx(ci.low, rel=1e-9, abs=1e-11)
    assert hi == pytest.approx(ci.high, rel=1e-9, abs=1e-11)


def test_clopper_pearson_at_other_levels_and_bad_counts():
    lo, hi = cs.clopper_pearson(7, 40, 0.9)
    assert lo == pytest.approx(scipy_stats.beta.ppf(0.05, 7, 34), rel=1e-9)
    assert hi == pytest.approx(scipy_stats.beta.ppf(0.95, 8, 33), rel=1e-9)
    with pytest.raises(ValueError, match="k = 5 failures of n = 4"):
        cs.clopper_pearson(5, 4)
    with pytest.raises(ValueError, match="confidence"):
        cs.clopper_pearson(1, 4, 1.5)


@pytest.mark.parametrize(
    "b,c", [(0, 0), (5, 2), (2, 5), (4, 4), (10, 0), (0, 1), (13, 30), (120, 95), (3, 400)]
)
def test_mcnemar_is_binomtest_of_the_discordant_pairs(b, c):
    want = 1.0 if b + c == 0 else scipy_stats.binomtest(b, b + c, 0.5).pvalue
    assert cs.mcnemar(b, c) == pytest.approx(want, rel=1e-9, abs=1e-300)


def _samples():
    rng = np.random.default_rng(20261224)
    x = rng.normal(size=60)
    y = x + rng.normal(0.3, 1.0, size=60)
    rounded_x = np.round(rng.normal(size=40), 1)
    rounded_y = np.round(rng.normal(0.2, 1.0, size=40), 1)
    return [
        # exact: no ties, no zeros, at most 50 pairs
        (x[:12], y[:12], "exact"),
        (x[:50], y[:50], "exact"),
        (x[:7], x[:7] + np.arange(1, 8), "exact"),
        # permutation: ties or zeros, at most 13 pairs
        ([1, 2, 2, 3, -4, 5, 0], [0] * 7, "permutation"),
        ([1, -1, 2, 3, 3, 3, -5, 6, 7, 8, 0, 0, 9], [0] * 13, "permutation"),
        # normal: more than 50 pairs, or ties and zeros beyond 13
        (x, y, "normal"),
        (rounded_x, rounded_y, "normal"),
        (np.r_[0, 0, 0, np.arange(1, 21)], np.zeros(23), "normal"),
    ]


@pytest.mark.parametrize("x,y,method", _samples())
def test_wilcoxon_is_scipys_default(x, y, method):
    got = cs.wilcoxon(x, y)
    assert got["method"] == method
    want = scipy_stats.wilcoxon(x, y)
    assert got["pvalue"] == pytest.approx(want.pvalue, rel=1e-9, abs=1e-15)
    assert min(got["r_plus"], got["r_minus"]) == pytest.approx(want.statistic, abs=1e-9)


def _signed_rank_cdf(n):
    """P(R⁺ ≤ s) for n untied ranks, by counting subsets (a numpy convolution)."""
    counts = np.zeros(n * (n + 1) // 2 + 1)
    counts[0] = 1
    for r in range(1, n + 1):
        shifted = np.zeros_like(counts)
        shifted[r:] = counts[:-r]
        counts = counts + shifted
    return np.cumsum(counts) / 2.0**n


@pytest.mark.parametrize("n", [6, 7, 10, 25, 40])
def test_hodges_lehmann_is_the_walsh_median_and_its_ranks(n):
    rng = np.random.default_rng(n)
    x = np.round(rng.normal(1.0, 2.0, size=n), 2)
    y = np.round(rng.normal(0.0, 1.0, size=n), 2)
    d = x - y
    walsh = np.sort([(d[i] + d[j]) / 2 for i in range(n) for j in range(i, n)])
    estimate, lo, hi = cs.hodges_lehmann(x, y)
    assert estimate == pytest.approx(np.median(walsh), rel=1e-12, abs=1e-12)
    # k: the largest with P(R⁺ ≤ k − 1) ≤ 2.5 %; the interval is [W(k), W(M + 1 − k)].
    cdf = _signed_rank_cdf(n)
    k = int(np.sum(cdf <= 0.025))
    m = len(walsh)
    assert lo == pytest.approx(walsh[k - 1], rel=1e-12, abs=1e-12)
    assert hi == pytest.approx(walsh[m - k], rel=1e-12, abs=1e-12)


def test_hodges_lehmann_has_no_interval_below_six_pairs():
    assert cs.hodges_lehmann([1, 2, 3], [0, 0, 0]) == (2.0, None, None)


def test_ranked_median_ranks_failures_worst():
    values = [4.0, 1.0, 3.0, 2.0]
    assert cs.ranked_median(values, 0) == np.median(values)
    # With f failures as +inf, the median of the n + f values (numpy's, where finite).
    for failed in range(4):
        both = np.r_[values, [np.inf] * failed]
        assert cs.ranked_median(values, failed) == np.median(both)
    assert cs.ranked_median(values, 4) == "failed"
    assert cs.ranked_median([], 0) is None


def test_the_permutation_rule_counts_every_sign_pattern():
    # A direct enumeration of the 2⁸ sign patterns of tied ranks, as the p value's definition.
    d = np.array([0.5, -0.5, 1.0, 1.0, 2.0, -3.0, 4.0, 4.0])
    ranks = scipy_stats.rankdata(np.abs(d))
    observed = ranks[d > 0].sum()
    sums = [np.dot(ranks, s) for s in itertools.product([0, 1], repeat=len(d))]
    below = sum(v <= observed for v in sums)
    above = sum(v >= observed for v in sums)
    want = min(1.0, 2 * min(below, above) / 2 ** len(d))
    assert cs.wilcoxon(d, np.zeros_like(d))["pvalue"] == pytest.approx(want, rel=1e-12)
