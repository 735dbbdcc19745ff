"""`pih compare` on synthetic runs: pairs on the same starts, flipped trials with their seeds."""

from __future__ import annotations

import pytest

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


@pytest.mark.slow
def test_runs_of_campaigns_that_differ_say_which_keys_first_and_unfinished_runs_are_named(
    write_campaign, tmp_path
) -> None:
    import yaml
    from typer.testing import CliRunner

    from pih.cli import app
    from tests.conftest import small_campaign

    runner = CliRunner()
    one = write_campaign(yaml.safe_dump(small_campaign(trials=1)), "one.yaml")
    other = write_campaign(yaml.safe_dump(small_campaign(trials=1, limits={"time_budget_s": 9.0})), "two.yaml")
    for path, out in ((one, "a"), (other, "b")):
        assert runner.invoke(app, ["run", "campaign", str(path), "--out", str(tmp_path / out)]).exit_code == 0
    result = runner.invoke(app, ["compare", str(tmp_path / "a"), str(tmp_path / "b")])
    assert result.exit_code == 0, result.output
    assert "note: the two runs' campaigns differ besides the seed: limits.time_budget_s: 10.0 → 9.0" in result.stderr
    assert "The two runs' campaigns differ in 1 key(s) besides the seed:\n\n- limits.time_budget_s: 10.0 → 9.0" in (
        result.stdout
    )
    manifest = tmp_path / "b" / "manifest.json"
    manifest.write_text(manifest.read_text().replace('"status": "complete"', '"status": "running"'))
    result = runner.invoke(app, ["compare", str(tmp_path / "a"), str(tmp_path / "a"), "--csv"])
    assert "note:" not in result.stderr and "warning" not in result.stderr  # the same run: nothing to say
    result = runner.invoke(app, ["compare", str(tmp_path / "a"), str(tmp_path / "b"), "--csv"])
    assert f"warning: {tmp_path / 'b'} is not finished (status running)" in result.stderr
