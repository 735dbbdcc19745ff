"""Plan a campaign into trial tasks, run them on an executor, and record each row as it finishes.

The runner knows nothing about physics: it hands `TrialTask`s to `run_trial` through an `Executor`
(serial or a process pool; a distributed engine only needs the same two-method interface).
"""

from __future__ import annotations

import concurrent.futures as cf
import datetime as dt
import json
import os
import platform
import signal
import socket
import subprocess
import sys
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pih
from pih.errors import InputError
from pih.registry import close_matches
from pih.sampling import sample_initial_error
from pih.seeding import error_rng, trial_seed
from pih.spec import CampaignSpec
from pih.store import RunDirectory
from pih.trial import TrialTask, run_trial

Row = dict[str, Any]


# --------------------------------------------------------------------------- planning


def plan(spec: CampaignSpec, *, strategies: list[str] | None = None) -> list[TrialTask]:
    """Trials × strategies, trial-major; trial i's starting error is drawn once and shared by all."""
    chosen = select_strategies(spec, strategies)
    arms = [arm for arm in spec.arms() if arm.label in chosen]
    tasks = []
    for trial in range(spec.trials):
        seed = trial_seed(spec.seed, trial)
        trace = trial in spec.trace_trials
        for arm in arms:  # every arm draws from the same stream: the same start wherever their errors agree
            error = sample_initial_error(arm.initial_error, error_rng(seed), trial)
            strategy = arm.strategy.model_copy(update={"label": arm.label})
            tasks.append(TrialTask(trial, seed, strategy, error, arm.scenario, spec.limits, trace, arm.variant))
    return tasks


def select_strategies(spec: CampaignSpec, names: list[str] | None) -> list[str]:
    """Labels to run: all, or those named by label or by strategy name (unknown ones are an InputError)."""
    arms = spec.arms()
    labels = [arm.label for arm in arms]
    if not names:
        return labels
    chosen = []
    for name in names:
        matches = [a.label for a in arms if name in (a.label, a.strategy.label, a.strategy.name, a.variant)]
        if not matches:
            raise InputError(
                f"--strategy {name!r}: not in campaign {spec.name!r}"
                f"{close_matches(name, labels + [s.name for s in spec.strategies] + [v.name for v in spec.variants])}; "
                f"its strategies: {', '.join(labels)}"
            )
        chosen.extend(m for m in matches if m not in chosen)
    return chosen


# --------------------------------------------------------------------------- executors


class Executor(ABC):
    """Runs trial tasks and yields their rows as they finish (in any order)."""

    @abstractmethod
    def map_unordered(self, fn: Callable[[Any], Row], tasks: Iterable[Any]) -> Iterator[Row]: ...

    def close(self) -> None:  # noqa: B027 - nothing to stop for executors that run in this process
        """Stop at once, dropping unfinished work (used on Ctrl-C)."""


class SerialExecutor(Executor):
    def map_unordered(self, fn: Callable[[Any], Row], tasks: Iterable[Any]) -> Iterator[Row]:
        for task in tasks:
            yield fn(task)


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C and stops the pool


class ProcessPoolExecutor(Executor):
    def __init__(self, jobs: int) -> None:
        self._pool = cf.ProcessPoolExecutor(max_workers=jobs, initializer=_ignore_sigint)

    def map_unordered(self, fn: Callable[[Any], Row], tasks: Iterable[Any]) -> Iterator[Row]:
        futures = [self._pool.submit(fn, task) for task in tasks]
        for future in cf.as_completed(futures):
            yield future.result()
        self._pool.shutdown()

    def close(self) -> None:
        for process in list(getattr(self._pool, "_processes", {}).values()):
            process.terminate()
        self._pool.shutdown(wait=False, cancel_futures=True)


def make_executor(jobs: int) -> Executor:
    return SerialExecutor() if jobs <= 1 else ProcessPoolExecutor(jobs)


def default_jobs() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


# --------------------------------------------------------------------------- running


class CampaignInterrupted(Exception):
    """Ctrl-C: the rows so far are on disk and `--resume` finishes the run."""


@dataclass
class RunSummary:
    run_dir: RunDirectory
    rows: list[Row]
    ran: int
    skipped: int


