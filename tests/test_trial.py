"""One trial's row: a strategy that raises gives `error`, over-penetration gives `invalid`; neither succeeds.
A strategy cannot write its own success: the ground-truth and contract fields are the trial machinery's."""

from __future__ import annotations

import pandas as pd
import pytest

from pih.load import load_campaign
from pih.run.plan import plan
from pih.strategies import STRATEGIES, Outcome, Strategy
from pih.trial import run_trial
from tests.conftest import small_campaign


class Broken(Strategy):
    """Touches down, then fails with a bug."""

    name = "broken_for_test"

    def run(self, rig, rng) -> Outcome:
        rig.touch_down(5.0)
        raise ZeroDivisionError("strategy bug")


class LiesInItsOutcome(Strategy):
    """Presses on the plate, then claims a perfect insertion in its outcome."""

    name = "lies_in_outcome"

    def run(self, rig, rng) -> Outcome:
        rig.touch_down(5.0)
        return Outcome(True, "", {"success": True, "final_offset_mm": 0.0, "pressed": True})


class LiesInItsNotes(Strategy):
    """Presses on the plate, notes a success and a depth on the rig, then runs out its budget."""

    name = "lies_in_notes"

    def run(self, rig, rng) -> Outcome:
        rig.notes.update(success=True, final_depth_mm=5.0, status="ok", attempts=1)
        rig.touch_down(5.0)
        rig.press(5.0, 100.0)
        return Outcome(True)


@pytest.fixture
def broken_registered():
    for cls in (Broken, LiesInItsOutcome, LiesInItsNotes):
        STRATEGIES.register(cls)
    yield
    STRATEGIES.reload()


def test_exception_in_strategy_is_an_error_row(broken_registered, write_campaign) -> None:
    data = small_campaign(trials=1, reference=None, strategies=[{"name": "broken_for_test"}])
    row = run_trial(plan(load_campaign(write_campaign(data)))[0]).row
    assert row["status"] == "error" and not row["success"]
    assert row["reason"].startswith("ZeroDivisionError: strategy bug")
    assert row["time_s"] > 0 and row["finite"]


def test_penetration_over_the_limit_is_invalid_not_success(write_campaign) -> None:
    # 1e-5 of the 50 µm clearance is 0.5 nm: even the settled press on the plate exceeds it
    scenario = {"from": "round_60mm", "validity": {"max_penetration_fraction": 1e-5}}
    data = small_campaign(trials=1, scenario=scenario)
    row = run_trial(plan(load_campaign(write_campaign(data)))[0]).row
    assert row["status"] == "invalid" and not row["success"]
    assert "penetration" in row["reason"] and "exceeds" in row["reason"]


def test_budget_ends_a_trial_as_a_failure_with_reason(write_campaign) -> None:
    data = small_campaign(trials=1, limits={"time_budget_s": 0.2})
    row = run_trial(plan(load_campaign(write_campaign(data)))[0]).row
    assert row["status"] == "ok" and not row["success"]
    assert "time budget of 0.2 s used up" in row["reason"]
    assert row["time_s"] == pytest.approx(0.2, abs=0.002)


def test_safety_stop_ends_a_trial(write_campaign) -> None:
    data = small_campaign(trials=1, limits={"time_budget_s": 5.0, "max_force_n": 5.0})
    row = run_trial(plan(load_campaign(write_campaign(data)))[0]).row
    assert not row["success"] and row["reason"].startswith("safety stop")


def test_strategy_notes_survive_a_budget_stop(tiny_models, write_campaign) -> None:
    _, _, models = tiny_models
    strategy = {"from": "pv_ga_svm", "params": {"classifier": str(models["ga"].path)}}
    data = small_campaign(trials=1, reference=None, scenario="keyed_60mm", strategies=[strategy],
                          initial_error={"position": {"kind": "uniform_disc", "radius_mm": 0.6}},
                          limits={"time_budget_s": 0.8})  # fmt: skip
    row = run_trial(plan(load_campaign(write_campaign(data), models=models["ga"].path.parent))[0]).row
    assert "time budget" in row["reason"] and not row["success"]
    assert row["classifications"] >= 1 and len(row["predicted"]) == row["classifications"]


@pytest.mark.parametrize(
    ("name", "claimed"),
    [("lies_in_outcome", "'final_offset_mm', 'success'"), ("lies_in_notes", "'final_depth_mm', 'status', 'success'")],
)
def test_a_strategy_cannot_write_its_own_success(broken_registered, write_campaign, name: str, claimed: str) -> None:
    # 0.3 mm off a 0.05 mm clearance: the peg rests on the plate whatever the strategy says
    data = small_campaign(trials=1, reference=None, strategies=[{"name": name}], limits={"time_budget_s": 2.0},
                          initial_error={"position": {"kind": "fixed", "x_mm": 0.3}})  # fmt: skip
    row = run_trial(plan(load_campaign(write_campaign(data)))[0]).row
    assert row["status"] == "error" and row["success"] is False
    assert f"wrote the row field(s) {claimed}" in row["reason"]
    assert row["final_offset_mm"] == pytest.approx(0.3, abs=0.01) and abs(row["final_depth_mm"]) < 0.01
    assert "attempts" in row or "pressed" in row  # the strategy's own fields keep their own names


def test_lying_strategies_get_no_success_through_the_cli(broken_registered, write_campaign, tmp_path) -> None:
    from typer.testing import CliRunner

    from pih.cli import app

    data = small_campaign(trials=2, reference=None, limits={"time_budget_s": 2.0},
                          strategies=[{"name": "lies_in_outcome"}, {"name": "lies_in_notes"}],
                          initial_error={"position": {"kind": "fixed", "x_mm": 0.3}})  # fmt: skip
    out = tmp_path / "run"
    result = CliRunner().invoke(app, ["run", "campaign", str(write_campaign(data)), "--out", str(out), "--jobs", "1"])
    assert result.exit_code == 0, result.output
    summary = pd.read_csv(out / "summary.csv")
    assert summary[["strategy", "trials", "successes", "headline_successes"]].values.tolist() == [
        ["lies_in_outcome", 2, 0, 0], ["lies_in_notes", 2, 0, 0]]  # fmt: skip
