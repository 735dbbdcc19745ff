"""The `pih` command: a Typer app (`pih.cli.app`) with one module per command group.

`main` keeps start-up light (each command imports what it needs when it runs) and makes a Ctrl-C that lands
during start-up a clean exit 130 instead of a traceback. An interrupt can surface as another exception (a
compiled module interrupted in its initialisation raises ImportError), so `main` notes that SIGINT arrived
and the commands' error handling (`common.exit_codes`) reads it.
"""

from __future__ import annotations

import signal
import sys
from typing import Any

_sigint_seen = False


def interrupted() -> bool:
    """Whether this process has received SIGINT (only when run through `main`)."""
    return _sigint_seen


def _on_sigint(signum: int, frame: Any) -> None:
    global _sigint_seen
    _sigint_seen = True
    raise KeyboardInterrupt


def main() -> None:
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:  # an ignored SIGINT (nohup) stays ignored
        signal.signal(signal.SIGINT, _on_sigint)
    try:
        from pih.cli.commands import app

        app()
    except KeyboardInterrupt:
        sys.stderr.write("interrupted: nothing was written\n")
        raise SystemExit(130) from None
    except Exception:
        if not _sigint_seen:
            raise
        sys.stderr.write("interrupted: nothing was written\n")
        raise SystemExit(130) from None


def __getattr__(name: str) -> Any:
    if name == "app":
        from pih.cli.commands import app

        return app
    raise AttributeError(name)
