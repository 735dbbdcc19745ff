"""`pih validate`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from pih.cli.common import exit_codes
from pih.errors import InputError
from pih.spec import load_campaign


@exit_codes
def validate(
    paths: Annotated[list[Path], typer.Argument(help="Campaign files, or folders of them.")],
) -> None:
    """Check campaign files (and the fragments they use) without running anything.

    Every problem is reported with its file, line and key; exit 2 if any file is wrong.

    Example: pih validate campaigns/
    """
    files = [f for p in paths for f in (sorted(p.glob("*.yaml")) if p.is_dir() else [p])]
    problems = []
    for file in files:
        try:
            spec = load_campaign(file)
        except InputError as exc:
            problems.append(str(exc))
            continue
        variants = f" x {len(spec.variants)} variants" if spec.variants else ""
        typer.echo(f"ok: {file} ({spec.trials} trials x {len(spec.strategies)} strategies{variants}, seed {spec.seed})")
    if problems:
        raise InputError("\n".join(problems))
