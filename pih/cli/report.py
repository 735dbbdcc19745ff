"""`pih report`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from pih.cli.common import exit_codes, print_summary


@exit_codes
def report(
    run_dir: Annotated[Path, typer.Argument(metavar="RUN_DIR", help="A run directory.")],
    latex: Annotated[
        bool,
        typer.Option(
            "--latex",
            help="Also write each table of report.md as LaTeX (booktabs) into RUN_DIR/tables/<name>.tex, with "
            "tables/tables.tex to preview them.",
        ),
    ] = False,
) -> None:
    """Write summary.csv, report.md and the figures from a run directory's trials.jsonl and manifest.

    Reads only the run directory: no MuJoCo is loaded. With --latex, every table of report.md (the summary and
    each paper's tables, the paper's column beside the simulated one) is also written for \\input into a paper.

    Example: pih report results/quickstart/20261214-101500-1a2b3c4d --latex
    """
    from pih.report.build import build_report
    from pih.store import RunDirectory

    directory = RunDirectory(run_dir)
    built = build_report(directory, latex=latex)
    if built.cut is not None:
        typer.echo(
            f"warning: the last line of {directory.trials_path} is cut short ({built.cut.describe()}; a killed run): "
            "it is left out here, and `pih run campaign ... --resume` reruns that trial",
            err=True,
        )
    print_summary(built.summary, str(directory.path))
    if built.latex:
        typer.echo(
            f"LaTeX: {len(built.latex)} tables in {built.latex[0].parent} (\\input each; tables.tex previews them)"
        )
    typer.echo(str(directory.path))
