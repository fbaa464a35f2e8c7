"""Inter-rater agreement of rating studies: Krippendorff's alpha (interval) and ICC(2,k).

Ratings are a matrix (units, raters) with NaN where a rater did not rate a unit. Alpha uses every
unit rated at least twice; ICC(2,k) (two-way random effects, mean of k raters, Shrout & Fleiss)
needs a complete matrix, so it is computed on the units every rater rated.
"""

from __future__ import annotations

import math

import numpy as np


def krippendorff_alpha(ratings: np.ndarray) -> float:
    """Krippendorff's alpha with the interval metric of `ratings` (units, raters); NaN = missing.

    1 is perfect agreement, 0 agreement at chance; NaN when fewer than two pairable values or when
    every value is the same (no variation to agree on).
    """
    x = np.asarray(ratings, dtype=np.float64)
    present = ~np.isnan(x)
    m = present.sum(1)
    keep = m >= 2  # only units with at least two values are pairable
    x, present, m = x[keep], present[keep], m[keep]
    n = m.sum()
    if n < 2:
        return math.nan
    v = np.where(present, x, 0.0)
    s1, s2 = v.sum(1), (v * v).sum(1)
    # sum over ordered pairs i != j of (v_i - v_j)^2 = 2 (m sum v^2 - (sum v)^2)
    observed = np.sum(2.0 * (m * s2 - s1 * s1) / (m - 1)) / n
    expected = 2.0 * (n * s2.sum() - s1.sum() ** 2) / (n * (n - 1))
    return math.nan if expected <= 0 else float(1.0 - observed / expected)


def _anova(ratings: np.ndarray) -> tuple[int, int, float, float, float] | None:
    """(n, k, mean square of targets, of raters, of error) of a complete (targets, raters) matrix."""
    x = np.asarray(ratings, dtype=np.float64)
    n, k = x.shape
    if n < 2 or k < 2 or np.isnan(x).any():
        return None
    grand = x.mean()
    ss_rows = k * np.sum((x.mean(1) - grand) ** 2)
    ss_cols = n * np.sum((x.mean(0) - grand) ** 2)
    ss_err = np.sum((x - grand) ** 2) - ss_rows - ss_cols
    return n, k, ss_rows / (n - 1), ss_cols / (k - 1), ss_err / ((n - 1) * (k - 1))


def icc2k(ratings: np.ndarray) -> float:
    """ICC(2,k) of a complete matrix (targets, raters): reliability of the mean of the k raters."""
    a = _anova(ratings)
    if a is None:
        return math.nan
    n, k, msr, msc, mse = a
    denom = msr + (msc - mse) / n
    return math.nan if denom <= 0 else float((msr - mse) / denom)


def icc21(ratings: np.ndarray) -> float:
    """ICC(2,1): reliability of a single rater (same model as `icc2k`)."""
    a = _anova(ratings)
    if a is None:
        return math.nan
    n, k, msr, msc, mse = a
    denom = msr + (k - 1) * mse + k * (msc - mse) / n
    return math.nan if denom <= 0 else float((msr - mse) / denom)


def alpha_interval(ratings: np.ndarray, confidence: float = 0.95, n_resamples: int = 1000,
                   seed: int = 0) -> tuple[float, float]:
    """Percentile bootstrap interval of `krippendorff_alpha`, resampling units (rows)."""
    x = np.asarray(ratings, dtype=np.float64)
    if len(x) < 2:
        return math.nan, math.nan
    rng = np.random.default_rng(seed)
    values = [krippendorff_alpha(x[rng.integers(0, len(x), len(x))]) for _ in range(n_resamples)]
    values = np.array([v for v in values if math.isfinite(v)])
    if not len(values):
        return math.nan, math.nan
    tail = 100.0 * (1.0 - confidence) / 2.0
    lo, hi = np.percentile(values, [tail, 100.0 - tail])
    return float(lo), float(hi)
