"""`pih schema`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from pih.cli.common import exit_codes


@exit_codes
def schema(
    out: Annotated[
        Path | None,
        typer.Option("--out", metavar="FILE", help="Write the schema to FILE (and print its path) instead of stdout."),
    ] = None,
) -> None:
    """Print the JSON Schema of a campaign file, so an editor checks and completes campaign YAML as you type.

    It comes from the campaign models, fragment references included (`scenario: round_60mm`, `{from: name,
    ...}`); a strategy's params and other plugin keys are left free-form (`pih validate` checks those).

    \b
    Example (then put the comment line on a campaign's first line):
    pih schema --out pih-campaign.schema.json
    # yaml-language-server: $schema=pih-campaign.schema.json
    """
    import json

    from pih.config.schema import campaign_schema

    text = json.dumps(campaign_schema(), indent=2, ensure_ascii=False) + "\n"
    if out is None:
        typer.echo(text, nl=False)
        return
    try:
        out.write_text(text, encoding="utf-8")
    except OSError as exc:
        from pih.errors import InputError

        raise InputError(f"--out {out}: cannot write the schema ({exc.strerror or exc})") from None
    typer.echo(str(out))
