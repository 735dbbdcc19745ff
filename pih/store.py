"""The run directory (DESIGN.md section 3): manifest.json, append-only trials.jsonl, artifacts, and a lock.

Rows are written with `trial` and `strategy` first, so even a line cut short by a kill names its trial.
Artifacts (traces, images) are written under `traces/` and `images/` before their row is appended.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pih.errors import InputError

MANIFEST = "manifest.json"
TRIALS = "trials.jsonl"
LOCK = ".lock"
ARTIFACT_FOLDERS = ("traces", "images")
_CUT_TRIAL = re.compile(r'^\{"trial":\s*(\d+),\s*"strategy":\s*("(?:[^"\\]|\\.)*")')


def label_slug(label: str) -> str:
    """A strategy label as a file-name part: every character that is not a letter or digit becomes '_'."""
    return "".join(c if c.isalnum() else "_" for c in label).strip("_")


def trace_name(trial: int, label: str) -> str:
    return f"trial-{trial}-{label_slug(label)}.csv"


@dataclass(frozen=True)
class Artifact:
    """A file a trial produced beside its row: the store writes it as `<folder>/<name>`."""

    folder: Literal["traces", "images"]
    name: str
    data: bytes


@dataclass(frozen=True)
class CutLine:
    """The last line of trials.jsonl, cut short by a kill mid-write: its trial reruns on resume."""

    line: int
    trial: int | None
    strategy: str | None

    def describe(self) -> str:
        which = f"trial {self.trial} of {self.strategy!r}" if self.trial is not None else "a trial it does not name"
        return f"line {self.line}, {which}"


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
        except (json.JSONDecodeError, UnicodeDecodeError) as exc:
            where = (
                f"{self.manifest_path}:{exc.lineno}" if isinstance(exc, json.JSONDecodeError) else self.manifest_path
            )
            raise InputError(f"{where}: corrupt manifest: {getattr(exc, 'msg', exc)}") from None
        if not isinstance(data, dict) or "campaign" not in data:
            raise InputError(f"{self.manifest_path}: corrupt manifest: no 'campaign' key")
        return data

    def write_text(self, name: str, text: str) -> Path:
        """Write a file of the run directory atomically: a temporary file renamed over the old one."""
        return self.write_bytes(name, text.encode())

    def write_bytes(self, name: str, data: bytes) -> Path:
        target = self.path / name
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.with_name(target.name + ".tmp")
        tmp.write_bytes(data)
        os.replace(tmp, target)
        return target

    # ------------------------------------------------------------------ trials

    def read_rows(self, *, repair: bool = False) -> tuple[list[dict[str, Any]], CutLine | None]:
        """The finished rows, and the last line if a kill cut it short (its trial reruns on resume).

        With `repair` the cut line is also removed from the file. Any other unreadable line is a corrupt
        results file: InputError saying how to repair it, and nothing changed.
        """
        if not self.trials_path.exists():
            return [], None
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
                raise InputError(self._corrupt(number, str(exc))) from None
            if not isinstance(row, dict) or not {"trial", "strategy"} <= row.keys():
                raise InputError(self._corrupt(number, "no 'trial'/'strategy'"))
            rows.append(row)
        cut = self._cut_line(len(complete) + 1, tail) if tail.strip() else None
        if cut is not None and repair:
            with self.trials_path.open("r+b") as handle:
                handle.truncate(len(raw) - len(tail))
        return rows, cut

    def _corrupt(self, number: int, problem: str) -> str:
        return (
            f"{self.trials_path}:{number}: corrupt trial row ({problem}). Only a cut-short last line is repaired "
            f"by itself; to redo this trial, delete line {number} (sed -i '{number}d' {self.trials_path}) and "
            "finish the run with --resume"
        )

    @staticmethod
    def _cut_line(number: int, tail: bytes) -> CutLine:
        match = _CUT_TRIAL.match(tail.decode(errors="replace"))
        if match is None:
            return CutLine(number, None, None)
        return CutLine(number, int(match.group(1)), json.loads(match.group(2)))

    def append(self, row: dict[str, Any]) -> None:
        """Append one row (trial and strategy first) and flush it to disk before the next trial is recorded."""
        ordered = {"trial": row["trial"], "strategy": row["strategy"]}
        ordered.update(sorted((k, v) for k, v in row.items() if k not in ordered))
        with self.trials_path.open("a") as handle:
            handle.write(json.dumps(ordered, allow_nan=True) + "\n")
            handle.flush()
            os.fsync(handle.fileno())

    def write_artifact(self, artifact: Artifact) -> Path:
        """`traces/<name>` or `images/<name>`, written atomically (before its trial's row is appended)."""
        if artifact.folder not in ARTIFACT_FOLDERS or "/" in artifact.name or artifact.name.startswith("."):
            raise ValueError(f"artifact {artifact.folder}/{artifact.name}: not a file name in {ARTIFACT_FOLDERS}")
        return self.write_bytes(f"{artifact.folder}/{artifact.name}", artifact.data)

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
