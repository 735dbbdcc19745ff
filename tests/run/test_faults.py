"""Faults around a run (pih/run/runner.py, pih/store.py): two writers on one directory, duplicated or mistyped rows,
a disk that fills up before or during a run, paths that cannot hold a run, a plan too big to hold in memory,
workers whose parent is killed. Each ends with a one-line message and the right exit code, and nothing is lost,
half-written or left to block a rerun."""

from __future__ import annotations

import errno
import importlib.util
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from pih.cli import app
from pih.load import load_campaign
from pih.rows import differing_fields
from pih.run.runner import run_campaign
from pih.store import RunDirectory
from tests.conftest import REPO, small_campaign


def run_cli(*args: str):
    return CliRunner().invoke(app, [str(a) for a in args])


def comparable(rows: list[dict]) -> dict:
    return {(r["trial"], r["strategy"]): {k: v for k, v in r.items() if k != "wall_s"} for r in rows}


@pytest.fixture(scope="module")
def a_finished_run(tmp_path_factory) -> tuple[Path, Path]:
    """One finished two-trial run, made once for the module."""
    folder = tmp_path_factory.mktemp("finished")
    path = folder / "campaign.yaml"
    path.write_text(yaml.safe_dump(small_campaign(trials=2)))
    os.environ.setdefault("PIH_CONFIGS", str(REPO / "configs"))
    result = run_cli("run", "campaign", path, "--out", folder / "run", "--jobs", "1")
    assert result.exit_code == 0, result.output
    return path, folder / "run"


@pytest.fixture
def finished_run(a_finished_run, tmp_path: Path) -> tuple[Path, Path]:
    """A copy of that run for a test to damage: its campaign file and its run directory."""
    path, run = a_finished_run
    campaign, out = tmp_path / "campaign.yaml", tmp_path / "run"
    shutil.copy(path, campaign)
    shutil.copytree(run, out)
    manifest = json.loads((out / "manifest.json").read_text())
    (out / "manifest.json").write_text(json.dumps({**manifest, "campaign_file": str(campaign)}))
    return campaign, out


# ---------------------------------------------------------------------- rows that are not a run's rows


def test_a_duplicated_row_is_a_corrupt_run_in_every_command_that_reads_rows(finished_run) -> None:
    path, out = finished_run
    trials = out / "trials.jsonl"
    lines = trials.read_text().splitlines()
    trials.write_text("\n".join([*lines, lines[0]]) + "\n")
    expected = f"{trials}:3: a second row for trial 0 of 'Archimedes spiral', which line 1 already holds"
    for command in (["report", out], ["compare", out, out], ["run", "trial", out, "--trial", "0", "--strategy",
                    "Archimedes spiral"], ["run", "campaign", path, "--out", out, "--resume"]):  # fmt: skip
        result = run_cli(*command)
        assert result.exit_code == 2, (command, result.output)
        assert expected in result.stderr, (command, result.stderr)
    assert trials.read_text().count("\n") == 3  # nothing repaired or dropped behind the user's back


@pytest.mark.parametrize(
    ("edit", "problem"),
    [
        ({"success": "yes"}, "field 'success' is \"yes\", not true or false"),
        ({"time_s": "fast"}, "field 'time_s' is \"fast\", not a finite number"),
        ({"status": "great"}, "field 'status' is \"great\", not one of ok, error, invalid"),
        ({"trial": -1}, "field 'trial' is -1, not a non-negative integer"),
        ({"status": "invalid", "success": True}, "success is true on a row of status 'invalid' (only an ok row"),
    ],
)
def test_a_row_of_the_wrong_type_is_refused_naming_its_line_and_field(finished_run, edit, problem) -> None:
    _, out = finished_run
    trials = out / "trials.jsonl"
    rows = [json.loads(line) for line in trials.read_text().splitlines()]
    rows[1].update(edit)
    trials.write_text("".join(json.dumps(r) + "\n" for r in rows))
    result = run_cli("report", out)
    assert result.exit_code == 2 and f"trials.jsonl:2: corrupt trial row ({problem}" in result.stderr, result.stderr


