"""`pih list`."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from pih.cli.common import ListConfigsOption, exit_codes


class Kind(StrEnum):
    strategies = "strategies"
    scenarios = "scenarios"
    campaigns = "campaigns"


@exit_codes
def list_items(
    kind: Annotated[Kind, typer.Argument(metavar="KIND", help="strategies, scenarios or campaigns.")],
    configs: ListConfigsOption = None,
) -> None:
    """List registered strategies (with their parameters), scenario fragments, or campaign files.

    Scenarios and campaigns come from --configs (or $PIH_CONFIGS), else the project the current directory is
    in, else the campaigns and configs pih ships; the first line says which. Exit 2 if there are none.

    Example: pih list campaigns
    """
    if kind is Kind.strategies:
        _list_strategies()
    else:
        _list_files(kind, configs)


def _list_strategies() -> None:
    from pih.errors import InputError
    from pih.strategies import STRATEGIES

    ambiguous = STRATEGIES.ambiguous()
    for name in STRATEGIES.names():
        if name in ambiguous:
            typer.echo(f"{name}: AMBIGUOUS, offered by {ambiguous[name]}; campaigns using it are refused")
            continue
        try:
            cls = STRATEGIES.get(name)
        except InputError as exc:
            typer.echo(f"{name}: UNUSABLE: {exc}")
            continue
        needs = f", needs {', '.join(sorted(cls.needs))}" if cls.needs else ""
        typer.echo(f"{name}: {_first_line(cls.__doc__)}  [{cls.__module__}; drives a {cls.robot}{needs}]")
        for field, info in cls.Params.model_fields.items():
            typer.echo(f"    {field} = {'(required)' if info.is_required() else repr(info.default)}")


def _list_files(kind: Kind, configs: Path | None) -> None:
    import yaml

    from pih.config.project import listed_project
    from pih.errors import InputError

    project, looked = listed_project(configs=configs)
    folder = project.fragments("scenario") if kind is Kind.scenarios else project.campaigns
    files = sorted(folder.glob("*.yaml"))
    if not files:
        raise InputError(f"no {kind.value} found in {folder} (looked in: {', '.join(map(str, looked))})")
    typer.echo(f"{kind.value} in {folder}:")
    for file in files:
        try:
            data = yaml.safe_load(file.read_text()) or {}
        except yaml.YAMLError:
            data = {}
        description = " ".join(str(data.get("description", "")).split()) if isinstance(data, dict) else ""
        if kind is Kind.scenarios:
            typer.echo(f"{file.stem}: {description}  [scene {data.get('scene', '?')}]")
        else:
            typer.echo(f"{file.stem}: {data.get('trials', '?')} trials. {description}")


def _first_line(text: str | None) -> str:
    return (text or "").strip().splitlines()[0] if text else ""
