"""What every command shares: the exit-code contract, the output consoles, and the shared options."""

from __future__ import annotations

import functools
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, ParamSpec, TypeVar

import typer
from rich.console import Console
from typer.core import TyperCommand

from pih.errors import CheckFailed, ExecutorFailed, InputError

if TYPE_CHECKING:
    import pandas as pd

P = ParamSpec("P")
R = TypeVar("R")

stdout = Console(highlight=False)
if not stdout.is_terminal:
    stdout.width = 200  # a piped or captured table keeps one line per strategy
stderr = Console(stderr=True, highlight=False)


def _folder_option(flag: str, help_text: str) -> Any:
    return Annotated[Path | None, typer.Option(flag, metavar="DIR", help=help_text)]


def _configs_option(above: str) -> Any:
    return _folder_option(
        "--configs",
        f"The configs/ folder fragments come from (default: $PIH_CONFIGS, else the nearest configs/ above {above}, "
        "else the shipped one).",
    )


ConfigsOption = _configs_option("the campaign file")
TrainingConfigsOption = _configs_option("the training file")
ListConfigsOption = _folder_option(
    "--configs",
    "The configs/ folder to list (default: $PIH_CONFIGS, else the project the current directory is in, else the "
    "shipped one).",
)
JobsOption = Annotated[int, typer.Option(min=0, metavar="INTEGER", help="Worker processes; 0 means all cores.")]
ExecutorOption = Annotated[
    str | None, typer.Option(metavar="NAME", help="Executor (serial, process, dask); default: by --jobs.")
]
AddressOption = Annotated[
    str | None,
    typer.Option(
        metavar="URL",
        help="With --executor dask: the scheduler of a running cluster (tcp://HOST:8786), whose workers run "
        "the trials (--jobs is then unused); tls://HOST:8786 connects with the TLS settings of the dask config "
        "(docs/cluster.md); without it, a LocalCluster of --jobs workers.",
    ),
]
ModelsOption = _folder_option(
    "--models",
    "The folder model files are named in (default: $PIH_MODELS, else the project's models/).",
)
TrustPicklesOption = Annotated[
    bool,
    typer.Option(
        "--trust-pickles",
        help="Load old .joblib model files, which are pickles and run whatever code they hold: only for files "
        "you made or trust (retrain with `pih train` for .skops files). Sets $PIH_TRUST_PICKLES=1 for the "
        "worker processes; a remote Dask worker needs it set itself.",
    ),
]


def trust_pickles(trusted: bool) -> None:
    """With --trust-pickles: warn, and let this process and every worker it starts load pickled model files
    (through the environment, which the process pool's fork server and a LocalCluster's workers inherit; call
    this before anything starts them)."""
    if not trusted:
        return
    import os

    from pih.learn.artifact import TRUST_PICKLES_ENV

    os.environ[TRUST_PICKLES_ENV] = "1"
    stderr.print(
        "warning: --trust-pickles: .joblib model files are pickles, which run whatever code they hold when "
        "loaded; pass it only for files you made or trust"
    )


class ClickStyleCommand(TyperCommand):
    """Help in Click's style: arguments named by their metavar (`pih run campaign [OPTIONS] CAMPAIGN`), not
    Typer's `{CAMPAIGN}` and `CAMPAIGN <path>`."""

    def collect_usage_pieces(self, ctx: typer.Context) -> list[str]:
        pieces = [self.options_metavar] if self.options_metavar else []
        for param in self.get_params(ctx):
            if param.param_type_name == "argument":
                name = (param.metavar or param.name or "").upper()
                pieces.append(name if param.required else f"[{name}]")
        return pieces

    def format_options(self, ctx: typer.Context, formatter) -> None:
        arguments = [((p.metavar or p.name or "").upper(), getattr(p, "help", None) or "")
                     for p in self.get_params(ctx) if p.param_type_name == "argument"]  # fmt: skip
        options = [r for p in self.get_params(ctx) if p.param_type_name == "option" and (r := p.get_help_record(ctx))]
        for title, records in (("Arguments", arguments), ("Options", options)):
            if records:
                with formatter.section(title):
                    formatter.write_dl(records)


def exit_codes(fn: Callable[P, R]) -> Callable[P, R]:
    """Map InputError to exit 2, CheckFailed and ExecutorFailed to exit 1 (each with its message on stderr), Ctrl-C
    to 130."""

    @functools.wraps(fn)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        try:
            return fn(*args, **kwargs)
        except InputError as exc:
            typer.echo(f"error: {exc}", err=True)
            raise typer.Exit(2) from None
        except CheckFailed as exc:
            typer.echo(f"check failed: {exc}", err=True)
            raise typer.Exit(1) from None
        except ExecutorFailed as exc:
            typer.echo(f"error: {exc}", err=True)
            raise typer.Exit(1) from None
        except KeyboardInterrupt:
            typer.echo("interrupted", err=True)
            raise typer.Exit(130) from None
        except typer.Exit:
            raise  # the command chose its exit code and said why
        except Exception:
            from pih.cli import interrupted

            if not interrupted():  # a Ctrl-C can surface as another error (ImportError from a compiled module)
                raise
            typer.echo("interrupted", err=True)
            raise typer.Exit(130) from None

    return wrapper


def print_summary(summary: pd.DataFrame, title: str) -> None:
    """The report table on stdout, one line per strategy, with what its times mean."""
    from rich.table import Table
    from rich.text import Text

    from pih.report.markdown import TIMES_NOTE, summary_table

    table = Table(title=title, title_justify="left", caption=f"{TIMES_NOTE[0].upper()}{TIMES_NOTE[1:]}.",
                  caption_justify="left")  # fmt: skip
    header, rows = summary_table(summary)
    for column in header:
        table.add_column(column, justify="left" if column == "strategy" else "right")
    for cells in rows:
        table.add_row(*(Text(c) for c in cells))
    stdout.print(table)
