"""Where trials run: executors registered by name through the `pih.executors` entry-point group.

An executor maps a picklable function over tasks and yields results as they finish, in any order. `serial`
runs them in this process; `process` in a pool of worker processes (workers ignore Ctrl-C: the parent alone
handles it and stops the pool); `dask` (`pih.run.dask_executor`, the `pih[dask]` extra) on a Dask cluster. A
distributed engine needs only the same two methods; `prepare` (optional) checks, before anything is written,
that the tasks can run where they will, and `options` names the keyword options its constructor takes (the
CLI's `--address`).
"""

from __future__ import annotations

import concurrent.futures as cf
import itertools
import multiprocessing
import os
import select
import signal
import threading
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any, ClassVar

from pih.errors import InputError
from pih.registry import Registry

WINDOW_PER_WORKER = 2  # tasks submitted per worker process: one running, one ready to start


class Executor(ABC):
    """Runs tasks and yields their results as they finish (in any order)."""

    name: ClassVar[str]
    options: ClassVar[frozenset[str]] = frozenset()  # keyword options of the constructor beyond `jobs`

    def __init__(self, jobs: int) -> None:
        self.jobs = jobs

    @abstractmethod
    def map_unordered(self, fn: Callable[[Any], Any], tasks: Iterable[Any]) -> Iterator[Any]: ...

    def prepare(self, tasks: Sequence[Any]) -> None:  # noqa: B027 - nothing to check where tasks run here
        """Check that `tasks` can run where this executor runs them (an InputError if not), before the runner
        writes anything."""

    def close(self) -> None:  # noqa: B027 - nothing to stop for executors that run in this process
        """Stop at once, dropping unfinished work (on Ctrl-C); after the last result, release what is held."""


class SerialExecutor(Executor):
    """Every task in this process, one after another (`jobs` is ignored)."""

    name = "serial"

    def map_unordered(self, fn: Callable[[Any], Any], tasks: Iterable[Any]) -> Iterator[Any]:
        for task in tasks:
            yield fn(task)


def _worker_start(parent: int) -> None:
    """A pool worker's start: Ctrl-C is the parent's to handle (it stops the pool), and the worker ends itself when
    the parent process does, however it ends (a kill -9 leaves no one to stop the pool)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_exit_with, args=(parent,), name="pih-parent-watch", daemon=True).start()


def _exit_with(parent: int) -> None:
    """Block until process `parent` ends, then end this one at once (no cleanup: the parent's run is over)."""
    try:
        handle = os.pidfd_open(parent)
    except (AttributeError, OSError):  # no pidfd (not Linux, or an old kernel): look every second
        while _alive(parent):
            time.sleep(1.0)
        os._exit(1)
    select.select([handle], [], [])
    os._exit(1)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class ProcessPoolExecutor(Executor):
    """`jobs` worker processes on this machine.

    Workers come from a fork server, never from a fork of the parent: a parent that has started threads
    (jax's thread pools, an OpenGL context for cameras) forks children that can deadlock on a lock some
    thread held. The fork server is a fresh process, so each worker imports what its trials need itself.
    """

    name = "process"

    def __init__(self, jobs: int) -> None:
        super().__init__(jobs)
        context = multiprocessing.get_context("forkserver")
        self._pool = cf.ProcessPoolExecutor(max_workers=jobs, initializer=_worker_start, initargs=(os.getpid(),),
                                            mp_context=context)  # fmt: skip

    def map_unordered(self, fn: Callable[[Any], Any], tasks: Iterable[Any]) -> Iterator[Any]:
        """Results as they finish, with at most two tasks per worker submitted at a time: a plan of a million
        trials is drawn as the workers free up, never held as a million futures."""
        pending = iter(tasks)
        running: set[cf.Future[Any]] = set()

        def top_up() -> None:
            for task in itertools.islice(pending, max(0, WINDOW_PER_WORKER * self.jobs - len(running))):
                running.add(self._pool.submit(fn, task))

        top_up()
        while running:
            done, _ = cf.wait(running, return_when=cf.FIRST_COMPLETED)
            for future in done:
                running.discard(future)
                result = future.result()
                top_up()  # before the caller records the row: the workers stay busy meanwhile
                yield result
        self._pool.shutdown()

    def close(self) -> None:
        for process in list((getattr(self._pool, "_processes", None) or {}).values()):  # None once shut down
            process.terminate()
        self._pool.shutdown(wait=False, cancel_futures=True)


EXECUTORS: Registry[Executor] = Registry("executor", "pih.executors")


def executor_class(jobs: int, name: str | None = None, options: Iterable[str] = ()) -> type[Executor]:
    """The executor `make_executor` would make, after checking it takes `options` (an InputError naming them)."""
    name = name or ("serial" if jobs <= 1 else "process")
    cls = EXECUTORS.get(name)
    unknown = sorted(set(options) - cls.options)
    if unknown:
        flags = ", ".join(f"--{option}" for option in unknown)
        raise InputError(
            f"{flags}: executor {name!r} takes no such option (it runs its workers on this machine); it is for an "
            "executor that connects to a cluster, such as --executor dask"
        )
    return cls


def make_executor(jobs: int, name: str | None = None, **options: Any) -> Executor:
    """The named executor with `jobs` workers and its keyword `options`; without a name, serial for one job and a
    process pool otherwise."""
    return executor_class(jobs, name, options)(jobs, **options)


def default_jobs() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
