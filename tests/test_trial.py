"""One trial's row: a strategy that raises gives `error`, over-penetration gives `invalid`; neither succeeds."""

from __future__ import annotations

import pytest

from pih.campaign import plan
from pih.spec import load_campaign
from pih.strategies import STRATEGIES, Outcome, Strategy
from pih.trial import run_trial
from tests.conftest import small_campaign


class Broken(Strategy):
    """Touches down, then fails with a bug."""

    name = "broken_for_test"

    def run(self, rig, rng) -> Outcome:
        rig.touch_down(5.0)
        raise ZeroDivisionError("strategy bug")


@pytest.fixture
def broken_registered():
    STRATEGIES.register(Broken)
    yield
    STRATEGIES.reload()


def test_exception_in_strategy_is_an_error_row(broken_registered, write_campaign) -> None:
    data = small_campaign(trials=1, reference=None, strategies=[{"name": "broken_for_test"}])
    row = run_trial(plan(load_campaign(write_campaign(data)))[0])
    assert row["status"] == "error" and not row["success"]
    assert row["reason"].startswith("ZeroDivisionError: strategy bug")
    assert row["time_s"] > 0 and row["finite"]


def test_penetration_over_the_limit_is_invalid_not_success(write_campaign) -> None:
    # 1e-5 of the 50 µm clearance is 0.5 nm: even the settled press on the plate exceeds it
    scenario = {"from": "round_60mm", "rig": {"max_penetration_fraction": 1e-5}}
    data = small_campaign(trials=1, scenario=scenario)
    row = run_trial(plan(load_campaign(write_campaign(data)))[0])
    assert row["status"] == "invalid" and not row["success"]
    assert "penetration" in row["reason"] and "exceeds" in row["reason"]


def test_budget_ends_a_trial_as_a_failure_with_reason(write_campaign) -> None:
    data = small_campaign(trials=1, limits={"time_budget_s": 0.2})
    row = run_trial(plan(load_campaign(write_campaign(data)))[0])
    assert row["status"] == "ok" and not row["success"]
    assert "time budget of 0.2 s used up" in row["reason"]
    assert row["time_s"] == pytest.approx(0.2, abs=0.002)


def test_safety_stop_ends_a_trial(write_campaign) -> None:
    data = small_campaign(trials=1, limits={"time_budget_s": 5.0, "max_force_n": 5.0})
    row = run_trial(plan(load_campaign(write_campaign(data)))[0])
    assert not row["success"] and row["reason"].startswith("safety stop")


def test_strategy_notes_survive_a_budget_stop(tiny_models, write_campaign) -> None:
    _, _, models = tiny_models
    strategy = {"from": "pv_ga_svm", "params": {"classifier": str(models["ga"].path)}}
    data = small_campaign(trials=1, reference=None, scenario="keyed_60mm", strategies=[strategy],
                          initial_error={"position": {"kind": "uniform_disc", "radius_mm": 0.6}},
                          limits={"time_budget_s": 0.8})  # fmt: skip
    row = run_trial(plan(load_campaign(write_campaign(data)))[0])
    assert "time budget" in row["reason"] and not row["success"]
    assert row["classifications"] >= 1 and len(row["predicted"]) == row["classifications"]
