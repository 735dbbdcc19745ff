"""Run a planned campaign on an executor, recording each row (and its artifacts) as its trial finishes.

The runner knows nothing about physics: it hands `TrialTask`s to `run_trial` through an executor and writes
what comes back. Ctrl-C leaves a run directory marked `interrupted` that `--resume` finishes; so do a kill and
an executor's failure (`ExecutorFailed`: a Dask scheduler lost).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from pih.config import CampaignSpec
from pih.errors import ExecutorFailed, InputError
from pih.rows import Row, row_key
from pih.run.executors import Executor, executor_class, make_executor
from pih.run.plan import plan
from pih.run.provenance import new_manifest, now
from pih.store import RunDirectory
from pih.trial import TrialResult, TrialTask, run_trial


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
    executor: str | None = None,
    executor_options: Mapping[str, Any] | None = None,
    strategies: list[str] | None = None,
    resume: bool = False,
    manifest: dict[str, Any] | None = None,
    scene_xml: str | None = None,
    on_start: Callable[[int, list[Row]], None] | None = None,
    on_row: Callable[[Row], None] | None = None,
    on_notice: Callable[[str], None] | None = None,
) -> RunSummary:
    """Run (or finish, with `resume`) the campaign into `run_dir`; rows are appended as trials end.

    `manifest` is a new run's manifest (see `provenance.new_manifest`; a minimal one if None); on resume the
    run's own is read. `executor_options` go to the executor's constructor (`address` for dask). `on_notice`
    hears what a resume repaired. The executor is made and prepared before anything is written (a new run's
    directory is not even created): a cluster that cannot be reached, or whose workers lack a model file, is an
    InputError that leaves nothing behind. An `ExecutorFailed` mid-run leaves the run interrupted, resumable.
    """
    tasks = plan(spec, strategies=strategies)
    keys = {t.key for t in tasks}
    options = dict(executor_options or {})
    if executor is not None or options:
        executor_class(jobs, executor, options)  # an unknown name or option is refused before anything is written
    if resume and not run_dir.exists():
        raise InputError(f"{run_dir.path}: no run to resume ({run_dir.manifest_path.name} not found)")
    if not resume and run_dir.path.exists() and any(run_dir.path.iterdir()):
        raise InputError(f"{run_dir.path}: already holds files; pass --resume to finish that run, or another --out")

    pool: Executor | None = None
    try:
        if not resume:
            pool = _start_executor(jobs, executor, options, tasks)
        with run_dir.lock():
            if resume:
                manifest = run_dir.read_manifest()
                _refuse_changed(run_dir, manifest, spec)
                rows, cut = run_dir.read_rows(repair=True)
                if cut is not None and on_notice is not None:
                    on_notice(
                        f"{run_dir.trials_path}: dropped the last line, cut short when the run was stopped "
                        f"({cut.describe()}); that trial runs again now"
                    )
            else:
                rows = []
                manifest = dict(manifest) if manifest is not None else new_manifest(spec, campaign_file=None, arms=[])
                if scene_xml is not None:
                    run_dir.write_text("scene.xml", scene_xml)
            done = {row_key(r) for r in rows}
            todo = [t for t in tasks if t.key not in done]
            if pool is None:
                pool = _start_executor(jobs, executor, options, todo)
            manifest.update(status="running", resumed=manifest.get("resumed", 0) + int(resume))
            run_dir.write_manifest(manifest)
            if on_start:
                on_start(len(tasks), [r for r in rows if row_key(r) in keys])
            finished: list[Row] = []
            try:
                result: TrialResult
                for result in pool.map_unordered(run_trial, todo):
                    for artifact in result.artifacts:
                        run_dir.write_artifact(artifact)
                    run_dir.append(result.row)
                    finished.append(result.row)
                    if on_row:
                        on_row(result.row)
            except (KeyboardInterrupt, ExecutorFailed) as exc:
                manifest.update(status="interrupted", interrupted=now())
                run_dir.write_manifest(manifest)
                counts = f"{len(finished)} trials recorded this time, {len(todo) - len(finished)} left"
                if isinstance(exc, ExecutorFailed):
                    raise ExecutorFailed(f"{exc}; {counts}") from None
                raise CampaignInterrupted(counts) from None
            manifest.update(status="complete", finished=now())
            run_dir.write_manifest(manifest)
    finally:
        if pool is not None:
            pool.close()
    return RunSummary(run_dir=run_dir, rows=rows + finished, ran=len(finished), skipped=len(tasks) - len(todo))


def _start_executor(jobs: int, name: str | None, options: dict[str, Any], todo: list[TrialTask]) -> Executor:
    """The executor for `todo` (no more workers than trials), checked to run them where it will; with nothing
    left to run (a resume of a finished run), the serial one: no cluster is started for no trial."""
    pool = make_executor(min(jobs, max(1, len(todo))), name, **options) if todo else make_executor(1)
    try:
        pool.prepare(todo)
    except BaseException:
        pool.close()
        raise
    return pool


def _refuse_changed(run_dir: RunDirectory, manifest: dict[str, Any], spec: CampaignSpec) -> None:
    """Resume only the campaign the run started with; say which keys differ."""
    if manifest.get("campaign_hash") == spec.content_hash():
        return
    changes = changed_keys(manifest.get("campaign", {}), spec.model_dump(mode="json"))
    shown = "; ".join(changes[:8]) + (f"; and {len(changes) - 8} more" if len(changes) > 8 else "")
    raise InputError(
        f"{run_dir.path}: the campaign changed since this run started ({shown or 'hashes differ'}; hash "
        f"{str(manifest.get('campaign_hash', '?'))[:12]} there, {spec.content_hash()[:12]} now); resume with the "
        "same campaign file, --trials and --seed, or start a new run"
    )


def changed_keys(before: Any, after: Any, path: str = "") -> list[str]:
    """'key.path: old → new' for every leaf that differs between two JSON-like trees."""
    if isinstance(before, dict) and isinstance(after, dict):
        out = []
        for key in sorted(before.keys() | after.keys(), key=str):
            out += changed_keys(before.get(key), after.get(key), f"{path}.{key}" if path else str(key))
        return out
    if isinstance(before, list) and isinstance(after, list) and len(before) == len(after):
        return [
            c for i, (b, a) in enumerate(zip(before, after, strict=True)) for c in changed_keys(b, a, f"{path}[{i}]")
        ]
    return [] if before == after else [f"{path}: {_short(before)} → {_short(after)}"]


def _short(value: Any) -> str:
    text = "(none)" if value is None else repr(value)
    return text if len(text) <= 40 else text[:37] + "..."
