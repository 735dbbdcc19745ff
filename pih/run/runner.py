"""Run a planned campaign on an executor, recording each row (and its artifacts) as its trial finishes.

The runner knows nothing about physics: it hands `TrialTask`s to `run_trial` through an executor and writes
what comes back. Ctrl-C leaves a run directory marked `interrupted` that `--resume` finishes; so do a kill and
an executor's failure (`ExecutorFailed`: a Dask scheduler lost).
"""

from __future__ import annotations

import contextlib
import errno
import shutil
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from pih.config import CampaignSpec, changed_keys, spec_hash
from pih.errors import ExecutorFailed, InputError, StorageFailed
from pih.rows import Row, row_key
from pih.run.executors import Executor, executor_class, make_executor
from pih.run.plan import Plan, plan
from pih.run.provenance import new_manifest, now
from pih.store import MANIFEST, SCENE_XML, CutLine, RunDirectory
from pih.trial import TrialResult, TrialTask, run_trial, scene_for


class CampaignInterrupted(Exception):
    """Ctrl-C: the rows so far are on disk and `--resume` finishes the run."""


@dataclass
class RunSummary:
    """What a run did: its directory, the trials it ran this time and those already done before (a resume)."""

    run_dir: RunDirectory
    ran: int
    skipped: int

    @property
    def rows(self) -> list[Row]:
        """Every row the run directory holds, read back from it (a long run keeps none of them in memory)."""
        return self.run_dir.read_rows()[0]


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
    hears what a resume repaired.

    The directory is locked first and held until its manifest is final, so a second writer is refused before
    it looks at anything; then the run is checked (a new run needs an empty directory, a resume the same
    campaign), the executor made and prepared, and the disk's room for the rows checked. A problem up to there
    is an InputError that leaves nothing behind (a directory this call created is removed again). An executor
    that fails mid-run (`ExecutorFailed`) or a write that fails (`StorageFailed`: a full disk, a read-only
    directory) leaves the run interrupted and resumable.
    """
    tasks = plan(spec, strategies=strategies)
    options = dict(executor_options or {})
    if executor is not None or options:
        executor_class(jobs, executor, options)  # an unknown name or option is refused before anything is written
    refuse_unfilmable(spec, tasks)
    if resume and not run_dir.exists():
        raise InputError(f"{run_dir.path}: no run to resume ({run_dir.manifest_path.name} not found)")
    refuse_unusable(run_dir)
    pool: Executor | None = None
    try:
        with contextlib.ExitStack() as held:
            try:
                created = held.enter_context(run_dir.lock())
            except OSError as exc:
                raise InputError(
                    f"--out {run_dir.path}: cannot make or lock the run directory: {_os_error(exc)}"
                ) from None
            try:
                rows, cut, manifest = _rows_so_far(run_dir, spec, resume=resume, manifest=manifest)
                done = {row_key(r) for r in rows}
                todo = sum(key not in done for key in tasks.row_keys())
                pool = _start_executor(jobs, executor, options, tasks.representatives(), todo)
                _refuse_too_little_room(run_dir, todo)
                run_dir.remove_leftovers()
                if cut is not None:
                    run_dir.read_rows(repair=True)
                    if on_notice is not None:
                        on_notice(
                            f"{run_dir.trials_path}: dropped the last line, cut short when the run was stopped "
                            f"({cut.describe()}); that trial runs again now"
                        )
                if not resume and scene_xml is not None:
                    run_dir.write_text(SCENE_XML, scene_xml)
                manifest.update(status="running", resumed=manifest.get("resumed", 0) + int(resume))
                run_dir.write_manifest(manifest)
            except BaseException as exc:
                if not resume:  # a new run that could not start leaves nothing behind
                    _undo_start(run_dir, created=created)
                if isinstance(exc, OSError):
                    left = "the run is as it was" if resume else "nothing was written"
                    raise StorageFailed(f"{run_dir.path}: could not start: {_os_error(exc)}; {left}",
                                        resumable=resume) from None  # fmt: skip
                raise
            if on_start:
                on_start(len(tasks), [r for r in rows if tasks.holds(row_key(r))])
            finished = 0
            try:
                result: TrialResult
                for result in pool.map_unordered(run_trial, tasks.remaining(done)):
                    try:
                        for artifact in result.artifacts:
                            run_dir.write_artifact(artifact)
                        run_dir.append(result.row)
                    except OSError as exc:
                        raise StorageFailed(
                            f"{run_dir.path}: could not record {_trial(result.row)}: {_os_error(exc)}"
                        ) from None
                    finished += 1
                    if on_row:
                        on_row(result.row)
                manifest.update(status="complete", finished=now())
                try:
                    run_dir.write_manifest(manifest)
                except OSError as exc:
                    raise StorageFailed(
                        f"{run_dir.path}: every trial is recorded, but the manifest could not be marked complete: "
                        f"{_os_error(exc)}"
                    ) from None
            except (KeyboardInterrupt, ExecutorFailed) as exc:
                stopped = _mark_interrupted(run_dir, manifest)
                counts = f"{finished} trials recorded this time, {todo - finished} left{stopped}"
                if isinstance(exc, ExecutorFailed):
                    raise type(exc)(f"{exc}; {counts}") from None
                raise CampaignInterrupted(counts) from None
    finally:
        if pool is not None:
            pool.close()
    return RunSummary(run_dir=run_dir, ran=finished, skipped=len(tasks) - todo)


ROW_BYTES = 8_000  # room asked for per row before a run starts: CaR's rows, with their attempts, are the largest


def _rows_so_far(
    run_dir: RunDirectory, spec: CampaignSpec, *, resume: bool, manifest: dict[str, Any] | None
) -> tuple[list[Row], CutLine | None, dict[str, Any]]:
    """A resumed run's rows, its cut-short last line and its own manifest (the same campaign, or an InputError);
    for a new run, which needs an empty directory, none, and the manifest to write."""
    if resume:
        found = run_dir.read_manifest()
        _refuse_changed(run_dir, found, spec)
        rows, cut = run_dir.read_rows()
        return rows, cut, found
    if run_dir.holds_files():
        raise InputError(f"{run_dir.path}: already holds files; pass --resume to finish that run, or another --out")
    return [], None, dict(manifest) if manifest is not None else new_manifest(spec, campaign_file=None, arms=[])


def _undo_start(run_dir: RunDirectory, *, created: bool) -> None:
    """Remove what a new run wrote before it could start: the directory itself if this run made it, else the
    files it put into the empty folder it was given."""
    if created:
        shutil.rmtree(run_dir.path, ignore_errors=True)
        return
    for name in (SCENE_XML, MANIFEST):
        with contextlib.suppress(OSError):
            (run_dir.path / name).unlink()
    run_dir.discard()


def refuse_unfilmable(spec: CampaignSpec, tasks: Plan) -> None:
    """A campaign that films its traced trials (`video:`) needs the video extra, and its camera must be one of every
    arm's scene: InputError before anything is written otherwise."""
    video = spec.video_spec()
    if video is None or not spec.trace_trials:
        return
    from pih.video import require_encoder
    from pih.video.cameras import refuse_unknown_cameras

    require_encoder(f"campaign {spec.name!r}: video:")
    scenarios = {spec_hash(arm.scenario): arm.scenario for arm in tasks.arms}
    refuse_unknown_cameras(video.camera, scenarios.values(), lambda scenario: scene_for(scenario).model,
                           what="video.camera:")  # fmt: skip


