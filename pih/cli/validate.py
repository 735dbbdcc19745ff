"""`pih validate`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from pih.cli.common import ConfigsOption, ModelsOption, exit_codes


@exit_codes
def validate(
    paths: Annotated[list[Path], typer.Argument(metavar="PATH...", help="Campaign files, or folders of them.")],
    strict: Annotated[
        bool, typer.Option("--strict", help="Treat a model that is not trained yet as an error (exit 2).")
    ] = False,
    configs: ConfigsOption = None,
    models: ModelsOption = None,
) -> None:
    """Check campaign files (and the fragments they use) without running anything.

    Every problem is reported with its file, line and key; exit 2 if any file is wrong. A model file that is
    not trained yet is a warning naming the `pih train` command (an error with --strict; `pih run` refuses it).

    Example: pih validate campaigns/
    """
    from pih.errors import InputError
    from pih.load import load_campaign

    files = [f for p in paths for f in (sorted(p.glob("*.yaml")) if p.is_dir() else [p])]
    problems = []
    warned = 0
    for file in files:
        warnings: list[str] = []
        try:
            spec = load_campaign(file, configs=configs, models=models, warnings=None if strict else warnings)
        except InputError as exc:
            problems.append(str(exc))
            continue
        for warning in dict.fromkeys(warnings):  # a variant repeats its strategies' warnings
            typer.echo(f"warning: {warning}", err=True)
        warned += bool(warnings)
        variants = f" x {len(spec.variants)} variants" if spec.variants else ""
        state = "ok, once its models are trained" if warnings else "ok"
        typer.echo(
            f"{state}: {file} ({spec.trials} trials x {len(spec.strategies)} strategies{variants}, seed {spec.seed})"
        )
    if problems:
        raise InputError("\n".join(problems))
