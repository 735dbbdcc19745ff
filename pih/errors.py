"""Exceptions that carry the CLI's exit-code contract (DESIGN.md section 3)."""

from __future__ import annotations

from pathlib import Path


class InputError(Exception):
    """Wrong input (bad YAML, unknown name, missing file): the CLI prints it and exits 2, writing nothing."""


class ModelFileError(InputError):
    """A model file a campaign names is unusable (altered, trained on another scenario, corrupt card);
    `training` is the command that makes it and `where` the campaign's file:line naming it, where known."""

    def __init__(self, path: Path, message: str, *, training: str = "", where: str = "") -> None:
        super().__init__(message)
        self.path = path
        self.training = training
        self.where = where


class MissingModel(ModelFileError):
    """A model file a campaign names is not there yet: `pih train` makes it (`pih validate` only warns)."""


class CheckFailed(Exception):
    """The work ran but a check did not pass: the CLI exits 1."""


class ExecutorFailed(Exception):
    """The machinery running the trials failed, not the input nor a check (a Dask scheduler that vanished, a trial
    that kept killing its workers): the CLI prints the message and exits 1; the rows so far are on disk, the run
    is marked interrupted, and `--resume` finishes it (unless `resumable` is False: the run never started)."""

    def __init__(self, message: str, *, resumable: bool = True) -> None:
        super().__init__(message)
        self.resumable = resumable


class StorageFailed(ExecutorFailed):
    """A run's files could not be written mid-run (a full disk, a read-only directory): exit 1 with the message;
    the rows so far are on disk and `--resume` finishes the run once the disk has room."""
