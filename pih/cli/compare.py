"""`pih compare`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from pih.cli.common import exit_codes


@exit_codes
def compare(
    run_a: Annotated[Path, typer.Argument(metavar="RUN_A", help="The run to compare against (before a change).")],
    run_b: Annotated[Path, typer.Argument(metavar="RUN_B", help="The run compared (after it).")],
    csv: Annotated[bool, typer.Option("--csv", help="Print one CSV row per arm instead of Markdown.")] = False,
    html: Annotated[
        Path | None,
        typer.Option(
            "--html",
            metavar="FILE",
            help="Also write the comparison as one offline page: both runs' tables side by side, the paired tests, "
            "and the flipped trials with the command that replays each in either run.",
        ),
    ] = None,
) -> None:
    """Compare two runs of one campaign trial by trial, on the starts they share: success rates with McNemar's
    exact p-value, mean-time difference with a paired bootstrap interval, and the trials whose outcome flipped
    (with the command that replays each).

    Reads only the two run directories: no MuJoCo is loaded.

    \b
    Examples (two run directories `pih run campaign quickstart` printed):
    pih compare results/quickstart/20261214-101500-1a2b3c4d results/quickstart/20261215-093000-5e6f7a8b
    pih compare --html cmp.html results/quickstart/20261214-101500-1a2b3c4d results/quickstart/20261215-093000-5e6f7a8b
    """
    from pih.errors import InputError
    from pih.report.compare import compare_runs, comparison_frame, comparison_markdown
    from pih.report.view import RunView
    from pih.store import RunDirectory

    views = []
    for path in (run_a, run_b):
        directory = RunDirectory(path)
        rows, cut = directory.read_rows()
        if cut is not None:
            typer.echo(f"warning: {directory.trials_path}: the last line is cut short; it is left out", err=True)
        views.append(RunView(directory.read_manifest(), rows))
    result = compare_runs(*views)
    if result.campaign_changes:  # said first, whatever the format: the reader must know what is being compared
        shown = "; ".join(result.campaign_changes[:6]) + (" ..." if len(result.campaign_changes) > 6 else "")
        typer.echo(f"note: the two runs' campaigns differ besides the seed: {shown}", err=True)
    for name, status in result.unfinished.items():
        run = run_a if name == "A" else run_b
        typer.echo(f"warning: {run} is not finished (status {status}); compared on its rows so far", err=True)
    if not any(arm.paired for arm in result.arms):
        raise InputError(
            f"{run_a} and {run_b} share no trial with the same start (arms in common: "
            f"{', '.join(a.label for a in result.arms) or 'none'}); compare two runs of one campaign and seed"
        )
    if html is not None:
        from pih.config.editing import write_atomically
        from pih.report.html_compare import compare_page

        if html.is_dir():
            raise InputError(f"--html {html}: a folder; name the page's file (e.g. {html / 'compare.html'})")
        html.parent.mkdir(parents=True, exist_ok=True)
        write_atomically(html, compare_page(result, *views, run_a=run_a, run_b=run_b, out=html))
        typer.echo(f"HTML: {html}", err=True)
    if csv:
        typer.echo(comparison_frame(result).to_csv(index=False), nl=False)
    else:
        typer.echo(comparison_markdown(result, run_a=str(run_a), run_b=str(run_b)), nl=False)
