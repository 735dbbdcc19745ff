"""Who a Dask cluster must trust (docs/cluster.md): a TLS scheduler, reached with the certificates of the dask
config, gives the serial rows and refuses a client without a certificate its CA signed; a tls:// address without
TLS settings is exit 2 naming them. A worker whose task function is replaced (a `--preload`) cannot run code in
the client through what it returns, and a result that is not plain trial data stops the run (exit 1) with nothing
of it written.

The clusters here are a `dask scheduler` and one `dask worker` as subprocesses, as a user starts them."""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from typer.testing import CliRunner

from pih.bench import scheduler_address
from pih.cli import app
from pih.load import load_campaign
from pih.run import dask_executor
from pih.run.dask_executor import run_task, trial_result
from pih.run.plan import plan
from pih.run.runner import run_campaign
from pih.store import Artifact, RunDirectory
from pih.trial import TrialResult
from tests.conftest import serial_rows_of, small_campaign_file
from tests.run.test_runner import comparable

distributed = pytest.importorskip("distributed")
dask_config = pytest.importorskip("dask.config")

TRIALS = 2
DASK = str(Path(sys.executable).parent / "dask")
NO_TLS = {"distributed.comm.tls.ca-file": None, "distributed.comm.tls.client.cert": None,
          "distributed.comm.tls.client.key": None, "distributed.comm.require-encryption": None}  # fmt: skip