def run_campaign(
    spec: CampaignSpec,
    run_dir: RunDirectory,
    *,
    jobs: int = 1,
    strategies: list[str] | None = None,
    resume: bool = False,
    campaign_file: str | None = None,
    scene_xml: str | None = None,
    on_start: Callable[[int, list[Row]], None] | None = None,
    on_row: Callable[[Row], None] | None = None,
) -> RunSummary:
    """Run (or finish, with `resume`) the campaign into `run_dir`; rows are appended as trials end."""
    tasks = plan(spec, strategies=strategies)
    keys = {t.key for t in tasks}
    if resume and not run_dir.exists():
        raise InputError(f"{run_dir.path}: no run to resume ({run_dir.manifest_path.name} not found)")
    if not resume and run_dir.path.exists() and any(run_dir.path.iterdir()):
        raise InputError(f"{run_dir.path}: already holds files; pass --resume to finish that run, or another --out")

    with run_dir.lock():
        if resume:
            manifest = run_dir.read_manifest()
            if manifest.get("campaign_hash") != spec.content_hash():
                raise InputError(
                    f"{run_dir.path}: the campaign changed since this run started (hash "
                    f"{manifest.get('campaign_hash', '?')[:12]} there, {spec.content_hash()[:12]} now); "
                    "resume with the same campaign file, --trials and --seed, or start a new run"
                )
            rows, _ = run_dir.read_rows(repair=True)
        else:
            rows, manifest = [], new_manifest(spec, campaign_file=campaign_file)
            if scene_xml is not None:
                run_dir.write_text("scene.xml", scene_xml)
        done = {(r["trial"], r["strategy"]) for r in rows}
        todo = [t for t in tasks if t.key not in done]
        manifest.update(status="running", resumed=manifest.get("resumed", 0) + int(resume))
        run_dir.write_manifest(manifest)
        if on_start:
            on_start(len(tasks), [r for r in rows if (r["trial"], r["strategy"]) in keys])
        executor = make_executor(min(jobs, max(1, len(todo))))
        finished: list[Row] = []
        try:
            for row in executor.map_unordered(run_trial, todo):
                trace = row.pop("_trace", None)
                if trace is not None:
                    run_dir.write_trace(row["trial"], row["strategy"], trace.columns, trace.rows)
                run_dir.append(row)
                finished.append(row)
                if on_row:
                    on_row(row)
        except KeyboardInterrupt:
            executor.close()
            manifest.update(status="interrupted", interrupted=_now())
            run_dir.write_manifest(manifest)
            raise CampaignInterrupted(
                f"{len(finished)} trials recorded this time, {len(todo) - len(finished)} left"
            ) from None
        manifest.update(status="complete", finished=_now())
        run_dir.write_manifest(manifest)
    return RunSummary(run_dir=run_dir, rows=rows + finished, ran=len(finished), skipped=len(tasks) - len(todo))


def new_manifest(spec: CampaignSpec, *, campaign_file: str | None) -> dict[str, Any]:
    """The manifest of a new run: resolved spec, its hash and seed, code and library versions, host, time."""
    import mujoco
    import numpy
    import sklearn

    return {
        "pih_manifest": 1,
        "campaign": spec.model_dump(mode="json"),
        "campaign_hash": spec.content_hash(),
        "campaign_file": campaign_file,
        "seed": spec.seed,
        "code": code_version(),
        "versions": {
            "python": platform.python_version(),
            "mujoco": mujoco.__version__,
            "numpy": numpy.__version__,
            "scikit-learn": sklearn.__version__,
        },
        "host": {"name": socket.gethostname(), "platform": platform.platform(), "cpus": os.cpu_count()},
        "started": _now(),
        "command": sys.argv,
    }


def code_version() -> dict[str, Any]:
    """pih's version, and its git commit and dirty flag when running from a checkout."""
    here = Path(pih.__file__).resolve().parent

    def git(*args: str) -> str | None:
        try:
            out = subprocess.run(["git", "-C", str(here), *args], capture_output=True, text=True, timeout=5)
        except (OSError, subprocess.TimeoutExpired):
            return None
        return out.stdout.strip() if out.returncode == 0 else None

    commit = git("rev-parse", "HEAD")
    dirty = git("status", "--porcelain", "--untracked-files=no") if commit else None
    return {"version": pih.__version__, "commit": commit, "dirty": bool(dirty) if commit else None}


def _now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds")


def rows_equal_except_wall(a: Row, b: Row) -> list[str]:
    """Fields in which two rows of the same trial differ (wall time excluded): [] when identical."""
    keys = (a.keys() | b.keys()) - {"wall_s"}
    return sorted(k for k in keys if json.dumps(a.get(k), sort_keys=True) != json.dumps(b.get(k), sort_keys=True))
