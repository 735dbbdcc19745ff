"""The progress bar campaigns show on stderr while their trials run (trials done, successes, time left)."""

from __future__ import annotations

from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

from pih.cli.common import stderr


class TrialProgress:
    """`on_start` / `on_row` callbacks for `run_campaign` that drive one bar; `stop` before printing."""

    def __init__(self, description: str) -> None:
        self.description = description
        self.successes = 0
        self._task = None
        self._bar = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                             TextColumn("successes {task.fields[successes]}"), TimeRemainingColumn(),
                             console=stderr)  # fmt: skip

    def on_start(self, total: int, done: list[dict]) -> None:
        self.successes = sum(bool(r["success"]) for r in done)
        self._bar.start()  # only now: an early error leaves no empty bar behind
        self._task = self._bar.add_task(self.description, total=total, completed=len(done), successes=self.successes)

    def on_row(self, row: dict) -> None:
        self.successes += bool(row["success"])
        self._bar.update(self._task, advance=1, successes=self.successes)

    def stop(self) -> None:
        self._bar.stop()
