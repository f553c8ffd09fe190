"""The statistics coxswain's studies report, computed by the same code as ``coxswain sweep``.

- ``clopper_pearson(k, n, confidence=0.95)``: the exact two-sided interval ``(lo, hi)`` of a
  rate of ``k`` events in ``n`` draws (the beta quantiles B(α/2; k, n−k+1) and
  B(1−α/2; k+1, n−k));
- ``mcnemar(b, c)``: the exact McNemar p value of ``b`` and ``c`` discordant pairs,
  ``min(1, 2 P(X ≤ min(b, c)))`` with ``X ~ Bin(b + c, ½)``;
- ``wilcoxon(x, y)``: the signed-rank test of ``x − y`` with scipy.stats.wilcoxon's defaults
  (zeros dropped, the exact distribution or the normal approximation by scipy's rule), as a
  dict with ``pvalue``, ``r_plus``, ``r_minus``, ``n``, ``nonzero`` and ``method``;
- ``hodges_lehmann(x, y)``: the median of the Walsh averages of ``x − y`` and its 95 %
  distribution-free interval, ``(estimate, lo, hi)``;
- ``ranked_median(completed, failed)``: the median over every run with ``failed`` failures
  ranked worst: a number, or ``"failed"``.
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Sequence, Tuple, Union

from . import _coxswain

__all__ = ["clopper_pearson", "mcnemar", "wilcoxon", "hodges_lehmann", "ranked_median"]


def clopper_pearson(k: int, n: int, confidence: float = 0.95) -> Tuple[float, float]:
    """The Clopper–Pearson interval ``(lo, hi)`` of ``k`` events in ``n`` draws."""
    return _coxswain.clopper_pearson(k, n, confidence)


def mcnemar(b: int, c: int) -> float:
    """The exact two-sided McNemar p value of the discordant counts ``b`` and ``c``."""
    return _coxswain.mcnemar(b, c)


def wilcoxon(x: Sequence[float], y: Sequence[float]) -> Dict[str, Any]:
    """The Wilcoxon signed-rank test of ``x − y`` (scipy.stats.wilcoxon's defaults)."""
    return _coxswain.wilcoxon([float(v) for v in x], [float(v) for v in y])


def hodges_lehmann(
    x: Sequence[float], y: Sequence[float]
) -> Tuple[float, Optional[float], Optional[float]]:
    """The Hodges–Lehmann estimate of ``x − y`` and its 95 % interval."""
    return _coxswain.hodges_lehmann([float(v) for v in x], [float(v) for v in y])


def ranked_median(completed: Sequence[float], failed: int) -> Union[float, str, None]:
    """The median of ``completed`` values with ``failed`` failures ranked worst."""
    return _coxswain.ranked_median([float(v) for v in completed], failed)
