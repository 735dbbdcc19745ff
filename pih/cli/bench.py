"""`pih bench`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from pih.cli.common import ConfigsOption, ModelsOption, exit_codes


@exit_codes
def bench(
    path: Annotated[
        Path | None,
        typer.Argument(metavar="CAMPAIGN", help="Campaign to measure (a file, or a shipped campaign's name)."),
    ] = None,
    trials: Annotated[int, typer.Option(min=1, metavar="INTEGER", help="Trials to time.")] = 12,
    jobs: Annotated[int, typer.Option(min=2, metavar="INTEGER", help="Workers for the parallel comparison.")] = 2,
    executor: Annotated[
        str | None,
        typer.Option(
            metavar="NAME",
            help="process (the default: the physics figures and --jobs scaling), or dask: the Dask executor's "
            "per-task overhead against the process pool, trials/s on 1 and --jobs workers, scheduler memory.",
        ),
    ] = None,
    every: Annotated[
        bool,
        typer.Option(
            "--all",
            help="Predict what every paper's reproduction costs (`pih reproduce all`): per "
            "campaign its simulated seconds, real-time factor and wall time on --jobs cores, from the first "
            "--sample trials of each arm.",
        ),
    ] = False,
    sample: Annotated[int, typer.Option(min=1, metavar="K", help="With --all: trials timed per arm.")] = 2,
    configs: ConfigsOption = None,
    models: ModelsOption = None,
) -> None:
    """Measure speed: real-time factor, overhead over raw mj_step, and --jobs scaling; or with --executor dask,
    what the Dask executor costs.

    With --executor dask (the dask extra), the Dask executor's figures instead: `pih bench quickstart
    --executor dask`.

    With --all, what each paper's reproduction will cost on --jobs cores, before running it: the first --sample
    trials of every arm of every campaign are timed, one to a core, and scaled to the campaign's size (training is
    not included): `pih bench --all` (about 2½ min on 2 cores at the default 2 trials per arm).

    Example: pih bench quickstart --trials 2
    """
    from pih.bench import bench_campaign, bench_dask
    from pih.config.project import find_campaign
    from pih.errors import InputError
    from pih.load import load_campaign

    if every:
        if path is not None:
            raise InputError(f"--all predicts every paper's campaigns; drop {path} or --all")
        _predict_papers(sample=sample, jobs=jobs, configs=configs, models=models)
        return
    path = path or Path("spiral_60mm")
    if executor not in (None, "process", "dask"):
        raise InputError(f"--executor {executor!r}: the bench measures process (the default) or dask")
    if executor == "dask":
        from pih.run.dask_executor import require_distributed

        require_distributed()  # before the process pool's half of the measurement
    spec = load_campaign(find_campaign(path, configs=configs), trials=trials, configs=configs, models=models)
    lines = bench_dask(spec, jobs=jobs) if executor == "dask" else bench_campaign(spec, jobs=jobs)
    for line in lines:
        typer.echo(line)


def _predict_papers(*, sample: int, jobs: int, configs: Path | None, models: Path | None) -> None:
    """One line per campaign and a total per paper and for all: simulated seconds, real-time factor on one core,
    predicted wall time on `jobs` cores."""
    from pih.config.paper import ALL, load_papers
    from pih.config.project import find_campaign
    from pih.errors import InputError
    from pih.load import load_campaign
    from pih.report.cells import duration_text
    from pih.run.estimate import estimate_campaigns

    papers = load_papers([ALL], configs=configs)
    specs, unloadable = {}, {}
    for paper, _ in papers:
        for name in paper.campaigns:
            try:  # a missing model: its arms are reported unestimated
                specs[name] = load_campaign(find_campaign(Path(name), configs=configs), configs=configs,
                                            models=models, warnings=[])  # fmt: skip
            except InputError as exc:  # e.g. the base install, without the square stage's vision extra
                unloadable[name] = str(exc).splitlines()[0]
    estimates = {e.name: e for e in estimate_campaigns(list(specs.values()), sample=sample, jobs=jobs)}
    grand, grand_partial = 0.0, False
    for paper, _ in papers:
        total, partial = 0.0, False
        for name in paper.campaigns:
            if name in unloadable:
                partial = True
                typer.echo(f"paper {paper.paper}: {name}: not estimated ({unloadable[name]})")
                continue
            estimate = estimates[specs[name].name]
            total += estimate.wall_s(jobs)
            partial |= not estimate.complete
            rtf = estimate.real_time_factor
            typer.echo(
                f"paper {paper.paper}: {name}: {estimate.rows} rows, {estimate.simulated_s:,.0f} simulated s, "
                f"real-time factor {rtf:.2f} on one core, {duration_text(estimate.wall_s(jobs))} on {jobs} cores"
                if rtf is not None
                else f"paper {paper.paper}: {name}: {estimate.rows} rows, no estimate"
            )
            for arm in estimate.arms:
                if arm.wall_s_per_trial is None:
                    typer.echo(f"  {arm.label}: not estimated ({arm.problem}); the total leaves its trials out")
        grand, grand_partial = grand + total, grand_partial or partial
        at_least = _at_least(partial)
        typer.echo(f"paper {paper.paper}: {at_least}{duration_text(total)} on {jobs} cores, training not included")
    typer.echo(
        f"all papers: {_at_least(grand_partial)}{duration_text(grand)} on {jobs} cores, from {sample} trial(s) "
        "per arm timed on one core each (training, pool start-up and the last worker's tail not included)"
    )


def _at_least(partial: bool) -> str:
    return "at least " if partial else ""
