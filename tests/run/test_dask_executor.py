"""Dask executor: rows as a serial run's (a LocalCluster of its own, or a cluster's --address), a killed worker
loses and duplicates no row, Ctrl-C and a vanished scheduler leave a run that resumes (on either executor), an
unreachable scheduler writes nothing, and model files are checked on the workers.

One LocalCluster (two worker processes) serves the tests that pass `--address`, so only the CLI test pays for a
cluster of its own."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from pih.bench import scheduler_address
from pih.cli import app
from pih.config import StrategySpec
from pih.errors import ExecutorFailed, InputError
from pih.load import load_campaign
from pih.run import dask_executor
from pih.run.dask_executor import DaskExecutor, run_task
from pih.run.runner import CampaignInterrupted, run_campaign
from pih.store import RunDirectory
from pih.trial import TrialResult, TrialTask
from tests.conftest import contract_row, serial_rows_of, small_campaign_file
from tests.run.test_runner import comparable

distributed = pytest.importorskip("distributed")

TRIALS = 6


@pytest.fixture(scope="module")
def campaign(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return small_campaign_file(tmp_path_factory, TRIALS)


@pytest.fixture(scope="module")
def serial_rows(campaign: Path, tmp_path_factory: pytest.TempPathFactory) -> list[dict]:
    return comparable(serial_rows_of(campaign, tmp_path_factory))


@pytest.fixture(scope="module")
def cluster():
    """Two worker processes, one thread each, as `DaskExecutor` starts them; and a client of the test's own."""
    cluster = dask_executor.local_cluster(2)
    client = distributed.Client(cluster, set_as_default=False)
    yield cluster, client
    client.close()
    cluster.close()


def on_cluster(cluster) -> dict:
    return {"executor": "dask", "executor_options": {"address": cluster[0].scheduler_address}}


def scheduler_tasks(client) -> int:
    return client.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.tasks))


