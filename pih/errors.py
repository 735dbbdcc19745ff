"""Exceptions that carry the CLI's exit-code contract (DESIGN.md section 3)."""

from __future__ import annotations

from pathlib import Path


class InputError(Exception):
    """Wrong input (bad YAML, unknown name, missing file): the CLI prints it and exits 2, writing nothing."""


class ModelFileError(InputError):
    """A model file a campaign names is unusable (altered, trained on another scenario, corrupt card)."""

    def __init__(self, path: Path, message: str) -> None:
        super().__init__(message)
        self.path = path


class MissingModel(ModelFileError):
    """A model file a campaign names is not there yet: `pih train` makes it (`pih validate` only warns)."""


class CheckFailed(Exception):
    """The work ran but a check did not pass: the CLI exits 1."""


class ExecutorFailed(Exception):
    """The machinery running the trials failed, not the input nor a check (a Dask scheduler that vanished, a trial
    that kept killing its workers): the CLI prints the message and exits 1; the rows so far are on disk, the run
    is marked interrupted, and `--resume` finishes it."""
