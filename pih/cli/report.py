"""`pih report`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from pih.cli.common import exit_codes, print_summary
from pih.report.build import build_report
from pih.store import RunDirectory


@exit_codes
def report(run_dir: Annotated[Path, typer.Argument(help="A run directory.")]) -> None:
    """Write summary.csv and report.md from a run directory's trials.jsonl and print the table.

    Example: pih report results/spiral_60mm/20261214-101500-1a2b3c4d
    """
    directory = RunDirectory(run_dir)
    built = build_report(directory)
    if built.truncated:
        typer.echo(
            f"warning: the last line of {directory.trials_path} is cut short (a killed run); "
            "it is left out here and rerun by --resume",
            err=True,
        )
    print_summary(built.summary, str(directory.path))
    typer.echo(str(directory.path))
