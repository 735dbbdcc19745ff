"""Runner: identical rows serial, parallel, interrupted and resumed, killed and resumed."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pih.errors import InputError
from pih.load import load_campaign
from pih.rows import differing_fields
from pih.run.runner import CampaignInterrupted, run_campaign
from pih.store import RunDirectory
from tests.conftest import interruptible, small_campaign


def comparable(rows: list[dict]) -> list[dict]:
    return sorted(
        ({k: v for k, v in r.items() if k != "wall_s"} for r in rows),
        key=lambda r: (r["trial"], r["strategy"]),
    )


@pytest.fixture(scope="module")
def serial_rows(tmp_path_factory) -> list[dict]:
    os.environ.setdefault("PIH_CONFIGS", str(Path(__file__).resolve().parents[2] / "configs"))
    folder = tmp_path_factory.mktemp("serial")
    path = folder / "c.yaml"
    path.write_text(json.dumps(small_campaign()))
    run = RunDirectory(folder / "run")
    return comparable(run_campaign(load_campaign(path), run, jobs=1).rows)


def test_serial_rows_are_real_and_complete(serial_rows) -> None:
    assert [r["trial"] for r in serial_rows] == [0, 1, 2, 3]
    for row in serial_rows:
        assert row["status"] == "ok" and row["finite"] and row["max_penetration_mm"] < 0.01
        assert row["success"] and 0 < row["time_s"] < 10
        assert {
            "trial",
            "strategy",
            "seed",
            "status",
            "success",
            "time_s",
            "reason",
            "initial_error",
        } <= row.keys()


def test_parallel_rows_equal_serial(serial_rows, write_campaign, tmp_path: Path) -> None:
    run = RunDirectory(tmp_path / "run")
    rows = run_campaign(load_campaign(write_campaign(small_campaign())), run, jobs=2).rows
    assert comparable(rows) == serial_rows
    assert comparable(run.read_rows()[0]) == serial_rows


def test_interrupt_then_resume_equals_serial(serial_rows, write_campaign, tmp_path: Path) -> None:
    spec = load_campaign(write_campaign(small_campaign()))
    run = RunDirectory(tmp_path / "run")

    def stop_after_first(row: dict) -> None:
        raise KeyboardInterrupt

    with pytest.raises(CampaignInterrupted):
        run_campaign(spec, run, jobs=1, on_row=stop_after_first)
    assert run.read_manifest()["status"] == "interrupted"
    assert len(run.read_rows()[0]) == 1
    summary = run_campaign(spec, run, jobs=2, resume=True)
    assert summary.skipped == 1 and summary.ran == 3
    assert comparable(run.read_rows()[0]) == serial_rows
    assert run.read_manifest()["status"] == "complete"


def test_resume_refuses_a_changed_campaign(write_campaign, tmp_path: Path) -> None:
    run = RunDirectory(tmp_path / "run")
    run_campaign(load_campaign(write_campaign(small_campaign(trials=1))), run, jobs=1)
    changed = load_campaign(write_campaign(small_campaign(trials=1, seed=12)))
    with pytest.raises(InputError, match=r"campaign changed since this run started \(seed: 11 → 12; hash"):
        run_campaign(changed, run, jobs=1, resume=True)
    with pytest.raises(InputError, match="already holds files"):
        run_campaign(changed, run, jobs=1)


def test_resume_drops_a_cut_short_line_and_says_which_trial(serial_rows, write_campaign, tmp_path: Path) -> None:
    spec = load_campaign(write_campaign(small_campaign()))
    run = RunDirectory(tmp_path / "run")

    def stop_after_two(row: dict) -> None:
        if len(run.read_rows()[0]) == 2:
            raise KeyboardInterrupt

    with pytest.raises(CampaignInterrupted):
        run_campaign(spec, run, jobs=1, on_row=stop_after_two)
    with run.trials_path.open("a") as handle:
        handle.write('{"trial": 2, "strategy": "Archimedes spiral", "fin')  # killed while writing trial 2's row
    notices: list[str] = []
    run_campaign(spec, run, jobs=1, resume=True, on_notice=notices.append)
    assert len(notices) == 1 and "line 3, trial 2 of 'Archimedes spiral'" in notices[0] and "runs again" in notices[0]
    assert comparable(run.read_rows()[0]) == serial_rows


@pytest.mark.slow  # a real subprocess, killed or interrupted: ~6 s each
def test_killed_subprocess_run_resumes_to_the_same_rows(serial_rows, write_campaign, tmp_path: Path) -> None:
    """A real `pih` process, SIGKILLed after its first row, then resumed: rows as a serial run."""
    campaign = write_campaign(small_campaign())
    out = tmp_path / "run"
    command = [
        sys.executable,
        "-m",
        "pih",
        "run",
        "campaign",
        str(campaign),
        "--out",
        str(out),
        "--jobs",
        "1",
    ]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    trials = out / "trials.jsonl"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (trials.exists() and trials.read_text().count("\n") >= 1):
        time.sleep(0.02)
    process.send_signal(signal.SIGKILL)
    process.wait()
    done_before = trials.read_text().count("\n")
    assert 1 <= done_before < 4, "the kill should land mid-campaign"
    result = subprocess.run([*command, "--resume"], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().splitlines()[-1] == str(out)
    rows = RunDirectory(out).read_rows()[0]
    assert comparable(rows) == serial_rows


def test_row_comparison_ignores_wall_time_only() -> None:
    assert differing_fields({"a": 1, "wall_s": 1}, {"a": 1, "wall_s": 2}) == []
    assert differing_fields({"a": 1.0}, {"a": 1.0000001}) == ["a"]


@pytest.mark.slow  # a real subprocess, killed or interrupted: ~6 s each
def test_ctrl_c_on_a_parallel_run_says_how_to_resume(serial_rows, write_campaign, tmp_path: Path) -> None:
    """SIGINT to a real `pih --jobs 2` process: exit 130, the resume command, and a run that resumes."""
    campaign = write_campaign(small_campaign())
    out = tmp_path / "run"
    command = [sys.executable, "-m", "pih", "run", "campaign", str(campaign), "--out", str(out), "--jobs", "2"]
    process = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=interruptible
    )
    trials = out / "trials.jsonl"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (trials.exists() and trials.read_text().count("\n") >= 1):
        time.sleep(0.02)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=60)
    if process.returncode == 0:
        pytest.skip("the run finished before the interrupt landed")
    assert process.returncode in (130, -signal.SIGINT), stderr  # see tests/cli: both read as 130 in a shell
    assert f"--out {out} --resume" in stderr
    assert json.loads((out / "manifest.json").read_text())["status"] == "interrupted"
    subprocess.run([*command, "--resume"], check=True, capture_output=True, timeout=120)
    assert comparable(RunDirectory(out).read_rows()[0]) == serial_rows


def test_resume_of_a_missing_run_is_refused_and_writes_nothing(write_campaign, tmp_path: Path) -> None:
    run = RunDirectory(tmp_path / "never")
    with pytest.raises(InputError, match="no run to resume"):
        run_campaign(load_campaign(write_campaign(small_campaign(trials=1))), run, jobs=1, resume=True)
    assert not run.path.exists()