def test_a_missing_contract_field_and_a_nan_token_are_corrupt_rows(finished_run) -> None:
    _, out = finished_run
    trials = out / "trials.jsonl"
    rows = [json.loads(line) for line in trials.read_text().splitlines()]
    del rows[0]["success"]
    trials.write_text(json.dumps(rows[0]) + "\n" + json.dumps(rows[1]).replace('"time_s": ', '"time_s": NaN, "x": ')
                      + "\n")  # fmt: skip
    result = run_cli("report", out)
    assert result.exit_code == 2 and "trials.jsonl:1: corrupt trial row (no 'success' field)" in result.stderr
    rows[0]["success"] = True
    trials.write_text(json.dumps(rows[0]) + "\n" + json.dumps(rows[1]).replace('"time_s": ', '"time_s": NaN, "x": ')
                      + "\n")  # fmt: skip
    result = run_cli("report", out)
    assert result.exit_code == 2 and "trials.jsonl:2: corrupt trial row (NaN is not strict JSON)" in result.stderr


def test_rows_are_written_as_strict_json(finished_run) -> None:
    _, out = finished_run

    def refuse(token: str) -> None:
        pytest.fail(f"{token} in trials.jsonl")

    for line in (out / "trials.jsonl").read_text().splitlines():
        json.loads(line, parse_constant=refuse)


def test_a_manifest_without_its_fields_is_a_corrupt_manifest(finished_run) -> None:
    _, out = finished_run
    manifest = json.loads((out / "manifest.json").read_text())
    for broken in ({**manifest, "campaign": "x"}, {**manifest, "arms": "x"}, {**manifest, "arms": [{}]}):
        (out / "manifest.json").write_text(json.dumps(broken))
        result = run_cli("report", out)
        assert result.exit_code == 2 and "manifest.json: corrupt manifest" in result.stderr, result.output


# ---------------------------------------------------------------------- two writers


def test_a_second_writer_is_refused_while_the_first_holds_the_directory(write_campaign, tmp_path: Path) -> None:
    out = tmp_path / "run"
    path = write_campaign(small_campaign(trials=1))
    with RunDirectory(out).lock():
        result = run_cli("run", "campaign", path, "--out", out)
    assert result.exit_code == 2 and "another pih run is writing this directory" in result.stderr
    assert sorted(p.name for p in out.iterdir()) == [".lock"]
    result = run_cli("run", "campaign", path, "--out", out)  # the lock file alone does not block a rerun
    assert result.exit_code == 0, result.output


@pytest.mark.slow
def test_two_runs_started_together_on_one_out_write_one_run(write_campaign, tmp_path: Path) -> None:
    """As the issue found it: one of the two on the Dask executor (whose cluster takes a while to start), where
    the dask extra is installed."""
    second = ["--executor", "dask", "--jobs", "1"] if importlib.util.find_spec("distributed") else []
    out = tmp_path / "run"
    path = write_campaign(small_campaign(trials=2))
    command = [sys.executable, "-m", "pih", "run", "campaign", str(path), "--out", str(out), "--jobs", "1"]
    procs = [subprocess.Popen(c, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=os.environ.copy())
             for c in (command, command + second)]  # fmt: skip
    results = [(p.wait(timeout=300), p.stderr.read()) for p in procs]
    codes = sorted(code for code, _ in results)
    assert codes == [0, 2], results
    refused = next(err for code, err in results if code == 2)
    assert "another pih run is writing" in refused or "already holds files" in refused, refused
    rows = [json.loads(line) for line in (out / "trials.jsonl").read_text().splitlines()]
    assert len(rows) == 2 and json.loads((out / "manifest.json").read_text())["status"] == "complete"


# ---------------------------------------------------------------------- a full disk, an unusable path


