"""Trials on a Dask cluster (`--executor dask`, the `pih[dask]` extra): a LocalCluster of `jobs` worker processes
here, or the workers of an existing scheduler (`--address tcp://HOST:8786`).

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
"""

from __future__ import annotations

import contextlib
import functools
import logging
import signal
import socket
import threading
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import CancelledError
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

import pih
from pih.cards import card_path, file_hash
from pih.errors import ExecutorFailed, InputError
from pih.run.executors import Executor
from pih.run.provenance import library_versions, source_hash

if TYPE_CHECKING:
    from distributed import Client, Future, LocalCluster

CONNECT_TIMEOUT_S = 10.0  # an unreachable --address fails after this long
WINDOW_PER_THREAD = 2  # futures in flight per worker thread: one running, one ready to start
WINDOW_REFRESH_S = 5.0  # how often the window follows workers that join or leave
INSTALL = "pip install 'pih[dask]'"

Files = tuple[tuple[str, str], ...]  # (path, SHA-256) of every model file (and card) a task reads


class WorkerFilesDiffer(Exception):
    """Raised on a worker whose model files are not the client's (a message naming the host and the paths)."""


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
    port, so two clusters never contend for 8787), logs below errors silenced, Ctrl-C left to the client."""
    from distributed import LocalCluster

    return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                        scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}, silence_logs=logging.ERROR,
                        preload=[__name__])  # fmt: skip


class DaskExecutor(Executor):
    """Tasks on a Dask cluster: `jobs` local worker processes (one thread each), or those of `address`."""

    name = "dask"
    options: ClassVar[frozenset[str]] = frozenset({"address"})

    def __init__(self, jobs: int, *, address: str | None = None, connect_timeout_s: float | None = None) -> None:
        super().__init__(jobs)
        require_distributed()
        from distributed import Client

        self.address = address
        self._cluster: LocalCluster | None = None
        self._futures: dict[str, tuple[Future, Any]] = {}
        self._hashes: dict[str, str] = {}
        self._window = 0
        self._window_at = 0.0
        timeout = CONNECT_TIMEOUT_S if connect_timeout_s is None else connect_timeout_s
        if address is None:
            self._cluster = local_cluster(max(1, jobs))
            self._client: Client | None = Client(self._cluster, set_as_default=False)
            self.where = f"a LocalCluster of {max(1, jobs)} worker processes"
        else:
            try:
                self._client = Client(address, timeout=timeout, set_as_default=False)
            except Exception as exc:  # OSError (refused, timed out); anything a non-Dask peer provokes
                raise InputError(
                    f"--address {address}: no Dask scheduler answered within {timeout:g} s ({type(exc).__name__}: "
                    f"{exc}); start one with `dask scheduler` and workers with `dask worker {address}`"
                ) from None
            self.where = f"the Dask scheduler at {address}"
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
        model files missing or different at the paths the trials name."""
        files = sorted({f for task in tasks for f in self.files_of(task)})
        client = self._connected()
        here = worker_facts([])
        try:
            facts = client.run(worker_facts, files)
        except Exception as exc:  # a worker that cannot import pih fails here, not in every trial
            raise InputError(
                f"{self.where}: its workers cannot run pih's tasks ({type(exc).__name__}: {exc}); install pih, "
                "the same version, on every worker"
            ) from None
        problems = []
        for worker, found in sorted(facts.items()):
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

    def map_unordered(self, fn: Callable[[Any], Any], tasks: Iterable[Any]) -> Iterator[Any]:
        """Results as they finish, at most `window` tasks submitted at a time."""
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

    def _result(self, future: Future, task: Any) -> Any:
        """The task's result, or the reason there is none as an ExecutorFailed (a bug in `fn` raises as is)."""
        from distributed import KilledWorker

        try:
            return future.result()
        except CancelledError:  # only the client's loss of the scheduler cancels what this executor submitted
            raise self._lost("the connection to it closed") from None
        except KilledWorker as exc:
            raise ExecutorFailed(
                f"{self.where}: {_describe(task)} killed every worker that ran it ({exc}); it is left for --resume"
            ) from None
        except WorkerFilesDiffer as exc:
            raise ExecutorFailed(f"{self.where}: {exc}") from None
        except Exception as exc:
            if future.status == "error":  # the task's own exception (a bug in `fn`): raised as the process pool does
                raise
            raise self._lost(exc) from None  # the result could not be fetched

    def _lost(self, why: Any) -> ExecutorFailed:
        return ExecutorFailed(f"lost {self.where} ({why}); the trials it was running are left for --resume")


_END = object()


def run_task(fn: Callable[[Any], Any], task: Any, files: Files) -> Any:
    """On the worker: `fn(task)`, once the model files the task reads are checked to be the client's."""
    unchecked = [f for f in files if f not in _CHECKED]
    if unchecked:
        problems = _file_problems(unchecked)
        if problems:
            raise WorkerFilesDiffer(f"worker on {socket.gethostname()}: {'; '.join(problems)}")
        _CHECKED.update(unchecked)
    return fn(task)


_CHECKED: set[tuple[str, str]] = set()  # model files this worker process has found as the client has them


def worker_facts(files: Sequence[tuple[str, str]]) -> dict[str, Any]:
    """What decides whether this process computes the client's rows: host, versions, pih's source, model files."""
    return {
        "host": socket.gethostname(),
        "versions": library_versions(),
        "source": _source(),
        "files": _file_problems(files),
    }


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


def _describe(task: Any) -> str:
    key = getattr(task, "key", None)
    return f"trial {key[0]} of {key[1]!r}" if isinstance(key, tuple) else f"task {task!r}"[:80]