def refuse_unusable(run_dir: RunDirectory) -> None:
    """A run directory must be a directory, or a path one can be made at: InputError otherwise (`--out /dev/full`)."""
    path = run_dir.path
    if path.exists() and not path.is_dir():
        raise InputError(f"--out {path}: not a directory (a run directory is a folder pih makes or finishes)")
    parent = next((p for p in [path, *path.parents] if p.exists()), None)
    if parent is not None and not parent.is_dir():
        raise InputError(f"--out {path}: {parent} is not a directory")


def _refuse_too_little_room(run_dir: RunDirectory, rows: int) -> None:
    """Refuse a run whose rows cannot fit on the disk (about ROW_BYTES a row, traces not counted)."""
    if not rows:
        return
    free = shutil.disk_usage(run_dir.path).free
    needed = rows * ROW_BYTES
    if free < needed:
        raise InputError(
            f"{run_dir.path}: {rows:,} rows need about {needed / 1e6:,.1f} MB (about {ROW_BYTES // 1000} kB a row), "
            f"and the disk has {free / 1e6:,.1f} MB free"
        )


def _mark_interrupted(run_dir: RunDirectory, manifest: dict[str, Any]) -> str:
    """Mark the manifest interrupted; on a disk too full for the atomic write, in place; '' when done, else a note
    saying the manifest still reads `running` (which `--resume` finishes just the same)."""
    manifest.update(status="interrupted", interrupted=now())
    try:
        run_dir.write_manifest(manifest)
        return ""
    except OSError:
        pass
    try:
        run_dir.write_manifest_in_place(manifest)
        return ""
    except OSError as exc:
        return f" (the manifest could not be marked interrupted: {_os_error(exc)}; it reads running, and --resume "
        "finishes it all the same)"


def _trial(row: Row) -> str:
    return f"trial {row.get('trial')} of {row.get('strategy')!r}"


def _os_error(exc: OSError) -> str:
    """'No space left on device (ENOSPC)': what the system said, in one line."""
    name = errno.errorcode.get(exc.errno or 0)
    where = f" ({exc.filename})" if exc.filename else ""
    return f"{exc.strerror or exc}{f' ({name})' if name else ''}{where}"


def _start_executor(jobs: int, name: str | None, options: dict[str, Any], sample: list[TrialTask],
                    todo: int) -> Executor:  # fmt: skip
    """The executor for `todo` tasks (no more workers than tasks), checked on `sample` (a task of each arm) to run
    them where it will; with nothing left to run (a resume of a finished run), the serial one: no cluster is
    started for no trial."""
    pool = make_executor(min(jobs, max(1, todo)), name, **options) if todo else make_executor(1)
    try:
        if todo:
            pool.prepare(sample)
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
