"""pih.api: runs go through `pih run campaign`'s machinery, frames hold the rows, and docs/api.md runs as written."""

from __future__ import annotations

import json
import re
import subprocess
import sys

import pandas as pd
import pytest

from pih import api
from pih.errors import CheckFailed, InputError
from pih.report.summary import summarise
from pih.report.view import RunView
from tests.conftest import REPO, small_campaign

SPIRAL = "Archimedes spiral"
MANIFEST_FIELDS = ("campaign", "campaign_hash", "campaign_file", "campaign_file_trials", "selected", "seed", "arms",
                   "paths", "model_files", "status")  # fmt: skip


def docs_blocks() -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", (REPO / "docs" / "api.md").read_text(), re.S | re.M)


@pytest.fixture(scope="module")
def quick(tmp_path_factory: pytest.TempPathFactory) -> api.Run:
    """quickstart, two trials, through the API (no report: the tests that need one write it)."""
    return api.run("quickstart", trials=2, out=tmp_path_factory.mktemp("api") / "quick", report=False)


def without_wall(rows: list[dict]) -> list[dict]:
    kept = [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]
    return sorted(kept, key=lambda r: (r["trial"], r["strategy"]))


@pytest.mark.slow
def test_docs_examples_run_as_written(tmp_path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    blocks = docs_blocks()
    text = "\n".join(blocks)
    for campaign in ("quickstart", "car_vertical", "layered_p_phase"):  # one example per paper
        assert f'"{campaign}"' in text
    namespace: dict = {}
    for number, block in enumerate(blocks, start=1):
        exec(compile(block, f"docs/api.md, python block {number}", "exec"), namespace)
    assert isinstance(namespace["attempts"], pd.DataFrame) and len(namespace["attempts"]) >= 1
    assert namespace["power"]["bi / uni"].notna().all()
    assert (tmp_path / "results" / "api-examples" / "car_vertical" / "trials-attempts.csv").is_file()


@pytest.mark.slow
def test_run_writes_what_the_command_writes(quick: api.Run, tmp_path) -> None:
    from typer.testing import CliRunner

    from pih.cli import app

    out = tmp_path / "cli"
    command = ["run", "campaign", "quickstart", "--trials", "2", "--out", str(out), "--jobs", "1"]
    result = CliRunner().invoke(app, command)
    assert result.exit_code == 0, result.output
    command = api.load(out)
    assert without_wall(command.rows) == without_wall(quick.rows)
    assert {k: command.manifest.get(k) for k in MANIFEST_FIELDS} == {k: quick.manifest.get(k) for k in MANIFEST_FIELDS}
    assert quick.status == "complete" and quick.path.is_absolute() and quick.name == "quickstart"
    assert not (quick.path / "summary.csv").exists()  # report=False
    pd.testing.assert_frame_equal(quick.summary, pd.read_csv(out / "summary.csv"), check_dtype=False)


@pytest.mark.slow  # runs a campaign (seconds)
def test_trials_frame_is_the_rows(quick: api.Run) -> None:
    frame = quick.trials
    assert len(frame) == len(quick.rows) == 4
    assert list(frame[["trial", "strategy"]].itertuples(index=False, name=None)) == [
        (0, SPIRAL), (0, "spiral, 0.09 mm pitch"), (1, SPIRAL), (1, "spiral, 0.09 mm pitch")]  # fmt: skip
    by_key = {(r["trial"], r["strategy"]): r for r in quick.rows}
    for line in frame.to_dict("records"):
        recorded = by_key[(line["trial"], line["strategy"])]
        assert line["success"] == recorded["success"] and line["seed"] == recorded["seed"]
        assert line["initial_error.x_mm"] == recorded["initial_error"]["x_mm"]
    assert quick.nested_fields == []
    with pytest.raises(InputError, match="nested fields: none"):
        quick.nested("attempts")


@pytest.mark.slow  # runs a campaign (seconds)
def test_summary_is_summary_csv(quick: api.Run) -> None:
    expected = summarise(RunView(quick.manifest, quick.rows))
    pd.testing.assert_frame_equal(quick.summary, expected)
    assert quick.summary["trials"].tolist() == [2, 2]


@pytest.mark.slow
def test_report_and_load(quick: api.Run, tmp_path) -> None:
    import shutil

    copy = tmp_path / "copy"
    shutil.copytree(quick.path, copy)
    opened = api.load(copy)
    assert opened.rows == quick.rows and opened.manifest == quick.manifest and "4 rows" in repr(opened)
    report = opened.report()
    assert report == copy / "report.md" and report.is_file()
    assert len(pd.read_csv(copy / "trials.csv")) == 4
    pd.testing.assert_frame_equal(opened.summary, pd.read_csv(copy / "summary.csv"), check_dtype=False)


@pytest.mark.slow  # runs a campaign (seconds)
def test_replay_reproduces_and_catches_a_changed_row(quick: api.Run) -> None:
    recorded = next(r for r in quick.rows if r["trial"] == 1 and r["strategy"] == SPIRAL)
    row = quick.replay(1, SPIRAL)
    assert row["seed"] == recorded["seed"] and row["time_s"] == recorded["time_s"]
    altered = [dict(r, time_s=r["time_s"] + 1.0) if r is recorded else r for r in quick.rows]
    with pytest.raises(CheckFailed, match="time_s"):
        api.Run(quick.path, quick.manifest, altered).replay(1, SPIRAL)
    with pytest.raises(InputError, match=r"trial=2: the campaign has trials 0\.\.1"):
        quick.replay(2, SPIRAL)
    with pytest.raises(InputError, match="names 2 arms"):
        quick.replay(0, "spiral")  # the strategy name both arms share


def test_bad_input_is_the_commands_input_error_and_writes_nothing(tmp_path) -> None:
    out = tmp_path / "never"
    cases = [
        ({"campaign": "no_such_campaign"}, "no such file, and no campaign of that name"),
        ({"campaign": "quickstart", "trials": 0}, r"trials=0: expected an integer of at least 1"),
        ({"campaign": "quickstart", "resume": True, "out": None}, "resume=True needs out="),
        ({"campaign": "quickstart", "address": "tcp://x:1"}, "it needs executor='dask'"),
        ({"campaign": "quickstart", "strategy": "nope"}, "--strategy 'nope': not in campaign 'quickstart'"),
        ({"campaign": small_campaign(bad=1)}, "bad: unknown key 'bad'"),
        ({"campaign": 3}, "expected a file, a shipped campaign's name or a mapping"),
    ]
    for options, message in cases:
        with pytest.raises(InputError, match=message):
            api.run(**{"out": out, **options})
        assert not out.exists()
    with pytest.raises(InputError, match="not a run directory"):
        api.load(tmp_path)


@pytest.mark.slow  # runs a campaign (seconds)
def test_campaign_as_a_mapping_and_one_strategy(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    data = small_campaign(trials=1, strategies=["spiral_60mm", {"from": "spiral_60mm", "label": "fine",
                                                                 "params": {"pitch_mm": 0.05}}])  # fmt: skip
    run = api.run(data, out=tmp_path / "mapped", strategy="fine", report=False)
    assert [(r["trial"], r["strategy"]) for r in run.rows] == [(0, "fine")]
    assert run.manifest["selected"] == ["fine"] and run.manifest["campaign_file"] is None
    assert run.manifest["campaign"]["name"] == "small"
    assert capsys.readouterr().out == ""  # nothing printed


@pytest.mark.slow  # runs a campaign (seconds)
def test_interrupted_run_says_how_to_resume_and_resumes(tmp_path, monkeypatch: pytest.MonkeyPatch) -> None:
    import pih.run.runner as runner
    from pih.run.runner import CampaignInterrupted

    real = runner.run_trial
    calls = []

    def stop_on_second(task, **kwargs):
        calls.append(task.trial)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(task, **kwargs)

    out = tmp_path / "stopped"
    data = small_campaign(trials=2)
    monkeypatch.setattr(runner, "run_trial", stop_on_second)
    with pytest.raises(CampaignInterrupted, match=re.escape(f"out={str(out)!r}, resume=True")):
        api.run(data, out=out, report=False)
    assert api.load(out).status == "interrupted" and len(api.load(out).rows) == 1
    monkeypatch.setattr(runner, "run_trial", real)
    finished = api.run(data, out=out, resume=True)
    assert finished.status == "complete" and len(finished.rows) == 2
    assert len(pd.read_csv(out / "trials.csv")) == 2


def test_import_is_light() -> None:
    heavy = ("pandas", "mujoco", "typer", "pih.cli", "pih.sim")
    code = f"import json, sys, pih.api; print(json.dumps([m for m in {heavy!r} if m in sys.modules]))"
    found = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert json.loads(found.stdout) == []
