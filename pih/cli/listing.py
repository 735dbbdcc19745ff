"""`pih list`."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer
import yaml

from pih.cli.common import exit_codes
from pih.spec import find_configs_dir, fragment_names
from pih.strategies import STRATEGIES


class Kind(StrEnum):
    strategies = "strategies"
    scenarios = "scenarios"
    campaigns = "campaigns"


@exit_codes
def list_items(kind: Annotated[Kind, typer.Argument(help="strategies, scenarios or campaigns.")]) -> None:
    """List registered strategies (with their parameters), scenario fragments, or campaign files.

    Example: pih list strategies
    """
    configs = find_configs_dir(Path.cwd())
    if kind is Kind.strategies:
        for name in STRATEGIES.names():
            cls = STRATEGIES.get(name)
            typer.echo(f"{name}: {_first_line(cls.__doc__)}  [{cls.__module__}]")
            for field, info in cls.Params.model_fields.items():
                typer.echo(f"    {field} = {'(required)' if info.is_required() else repr(info.default)}")
    elif kind is Kind.scenarios:
        for name in fragment_names(configs, "scenario"):
            data = yaml.safe_load((configs / "scenarios" / f"{name}.yaml").read_text()) or {}
            typer.echo(f"{name}: {data.get('description', '')}  [scene {data.get('scene', '?')}]")
    else:
        folder = configs.parent / "campaigns"
        for file in sorted(folder.glob("*.yaml")):
            data = yaml.safe_load(file.read_text()) or {}
            description = " ".join(str(data.get("description", "")).split())
            typer.echo(f"{file.stem}: {data.get('trials', '?')} trials. {description}")


def _first_line(text: str | None) -> str:
    return (text or "").strip().splitlines()[0] if text else ""
