"""Paired tests on the same starts: two arms (or two runs) that ran the same trials are compared trial by trial.

McNemar's exact test for outcomes (a binomial test on the discordant pairs: only trials where exactly one side
succeeded say which side is better), a one-sided paired t-test for a numeric claim with a factor, a paired t
interval for a mean difference and a paired bootstrap one, and the smallest change each would detect.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy.stats import binomtest, bootstrap, t, ttest_1samp

Alternative = Literal["two-sided", "greater", "less"]


@dataclass(frozen=True)
class McNemar:
    """Discordant pairs of two paired outcome vectors, and McNemar's exact p-value for them."""

    only_a: int  # trials a succeeded and b did not
    only_b: int
    pairs: int
    p_value: float

    @property
    def discordant(self) -> int:
        return self.only_a + self.only_b


def mcnemar_exact(a: np.ndarray, b: np.ndarray, *, alternative: Alternative = "two-sided") -> McNemar:
    """McNemar's exact test of paired successes `a`, `b` (same trials, same order).

    `alternative="greater"`: a succeeds more often than b. With no discordant pair there is no evidence
    either way: p = 1.
    """
    a, b = np.asarray(a, dtype=bool), np.asarray(b, dtype=bool)
    if a.shape != b.shape:
        raise ValueError(f"paired outcomes need the same trials: {a.shape} and {b.shape}")
    only_a, only_b = int((a & ~b).sum()), int((~a & b).sum())
    n = only_a + only_b
    p = 1.0 if n == 0 else float(binomtest(only_a, n, 0.5, alternative=alternative).pvalue)
    return McNemar(only_a, only_b, len(a), p)


def mcnemar_detectable_losses(*, alpha: float) -> int:
    """The fewest trials one side must lose (with nothing won back) for McNemar's one-sided exact test to show it
    worse at level `alpha`: the smallest k with ½^k < α (7 at α = 0.01, 5 at α = 0.05). The losses can only fall
    on the trials the other side succeeded in, so a reference with fewer successes cannot be shown beaten."""
    if not 0 < alpha < 1:
        raise ValueError(f"alpha {alpha}: must lie in (0, 1)")
    losses = 1
    while binomtest(0, losses, 0.5, alternative="less").pvalue >= alpha:
        losses += 1
    return losses


def paired_t_interval(differences: np.ndarray, *, confidence: float) -> tuple[float, float]:
    """The mean of paired `differences` and the half-width of its two-sided t interval at `confidence`: the
    smallest mean shift the paired t-test would show at this size and spread (NaN below 2 pairs; 0 when every
    difference is the same)."""
    d = np.asarray(differences, dtype=float)
    if len(d) < 2:
        return (float(d.mean()) if len(d) else math.nan), math.nan
    spread = float(d.std(ddof=1)) if not np.all(d == d[0]) else 0.0
    return float(d.mean()), float(t.ppf(1 - (1 - confidence) / 2, len(d) - 1) * spread / math.sqrt(len(d)))


def paired_t_p(differences: np.ndarray, *, alternative: Alternative) -> float:
    """One- or two-sided p-value of a paired t-test that the mean of `differences` is 0 (NaN below 2 pairs;
    0 or 1 when every difference is the same nonzero value, where the t statistic is undefined)."""
    d = np.asarray(differences, dtype=float)
    if len(d) < 2:
        return math.nan
    if np.all(d == d[0]):
        if d[0] == 0:
            return 1.0
        shows = {"greater": d[0] > 0, "less": d[0] < 0, "two-sided": True}[alternative]
        return 0.0 if shows else 1.0
    return float(ttest_1samp(d, 0.0, alternative=alternative).pvalue)


def paired_mean_difference_interval(
    a: np.ndarray, b: np.ndarray, *, confidence: float = 0.95, seed: int = 0
) -> tuple[float, float]:
    """Bootstrap interval (BCa, resampling pairs) for mean(a − b); NaN below 2 pairs, exact for equal pairs."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    d = a - b
    if len(d) < 2:
        return math.nan, math.nan
    if np.all(d == d[0]):
        return float(d[0]), float(d[0])
    result = bootstrap(
        (a, b),
        lambda x, y, axis=-1: np.mean(x - y, axis=axis),
        paired=True,
        confidence_level=confidence,
        n_resamples=4999,
        rng=np.random.default_rng(seed),
    )
    return float(result.confidence_interval.low), float(result.confidence_interval.high)
