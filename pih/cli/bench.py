"""`pih bench`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from pih.cli.common import ConfigsOption, ModelsOption, exit_codes


@exit_codes
def bench(
    path: Annotated[
        Path, typer.Argument(metavar="CAMPAIGN", help="Campaign to measure (a file, or a shipped campaign's name).")
    ] = Path("spiral_60mm"),
    trials: Annotated[int, typer.Option(min=1, metavar="INTEGER", help="Trials to time.")] = 12,
    jobs: Annotated[int, typer.Option(min=2, metavar="INTEGER", help="Workers for the parallel comparison.")] = 2,
    configs: ConfigsOption = None,
    models: ModelsOption = None,
) -> None:
    """Measure speed: real-time factor, overhead over raw mj_step, and --jobs scaling.

    Example: pih bench spiral_60mm --trials 12
    """
    from pih.bench import bench_campaign
    from pih.config.project import find_campaign
    from pih.load import load_campaign

    spec = load_campaign(find_campaign(path, configs=configs), trials=trials, configs=configs, models=models)
    for line in bench_campaign(spec, jobs=jobs):
        typer.echo(line)
