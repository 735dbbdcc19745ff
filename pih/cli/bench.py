"""`pih bench`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from pih.bench import bench_campaign
from pih.cli.common import exit_codes


@exit_codes
def bench(
    path: Annotated[Path, typer.Argument(help="Campaign to measure.")] = Path("campaigns/spiral_60mm.yaml"),
    trials: Annotated[int, typer.Option(min=1, help="Trials to time.")] = 12,
    jobs: Annotated[int, typer.Option(min=2, help="Workers for the parallel comparison.")] = 2,
) -> None:
    """Measure speed: real-time factor, overhead over raw mj_step, and --jobs scaling.

    Example: pih bench campaigns/spiral_60mm.yaml --trials 12
    """
    for line in bench_campaign(path, trials=trials, jobs=jobs):
        typer.echo(line)
