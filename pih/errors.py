"""Exceptions that carry the CLI's exit-code contract (DESIGN.md section 3)."""

from __future__ import annotations


class InputError(Exception):
    """Wrong input (bad YAML, unknown name, missing file): the CLI prints it and exits 2, writing nothing."""


class CheckFailed(Exception):
    """The work ran but a check did not pass: the CLI exits 1."""
