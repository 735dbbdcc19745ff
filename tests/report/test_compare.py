"""`pih compare` on synthetic runs: pairs on the same starts, flipped trials with their seeds."""

from __future__ import annotations

from pih.report.compare import compare_runs, comparison_frame, comparison_markdown
from tests.report.test_expectations import FAST, make_run


def test_flipped_trials_are_listed_with_seeds_and_replay_commands() -> None:
    before = make_run({"fast": FAST})
    after_outcomes = list(FAST)
    after_outcomes[2] = (False, 60.0)
    after_outcomes[18] = (True, 7.0)
    result = compare_runs(before, make_run({"fast": after_outcomes}))
    assert [(f.trial, f.seed, f.a, f.b) for f in result.flips] == [
        (2, 1002, "success", "failure: budget"),
        (18, 1018, "failure: budget", "success"),
    ]
    arm = result.arms[0]
    assert (arm.paired, arm.successes_a, arm.successes_b, arm.p_value) == (20, 18, 18, 1.0)
    text = comparison_markdown(result, run_a="A", run_b="B")
    assert "pih run trial B --trial 2 --strategy 'fast'" in text
    assert comparison_frame(result)["flipped_trials"].tolist() == ["2 18"]


def test_rows_drawn_from_other_starts_are_not_paired() -> None:
    before = make_run({"fast": FAST})
    after = make_run({"fast": FAST})
    for row in after.rows[:5]:
        row["initial_error"] = {"x_mm": 9.0}
    result = compare_runs(before, after)
    assert result.other_starts == 5 and result.arms[0].paired == 15
