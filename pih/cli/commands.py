"""The Typer app: every command, registered here; their heavy imports happen inside them."""

from __future__ import annotations

from typing import Annotated

import typer
import typer.core

import pih
from pih.cli import bench, check, compare, listing, report, reproduce, run, schema, sensitivity, train, validate
from pih.cli.common import ClickStyleCommand

# `pih --help` lists the commands in the order a user meets them: run, look at, check, then the tools around.
WORKFLOW = (
    "run", "reproduce", "report", "check", "compare", "sensitivity", "validate", "list", "train", "bench", "schema"
)  # fmt: skip


class WorkflowGroup(typer.core.TyperGroup):
    """The top-level command group, listing its commands in WORKFLOW order (others after, by name)."""

    def list_commands(self, ctx: typer.Context) -> list[str]:
        return sorted(self.commands, key=lambda n: (WORKFLOW.index(n) if n in WORKFLOW else len(WORKFLOW), n))


app = typer.Typer(
    cls=WorkflowGroup,
    name="pih",
    help=(
        "Run peg-in-hole search strategies through randomized MuJoCo campaigns and compare them with the papers.\n\n"
        "Example: pih run campaign quickstart --jobs 2"
    ),
    no_args_is_help=True,
    add_completion=False,
    rich_markup_mode=None,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"pih {pih.__version__}")
        raise typer.Exit()


@app.callback()
def _options(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Print pih's version and exit.")
    ] = False,
) -> None:
    """Run peg-in-hole search strategies through randomized MuJoCo campaigns."""


app.add_typer(run.app, name="run", short_help="Run a campaign, or replay one trial of a run directory.")
app.command(
    "reproduce", short_help="Reproduce a paper: train, run its campaigns, compare each headline.", cls=ClickStyleCommand
)(reproduce.reproduce)
app.command(
    "sensitivity", short_help="Screen what a campaign's results hinge on (Morris, SALib).", cls=ClickStyleCommand
)(sensitivity.sensitivity)
app.command(
    "report", short_help="Rebuild summary.csv, report.md and figures of a run directory.", cls=ClickStyleCommand
)(report.report)
app.command(
    "validate", short_help="Check campaign files and their fragments without running them.", cls=ClickStyleCommand
)(validate.validate)
app.command("list", short_help="List strategies, scenarios or campaigns.", cls=ClickStyleCommand)(listing.list_items)
app.command(
    "train", short_help="Collect an F/T dataset in simulation and train the classifiers.", cls=ClickStyleCommand
)(train.train)
app.command("bench", short_help="Measure speed: real-time factor, overhead, --jobs scaling.", cls=ClickStyleCommand)(
    bench.bench
)
app.command("schema", short_help="Print the JSON Schema of campaign files, for editors.", cls=ClickStyleCommand)(
    schema.schema
)
app.command(
    "check",
    short_help="Check a campaign's run against its expect: block (exit 1 when one falls outside).",
    cls=ClickStyleCommand,
)(check.check)
app.command(
    "compare",
    short_help="Compare two runs of one campaign trial by trial (paired, same starts).",
    cls=ClickStyleCommand,
)(compare.compare)
