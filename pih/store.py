"""The run directory (DESIGN.md section 3): manifest.json, append-only trials.jsonl, and a lock."""

from __future__ import annotations

import contextlib
import csv
import fcntl
import json
import os
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

from pih.errors import InputError

MANIFEST = "manifest.json"
TRIALS = "trials.jsonl"
LOCK = ".lock"


def label_slug(label: str) -> str:
    """A strategy label as a file-name part: every character that is not a letter or digit becomes '_'."""
    return "".join(c if c.isalnum() else "_" for c in label).strip("_")


def trace_name(trial: int, label: str) -> str:
    return f"trial-{trial}-{label_slug(label)}.csv"


class RunDirectory:
    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.manifest_path = self.path / MANIFEST
        self.trials_path = self.path / TRIALS

    def exists(self) -> bool:
        return self.manifest_path.is_file()

    # ------------------------------------------------------------------ manifest

    def write_manifest(self, manifest: dict[str, Any]) -> None:
        """Write the manifest atomically (a temporary file renamed over the old one)."""
        self.write_text(MANIFEST, json.dumps(manifest, indent=2, sort_keys=True) + "\n")

    def read_manifest(self) -> dict[str, Any]:
        try:
            data = json.loads(self.manifest_path.read_text())
        except FileNotFoundError:
            raise InputError(f"{self.path}: not a run directory ({MANIFEST} not found)") from None
        except json.JSONDecodeError as exc:
            raise InputError(f"{self.manifest_path}:{exc.lineno}: corrupt manifest: {exc.msg}") from None
        if not isinstance(data, dict) or "campaign" not in data:
            raise InputError(f"{self.manifest_path}: corrupt manifest: no 'campaign' key")
        return data

    def write_text(self, name: str, text: str) -> Path:
        """Write a file of the run directory atomically: a temporary file renamed over the old one."""
        self.path.mkdir(parents=True, exist_ok=True)
        target = self.path / name
        tmp = target.with_name(target.name + ".tmp")
        tmp.write_text(text)
        os.replace(tmp, target)
        return target

    # ------------------------------------------------------------------ trials

    def read_rows(self, *, repair: bool = False) -> tuple[list[dict[str, Any]], bool]:
        """The finished rows, and whether the last line was cut short (a run killed mid-write).

        A cut-short last line is dropped (its trial reruns on resume); with `repair` it is also removed
        from the file. Any other unreadable line is a corrupt results file: InputError, nothing changed.
        """
        if not self.trials_path.exists():
            return [], False
        raw = self.trials_path.read_bytes()
        lines = raw.split(b"\n")
        complete, tail = lines[:-1], lines[-1]
        rows = []
        for number, line in enumerate(complete, start=1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
            except (json.JSONDecodeError, UnicodeDecodeError) as exc:
                raise InputError(f"{self.trials_path}:{number}: corrupt trial row ({exc})") from None
            if not isinstance(row, dict) or not {"trial", "strategy"} <= row.keys():
                raise InputError(f"{self.trials_path}:{number}: corrupt trial row (no 'trial'/'strategy')")
            rows.append(row)
        truncated = bool(tail.strip())
        if truncated and repair:
            with self.trials_path.open("r+b") as handle:
                handle.truncate(len(raw) - len(tail))
        return rows, truncated

    def append(self, row: dict[str, Any]) -> None:
        """Append one row and flush it to disk before the next trial is recorded."""
        with self.trials_path.open("a") as handle:
            handle.write(json.dumps(row, sort_keys=True, allow_nan=True) + "\n")
            handle.flush()
            os.fsync(handle.fileno())

    def write_trace(self, trial: int, label: str, columns: Sequence[str], rows: list[list[float]]) -> Path:
        """traces/trial-<i>-<label>.csv: one trial's time series (written before its row is appended)."""
        target = self.path / "traces" / trace_name(trial, label)
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.with_name(target.name + ".tmp")
        with tmp.open("w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(columns)
            writer.writerows(rows)
        os.replace(tmp, target)
        return target

    # ------------------------------------------------------------------ locking

    @contextlib.contextmanager
    def lock(self) -> Iterator[None]:
        """Hold an exclusive lock on the directory; a second writer is refused at once."""
        self.path.mkdir(parents=True, exist_ok=True)
        with (self.path / LOCK).open("a+") as handle:
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                handle.seek(0)
                holder = handle.read().strip() or "another process"
                raise InputError(f"{self.path}: another pih run is writing this directory ({holder})") from None
            handle.seek(0)
            handle.truncate()
            handle.write(f"pid {os.getpid()}")
            handle.flush()
            try:
                yield
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)
