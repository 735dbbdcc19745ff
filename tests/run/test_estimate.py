"""Predicting a campaign's cost from its first trials: the arithmetic, and a real sample of a small campaign."""

from __future__ import annotations

import pytest

from pih.load import load_campaign
from pih.run.estimate import ArmEstimate, CampaignEstimate, estimate_campaigns, sample_tasks
from tests.conftest import small_campaign


def test_the_prediction_scales_each_arms_sample_to_its_trials() -> None:
    estimate = CampaignEstimate("c", (ArmEstimate("a", 30, 2, 10.0, 4.0), ArmEstimate("b", 10, 2, 100.0, 20.0)))
    assert estimate.rows == 40 and estimate.complete
    assert estimate.simulated_s == 30 * 10 + 10 * 100 and estimate.serial_wall_s == 30 * 4 + 10 * 20
    assert estimate.real_time_factor == pytest.approx(1300 / 320)
    assert estimate.wall_s(2) == 160 and estimate.wall_s(1000) == 20.0  # never under the longest trial
    missing = CampaignEstimate("m", (ArmEstimate("a", 5, 1, None, None, "model missing"),))
    assert not missing.complete and missing.serial_wall_s == 0 and missing.real_time_factor is None


def test_a_sample_times_the_first_trials_of_every_arm(write_campaign) -> None:
    variants = [{"name": "all"}, {"name": "one", "trials": 1}]
    spec = load_campaign(write_campaign(small_campaign(trials=3, reference=None, variants=variants)))
    tasks = sample_tasks(spec, 2)
    assert [(t.variant, t.trial) for t in tasks] == [("all", 0), ("all", 1), ("one", 0)]
    assert not any(t.trace or t.video for t in tasks)
    seen = []
    (estimate,) = estimate_campaigns([spec], sample=2, jobs=1, on_trial=seen.append)
    assert len(seen) == 3 and estimate.rows == 3 + 1 and estimate.complete
    every, one = estimate.arms
    assert (every.trials, every.sampled, one.trials, one.sampled) == (3, 2, 1, 1)
    assert every.simulated_s_per_trial == pytest.approx(sum(s.simulated_s for s in seen[:2]) / 2)
    assert 0 < every.wall_s_per_trial < 60 and estimate.real_time_factor > 0
