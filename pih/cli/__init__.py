"""The `pih` command: a Typer app (`pih.cli.app`) with one module per command group.

`main` keeps start-up light (each command imports what it needs when it runs) and turns a Ctrl-C that lands
before a command has started into a clean exit 130 instead of a traceback.
"""

from __future__ import annotations

import sys
from typing import Any


def main() -> None:
    try:
        from pih.cli.commands import app

        app()
    except KeyboardInterrupt:
        sys.stderr.write("interrupted: nothing was written\n")
        raise SystemExit(130) from None


def __getattr__(name: str) -> Any:
    if name == "app":
        from pih.cli.commands import app

        return app
    raise AttributeError(name)
