"""Bands a rerun falls in, from a reference run: what `pih check --bless` writes into a campaign's `expect:`.

Each band is a prediction interval for a rerun of the same size, not a confidence interval for the true value:
it holds both runs' sampling error. A rate's band is the beta-binomial predictive distribution (Jeffreys prior
on the reference's count); a mean time's is the reference mean plus the spread of the difference between two
independent bootstrap resamples of the reference's times (widened for small samples; simulated misses of a
99 % band: 1-3 % for normal, log-normal and exponential times at n = 8 to 60); an accuracy's floor the same
over trials.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.stats import betabinom, norm, t

RESAMPLES = 20_000


def _predictive(count: int, trials: int) -> betabinom:
    """A rerun's count of `trials` given `count` in the reference (Jeffreys Beta(½, ½) prior)."""
    return betabinom(trials, count + 0.5, trials - count + 0.5)


def rate_band(count: int, trials: int, *, confidence: float) -> tuple[float, float]:
    """The rates a rerun of `trials` falls in with probability ≥ `confidence` (central)."""
    predictive = _predictive(count, trials)
    tail = (1 - confidence) / 2
    return float(predictive.ppf(tail)) / trials, float(predictive.ppf(1 - tail)) / trials


def count_ceiling(count: int, trials: int, *, confidence: float) -> int:
    """The count a rerun of `trials` stays at or below with probability ≥ `confidence`."""
    return int(_predictive(count, trials).ppf(confidence))


def mean_band(values: np.ndarray, *, confidence: float, rng: np.random.Generator) -> tuple[float, float]:
    """The means a rerun with as many values falls in with probability ≈ `confidence` (central); NaN below 2."""
    x = np.asarray(values, dtype=float)
    if len(x) < 2:
        return math.nan, math.nan
    tail = (1 - confidence) / 2
    # The bootstrap's spread is short by n/(n-1) in variance and by a t's tails at small n: widened by both.
    widen = math.sqrt(len(x) / (len(x) - 1)) * t.ppf(1 - tail, len(x) - 1) / norm.ppf(1 - tail)
    spread = (_resampled_means(x, rng) - _resampled_means(x, rng)) * widen
    low, high = np.quantile(spread, [tail, 1 - tail])
    return float(x.mean() + low), float(x.mean() + high)


def ratio_floor(
    numerators: np.ndarray, denominators: np.ndarray, *, confidence: float, rng: np.random.Generator
) -> float:
    """The pooled ratio Σnum/Σden (an accuracy over every trial's classifications) a rerun of as many trials
    stays at or above with probability ≈ `confidence`; resamples trials, since one trial's classifications
    are not independent. NaN without denominators."""
    num, den = np.asarray(numerators, dtype=float), np.asarray(denominators, dtype=float)
    if den.sum() == 0 or len(den) < 2:
        return math.nan
    picks = [rng.integers(0, len(den), size=(RESAMPLES, len(den))) for _ in range(2)]
    ratios = [num[p].sum(axis=1) / np.maximum(den[p].sum(axis=1), 1e-300) for p in picks]
    return float(num.sum() / den.sum() + np.quantile(ratios[0] - ratios[1], 1 - confidence))


def _resampled_means(x: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    return x[rng.integers(0, len(x), size=(RESAMPLES, len(x)))].mean(axis=1)
