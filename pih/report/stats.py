"""Small statistics the tables need."""

from __future__ import annotations

import math

import numpy as np
from scipy.stats import binomtest, fisher_exact, t, ttest_ind


def wilson_interval(successes: int, trials: int, *, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval for a success rate (sound at 0 % and 100 %, unlike the normal approximation)."""
    if trials == 0:
        return float("nan"), float("nan")
    ci = binomtest(successes, trials).proportion_ci(confidence_level=confidence, method="wilson")
    return float(ci.low), float(ci.high)


def mean_interval(values: np.ndarray | list[float], *, confidence: float = 0.95) -> tuple[float, float]:
    """Student-t interval for a mean (NaN for fewer than two values)."""
    x = np.asarray(values, dtype=float)
    x = x[~np.isnan(x)]
    if len(x) < 2:
        return math.nan, math.nan
    half = float(t.ppf(0.5 + confidence / 2, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x)))
    return float(x.mean()) - half, float(x.mean()) + half


def fisher_p(successes_a: int, trials_a: int, successes_b: int, trials_b: int, *, alternative: str) -> float:
    """Fisher's exact p-value that group a's success rate differs from (`greater`: exceeds) group b's; for two
    groups of different trials, where no pairing exists. NaN when either group is empty."""
    if trials_a == 0 or trials_b == 0:
        return math.nan
    table = [[successes_a, trials_a - successes_a], [successes_b, trials_b - successes_b]]
    return float(fisher_exact(table, alternative=alternative).pvalue)


def welch_p(a: np.ndarray, b: np.ndarray, *, alternative: str) -> float:
    """Welch's t-test p-value that mean(a) differs from (`greater`: exceeds) mean(b); NaN below 2 values a side."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if len(a) < 2 or len(b) < 2:
        return math.nan
    return float(ttest_ind(a, b, equal_var=False, alternative=alternative).pvalue)


def clustered_interval(correct: list[int], total: list[int], *, confidence: float = 0.95) -> tuple[float, float]:
    """Interval for the accuracy Σ correct / Σ total over trials, clustered by trial (the classifications of one
    trial share its start and its sensor's zero error): the ratio estimator's linearised variance, Student t."""
    c, n = np.asarray(correct, dtype=float), np.asarray(total, dtype=float)
    keep = n > 0
    c, n, m = c[keep], n[keep], int(keep.sum())
    if m < 2:
        return math.nan, math.nan
    ratio = c.sum() / n.sum()
    se = math.sqrt(m / (m - 1) * float(((c - ratio * n) ** 2).sum())) / n.sum()
    half = float(t.ppf(0.5 + confidence / 2, m - 1)) * se
    return max(0.0, ratio - half), min(1.0, ratio + half)
