"""The `pih` command: a Typer app (`pih.cli.app`) with one module per command group.

`main` keeps start-up light (each command imports what it needs when it runs) and makes a Ctrl-C that lands
during start-up a clean exit 130 instead of a traceback. An interrupt can surface as another exception (a
compiled module interrupted in its initialisation raises ImportError), so `main` notes that SIGINT arrived
and the commands' error handling (`common.exit_codes`) reads it. An interrupt that lands where Python can only
print it (a weakref callback such as importlib's module-lock clean-up, a `__del__`) is delivered again as a
fresh SIGINT instead of being printed and lost.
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


def _on_unraisable(unraisable: Any) -> None:
    """Deliver again an interrupt that Python would only print (it was raised inside a callback)."""
    if isinstance(unraisable.exc_value, KeyboardInterrupt):
        # A timer 10 ms on, so that it lands after this hook and the callback have returned: a signal tripped
        # here would run its handler inside this hook and be lost again.
        signal.signal(signal.SIGALRM, _redeliver)
        signal.setitimer(signal.ITIMER_REAL, 0.01)
        return
    sys.__unraisablehook__(unraisable)


def _redeliver(signum: int, frame: Any) -> None:
    handler = signal.getsignal(signal.SIGINT)
    if callable(handler):
        handler(signal.SIGINT, frame)


def install_interrupt_handling() -> None:
    """Make SIGINT a noted KeyboardInterrupt that no callback can swallow; an ignored SIGINT (nohup) stays so."""
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        signal.signal(signal.SIGINT, _on_sigint)
        sys.unraisablehook = _on_unraisable


def main() -> None:
    install_interrupt_handling()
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
