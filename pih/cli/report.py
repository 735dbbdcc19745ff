"""`pih report`."""

from __future__ import annotations

from contextlib import nullcontext
from pathlib import Path
from typing import Annotated

import typer

from pih.cli.common import exit_codes, print_summary


@exit_codes
def report(
    run_dirs: Annotated[
        list[Path],
        typer.Argument(metavar="RUN_DIR...", help="A run directory, or several of one campaign family (with --html)."),
    ],
    latex: Annotated[
        bool,
        typer.Option(
            "--latex",
            help="Also write each table of report.md as LaTeX (booktabs) into RUN_DIR/tables/<name>.tex, with "
            "tables/tables.tex to preview them.",
        ),
    ] = False,
    html: Annotated[
        Path | None,
        typer.Option(
            "--html",
            metavar="FILE",
            help="Also write one page over every RUN_DIR (variants of a sweep in one run, or several campaigns of one "
            "paper): per arm, the success rate and mean time with their intervals in one table, and one chart "
            "against the variable the variants sweep.",
        ),
    ] = None,
    check_figures: Annotated[
        bool,
        typer.Option(
            "--check-figures",
            help="Also check every figure for what a reader would notice (overlapping or clipped text, an axis "
            "without a unit, a legend over data, data cut off, a tick label that is not a plain number): each "
            "problem is printed, and any makes the exit status 1.",
        ),
    ] = False,
) -> None:
    """Write summary.csv, report.md, the figures and report.html from a run directory's trials.jsonl and manifest.

    Reads only the run directories: no MuJoCo is loaded. report.html is one offline page (no network, no server)
    with report.md's tables, the captioned figures, interactive charts, and every trial with its replay command.
    With --latex, every table of report.md (the summary and each paper's tables, the paper's column beside the
    simulated one) is also written for \\input into a paper. Several RUN_DIRs each get their report; --html FILE
    puts their headline numbers on one page.

    \b
    Examples:
    pih report results/quickstart/20261214-101500-1a2b3c4d --latex
    pih report results/quickstart/20261214-101500-1a2b3c4d --check-figures
    pih report --html runs.html results/quickstart/20261214-101500-1a2b3c4d results/quickstart/20261215-093000-5e6f7a8b
    """
    from pih.errors import InputError
    from pih.report.build import build_report
    from pih.report.figure_file import checking_figures
    from pih.store import RunDirectory

    directories = [RunDirectory(path) for path in run_dirs]
    for directory in directories:  # every one is read before any report is written
        directory.read_manifest()
    if html is not None and html.is_dir():
        raise InputError(f"--html {html}: a folder; name the page's file (e.g. {html / 'runs.html'})")
    built_reports = []
    problems = 0
    for directory in directories:
        with checking_figures() if check_figures else nullcontext():
            built = build_report(directory, latex=latex)
        built_reports.append(built)
        for figure in built.figures if check_figures else []:
            for problem in figure.problems:
                typer.echo(f"figure {directory.path / figure.name}: {problem}", err=True)
                problems += 1
        if built.cut is not None:
            typer.echo(
                f"warning: the last line of {directory.trials_path} is cut short ({built.cut.describe()}; a killed "
                "run): it is left out here, and `pih run campaign ... --resume` reruns that trial",
                err=True,
            )
        print_summary(built.summary, str(directory.path))
        if built.latex:
            typer.echo(
                f"LaTeX: {len(built.latex)} tables in {built.latex[0].parent} (\\input each; tables.tex previews them)"
            )
    if html is not None:
        from pih.config.editing import write_atomically
        from pih.report.html_family import FamilyRun, family_page

        runs = [FamilyRun(d.path, b.view) for d, b in zip(directories, built_reports, strict=True)]
        html.parent.mkdir(parents=True, exist_ok=True)
        write_atomically(html, family_page(runs, html))
        typer.echo(f"HTML: {html}", err=True)
    for directory in directories:
        typer.echo(str(directory.path))
    if problems:
        typer.echo(f"{problems} figure problem(s): see above", err=True)
        raise typer.Exit(1)
