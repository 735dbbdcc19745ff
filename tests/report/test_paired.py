"""Paired tests: McNemar's exact p-value against a hand computation, the t-test's edge cases, the bootstrap."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pih.report.paired import (
    mcnemar_detectable_losses,
    mcnemar_exact,
    paired_mean_difference_interval,
    paired_t_interval,
    paired_t_p,
)


def test_mcnemar_matches_the_binomial_by_hand() -> None:
    # 10 pairs: a alone succeeds in 5, b alone in 1, both in 2, neither in 2. Only the 6 discordant pairs count:
    # P(X >= 5 | n = 6, 1/2) = (C(6,5) + C(6,6)) / 2^6 = 7/64; two-sided doubles it.
    a = np.array([1, 1, 1, 1, 1, 0, 1, 1, 0, 0], bool)
    b = np.array([0, 0, 0, 0, 0, 1, 1, 1, 0, 0], bool)
    test = mcnemar_exact(a, b)
    assert (test.only_a, test.only_b, test.pairs) == (5, 1, 10)
    assert test.p_value == pytest.approx(14 / 64)
    assert mcnemar_exact(a, b, alternative="greater").p_value == pytest.approx(7 / 64)
    assert mcnemar_exact(a, b, alternative="less").p_value == pytest.approx(63 / 64)


def test_mcnemar_without_discordant_pairs_shows_nothing() -> None:
    same = np.array([1, 0, 1], bool)
    assert mcnemar_exact(same, same).p_value == 1.0
    with pytest.raises(ValueError, match="same trials"):
        mcnemar_exact(same, same[:2])


def test_paired_t_edge_cases() -> None:
    assert math.isnan(paired_t_p(np.array([1.0]), alternative="less"))
    assert paired_t_p(np.zeros(4), alternative="less") == 1.0
    assert paired_t_p(np.full(4, -2.0), alternative="less") == 0.0
    assert paired_t_p(np.full(4, -2.0), alternative="greater") == 1.0
    # mean −1.875, s = 0.854, t = −4.39 on 3 degrees of freedom: one-sided p = 0.0109
    assert paired_t_p(np.array([-1.0, -2.0, -1.5, -3.0]), alternative="less") == pytest.approx(0.0109, abs=1e-4)


def test_paired_bootstrap_interval_holds_the_shift() -> None:
    rng = np.random.default_rng(3)
    b = rng.normal(10, 3, size=40)
    a = b + 1.0 + rng.normal(0, 0.2, size=40)  # a paired shift of 1 s, small beside the spread between trials
    low, high = paired_mean_difference_interval(a, b, seed=1)
    assert low < 1.0 < high and high - low < 0.3
    assert paired_mean_difference_interval(a, b, seed=1) == (low, high)  # seeded: the same interval again


def test_the_fewest_lost_trials_mcnemar_shows() -> None:
    # one-sided p of k losses and no gains is ½^k: ½⁶ = 0.0156, ½⁷ = 0.0078; ½⁴ = 0.0625, ½⁵ = 0.031
    assert mcnemar_detectable_losses(alpha=0.01) == 7
    assert mcnemar_detectable_losses(alpha=0.05) == 5
    seven, six = (np.array([0] * k + [1] * (20 - k), bool) for k in (7, 6))
    assert mcnemar_exact(seven, np.ones(20, bool), alternative="less").p_value < 0.01
    assert mcnemar_exact(six, np.ones(20, bool), alternative="less").p_value >= 0.01


def test_paired_t_interval_half_width() -> None:
    # mean −1.875, s = 0.854 on 4 pairs: t(0.995, 3) = 5.841, half-width 5.841 × 0.854 / 2 = 2.494
    mean, half = paired_t_interval(np.array([-1.0, -2.0, -1.5, -3.0]), confidence=0.99)
    assert mean == pytest.approx(-1.875) and half == pytest.approx(2.494, abs=1e-3)
    assert paired_t_interval(np.full(5, 0.3), confidence=0.99) == (pytest.approx(0.3), 0.0)
    assert math.isnan(paired_t_interval(np.array([1.0]), confidence=0.99)[1])
