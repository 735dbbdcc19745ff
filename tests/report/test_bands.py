"""Bands from a reference run: prediction intervals a rerun of the same size falls in."""

from __future__ import annotations

import numpy as np

from pih.report.bands import count_ceiling, mean_band, rate_band, ratio_floor


def test_rate_band_holds_the_reference_and_widens_for_small_runs() -> None:
    low, high = rate_band(16, 20, confidence=0.99)
    assert low <= 0.8 <= high and high <= 1.0
    assert rate_band(160, 200, confidence=0.99)[1] - rate_band(160, 200, confidence=0.99)[0] < high - low
    assert rate_band(20, 20, confidence=0.99)[1] == 1.0 and rate_band(0, 20, confidence=0.99)[0] == 0.0


def test_rate_band_covers_reruns_as_stated() -> None:
    rng = np.random.default_rng(0)
    misses = 0
    for _ in range(1000):
        reference, rerun = rng.binomial(30, 0.7, size=2)
        low, high = rate_band(int(reference), 30, confidence=0.99)
        misses += not low <= rerun / 30 <= high
    assert misses <= 25  # 1 % expected; 25 of 1000 would be far outside binomial noise around 10


def test_count_ceiling_and_mean_band() -> None:
    assert count_ceiling(0, 20, confidence=0.99) >= 1  # even a clean reference cannot promise zero
    assert count_ceiling(5, 20, confidence=0.99) > 5
    rng = np.random.default_rng(1)
    times = rng.normal(20, 4, size=25)
    low, high = mean_band(times, confidence=0.99, rng=rng)
    assert low < times.mean() < high
    assert np.isnan(mean_band(times[:1], confidence=0.99, rng=rng)[0])


def test_ratio_floor_is_below_the_pooled_ratio() -> None:
    rng = np.random.default_rng(2)
    classifications = rng.integers(1, 6, size=30)
    correct = np.minimum(classifications, rng.binomial(classifications, 0.9))
    floor = ratio_floor(correct, classifications, confidence=0.99, rng=rng)
    assert floor < correct.sum() / classifications.sum()
    assert np.isnan(ratio_floor(correct, np.zeros(30), confidence=0.99, rng=rng))