def enospc(*args, **kwargs):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


@pytest.mark.slow
def test_a_disk_that_fills_mid_run_stops_it_resumably(write_campaign, tmp_path: Path, monkeypatch) -> None:
    path = write_campaign(small_campaign(trials=3))
    clean = tmp_path / "clean"
    assert run_cli("run", "campaign", path, "--out", clean, "--jobs", "1").exit_code == 0
    out = tmp_path / "run"
    real_append = RunDirectory.append
    calls = {"n": 0}

    def append_then_fill(self, row):
        calls["n"] += 1
        if calls["n"] == 2:
            with self.trials_path.open("a") as handle:  # the disk takes half a line, then is full
                handle.write(json.dumps(row)[:40])
            enospc()
        real_append(self, row)

    monkeypatch.setattr(RunDirectory, "append", append_then_fill)
    real_manifest = RunDirectory.write_manifest

    def full_for_the_last_manifest(self, manifest):  # too full for the atomic write's temporary
        if manifest.get("status") == "interrupted":
            enospc()
        real_manifest(self, manifest)

    monkeypatch.setattr(RunDirectory, "write_manifest", full_for_the_last_manifest)
    result = run_cli("run", "campaign", path, "--out", out, "--jobs", "1")
    assert result.exit_code == 1, result.output
    lines = result.stderr.splitlines()
    message = lines[next(i for i, line in enumerate(lines) if line.startswith("error: "))]
    assert "could not record trial 1 of 'Archimedes spiral': No space left on device (ENOSPC)" in message
    assert "1 trials recorded this time, 2 left" in message
    assert lines[-1] == "  " + f"pih run campaign {path} --out {out} --resume"
    assert "Traceback" not in result.output
    assert json.loads((out / "manifest.json").read_text())["status"] == "interrupted"  # written in place
    monkeypatch.undo()
    result = run_cli("run", "campaign", path, "--out", out, "--resume", "--jobs", "1")
    assert result.exit_code == 0, result.output
    rows = [json.loads(line) for line in (out / "trials.jsonl").read_text().splitlines()]
    clean_rows = [json.loads(line) for line in (clean / "trials.jsonl").read_text().splitlines()]
    a, b = comparable(rows), comparable(clean_rows)
    assert a.keys() == b.keys() and all(not differing_fields(a[k], b[k]) for k in a)


@pytest.mark.parametrize("given", [False, True])
def test_a_disk_full_at_start_leaves_nothing_that_blocks_a_rerun(write_campaign, tmp_path, monkeypatch, given):
    path = write_campaign(small_campaign(trials=1))
    out = tmp_path / "run"
    if given:
        out.mkdir()  # an empty folder the user made
    real = RunDirectory.write_bytes

    def full_for_the_scene(self, name, data):
        if name == "scene.xml":
            (self.path / "scene.xml.tmp").write_bytes(data[:10])
            enospc()
        return real(self, name, data)

    monkeypatch.setattr(RunDirectory, "write_bytes", full_for_the_scene)
    result = run_cli("run", "campaign", path, "--out", out)
    assert result.exit_code == 1 and "could not start: No space left on device (ENOSPC)" in result.stderr
    assert "nothing was written" in result.stderr and "--resume" not in result.stderr
    assert (list(out.iterdir()) == []) if given else not out.exists()
    monkeypatch.undo()
    assert run_cli("run", "campaign", path, "--out", out).exit_code == 0


def test_a_run_the_disk_cannot_hold_is_refused_before_it_starts(write_campaign, tmp_path, monkeypatch) -> None:
    from pih.run import runner

    path = write_campaign(small_campaign(trials=4))
    monkeypatch.setattr(runner.shutil, "disk_usage", lambda p: shutil._ntuple_diskusage(10**9, 10**9 - 1000, 1000))
    out = tmp_path / "run"
    result = run_cli("run", "campaign", path, "--out", out)
    assert result.exit_code == 2 and "4 rows need about 0.0 MB" in result.stderr and "1000" not in result.stdout
    assert not out.exists()


