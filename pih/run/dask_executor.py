"""Trials on a Dask cluster (`--executor dask`, the `pih[dask]` extra): a LocalCluster of `jobs` worker processes
here, or the workers of an existing scheduler (`--address tcp://HOST:8786`, or `tls://HOST:8786`).

Tasks are self-contained. A `TrialTask` carries the resolved scenario, strategy and start, so a worker reads no
campaign, fragment or config; the scene cache stays per worker process (`pih.trial.scene_for`). Trained models
are not shipped: a model file is named by the absolute path the campaign resolved, which must hold the same
bytes on every worker (a shared folder, or a copy at the same path). `prepare` asks every worker, before
anything is written, for its host, library versions, pih's source hash and the SHA-256 of each model file (and
its card) the trials name, and refuses a worker that differs from this machine; each task checks its files
again on the worker that runs it (once per worker process), for workers that join later.

At most `window` futures (two per worker thread) are in flight: a 10 000-trial sweep never holds 10 000 futures,
nor their results, in the client or the scheduler, and each result is yielded (and its row written) as it
comes. A worker lost mid-trial is the scheduler's to handle: it runs the trial again on another worker (up to
`distributed.scheduler.allowed-failures` times), and the trial's one future yields one result, so no row is
lost or duplicated. A trial that keeps killing its workers, or a scheduler that vanishes, is `ExecutorFailed`.

Security (docs/cluster.md, "Who must be trusted"). A `tls://` address connects with the dask config's own
security settings (`distributed.security.Security()`: `distributed.comm.tls.*`, `distributed.comm.require-encryption`);
without a client certificate there it is an InputError naming the settings. Every worker computes rows with this
machine's authority: nothing here can tell a worker that lies about its versions or its rows. What a worker cannot
do through pih's own channel is run code here: the task returns plain data only (the row as strict-JSON text,
artifacts as (folder, name, bytes)), the client decodes results with msgpack alone (never pickle), it never
unpickles the type a worker reports for a result nor the exception of a task that erred, and `trial_result`
rebuilds and checks the `TrialResult` before the runner writes any of it. Dask's own messages are not covered: the
scheduler unpickles what a worker marks as pickled, and the client what the scheduler so marks, so a worker that
alters distributed itself can still reach the client; who may join (TLS) is the boundary.
"""

from __future__ import annotations

import contextlib
import functools
import json
import logging
import signal
import socket
import ssl
import threading
import time
import traceback
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import CancelledError
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

import pih
from pih.cards import card_path, file_hash
from pih.errors import ExecutorFailed, InputError
from pih.rows import parse_row_line
from pih.run.executors import Executor
from pih.run.provenance import library_versions, source_hash
from pih.store import ARTIFACT_FOLDERS, Artifact

if TYPE_CHECKING:
    from distributed import Client, Future, LocalCluster
    from distributed.security import Security

    from pih.trial import TrialResult

CONNECT_TIMEOUT_S = 10.0  # an unreachable --address fails after this long
WINDOW_PER_THREAD = 2  # futures in flight per worker thread: one running, one ready to start
WINDOW_REFRESH_S = 5.0  # how often the window follows workers that join or leave
PREPARE_TIMEOUT_S = 120.0  # for every worker's facts (its first task imports pih and hashes its source)
INSTALL = "pip install 'pih[dask]'"
PLAIN_DESERIALIZERS = ("msgpack", "error")  # what the client decodes: never "pickle", nor "dask" (it unpickles a type)
TLS_SCHEMES = ("tls://", "wss://")
TLS_SETTINGS = (
    "distributed.comm.tls.ca-file (the cluster's CA certificate), distributed.comm.tls.client.cert and "
    "distributed.comm.tls.client.key (this machine's certificate and key, signed by that CA) in a YAML file in "
    "~/.config/dask/, or the environment variables DASK_DISTRIBUTED__COMM__TLS__CA_FILE, "
    "DASK_DISTRIBUTED__COMM__TLS__CLIENT__CERT and DASK_DISTRIBUTED__COMM__TLS__CLIENT__KEY (docs/cluster.md)"
)
TRUST = "every worker on the scheduler runs trials with this machine's authority (docs/cluster.md, Who must be trusted)"

