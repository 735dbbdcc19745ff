"""`pih report`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from pih.cli.common import exit_codes, print_summary


@exit_codes
def report(run_dir: Annotated[Path, typer.Argument(metavar="RUN_DIR", help="A run directory.")]) -> None:
    """Write summary.csv, report.md and the figures from a run directory's trials.jsonl and manifest.

    Reads only the run directory: no MuJoCo is loaded.

    Example: pih report results/quickstart/20261214-101500-1a2b3c4d
    """
    from pih.report.build import build_report
    from pih.store import RunDirectory

    directory = RunDirectory(run_dir)
    built = build_report(directory)
    if built.cut is not None:
        typer.echo(
            f"warning: the last line of {directory.trials_path} is cut short ({built.cut.describe()}; a killed run): "
            "it is left out here, and `pih run campaign ... --resume` reruns that trial",
            err=True,
        )
    print_summary(built.summary, str(directory.path))
    typer.echo(str(directory.path))