@pytest.mark.slow
def test_cli_on_a_local_cluster_gives_the_serial_rows(campaign: Path, serial_rows, tmp_path: Path) -> None:
    out = tmp_path / "run"
    args = ["run", "campaign", str(campaign), "--out", str(out), "--executor", "dask", "--jobs", "2"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    assert result.stdout.strip().splitlines()[-1] == str(out)
    rows = RunDirectory(out).read_rows()[0]
    assert len(rows) == TRIALS and comparable(rows) == serial_rows  # field for field, wall_s aside


def test_an_unreachable_scheduler_exits_2_and_writes_nothing(
    campaign: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(dask_executor, "CONNECT_TIMEOUT_S", 0.5)
    out = tmp_path / "run"
    args = ["run", "campaign", str(campaign), "--out", str(out), "--executor", "dask", "--address", "tcp://127.0.0.1:1"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 2, result.output
    assert "--address tcp://127.0.0.1:1: no Dask scheduler answered within 0.5 s" in result.stderr
    assert not out.exists()


def test_address_needs_an_executor_that_takes_it(campaign: Path, tmp_path: Path) -> None:
    out = tmp_path / "run"
    base = ["run", "campaign", str(campaign), "--out", str(out), "--address", "tcp://127.0.0.1:1"]
    result = CliRunner().invoke(app, base)
    assert result.exit_code == 2 and "it needs --executor dask" in result.stderr
    result = CliRunner().invoke(app, [*base, "--executor", "process"])
    assert result.exit_code == 2 and "--address: executor 'process' takes no such option" in result.stderr
    assert not out.exists()


def test_model_files_are_hashed_with_their_card_and_checked_on_the_worker(tmp_path: Path) -> None:
    model, card = tmp_path / "m.skops", tmp_path / "m.json"
    model.write_bytes(b"model")
    card.write_text("{}")
    strategy = StrategySpec(name="position_vector", params={"classifier": str(model)})
    task = TrialTask(0, 0, strategy, {}, None, None)  # type: ignore[arg-type]  # only the strategy is read
    executor = DaskExecutor.__new__(DaskExecutor)  # no cluster: files_of reads the task alone
    executor._hashes = {}
    files = executor.files_of(task)
    assert [path for path, _ in files] == [str(model), str(card)]
    row = contract_row(0, "a")
    assert run_task(lambda task: TrialResult(row), task, files) == ("ok", json.dumps(row), ())
    model.write_bytes(b"other model")
    dask_executor._CHECKED.clear()
    kind, why = run_task(len, [1, 2], files)  # on the worker: plain data, never an exception
    assert kind == "files" and re.search(rf"{model} differs \(SHA-256 [0-9a-f]{{12}}, the campaign's", why)
    model.unlink()
    kind, why = run_task(len, [1, 2], files)
    assert kind == "files" and f"{model} not found" in why


@pytest.mark.slow  # the shared LocalCluster (2 s) and a run on it
def test_rows_through_an_address_equal_serial_and_workers_are_checked(
    cluster, campaign: Path, serial_rows, tmp_path: Path
) -> None:
    run = RunDirectory(tmp_path / "run")
    summary = run_campaign(load_campaign(campaign), run, jobs=2, **on_cluster(cluster))
    assert comparable(summary.rows) == serial_rows and comparable(run.read_rows()[0]) == serial_rows
    executor = DaskExecutor(2, address=cluster[0].scheduler_address)
    try:
        executor.files_of = lambda task: ((str(tmp_path / "absent.skops"), "0" * 64),)  # type: ignore[method-assign]
        with pytest.raises(InputError, match=r"2 problem\(s\).*absent.skops not found"):
            executor.prepare([object()])
    finally:
        executor.close()


@pytest.mark.slow
def test_a_killed_worker_loses_and_duplicates_no_row(cluster, campaign: Path, serial_rows, tmp_path: Path) -> None:
    """SIGKILL a worker process that holds a trial, at the first row: that trial runs again elsewhere."""
    _, client = cluster
    pids = client.run(os.getpid)
    killed: list[tuple] = []

    def kill_a_busy_worker(row: dict) -> None:
        if not killed:
            busy = [(worker, keys) for worker, keys in client.processing().items() if keys]
            assert busy, "a worker should hold a trial when the first row arrives"
            os.kill(pids[busy[0][0]], signal.SIGKILL)
            killed.append(busy[0])

    run = RunDirectory(tmp_path / "run")
    run_campaign(load_campaign(campaign), run, jobs=2, on_row=kill_a_busy_worker, **on_cluster(cluster))
    assert killed
    rows = run.read_rows()[0]
    assert len(rows) == TRIALS and comparable(rows) == serial_rows  # none lost, none twice
    client.wait_for_workers(2, timeout=30)  # its nanny restarts it, for the next test
    assert pids[killed[0][0]] not in client.run(os.getpid).values(), "the worker that held the trial was killed"


@pytest.mark.slow
def test_ctrl_c_cancels_and_the_run_resumes_on_either_executor(
    cluster, campaign: Path, serial_rows, tmp_path: Path
) -> None:
    spec = load_campaign(campaign)

    def stop_after_first(row: dict) -> None:
        raise KeyboardInterrupt

    dask_run = RunDirectory(tmp_path / "dask")
    with pytest.raises(CampaignInterrupted):
        run_campaign(spec, dask_run, jobs=2, on_row=stop_after_first, **on_cluster(cluster))
    assert dask_run.read_manifest()["status"] == "interrupted" and len(dask_run.read_rows()[0]) == 1
    deadline = time.monotonic() + 10
    while scheduler_tasks(cluster[1]) and time.monotonic() < deadline:  # the outstanding futures were cancelled
        time.sleep(0.05)
    assert scheduler_tasks(cluster[1]) == 0
    summary = run_campaign(spec, dask_run, jobs=2, resume=True, **on_cluster(cluster))
    assert summary.skipped == 1 and summary.ran == TRIALS - 1
    assert comparable(dask_run.read_rows()[0]) == serial_rows and dask_run.read_manifest()["status"] == "complete"

    serial_run = RunDirectory(tmp_path / "serial")
    with pytest.raises(CampaignInterrupted):
        run_campaign(spec, serial_run, jobs=1, on_row=stop_after_first)
    run_campaign(spec, serial_run, jobs=2, resume=True, **on_cluster(cluster))
    assert comparable(serial_run.read_rows()[0]) == serial_rows


@pytest.mark.slow  # a scheduler and a worker of their own, as subprocesses: ~4 s
def test_a_vanished_scheduler_is_a_clear_error_and_the_run_resumes(
    cluster, campaign: Path, serial_rows, tmp_path: Path
) -> None:
    dask = str(Path(sys.executable).parent / "dask")
    address_file = tmp_path / "scheduler.json"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    scheduler = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                  "--scheduler-file", str(address_file)], **quiet)  # fmt: skip
    worker = None
    try:
        address = scheduler_address(address_file)
        worker = subprocess.Popen([dask, "worker", address, "--nthreads", "1", "--no-dashboard"], **quiet)

        def kill_scheduler(row: dict) -> None:
            scheduler.kill()
            scheduler.wait()

        run = RunDirectory(tmp_path / "run")
        spec = load_campaign(campaign)
        lost = rf"lost the Dask scheduler at {address} .* left for --resume; 1 trials recorded this time"
        with pytest.raises(ExecutorFailed, match=lost):
            run_campaign(spec, run, jobs=1, on_row=kill_scheduler, executor="dask",
                         executor_options={"address": address})  # fmt: skip
        assert run.read_manifest()["status"] == "interrupted" and len(run.read_rows()[0]) == 1
    finally:
        for process in (scheduler, worker):
            if process is not None and process.poll() is None:
                process.kill()
                process.wait()
    run_campaign(spec, run, jobs=2, resume=True, **on_cluster(cluster))
    assert comparable(run.read_rows()[0]) == serial_rows