Files = tuple[tuple[str, str], ...]  # (path, SHA-256) of every model file (and card) a task reads
Plain = tuple[Any, ...]  # what `run_task` returns: ("ok", row JSON, artifacts) | ("files", why) | ("raised", traceback)


class TaskErred(Exception):
    """What the client records for a task the cluster reports as erred: the error itself is never unpickled."""


def require_distributed() -> None:
    """An InputError naming the extra to install when dask.distributed is missing."""
    try:
        import distributed  # noqa: F401
    except ImportError as exc:
        raise InputError(f"--executor dask needs dask.distributed ({exc}): {INSTALL}") from None


def dask_setup(worker: Any) -> None:
    """Worker preload (`preload=["pih.run.dask_executor"]`): ignore Ctrl-C, which the terminal sends to the whole
    process group; the client alone handles it and cancels what is outstanding."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def local_cluster(workers: int) -> LocalCluster:
    """`workers` worker processes of one thread each on this machine: no dashboard (its HTTP server on a free
    port, so two clusters never contend for 8787), logs below errors silenced, Ctrl-C left to the client. Its
    scheduler listens on 127.0.0.1, in plain tcp."""
    from distributed import LocalCluster

    return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                        scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}, silence_logs=logging.ERROR,
                        preload=[__name__])  # fmt: skip


def client_security(address: str) -> Security:
    """The dask config's security settings for a client of `address` (`distributed.security.Security()`), checked
    before connecting: a tls:// address needs the CA and a client certificate, and a config that requires
    encryption refuses a plain address; either is an InputError naming what to set."""
    from distributed.security import Security

    try:
        security = Security()  # distributed.comm.tls.* and distributed.comm.require-encryption of the dask config
    except Exception as exc:  # an unknown TLS version, a certificate file that cannot be read
        raise InputError(f"--address {address}: the dask config's TLS settings are unusable ({exc})") from None
    if address.startswith(TLS_SCHEMES):
        given = {"distributed.comm.tls.ca-file": security.tls_ca_file,
                 "distributed.comm.tls.client.cert": security.tls_client_cert}  # fmt: skip
        unset = [name for name, value in given.items() if not value]
        if unset:
            raise InputError(
                f"--address {address}: a TLS scheduler admits only clients with a certificate, and the dask config "
                f"gives none ({' and '.join(unset)} unset); set {TLS_SETTINGS}"
            )
        try:
            security.get_connection_args("client")  # loads the CA, the certificate and its key
        except (OSError, ssl.SSLError, ValueError) as exc:
            raise InputError(
                f"--address {address}: the TLS files the dask config names cannot be used ({type(exc).__name__}: "
                f"{exc}); set {TLS_SETTINGS}"
            ) from None
    elif security.require_encryption:
        raise InputError(
            f"--address {address}: the dask config requires encryption (distributed.comm.require-encryption), "
            "which this address cannot give; use the scheduler's tls:// address"
        )
    return security


def plain_client(target: Any, **options: Any) -> Client:
    """A client of `target` (a scheduler's address or a LocalCluster) that unpickles nothing a worker sends through
    pih's channel: results, and every reply to this client's requests, are decoded with msgpack alone (a pickled
    result is a TypeError, not a call), the type a worker reports for each result is dropped unread, and the
    exception of a task that erred stays undecoded (its future holds a `TaskErred`). These hooks are distributed's
    private ones (pinned below 2027 in pyproject.toml); without them, this refuses to connect."""
    from distributed import Client

    client = Client(target, set_as_default=False, deserializers=list(PLAIN_DESERIALIZERS), **options)
    try:
        finished, erred = functools.partial(_finished, client), functools.partial(_erred, client)
        client._stream_handlers.update({"key-in-memory": finished, "task-erred": erred})
        client._state_handlers.update({"memory": finished, "erred": erred})
        client.scheduler_comm.comm.deserialize = False  # the report stream: pickled exceptions stay bytes
    except AttributeError as exc:  # a distributed whose client lacks these hooks: refuse rather than unpickle
        client.close()
        raise InputError(f"this distributed lacks the client hooks pih needs to refuse pickles ({exc})") from None
    return client


def _finished(client: Client, key: Any = None, type: Any = None, **_: Any) -> None:
    """`key-in-memory` without `loads(type)`: the type a worker reports is pickled bytes it chose."""
    state = client.futures.get(key)
    if state is not None:
        state.finish(None)


def _erred(client: Client, key: Any = None, **_: Any) -> None:
    """`task-erred` without the exception and traceback, which are pickles a worker (or the scheduler) made."""
    state = client.futures.get(key)
    if state is not None:
        state.set_error(TaskErred(f"task {key} erred on the cluster"), None)


class DaskExecutor(Executor):
    """Tasks on a Dask cluster: `jobs` local worker processes (one thread each), or those of `address`.

    `fn` must return a `pih.trial.TrialResult`: it travels back as plain data, and what is not is refused."""

    name = "dask"
    options: ClassVar[frozenset[str]] = frozenset({"address"})

    def __init__(self, jobs: int, *, address: str | None = None, connect_timeout_s: float | None = None) -> None:
        super().__init__(jobs)
        require_distributed()

        self.address = address
        self._cluster: LocalCluster | None = None
        self._client: Client | None = None
        self._futures: dict[str, tuple[Future, Any]] = {}
        self._hashes: dict[str, str] = {}
        self._window = 0
        self._window_at = 0.0
        timeout = CONNECT_TIMEOUT_S if connect_timeout_s is None else connect_timeout_s
        if address is None:
            self._cluster = local_cluster(max(1, jobs))
            self.where = f"a LocalCluster of {max(1, jobs)} worker processes"
            try:
                self._client = plain_client(self._cluster)
            except BaseException:
                self.close()
                raise
        else:
            security = client_security(address)
            self.where = f"the Dask scheduler at {address}"
            try:
                self._client = plain_client(address, timeout=timeout, security=security)
            except InputError:
                raise
            except Exception as exc:  # OSError (refused, timed out, a TLS handshake refused); a non-Dask peer
                hint = (
                    "; a scheduler started with --tls-* options takes tls:// addresses only"
                    if not address.startswith(TLS_SCHEMES)
                    else "; a TLS scheduler also refuses a certificate its CA did not sign (distributed.comm.tls.*)"
                )
                raise InputError(
                    f"--address {address}: no Dask scheduler answered within {timeout:g} s ({type(exc).__name__}: "
                    f"{exc}); start one with `dask scheduler` and workers with `dask worker {address}`{hint}"
                ) from None
            try:
                self._client.wait_for_workers(1, timeout=timeout)
            except Exception:
                self.close()
                raise InputError(
                    f"--address {address}: the scheduler has no workers after {timeout:g} s; start them with "
                    f"`dask worker {address} --nworkers N --nthreads 1`"
                ) from None

    # ------------------------------------------------------------------ the Executor interface

    def prepare(self, tasks: Sequence[Any]) -> None:
        """Refuse workers that would not give this machine's rows: other library versions, other pih source, or
        model files missing or different at the paths the trials name. `tasks` may be one per arm: only the
        model files they name are read."""
        files = sorted({f for task in tasks for f in self.files_of(task)})
        here = worker_facts([])
        problems = []
        for worker, found in sorted(self._worker_facts(files).items()):
            where = f"worker {worker} on {found['host']}"
            differ = [f"{k} {found['versions'].get(k)} (here {v})" for k, v in here["versions"].items()
                      if found["versions"].get(k) != v]  # fmt: skip
            if differ:
                problems.append(f"{where} has {', '.join(differ)}")
            if found["source"] != here["source"]:
                problems.append(
                    f"{where} runs other pih source (hash {found['source'][:12]}, here {here['source'][:12]})"
                )
            problems += [f"{where}: {p}" for p in found["files"]]
        if problems:
            raise InputError(
                f"{self.where}: {len(problems)} problem(s) would make rows differ from this machine's: "
                + "; ".join(problems[:6])
                + ("; ..." if len(problems) > 6 else "")
                + " (model files must be at the same absolute paths on every worker, with the same bytes)"
            )

    def map_unordered(self, fn: Callable[[Any], Any], tasks: Iterable[Any]) -> Iterator[TrialResult]:
        """Results as they finish, at most `window` tasks submitted at a time (`tasks` is read lazily)."""
        from distributed import as_completed

        client = self._connected()
        pending = iter(tasks)
        finished = as_completed(loop=client.loop)

        def top_up() -> None:
            try:
                while len(self._futures) < self.window():
                    task = next(pending, _END)
                    if task is _END:
                        return
                    future = client.submit(run_task, fn, task, self.files_of(task), pure=False)
                    self._futures[future.key] = (future, task)
                    finished.add(future)
            except (OSError, TimeoutError) as exc:  # the connection itself (CommClosedError is an OSError)
                raise self._lost(exc) from None

        top_up()
        for future in finished:
            _, task = self._futures.pop(future.key)
            result = self._result(future, task)
            top_up()  # before the caller writes the row: the workers stay busy meanwhile
            yield result

    def close(self) -> None:
        """Cancel what is outstanding, close the client, and stop the LocalCluster if this executor started it."""
        client, self._client = self._client, None
        futures = [f for f, _ in self._futures.values()]
        self._futures.clear()
        if client is not None:
            with contextlib.suppress(Exception):  # a scheduler already gone: nothing left to cancel
                if futures and client.status == "running":
                    client.cancel(futures, force=True)
            with contextlib.suppress(Exception), _quiet_distributed():  # a lost client logs its reconnect's end
                client.close(timeout=2)
        cluster, self._cluster = self._cluster, None
        if cluster is not None:
            with contextlib.suppress(Exception):
                cluster.close(timeout=5)

    # ------------------------------------------------------------------ helpers

    @property
    def client(self) -> Client:
        """The connected client (a benchmark warms the workers through it)."""
        return self._connected()

    def window(self) -> int:
        """Futures to keep in flight: two per worker thread the scheduler knows (re-read every few seconds)."""
        now = time.monotonic()
        if now - self._window_at > WINDOW_REFRESH_S or not self._window:
            threads = sum(self._connected().nthreads().values())
            self._window, self._window_at = max(WINDOW_PER_THREAD, WINDOW_PER_THREAD * threads), now
        return self._window

    def files_of(self, task: Any) -> Files:
        """(path, SHA-256) of each model file a trial task names, and of its card: what its worker must hold."""
        from pih.trial import TrialTask

        if not isinstance(task, TrialTask):
            return ()
        found = []
        for field in _model_fields(task.strategy.name):
            value = task.strategy.params.get(field)
            if isinstance(value, str):
                for path in (Path(value), card_path(Path(value))):
                    if path.is_file():
                        key = str(path)
                        if key not in self._hashes:
                            self._hashes[key] = file_hash(path)
                        found.append((key, self._hashes[key]))
        return tuple(found)

    def _connected(self) -> Client:
        if self._client is None:
            raise ExecutorFailed(f"{self.where}: the executor was closed")
        return self._client

    def _worker_facts(self, files: Sequence[tuple[str, str]]) -> dict[str, dict[str, Any]]:
        """Each worker's `worker_facts`, from a task pinned to it (a task's reply comes through the same plain
        channel as a trial's; `client.run` would unpickle the exception of a function that raised)."""
        client = self._connected()
        futures = {worker: client.submit(worker_facts, files, workers=[worker], allow_other_workers=False, pure=False)
                   for worker in sorted(client.nthreads())}  # fmt: skip
        deadline = time.monotonic() + PREPARE_TIMEOUT_S
        facts = {}
        for worker, future in futures.items():
            try:
                found = future.result(timeout=max(0.1, deadline - time.monotonic()))
            except TaskErred:  # a worker that cannot import pih, or a task that does not run as shipped
                raise InputError(
                    f"{self.where}: worker {worker} cannot run pih's tasks ({self._why_erred(future.key)}); install "
                    "pih, the same version, on every worker"
                ) from None
            except TimeoutError:
                raise InputError(f"{self.where}: worker {worker} answered nothing in {PREPARE_TIMEOUT_S:g} s") from None
            except TypeError as exc:  # refused by the plain deserializers
                found, problem = None, f"not plain data ({_first_line(exc)})"
            except Exception as exc:  # the connection, a worker that left
                raise InputError(f"{self.where}: worker {worker} gave no facts ({type(exc).__name__}: {exc})") from None
            else:
                problem = _facts_problem(found)
            if problem is not None:
                raise InputError(f"{self.where}: worker {worker} answered pih's check with {problem}; {TRUST}")
            facts[worker] = found
        return facts

    def _result(self, future: Future, task: Any) -> TrialResult:
        """The task's result rebuilt from plain data, or the reason there is none as an ExecutorFailed."""
        if future.status == "error":  # checked before `result()`, which would try to decode the error
            raise self._erred(future, task)
        try:
            payload = future.result()
        except CancelledError:  # only the client's loss of the scheduler cancels what this executor submitted
            raise self._lost("the connection to it closed") from None
        except TaskErred:  # lost after it finished, and erred when run again
            raise self._erred(future, task) from None
        except TypeError as exc:  # the plain deserializers refused it: a pickle, or what msgpack cannot hold
            raise self._refused(future, task, f"not plain data: {_first_line(exc)}") from None
        except Exception as exc:
            raise self._lost(exc) from None  # the result could not be fetched
        kind = payload[0] if type(payload) is tuple and payload else None
        if kind == "files" and len(payload) == 2 and type(payload[1]) is str:
            raise ExecutorFailed(f"{self.where}: {payload[1][:2000]}")
        if kind == "raised" and len(payload) == 2 and type(payload[1]) is str:
            raise ExecutorFailed(f"{self.where}: {_describe(task)} raised on its worker:\n{payload[1][-3000:]}")
        try:
            return trial_result(payload, task)
        except ValueError as exc:
            raise self._refused(future, task, str(exc)) from None

    def _refused(self, future: Future, task: Any, why: str) -> ExecutorFailed:
        return ExecutorFailed(
            f"{self.where}: worker {self._worker_of(future)} returned for {_describe(task)} a result that is not plain "
            f"trial data ({why[:300]}); nothing of it was written; {TRUST}"
        )

    def _erred(self, future: Future, task: Any) -> ExecutorFailed:
        story = self._scheduler_story(future.key)
        if story and story["suspicious"] > story["allowed"]:
            return ExecutorFailed(
                f"{self.where}: {_describe(task)} killed every worker that ran it ({story['suspicious']} died running "
                f"it; distributed.scheduler.allowed-failures is {story['allowed']}); it is left for --resume"
            )
        return ExecutorFailed(
            f"{self.where}: {_describe(task)} erred on {_workers(story)} instead of returning a result "
            f"({self._why_erred(future.key, story)}); pih's task returns its errors as plain data, so that worker "
            f"could not load it or does not run it as shipped; nothing of the error was unpickled; {TRUST}"
        )

    def _why_erred(self, key: str, story: dict[str, Any] | None = None) -> str:
        story = story or self._scheduler_story(key)
        text = story["text"] if story else ""
        return (text or "the scheduler keeps no text of the error")[:300]

    def _scheduler_story(self, key: str) -> dict[str, Any] | None:
        """What the scheduler (trusted: it is the cluster) holds of a task that erred, as plain data."""

        def story(dask_scheduler: Any, key: str) -> dict[str, Any] | None:
            ts = dask_scheduler.tasks.get(key)
            if ts is None:
                return None
            return {"suspicious": int(ts.suspicious), "allowed": int(dask_scheduler.allowed_failures),
                    "text": str(ts.exception_text or ""), "workers": sorted(map(str, ts.erred_on or ()))}  # fmt: skip

        try:
            found = self._connected().run_on_scheduler(story, key=key)
        except Exception:  # a scheduler without pih, or gone: the message says less
            return None
        return found if type(found) is dict else None

    def _worker_of(self, future: Future) -> str:
        """The worker the scheduler says holds the result (not what the worker says of itself)."""
        try:
            holders = self._connected().who_has([future]).get(future.key) or ()
        except Exception:
            holders = ()
        return ", ".join(map(str, holders)) or "(unknown)"

    def _lost(self, why: Any) -> ExecutorFailed:
        return ExecutorFailed(f"lost {self.where} ({why}); the trials it was running are left for --resume")


_END = object()


def run_task(fn: Callable[[Any], TrialResult], task: Any, files: Files) -> Plain:
    """On the worker: `fn(task)` as plain data, once the model files the task reads are checked to be the client's.

    ("ok", the row as strict-JSON text, ((folder, name, bytes), ...)); ("files", why) when a model file differs;
    ("raised", the traceback's text) when `fn` raised. Nothing here raises, so an honest worker never sends the
    client a pickled exception."""
    try:
        unchecked = [f for f in files if f not in _CHECKED]
        if unchecked:
            problems = _file_problems(unchecked)
            if problems:
                return ("files", f"worker on {socket.gethostname()}: {'; '.join(problems)}")
            _CHECKED.update(unchecked)
        result = fn(task)
        row = json.dumps(result.row, allow_nan=False)
        artifacts = tuple((str(a.folder), str(a.name), bytes(a.data)) for a in result.artifacts)
    except Exception:
        return ("raised", f"worker on {socket.gethostname()}:\n{traceback.format_exc()}")
    return ("ok", row, artifacts)


_CHECKED: set[tuple[str, str]] = set()  # model files this worker process has found as the client has them


def trial_result(payload: Any, task: Any) -> TrialResult:
    """The `TrialResult` a worker's ("ok", row JSON, artifacts) payload stands for, after checking it is exactly
    that: a tuple of plain types, a strict-JSON row with its contract fields typed (`pih.rows.parse_row_line`) and
    naming the task's trial, arm, variant and seed, artifacts in a known folder with a plain file name. ValueError
    saying what is wrong otherwise."""
    from pih.trial import TrialResult, TrialTask

    if type(payload) is not tuple or len(payload) != 3 or payload[0] != "ok":
        raise ValueError(f"not pih's (ok, row, artifacts) but {_shape(payload)}")
    _, text, artifacts = payload
    if type(text) is not str:
        raise ValueError(f"the row is {type(text).__name__}, not JSON text")
    try:
        row = parse_row_line(text)
    except ValueError as exc:
        raise ValueError(f"the row: {exc}") from None
    if isinstance(task, TrialTask):
        sent = {"trial": task.trial, "strategy": task.strategy.label, "variant": task.variant, "seed": task.seed}
        other = {k: row.get(k) for k, v in sent.items() if row.get(k) != v}
        if other:
            raise ValueError(f"the row is not the task's: it has {json.dumps(other)[:120]}, the task {sent}")
    if type(artifacts) is not tuple:
        raise ValueError(f"the artifacts are {type(artifacts).__name__}, not a tuple")
    files = []
    for item in artifacts:
        if type(item) is not tuple or len(item) != 3 or [type(x) for x in item] != [str, str, bytes]:
            raise ValueError(f"an artifact is {_shape(item)}, not (folder, name, bytes)")
        folder, name, data = item
        if folder not in ARTIFACT_FOLDERS:
            raise ValueError(f"an artifact's folder is {folder[:40]!r}, not one of {', '.join(ARTIFACT_FOLDERS)}")
        if not _plain_name(name):
            raise ValueError(f"an artifact's name is {name[:60]!r}, not a plain file name")
        files.append(Artifact(folder, name, data))  # type: ignore[arg-type]  # the folder is checked above
    return TrialResult(row, files)


def _plain_name(name: str) -> bool:
    return (0 < len(name) <= 255 and name.isprintable() and not name.startswith(".")
            and not any(c in name for c in "/\\"))  # fmt: skip


def _shape(value: Any) -> str:
    if type(value) is tuple:
        return f"a tuple of {', '.join(type(v).__name__ for v in value[:4])}{', ...' if len(value) > 4 else ''}"
    return type(value).__name__


def worker_facts(files: Sequence[tuple[str, str]]) -> dict[str, Any]:
    """What decides whether this process computes the client's rows: host, versions, pih's source, model files."""
    return {
        "host": socket.gethostname(),
        "versions": library_versions(),
        "source": _source(),
        "files": _file_problems(files),
    }


def _facts_problem(found: Any) -> str | None:
    """What makes a worker's reply to `worker_facts` other than its plain data (msgpack gives lists as tuples)."""
    if type(found) is not dict:
        return f"not a mapping but {type(found).__name__}"
    versions, files = found.get("versions"), found.get("files")
    if not (type(found.get("host")) is str and type(found.get("source")) is str and type(versions) is dict
            and all(type(k) is str and (v is None or type(v) is str) for k, v in versions.items())
            and type(files) in (tuple, list) and all(type(f) is str for f in files)):  # fmt: skip
        return "facts that are not host, versions, source and files as strings"
    return None


def _file_problems(files: Iterable[tuple[str, str]]) -> list[str]:
    problems = []
    for path, digest in files:
        if not Path(path).is_file():
            problems.append(f"{path} not found (model files must be at the same path on every worker, or shared)")
        elif (found := file_hash(Path(path))) != digest:
            problems.append(f"{path} differs (SHA-256 {found[:12]}, the campaign's {digest[:12]})")
    return problems


@functools.cache
def _source() -> str:
    return source_hash(Path(pih.__file__).resolve().parent)


@functools.cache
def _model_fields(strategy: str) -> tuple[str, ...]:
    """A strategy's params marked `ModelFile` (the model files its trials read)."""
    from pih.load import model_fields
    from pih.strategies import STRATEGIES

    return tuple(sorted(model_fields(STRATEGIES.get(strategy).Params)))


@contextlib.contextmanager
def _quiet_distributed() -> Iterator[None]:
    """distributed's loggers at CRITICAL for a moment (their levels restored after)."""
    loggers = [
        logging.getLogger(name) for name in list(logging.root.manager.loggerDict) if name.startswith("distributed")
    ]
    levels = [logger.level for logger in loggers]
    for logger in loggers:
        logger.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        for logger, level in zip(loggers, levels, strict=True):
            logger.setLevel(level)


def _first_line(exc: BaseException) -> str:
    return (str(exc).strip().splitlines() or [type(exc).__name__])[0][:200]


def _workers(story: dict[str, Any] | None) -> str:
    workers = story.get("workers") if story else None
    return f"worker {', '.join(workers)}" if workers else "its worker"


def _describe(task: Any) -> str:
    key = getattr(task, "key", None)
    return f"trial {key[0]} of {key[1]!r}" if isinstance(key, tuple) else f"task {task!r}"[:80]
