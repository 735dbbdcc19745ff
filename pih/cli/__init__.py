"""The `pih` command: a Typer app with one module per command group."""

from __future__ import annotations

import typer

from pih.cli import bench, listing, report, run, train, validate

app = typer.Typer(
    name="pih",
    help=(
        "Run peg-in-hole search strategies through randomized MuJoCo campaigns and compare them with the papers.\n\n"
        "Example: pih run campaign campaigns/quickstart.yaml"
    ),
    no_args_is_help=True,
    add_completion=False,
    rich_markup_mode=None,
)
app.add_typer(run.app, name="run")
app.command("report")(report.report)
app.command("validate")(validate.validate)
app.command("list")(listing.list_items)
app.command("train")(train.train)
app.command("bench")(bench.bench)


def main() -> None:
    app()
