"""`pih sensitivity`: what a campaign's headline results hinge on. A Morris screening (SALib's design) of the
factors a factors file names, run as one campaign whose variants are the design's points (any executor, a Dask
cluster, `--resume`), then screened metric by metric (pih.report.sensitivity)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from pih.cli.common import (
    AddressOption,
    ConfigsOption,
    ExecutorOption,
    JobsOption,
    ModelsOption,
    exit_codes,
    stderr,
)

if TYPE_CHECKING:
    from pih.config.campaign import CampaignSpec
    from pih.config.sensitivity import Design, SensitivitySpec
    from pih.store import RunDirectory

RUN = "run"  # the screening's run directory, inside --out


@exit_codes
def sensitivity(
    path: Annotated[Path, typer.Argument(metavar="CAMPAIGN", help="Campaign YAML file, or a shipped campaign's name.")],
    factors: Annotated[
        Path | None,
        typer.Option(metavar="FILE", help="Factors file (default: configs/sensitivity/<campaign>.yaml)."),
    ] = None,
    out: Annotated[
        Path | None,
        typer.Option(metavar="DIR", help="Folder for its run and report (default: results/sensitivity/<campaign>)."),
    ] = None,
    resume: Annotated[bool, typer.Option("--resume", help="Finish a stopped screening in --out.")] = False,
    dry_run: Annotated[
        bool, typer.Option("--dry-run", help="Check the factors and say how many trials it would run; run nothing.")
    ] = False,
    jobs: JobsOption = 0,
    executor: ExecutorOption = None,
    address: AddressOption = None,
    configs: ConfigsOption = None,
    models: ModelsOption = None,
) -> None:
    """Screen what a campaign's results hinge on: Morris elementary effects of every factor in the factors file,
    on paired starts, and DIR/sensitivity.md with μ*, σ and their intervals per headline metric and a figure each.

    The last line of stdout is sensitivity.md. Ctrl-C stops cleanly; --resume finishes the screening.

    \b
    Examples:
    pih sensitivity layered_p_phase --dry-run
    pih sensitivity car_vertical --factors my_factors.yaml --jobs 2
    """
    from pih.config.project import find_campaign
    from pih.errors import InputError

    if address is not None and executor is None:
        raise InputError(f"--address {address}: names a cluster's scheduler; it needs --executor dask")
    plan = plan_screening(find_campaign(path, configs=configs), factors=factors, out=out, configs=configs,
                          models=models)  # fmt: skip
    if dry_run:
        typer.echo(plan.describe())
        typer.echo(f"what it costs on this machine, before running it: pih bench {plan.path} (per trial) x "
                   f"{plan.campaign.row_count()}")  # fmt: skip
        return
    if resume and not plan.run_dir.exists():
        raise InputError(f"--out {plan.folder}: no screening to resume ({plan.run_dir.path} has no run)")
    if not resume and plan.run_dir.exists():
        raise InputError(f"--out {plan.folder}: holds a screening already; finish it with --resume, or choose another")
    typer.echo(run_screening(plan, jobs=jobs, executor=executor, address=address, resume=resume))


@dataclass(frozen=True)
class ScreeningPlan:
    """A screening ready to run: the campaign file, its factors, SALib's design, the derived campaign, where it
    goes, and what is printed beside pih's values."""

    path: Path
    factors: Path
    spec: SensitivitySpec
    design: Design
    campaign: CampaignSpec
    defaults: list[float]
    paper: dict[str, dict[str, float]]
    folder: Path
    configs: Path | None
    models: Path | None

    @property
    def run_dir(self) -> RunDirectory:
        from pih.store import RunDirectory

        return RunDirectory(self.folder / RUN)

    def describe(self) -> str:
        name = self.campaign.name.removesuffix(".sensitivity")
        return (f"{name}: {len(self.spec.factors)} factors, {self.design.points} points ({self.spec.trajectories} "
                f"trajectories) and pih's own values, {len(self.campaign.strategies)} strategies x {self.spec.trials} "
                f"starts: {self.campaign.row_count()} trial rows into {self.run_dir.path}")  # fmt: skip


def plan_screening(path: Path, *, factors: Path | None, out: Path | None, configs: Path | None,
                   models: Path | None, trials: int | None = None) -> ScreeningPlan:  # fmt: skip
    """Load the campaign and its factors file (default: configs/sensitivity/<campaign>.yaml), make SALib's design
    and the screening's campaign (`trials`: fewer starts per point, a quick look)."""
    from pih.config.sensitivity import default_factors_file, load_sensitivity, morris_design
    from pih.load import load_campaign
    from pih.report.sensitivity import paper_figures
    from pih.run.sensitivity import default_values, screening_campaign

    base = load_campaign(path, configs=configs, models=models)
    factors = factors or default_factors_file(path, base.name, configs=configs)
    spec = load_sensitivity(factors)
    if trials is not None:
        spec = spec.model_copy(update={"trials": min(trials, spec.trials)})
    design = morris_design(spec)
    campaign = screening_campaign(path, spec, design, factors_file=factors, configs=configs, models=models)
    defaults = default_values(path, spec, factors_file=factors, configs=configs, models=models)
    reference = base.reference.model_dump(mode="json") if base.reference else None
    paper = paper_figures(reference, [s.label for s in campaign.strategies], spec.variant)
    folder = out or Path("results") / "sensitivity" / base.name
    return ScreeningPlan(path, factors, spec, design, campaign, defaults, paper, folder, configs, models)


def run_screening(plan: ScreeningPlan, *, jobs: int, executor: str | None, address: str | None,
                  resume: bool) -> Path:  # fmt: skip
    """Run (or finish) the screening's campaign, then screen it: the path of its sensitivity.md."""
    from pih.cli.launch import new_run_files
    from pih.cli.progress import TrialProgress
    from pih.errors import ExecutorFailed
    from pih.report.sensitivity import write_sensitivity
    from pih.report.view import RunView
    from pih.run.executors import default_jobs
    from pih.run.runner import CampaignInterrupted, run_campaign

    run_dir = plan.run_dir
    manifest, scene_xml = (None, None) if resume else new_run_files(plan.campaign, plan.path, configs=plan.configs,
                                                                    models=plan.models)  # fmt: skip
    progress = TrialProgress(plan.campaign.name)
    try:
        run_campaign(plan.campaign, run_dir, jobs=jobs or default_jobs(), executor=executor,
                     executor_options={"address": address} if address is not None else None, resume=resume,
                     manifest=manifest, scene_xml=scene_xml, on_start=progress.on_start, on_row=progress.on_row,
                     on_notice=lambda message: stderr.print(f"warning: {message}"))  # fmt: skip
    except (CampaignInterrupted, ExecutorFailed) as exc:
        progress.stop()
        again = f"pih sensitivity {plan.path} --factors {plan.factors} --out {plan.folder} --resume"
        if isinstance(exc, ExecutorFailed) and not exc.resumable:
            raise
        if isinstance(exc, ExecutorFailed):
            raise ExecutorFailed(f"{exc}. Resume with:\n  {again}") from None
        typer.echo(f"interrupted: {exc}. Resume with:\n  {again}", err=True)
        raise typer.Exit(130) from None
    progress.stop()
    view = RunView(run_dir.read_manifest(), run_dir.read_rows()[0])
    return write_sensitivity(plan.folder, view, plan.spec, plan.design, plan.defaults, factors_file=str(plan.factors),
                             run=str(run_dir.path), paper=plan.paper)  # fmt: skip
