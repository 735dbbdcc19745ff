"""What every command shares: the exit-code contract and the output consoles."""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import ParamSpec, TypeVar

import pandas as pd
import typer
from rich.console import Console
from rich.table import Table
from rich.text import Text

from pih.errors import CheckFailed, InputError
from pih.report.markdown import summary_table

P = ParamSpec("P")
R = TypeVar("R")

stdout = Console(highlight=False)
if not stdout.is_terminal:
    stdout.width = 200  # a piped or captured table keeps one line per strategy
stderr = Console(stderr=True, highlight=False)


def exit_codes(fn: Callable[P, R]) -> Callable[P, R]:
    """Map InputError to exit 2 and CheckFailed to exit 1, each with its message on stderr."""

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

    return wrapper


def print_summary(summary: pd.DataFrame, title: str) -> None:
    """The report table on stdout, one line per strategy."""
    table = Table(title=title, title_justify="left")
    header, rows = summary_table(summary)
    for column in header:
        table.add_column(column, justify="left" if column == "strategy" else "right")
    for cells in rows:
        table.add_row(*(Text(c) for c in cells))
    stdout.print(table)