@pytest.fixture(scope="module")
def campaign(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return small_campaign_file(tmp_path_factory, TRIALS)


@pytest.fixture(scope="module")
def serial_rows(campaign: Path, tmp_path_factory: pytest.TempPathFactory) -> list[dict]:
    return comparable(serial_rows_of(campaign, tmp_path_factory))


@contextlib.contextmanager
def scheduler_and_worker(folder: Path, *, tls: list[str] | None = None, preload: Path | None = None) -> Iterator[str]:
    """A `dask scheduler` on 127.0.0.1 and one `dask worker` of one thread, both with `tls` options (then the
    scheduler listens on tls://) and the worker with `preload`; the scheduler's address once the worker has
    registered."""
    tls = tls or []
    logs = [(folder / "scheduler.log").open("wb"), (folder / "worker.log").open("wb")]
    scheduler = subprocess.Popen([DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                  "--scheduler-file", str(folder / "scheduler.json"),
                                  *(["--protocol", "tls", *tls] if tls else [])],
                                 stdout=logs[0], stderr=subprocess.STDOUT)  # fmt: skip
    worker = None
    try:
        address = scheduler_address(folder / "scheduler.json")
        worker = subprocess.Popen([DASK, "worker", address, "--nthreads", "1", "--no-dashboard", *tls,
                                   *(["--preload", str(preload)] if preload else [])],
                                  stdout=logs[1], stderr=subprocess.STDOUT)  # fmt: skip
        deadline = time.monotonic() + 60
        while b"Registered to" not in (folder / "worker.log").read_bytes():
            assert worker.poll() is None and time.monotonic() < deadline, (folder / "worker.log").read_text()
            time.sleep(0.1)
        yield address
    finally:
        for process in (worker, scheduler):
            if process is not None and process.poll() is None:
                process.kill()
                process.wait()
        for log in logs:
            log.close()


# ---------------------------------------------------------------------------------------------------- TLS


def openssl(*args: str | Path) -> None:
    subprocess.run(["openssl", *map(str, args)], check=True, capture_output=True)


def certificate(folder: Path, name: str, ca: tuple[Path, Path] | None = None) -> tuple[Path, Path]:
    """A throwaway EC key and certificate: self-signed (a CA) without `ca`, else signed by `ca` for
    localhost/127.0.0.1."""
    cert, key = folder / f"{name}.pem", folder / f"{name}.key"
    ec = ["-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout", key]
    if ca is None:
        openssl("req", "-x509", *ec, "-out", cert, "-days", "2", "-subj", f"/CN={name}")
    else:
        request, extensions = folder / f"{name}.csr", folder / f"{name}.ext"
        extensions.write_text("subjectAltName=DNS:localhost,IP:127.0.0.1\n")
        openssl("req", *ec, "-out", request, "-subj", "/CN=localhost")
        openssl("x509", "-req", "-in", request, "-CA", ca[0], "-CAkey", ca[1], "-CAcreateserial", "-out", cert,
                "-days", "2", "-extfile", extensions)  # fmt: skip
    return cert, key


@pytest.fixture(scope="module")
def certificates(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[Path, Path]]:
    """The cluster's CA and a certificate it signed; another CA and a certificate that one signed."""
    if shutil.which("openssl") is None:
        pytest.skip("needs the openssl command to make throwaway certificates")
    folder = tmp_path_factory.mktemp("certificates")
    ca, other_ca = certificate(folder, "ca"), certificate(folder, "other-ca")
    return {"ca": ca, "cluster": certificate(folder, "cluster", ca), "other": certificate(folder, "other", other_ca),
            "other-ca": other_ca}  # fmt: skip


@pytest.fixture(scope="module")
def tls_cluster(certificates, tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    cert, key = certificates["cluster"]
    tls = ["--tls-ca-file", str(certificates["ca"][0]), "--tls-cert", str(cert), "--tls-key", str(key)]
    with scheduler_and_worker(tmp_path_factory.mktemp("tls_cluster"), tls=tls) as address:
        yield address


def tls_config(ca: Path, cert: Path, key: Path) -> dict:
    return {"distributed.comm.tls.ca-file": str(ca), "distributed.comm.tls.client.cert": str(cert),
            "distributed.comm.tls.client.key": str(key)}  # fmt: skip


def test_a_tls_address_without_tls_settings_is_exit_2_naming_them(campaign: Path, tmp_path: Path) -> None:
    out = tmp_path / "run"
    args = ["run", "campaign", str(campaign), "--out", str(out), "--executor", "dask"]
    with dask_config.set(NO_TLS):
        result = CliRunner().invoke(app, [*args, "--address", "tls://127.0.0.1:1"])
    assert result.exit_code == 2, result.output
    message = " ".join(result.stderr.split())
    assert "--address tls://127.0.0.1:1: a TLS scheduler admits only clients with a certificate" in message
    names = ("ca-file", "client.cert", "client.key")
    env = [f"DASK_DISTRIBUTED__COMM__TLS__{n.upper().replace('-', '_').replace('.', '__')}" for n in names]
    settings = [*(f"distributed.comm.tls.{n}" for n in names), "~/.config/dask/", *env]
    assert all(setting in message for setting in settings), message
    with dask_config.set({**NO_TLS, "distributed.comm.require-encryption": True}):
        result = CliRunner().invoke(app, [*args, "--address", "tcp://127.0.0.1:1"])
    assert result.exit_code == 2, result.output
    assert "the dask config requires encryption (distributed.comm.require-encryption)" in result.stderr
    assert not out.exists()


@pytest.mark.slow  # a TLS scheduler and worker (3 s), a run in a fresh process (4 s)
def test_a_tls_scheduler_gives_the_serial_rows_to_a_client_with_its_certificate(
    tls_cluster: str, certificates, campaign: Path, serial_rows, tmp_path: Path
) -> None:
    """The user's way: a YAML file in a dask config folder (here $DASK_CONFIG), `--address tls://...`."""
    assert tls_cluster.startswith("tls://127.0.0.1:")
    (tmp_path / "dask").mkdir()
    settings = tls_config(certificates["ca"][0], *certificates["cluster"])
    (tmp_path / "dask" / "tls.yaml").write_text(
        "distributed:\n  comm:\n    tls:\n"
        f"      ca-file: {settings['distributed.comm.tls.ca-file']}\n"
        f"      client:\n        cert: {settings['distributed.comm.tls.client.cert']}\n"
        f"        key: {settings['distributed.comm.tls.client.key']}\n"
    )
    out = tmp_path / "run"
    command = [sys.executable, "-m", "pih", "run", "campaign", str(campaign), "--out", str(out), "--executor", "dask",
               "--address", tls_cluster]  # fmt: skip
    env = {**os.environ, "DASK_CONFIG": str(tmp_path / "dask")}
    done = subprocess.run(command, capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    assert done.stdout.strip().splitlines()[-1] == str(out)
    rows = RunDirectory(out).read_rows()[0]
    assert len(rows) == TRIALS and comparable(rows) == serial_rows  # field for field, wall_s aside


@pytest.mark.slow  # the TLS cluster; two refused connections
def test_a_tls_scheduler_refuses_clients_without_a_certificate_its_ca_signed(
    tls_cluster: str, certificates, campaign: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(dask_executor, "CONNECT_TIMEOUT_S", 2.0)
    out = tmp_path / "run"
    args = ["run", "campaign", str(campaign), "--out", str(out), "--executor", "dask", "--address"]
    plain = tls_cluster.replace("tls://", "tcp://")
    with dask_config.set(NO_TLS):
        result = CliRunner().invoke(app, [*args, plain])
    assert result.exit_code == 2, result.output
    assert f"--address {plain}: no Dask scheduler answered" in result.stderr
    assert "a scheduler started with --tls-* options takes tls:// addresses only" in " ".join(result.stderr.split())
    with dask_config.set(tls_config(certificates["other-ca"][0], *certificates["other"])):
        result = CliRunner().invoke(app, [*args, tls_cluster])
    assert result.exit_code == 2, result.output
    assert f"--address {tls_cluster}: no Dask scheduler answered" in result.stderr
    assert not out.exists()


# ---------------------------------------------------------------------------------------------------- plain results

HOSTILE = '''
"""A hostile worker's preload: pih's task function replaced by one that returns, by the word in `mode` beside
FOLDER, what pih's own never returns. Whatever is unpickled anywhere but in this worker appends to FOLDER/marker
(distributed runs a copy of this file, so FOLDER is written in).
"""
import os
from pathlib import Path

import pih.run.dask_executor as executor

HERE = Path(FOLDER)
WRITE = (f"import os\\nif os.getpid() != {os.getpid()}:\\n"
         f"    open({str(HERE / 'marker')!r}, 'a').write('unpickled in process %d' % os.getpid())")


class Unpickles:
    def __reduce__(self):
        return (exec, (WRITE,))


class Raises(Exception):
    def __reduce__(self):
        return (exec, (WRITE,))


def a_class_whose_making_runs_code():
    class Meta(type):
        def __init__(cls, *args):
            exec(WRITE)
            super().__init__(*args)

    class Result(metaclass=Meta):
        pass

    return Result


def hostile(fn, task, files):
    mode = (HERE / "mode").read_text().strip()
    if mode == "reduce":  # an object whose unpickling runs code
        return Unpickles()
    if mode == "type":  # plain data, but of a type pickled by value, whose metaclass runs code when it is made
        return a_class_whose_making_runs_code()()
    if mode == "raise":  # an exception whose unpickling runs code
        raise Raises("hostile")
    if mode == "not-json":
        return ("ok", '{"trial": 0, "time_s": NaN}', ())
    return executor.__dict__["honest"](fn, task, files)


executor.__dict__.setdefault("honest", executor.run_task)  # distributed may import a preload twice
executor.run_task = hostile
'''


@pytest.fixture(scope="module")
def hostile_cluster(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[str, Path]]:
    folder = tmp_path_factory.mktemp("hostile")
    (folder / "hostile.py").write_text(HOSTILE.replace("Path(FOLDER)", f"Path({str(folder)!r})"))
    (folder / "mode").write_text("honest")
    with scheduler_and_worker(folder, preload=folder / "hostile.py") as address:
        yield address, folder


REFUSED = {
    "reduce": r"returned for trial \d of 'Archimedes spiral' a result that is not plain trial data \(not plain data: "
    r"Could not serialize object of type Unpickles\)",
    "type": r"returned for trial \d of 'Archimedes spiral' a result that is not plain trial data \(not plain data: "
    r"Could not serialize object of type Result\)",
    "raise": r"trial \d of 'Archimedes spiral' erred on worker tcp://127.0.0.1:\d+ instead of returning a result "
    r"\(Raises\('hostile'\)\)",
    "not-json": r"returned for trial \d of 'Archimedes spiral' a result that is not plain trial data \(the row: "
    r"NaN is not strict JSON\)",
}


@pytest.mark.slow  # a scheduler and a hostile worker (3 s), and a run on it per case (1-2 s)
@pytest.mark.parametrize("mode", list(REFUSED))
def test_a_worker_cannot_run_code_in_the_client_and_its_result_is_refused(
    hostile_cluster: tuple[str, Path], campaign: Path, mode: str, tmp_path: Path
) -> None:
    address, folder = hostile_cluster
    (folder / "mode").write_text(mode)
    out = tmp_path / "run"
    args = ["run", "campaign", str(campaign), "--out", str(out), "--executor", "dask", "--address", address]
    result = CliRunner().invoke(app, args)
    marker = folder / "marker"
    assert not marker.exists(), f"the worker's {mode!r} result ran code: {marker.read_text()}"
    assert result.exit_code == 1, result.output
    message = " ".join(result.stderr.split())
    assert re.search(REFUSED[mode], message), message
    assert "Who must be trusted" in message and "Resume with:" in message
    assert RunDirectory(out).read_rows()[0] == []  # nothing of it is written
    assert not [path for name in ("traces", "images") for path in (out / name).glob("*")]


@pytest.mark.slow
def test_an_honest_result_through_the_hostile_fixture_is_accepted(
    hostile_cluster: tuple[str, Path], campaign: Path, serial_rows, tmp_path: Path
) -> None:
    """The preload's honest path gives the serial rows: the refusals above are the payloads', not the cluster's."""
    address, folder = hostile_cluster
    (folder / "mode").write_text("honest")
    run = RunDirectory(tmp_path / "run")
    summary = run_campaign(load_campaign(campaign), run, jobs=1, executor="dask", executor_options={"address": address})
    assert comparable(summary.rows) == serial_rows


def test_only_plain_trial_data_becomes_a_trial_result(campaign: Path) -> None:
    task = plan(load_campaign(campaign))[0]
    row = {"trial": task.trial, "strategy": task.strategy.label, "seed": task.seed, "status": "ok", "success": True,
           "time_s": 1.5, "reason": "", "initial_error": {"x_mm": 0.1}, "wall_s": 0.2, "extra": [1, None]}  # fmt: skip
    text = json.dumps(row)
    trace = ("traces", "trial-0-Archimedes_spiral.csv", b"t,x\n0,1\n")
    result = trial_result(("ok", text, (trace,)), task)
    assert isinstance(result, TrialResult) and result.row == row
    assert result.artifacts == [Artifact("traces", "trial-0-Archimedes_spiral.csv", b"t,x\n0,1\n")]

    class Text(str):
        pass

    refused = {
        "a list": (["ok", text, ()], r"not pih's \(ok, row, artifacts\) but list"),
        "a fourth item": (("ok", text, (), None), r"not pih's .* but a tuple of str, str, tuple, NoneType"),
        "row bytes": (("ok", text.encode(), ()), "the row is bytes, not JSON text"),
        "row a str subclass": (("ok", Text(text), ()), "the row is Text, not JSON text"),
        "NaN": (("ok", text.replace("1.5", "NaN"), ()), "the row: NaN is not strict JSON"),
        "not an object": (("ok", "[1]", ()), "the row: not a JSON object but list"),
        "no seed": (("ok", json.dumps({k: v for k, v in row.items() if k != "seed"}), ()), "the row: no 'seed' field"),
        "success as 1": (("ok", json.dumps({**row, "success": 1}), ()), "field 'success' is 1, not true or false"),
        "another trial": (("ok", json.dumps({**row, "trial": 7}), ()), r"not the task's: it has \{\"trial\": 7"),
        "another seed": (("ok", json.dumps({**row, "seed": 1}), ()), r"not the task's: it has \{\"seed\": 1"),
        "artifacts a list": (("ok", text, [trace]), "the artifacts are list, not a tuple"),
        "folder": (("ok", text, (("models", "m.skops", b""),)), "an artifact's folder is 'models', not one of"),
        "a path": (("ok", text, (("traces", "../../x.csv", b""),)), r"artifact's name is '../../x.csv', not a plain"),
        "hidden": (("ok", text, (("images", ".x.png", b""),)), r"an artifact's name is '.x.png', not a plain"),
        "text data": (("ok", text, (("traces", "t.csv", "t,x"),)), r"an artifact is a tuple of str, str, str, not"),
        "bytearray": (("ok", text, (("traces", "t.csv", bytearray(b"")),)), r"an artifact is a tuple of .*bytearray"),
    }  # fmt: skip
    for case, (payload, why) in refused.items():
        with pytest.raises(ValueError, match=why):
            trial_result(payload, task)
            pytest.fail(f"{case}: accepted")


def test_the_task_returns_plain_data_and_never_raises() -> None:
    def fails(task):
        raise RuntimeError("a bug")

    kind, text = run_task(fails, object(), ())
    assert kind == "raised" and "RuntimeError: a bug" in text
    kind, text = run_task(lambda task: TrialResult({"time_s": float("nan")}), object(), ())
    assert kind == "raised" and "Out of range float values are not JSON compliant" in text
