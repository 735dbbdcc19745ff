"""Summary table: Wilson intervals, timing of successes only, the paper's figure beside."""

from __future__ import annotations

import math

import pytest

from pih.report.markdown import render_report
from pih.report.stats import wilson_interval
from pih.report.summary import SUMMARY_COLUMNS, summarise
from pih.report.view import RunView


def test_wilson_interval_known_values() -> None:
    low, high = wilson_interval(8, 10)
    assert (low, high) == pytest.approx((0.4902, 0.9433), abs=1e-4)  # Wilson 1927 / standard tables
    low, high = wilson_interval(30, 30)
    assert high == 1.0 and low == pytest.approx(0.8865, abs=1e-4)
    assert all(math.isnan(v) for v in wilson_interval(0, 0))


def test_summary_counts_and_times() -> None:
    rows = [
        {"trial": i, "strategy": "s", "status": "ok", "success": i < 3, "time_s": float(i + 1), "reason": ""}
        for i in range(4)
    ] + [{"trial": 4, "strategy": "s", "status": "invalid", "success": False, "time_s": 9.0, "reason": "pen"}]
    campaign = {
        "name": "c", "seed": 1, "trials": 5, "scenario": {"name": "x"},
        "strategies": [{"label": "s"}],
        "reference": {"source": "paper", "strategies": {"s": {"success_rate": 1.0, "mean_time_s": 228.1, "note": ""}}},
    }  # fmt: skip
    view = RunView({"campaign": campaign, "arms": [{"label": "s", "strategy": "spiral"}], "status": "complete"}, rows)
    summary = summarise(view)
    assert list(summary.columns) == SUMMARY_COLUMNS
    row = summary.iloc[0]
    assert (row.trials, row.successes, row.invalid, row.errors) == (5, 3, 1, 0)
    assert row.success_rate == pytest.approx(0.6)
    assert row.mean_time_s == pytest.approx(2.0) and row.median_time_s == pytest.approx(2.0)
    assert row.paper_mean_time_s == 228.1
    text = render_report(summary, view, [], [])
    assert "| s | 5 | 60.0 %" in text and "228.10" in text and "| s | invalid | pen | 1 |" in text
    assert "- this run: 5 trials × 1 arms; run complete" in text


def test_a_measurement_has_no_success_rate_and_a_short_run_says_so() -> None:
    rows = [{"trial": 0, "strategy": "e", "status": "ok", "success": False, "time_s": 1.0, "reason": "measured"}]
    campaign = {"name": "c", "seed": 1, "trials": 3, "scenario": {"name": "x"}, "strategies": [{"label": "e"}]}
    manifest = {"campaign": campaign, "arms": [{"label": "e", "strategy": "contact_estimate", "inserts": False}],
                "status": "interrupted", "campaign_file_trials": 180}  # fmt: skip
    view = RunView(manifest, rows)
    summary = summarise(view)
    assert math.isnan(summary.iloc[0].success_rate) and math.isnan(summary.iloc[0].ci_low)
    text = render_report(summary, view, [], [])
    assert "this run: 3 trials (the campaign file asks for 180; --trials 3) × 1 arms; 1 of 3 trial rows" in text


CRITERION = {"name": "released within three attempts", "field": "released_attempt", "source": "paper 001, III-C"}


def test_the_headline_counts_by_the_papers_own_criterion_with_ground_truth_beside() -> None:
    """12 CaR trials: 9 released by the paper's rule (1, 2 or 3), 6 of them inserted (ground truth); a spiral arm
    beside it, with no criterion of its own, headlines its ground truth."""
    released = [1, 1, 2, 3, None, 1, 2, 1, 1, None, 3, None]
    inserted = [True, True, False, True, False, True, False, True, False, False, True, False]
    rows = [
        {"trial": i, "strategy": "CaR", "status": "ok", "success": ok, "time_s": 2.0, "reason": "",
         "released_attempt": k}
        for i, (k, ok) in enumerate(zip(released, inserted, strict=True))
    ] + [{"trial": i, "strategy": "spiral", "status": "ok", "success": i < 6, "time_s": 1.0, "reason": ""}
         for i in range(12)]  # fmt: skip
    campaign = {"name": "c", "seed": 1, "trials": 12, "scenario": {"name": "x"},
                "strategies": [{"label": "CaR"}, {"label": "spiral"}],
                "reference": {"source": "paper", "strategies": {"CaR": {"success_rate": 0.8}}}}  # fmt: skip
    arms = [{"label": "CaR", "strategy": "car", "criterion": CRITERION}, {"label": "spiral", "strategy": "spiral"}]
    view = RunView({"campaign": campaign, "arms": arms, "status": "complete"}, rows)
    summary = summarise(view).set_index("strategy")
    car, spiral = summary.loc["CaR"], summary.loc["spiral"]
    assert (car.criterion, car.headline_successes, car.successes) == ("released within three attempts", 9, 6)
    assert car.headline_rate == pytest.approx(0.75) and car.success_rate == pytest.approx(0.5)
    assert (car.headline_ci_low, car.headline_ci_high) == pytest.approx(wilson_interval(9, 12))
    assert (spiral.criterion, spiral.headline_successes, spiral.successes) == ("ground truth", 6, 6)
    text = render_report(summaries := summarise(view), view, [], [])
    assert "success (95 % CI), by the criterion named | paper success | inserted, ground truth (95 % CI)" in text
    assert "| CaR | 12 | 75.0 % [46.8 %, 91.1 %]: released within three attempts | 80.0 % | 50.0 % [" in text
    assert "| spiral | 12 | 50.0 % [25.4 %, 74.6 %]: ground truth | – | 50.0 % [" in text
    assert "paper's own criterion, paper 001, III-C" in text
    assert len(summaries) == 2


def test_a_small_sample_shows_no_interval() -> None:
    rows = [
        {"trial": i, "strategy": "s", "status": "ok", "success": True, "time_s": 1.0, "reason": ""} for i in range(5)
    ]
    campaign = {"name": "c", "seed": 1, "trials": 5, "scenario": {"name": "x"}, "strategies": [{"label": "s"}]}
    view = RunView({"campaign": campaign, "arms": [{"label": "s", "strategy": "spiral"}], "status": "complete"}, rows)
    text = render_report(summarise(view), view, [], [])
    assert "| s | 5 | 100.0 % (n = 5: too few for an interval) |" in text
