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
