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
    executor: Annotated[
        str | None,
        typer.Option(
            metavar="NAME",
            help="process (the default: the physics figures and --jobs scaling), or dask: the Dask executor's "
            "per-task overhead against the process pool, trials/s on 1 and --jobs workers, scheduler memory.",
        ),
    ] = None,
    configs: ConfigsOption = None,
    models: ModelsOption = None,
) -> None:
    """Measure speed: real-time factor, overhead over raw mj_step, and --jobs scaling; or with --executor dask,
    what the Dask executor costs.

    With --executor dask (the dask extra), the Dask executor's figures instead: `pih bench quickstart
    --executor dask`.

    Example: pih bench quickstart --trials 2
    """
    from pih.bench import bench_campaign, bench_dask
    from pih.config.project import find_campaign
    from pih.errors import InputError
    from pih.load import load_campaign

    if executor not in (None, "process", "dask"):
        raise InputError(f"--executor {executor!r}: the bench measures process (the default) or dask")
    if executor == "dask":
        from pih.run.dask_executor import require_distributed

        require_distributed()  # before the process pool's half of the measurement
    spec = load_campaign(find_campaign(path, configs=configs), trials=trials, configs=configs, models=models)
    lines = bench_dask(spec, jobs=jobs) if executor == "dask" else bench_campaign(spec, jobs=jobs)
    for line in lines:
        typer.echo(line)