@pytest.mark.parametrize("target", ["/dev/full", "file"])
def test_an_out_that_cannot_be_a_run_directory_is_exit_2(write_campaign, tmp_path: Path, target: str) -> None:
    path = write_campaign(small_campaign(trials=1))
    out = Path(target) if target.startswith("/") else tmp_path / target
    if not out.exists():
        out.write_text("a file")
    result = run_cli("run", "campaign", path, "--out", out)
    assert result.exit_code == 2 and f"--out {out}: not a directory" in result.stderr
    result = run_cli("run", "campaign", path, "--out", out / "below")
    assert result.exit_code == 2 and "is not a directory" in result.stderr


def test_leftover_temporaries_are_cleaned_when_a_run_resumes(finished_run) -> None:
    path, out = finished_run
    manifest = json.loads((out / "manifest.json").read_text())
    (out / "manifest.json").write_text(json.dumps({**manifest, "status": "running"}))
    (out / "manifest.json.tmp").write_text("{")
    (out / "traces").mkdir(exist_ok=True)
    (out / "traces" / "trial-0-x.csv.tmp").write_text("t_s")
    result = run_cli("run", "campaign", path, "--out", out, "--resume")
    assert result.exit_code == 0, result.output
    assert not list(out.rglob("*.tmp"))


# ---------------------------------------------------------------------- a plan too big to hold


@pytest.mark.slow
def test_a_million_trials_are_planned_lazily_and_drawn_as_workers_free_up(write_campaign, tmp_path, monkeypatch):
    from pih.run import runner
    from pih.run.executors import SerialExecutor
    from pih.run.plan import plan

    spec = load_campaign(write_campaign(small_campaign(trials=1_000_000)))
    tasks = plan(spec)
    assert len(tasks) == 1_000_000 and tasks[999_999].trial == 999_999
    drawn = []

    class Two(SerialExecutor):
        def map_unordered(self, fn, todo):
            assert not isinstance(todo, list | tuple)
            for task in todo:
                drawn.append(task.trial)
                if len(drawn) > 2:
                    raise KeyboardInterrupt
                yield fn(task)

    monkeypatch.setattr(runner, "make_executor", lambda jobs, name=None, **options: Two(jobs))
    with pytest.raises(runner.CampaignInterrupted, match="2 trials recorded this time, 999998 left"):
        run_campaign(spec, RunDirectory(tmp_path / "run"), jobs=1)
    assert drawn == [0, 1, 2]


# ---------------------------------------------------------------------- workers outlive no parent


def _children_of(pid: int) -> set[int]:
    """Every process below `pid` (from /proc), at this moment."""
    parents = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                parents[int(entry.name)] = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
    found, frontier = set(), {pid}
    while frontier:
        frontier = {p for p, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc").is_dir(), reason="reads the process tree from /proc")
def test_workers_end_when_their_parent_is_killed(write_campaign, tmp_path: Path) -> None:
    path = write_campaign(yaml.safe_dump(small_campaign(trials=40)))
    proc = subprocess.Popen([sys.executable, "-m", "pih", "run", "campaign", str(path), "--out",
                             str(tmp_path / "run"), "--jobs", "2"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)  # fmt: skip
    deadline = time.monotonic() + 120
    while not (tmp_path / "run" / "trials.jsonl").exists() and time.monotonic() < deadline:
        time.sleep(0.2)
    below = _children_of(proc.pid)
    assert len(below) >= 3  # the fork server, its two workers (and the resource tracker)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    deadline = time.monotonic() + 15
    while time.monotonic() < deadline and any(Path(f"/proc/{p}").exists() for p in below):
        time.sleep(0.2)
    alive = [p for p in below if Path(f"/proc/{p}").exists()
             and "zombie" not in Path(f"/proc/{p}/status").read_text().lower()]  # fmt: skip
    assert alive == []
