"""`pih run campaign` and `pih run trial`."""

from __future__ import annotations

import datetime as dt
import json
from pathlib import Path
from typing import Annotated

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

from pih.campaign import (
    CampaignInterrupted,
    default_jobs,
    plan,
    rows_equal_except_wall,
    run_campaign,
    select_strategies,
)
from pih.cli.common import exit_codes, print_summary, stderr
from pih.errors import CheckFailed, InputError
from pih.report.build import build_report
from pih.spec import CampaignSpec, campaign_from_dict, load_campaign
from pih.store import RunDirectory
from pih.trial import run_trial, scene_for

app = typer.Typer(
    help="Run a campaign, or replay one trial of a run directory.\n\n"
    "Example: pih run campaign campaigns/quickstart.yaml",
    no_args_is_help=True,
)


def default_run_dir(spec: CampaignSpec) -> Path:
    stamp = dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    return Path("results") / spec.name / f"{stamp}-{spec.content_hash()[:8]}"


@app.command("campaign")
@exit_codes
def campaign(
    path: Annotated[Path, typer.Argument(help="Campaign YAML file.")],
    trials: Annotated[int | None, typer.Option(min=1, help="Override the campaign's trial count.")] = None,
    seed: Annotated[int | None, typer.Option(min=0, help="Override the campaign's seed.")] = None,
    jobs: Annotated[int, typer.Option(min=0, help="Worker processes; 0 means all cores.")] = 0,
    out: Annotated[Path | None, typer.Option(help="Run directory (default results/<campaign>/<time>-<hash>).")] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Finish the run in --out, skipping finished trials.")
    ] = False,
    strategy: Annotated[
        list[str] | None,
        typer.Option("--strategy", help="Run only this strategy (label or name); repeatable."),
    ] = None,
) -> None:
    """Run every trial of a campaign for every strategy, write the run directory, print the table.

    The last line of stdout is the run directory. Ctrl-C stops cleanly; --resume finishes the run.

    Example: pih run campaign campaigns/spiral_60mm.yaml --jobs 2
    """
    spec = load_campaign(path, trials=trials, seed=seed)
    if resume and out is None:
        raise InputError("--resume needs --out RUN_DIR: the run directory to finish")
    select_strategies(spec, strategy)
    run_dir = RunDirectory(out or default_run_dir(spec))
    scene_xml = scene_for(spec.scenario).spec.to_xml()
    progress = Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("successes {task.fields[successes]}"),
        TimeRemainingColumn(),
        console=stderr,
    )
    task_id = progress.add_task(spec.name, total=None, successes=0)
    successes = 0

    def on_start(total: int, done: list[dict]) -> None:
        nonlocal successes
        successes = sum(bool(r["success"]) for r in done)
        progress.update(task_id, total=total, completed=len(done), successes=successes)

    def on_row(row: dict) -> None:
        nonlocal successes
        successes += bool(row["success"])
        progress.update(task_id, advance=1, successes=successes)

    try:
        with progress:
            run_campaign(
                spec,
                run_dir,
                jobs=jobs or default_jobs(),
                strategies=strategy,
                resume=resume,
                campaign_file=str(path),
                scene_xml=scene_xml,
                on_start=on_start,
                on_row=on_row,
            )
    except CampaignInterrupted as exc:
        typer.echo(
            f"interrupted: {exc}. Resume with:\n  pih run campaign {path} --out {run_dir.path} --resume"
            + "".join(f" --strategy '{s}'" for s in strategy or [])
            + (f" --trials {trials}" if trials else "")
            + (f" --seed {seed}" if seed is not None else ""),
            err=True,
        )
        raise typer.Exit(130) from None
    report = build_report(run_dir)
    print_summary(report.summary, f"{spec.name}: {spec.trials} trials, seed {spec.seed}")
    typer.echo(str(run_dir.path))


@app.command("trial")
@exit_codes
def trial(
    run_dir: Annotated[Path, typer.Argument(help="A run directory written by `pih run campaign`.")],
    index: Annotated[int, typer.Option("--trial", min=0, help="Trial index inside the campaign.")],
    strategy: Annotated[str, typer.Option(help="Strategy label (or name) of the row to replay.")],
    trace: Annotated[bool, typer.Option("--trace", help="Save the time series to RUN_DIR/traces/.")] = False,
) -> None:
    """Replay one trial of a run directory from its manifest and check it reproduces the recorded row.

    Exits 1 if the replayed row differs from the recorded one (wall time aside).

    Example: pih run trial results/spiral_60mm/20261214-101500-1a2b3c4d --trial 3 --strategy spiral --trace
    """
    directory = RunDirectory(run_dir)
    spec = campaign_from_dict(directory.read_manifest()["campaign"], source=str(directory.manifest_path))
    if index >= spec.trials:
        raise InputError(f"--trial {index}: the campaign has trials 0..{spec.trials - 1}")
    tasks = [t for t in plan(spec, strategies=[strategy]) if t.trial == index]
    if len(tasks) > 1:
        labels = ", ".join(repr(t.strategy.label) for t in tasks)
        raise InputError(f"--strategy {strategy!r} names {len(tasks)} arms of this run; give one label: {labels}")
    task = tasks[0]
    row = run_trial(task, trace=trace)
    series = row.pop("_trace", None)
    typer.echo(json.dumps(row, indent=2, sort_keys=True))
    if series is not None:
        target = directory.write_trace(index, task.strategy.label, series.columns, series.rows)
        typer.echo(f"trace: {target}", err=True)
    recorded, _ = directory.read_rows()
    match = [r for r in recorded if r["trial"] == index and r["strategy"] == task.strategy.label]
    if not match:
        typer.echo("no recorded row for this trial to compare with", err=True)
        return
    differences = rows_equal_except_wall(match[0], row)
    if differences:
        raise CheckFailed(f"replay differs from the recorded row in: {', '.join(differences)}")
    typer.echo("replay identical to the recorded row", err=True)
