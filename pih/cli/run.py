"""`pih run campaign` and `pih run trial`."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from pih.cli.common import (
    AddressOption,
    ClickStyleCommand,
    ConfigsOption,
    ExecutorOption,
    JobsOption,
    ModelsOption,
    TrustPicklesOption,
    exit_codes,
    print_summary,
    stderr,
    trust_pickles,
)

if TYPE_CHECKING:
    from pih.config.campaign import VideoSpec
    from pih.trial import TrialTask

app = typer.Typer(
    help="Run a campaign, or replay one trial of a run directory.\n\nExample: pih run campaign quickstart --jobs 2",
    no_args_is_help=True,
)


@app.command("campaign", short_help="Run every trial of a campaign and write its run directory.", cls=ClickStyleCommand)
@exit_codes
def campaign(
    path: Annotated[Path, typer.Argument(metavar="CAMPAIGN", help="Campaign YAML file, or a shipped campaign's name.")],
    trials: Annotated[
        int | None, typer.Option(min=1, metavar="INTEGER", help="Run this many trials instead of the campaign's.")
    ] = None,
    seed: Annotated[int | None, typer.Option(min=0, metavar="INTEGER", help="Override the campaign's seed.")] = None,
    jobs: JobsOption = 0,
    executor: ExecutorOption = None,
    address: AddressOption = None,
    out: Annotated[
        Path | None,
        typer.Option(metavar="DIR", help="Run directory (default: results/<campaign>/<time>-<hash> here)."),
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Finish the run in --out, skipping finished trials.")
    ] = False,
    strategy: Annotated[
        list[str] | None,
        typer.Option("--strategy", metavar="NAME", help="Run only this strategy (label, name or variant); repeatable."),
    ] = None,
    configs: ConfigsOption = None,
    models: ModelsOption = None,
    pickles: TrustPicklesOption = False,
) -> None:
    """Run every trial of a campaign for every strategy, write the run directory, print the table.

    The last line of stdout is the run directory. Ctrl-C stops cleanly; --resume finishes the run. A lost
    cluster (--executor dask) exits 1 and leaves the run to --resume too. On a running Dask cluster, add
    --address tcp://HOST:8786 (or tls://, README "Running a campaign on a cluster").

    \b
    Examples:
    pih run campaign quickstart --jobs 2
    pih run campaign quickstart --executor dask --jobs 2
    """
    from pih.api import prepare_run
    from pih.cli.progress import TrialProgress
    from pih.config.project import find_campaign
    from pih.errors import ExecutorFailed, InputError
    from pih.report.build import build_report
    from pih.run.executors import default_jobs
    from pih.run.runner import CampaignInterrupted, run_campaign

    path = find_campaign(path, configs=configs)
    if resume and out is None:
        raise InputError("--resume needs --out RUN_DIR: the run directory to finish")
    if address is not None and executor is None:
        raise InputError(f"--address {address}: names a cluster's scheduler; it needs --executor dask")
    trust_pickles(pickles)  # before the campaign's models are checked and any worker starts
    spec, run_dir, manifest, scene_xml = prepare_run(
        path, trials=trials, seed=seed, out=out, resume=resume, strategies=strategy, configs=configs, models=models
    )
    progress = TrialProgress(spec.name)
    try:
        run_campaign(
            spec,
            run_dir,
            jobs=jobs or default_jobs(),
            executor=executor,
            executor_options={"address": address} if address is not None else None,
            strategies=strategy,
            resume=resume,
            manifest=manifest,
            scene_xml=scene_xml,
            on_start=progress.on_start,
            on_row=progress.on_row,
            on_notice=lambda message: stderr.print(f"warning: {message}"),
        )
    except (CampaignInterrupted, ExecutorFailed) as exc:
        progress.stop()  # before the message: a live bar would overwrite it
        again = (
            f"pih run campaign {path} --out {run_dir.path} --resume"
            + "".join(f" --strategy '{s}'" for s in strategy or [])
            + (f" --trials {trials}" if trials else "")
            + (f" --seed {seed}" if seed is not None else "")
            + (f" --executor {executor}" if executor else "")
            + (f" --address {address}" if address else "")
        )
        if isinstance(exc, ExecutorFailed) and not exc.resumable:  # it never started: nothing to resume
            raise
        if isinstance(exc, ExecutorFailed):  # exit 1 (common.exit_codes): the machinery failed, not the input
            raise ExecutorFailed(f"{exc}. Resume with:\n  {again}") from None
        typer.echo(f"interrupted: {exc}. Resume with:\n  {again}", err=True)
        raise typer.Exit(130) from None
    finally:
        progress.stop()
    report = build_report(run_dir)
    print_summary(report.summary, f"{spec.name}: {spec.trials} trials per strategy, seed {spec.seed}")
    typer.echo(str(run_dir.path))


@app.command(
    "trial", short_help="Replay one trial of a run directory and check it reproduces its row.", cls=ClickStyleCommand
)
@exit_codes
def trial(
    run_dir: Annotated[Path, typer.Argument(metavar="RUN_DIR", help="A run directory written by `pih run campaign`.")],
    index: Annotated[int, typer.Option("--trial", min=0, metavar="INTEGER", help="Trial index inside the campaign.")],
    strategy: Annotated[str, typer.Option(metavar="LABEL", help="Strategy label (or name) of the row to replay.")],
    trace: Annotated[
        bool, typer.Option("--trace", help="Save the time series to RUN_DIR/traces/ (`pih report RUN_DIR` draws it).")
    ] = False,
    video: Annotated[
        Path | None,
        typer.Option("--video", metavar="FILE.mp4", help="Also film the replay into FILE (H.264; the video extra)."),
    ] = None,
    camera: Annotated[
        str | None,
        typer.Option(metavar="NAME", help="Camera of --video: a view of the scene or a camera of its model."),
    ] = None,
    speed: Annotated[
        float | None,
        typer.Option(metavar="S", help="Speed of --video against real time: 0.25 is four times slower [default: 1]."),
    ] = None,
    pickles: TrustPicklesOption = False,
) -> None:
    """Replay one trial of a run directory from its manifest and check it reproduces the recorded row.

    Exits 1 if the replayed row differs from the recorded one (wall time aside). With --video FILE.mp4 (the video
    extra: pip install -e ".[video]") the replay is also filmed, rendered offscreen once its row is made, which
    filming never changes: 30 frames a second of video, the simulated time and the wrist's force on each frame;
    --speed 0.25 plays it four times slower, --camera NAME films it from another view.

    \b
    Example (on the run directory `pih run campaign quickstart` printed):
    pih run trial results/quickstart/20261214-101500-1a2b3c4d --trial 3 --strategy "Archimedes spiral" --trace
    """
    import dataclasses

    from pih.errors import CheckFailed, InputError
    from pih.load import campaign_from_manifest
    from pih.rows import differing_fields
    from pih.run.plan import plan
    from pih.store import RunDirectory
    from pih.trial import run_trial

    trust_pickles(pickles)
    if video is None and (camera is not None or speed is not None):
        given = " and ".join(f for f, v in (("--camera", camera), ("--speed", speed)) if v is not None)
        raise InputError(f"{given} set how --video films the replay; give --video FILE.mp4 too")
    if video is not None:
        _refuse_unwritable_video(video, speed)
    directory = RunDirectory(run_dir)
    spec = campaign_from_manifest(directory.read_manifest(), source=str(directory.manifest_path))
    if index >= spec.trials:
        raise InputError(f"--trial {index}: the campaign has trials 0..{spec.trials - 1}")
    chosen = plan(spec, strategies=[strategy])
    tasks = chosen.trial_tasks(index)  # that trial alone is drawn
    if len(tasks) > 1:
        labels = ", ".join(repr(t.strategy.label) for t in tasks)
        raise InputError(f"--strategy {strategy!r} names {len(tasks)} arms of this run; give one label: {labels}")
    filming = None if video is None else _filming(tasks[0], spec.limits.time_budget_s, camera, speed)
    task = dataclasses.replace(tasks[0], video=filming)  # only a replay asked to film one is filmed
    recorded, _ = directory.read_rows()  # a corrupt run is refused before anything replays
    result = run_trial(task, trace=trace)
    typer.echo(json.dumps(result.row, indent=2, sort_keys=True))
    for artifact in result.artifacts:
        if artifact.folder == "videos" and video is not None and task.video is not None:
            _write_video(video, artifact.data)
            frames = task.video.frames_for(result.row["time_s"])
            typer.echo(f"video: {video} ({frames} frames, {frames / 30:.1f} s at 30 fps, {task.video.speed:g}x real "
                       f"time, camera {task.video.camera or 'the scene default'})", err=True)  # fmt: skip
            continue
        typer.echo(f"{artifact.folder[:-1]}: {directory.write_artifact(artifact)}", err=True)
    if task.video is not None and not any(a.folder == "videos" for a in result.artifacts):
        typer.echo(f"no video: the trial ended before its strategy started ({result.row['reason']})", err=True)
    if any(a.folder != "videos" for a in result.artifacts):
        typer.echo(f"pih report {directory.path} draws it with the run's figures (trial-{index}-...png)", err=True)
    match = [r for r in recorded if r["trial"] == index and r["strategy"] == task.strategy.label]
    if not match:
        typer.echo("no recorded row for this trial to compare with", err=True)
        return
    differences = differing_fields(match[0], result.row)
    if differences:
        raise CheckFailed(f"replay differs from the recorded row in: {', '.join(differences)}")
    typer.echo("replay identical to the recorded row", err=True)


def _refuse_unwritable_video(video: Path, speed: float | None) -> None:
    """--video FILE.mp4 and --speed as `pih run trial` takes them, and the encoder installed: InputError if not."""
    import math

    from pih.errors import InputError
    from pih.video import require_encoder

    if video.suffix.lower() != ".mp4":
        raise InputError(f"--video {video}: the file must end in .mp4 (an H.264 MP4)")
    if video.is_dir() or not (video.parent if str(video.parent) else Path(".")).is_dir():
        raise InputError(f"--video {video}: {'a folder' if video.is_dir() else f'no folder {video.parent}'}; name an "
                         ".mp4 file in an existing folder")  # fmt: skip
    if speed is not None and not (math.isfinite(speed) and speed > 0):
        raise InputError(f"--speed {speed}: must be a positive number (0.25 plays four times slower)")
    require_encoder("--video")


def _filming(task: TrialTask, budget_s: float, camera: str | None, speed: float | None) -> VideoSpec:
    """The video --camera and --speed ask for, its camera checked against the trial's scene."""
    from pih.config.campaign import VideoSpec
    from pih.errors import InputError
    from pih.trial import scene_for
    from pih.video.cameras import choose_camera

    choose_camera(camera, task.scenario, scene_for(task.scenario).model, what="--camera")
    filming = VideoSpec(speed=1.0 if speed is None else speed, camera=camera)
    try:
        filming.refuse_too_long(budget_s, what="--speed")
    except ValueError as exc:
        raise InputError(str(exc)) from None
    return filming


def _write_video(video: Path, data: bytes) -> None:
    """Write the MP4 atomically (a temporary file beside it, renamed)."""
    import os

    from pih.errors import InputError

    tmp = video.with_name(video.name + ".tmp")
    try:
        tmp.write_bytes(data)
        os.replace(tmp, video)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise InputError(f"--video {video}: cannot write it ({exc.strerror or exc})") from None
