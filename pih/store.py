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
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pih.errors import InputError
from pih.rows import Row, RowKey, describe_key, label_slug, parse_row_line, row_key, strict_json

MANIFEST = "manifest.json"
SCENE_XML = "scene.xml"
TRIALS = "trials.jsonl"
LOCK = ".lock"
ARTIFACT_FOLDERS = ("traces", "images", "videos")
TMP_SUFFIX = ".tmp"
_CUT_TRIAL = re.compile(r'^\{"trial":\s*(\d+),\s*"strategy":\s*("(?:[^"\\]|\\.)*")')


def trace_name(trial: int, label: str) -> str:
    return f"trial-{trial}-{label_slug(label)}.csv"


@dataclass(frozen=True)
class Artifact:
    """A file a trial produced beside its row: the store writes it as `<folder>/<name>`."""

    folder: Literal["traces", "images", "videos"]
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


def parse_rows(
    raw: bytes, path: Path, *, fix: Callable[[int], str], allow_cut: bool = True
) -> tuple[list[Row], CutLine | None]:
    """The rows of a JSON-lines file of trial rows (a run's trials.jsonl, a blessed reference), and its last line
    when a kill cut it short (`allow_cut`; otherwise that too is corrupt).

    Every complete line must be a strict-JSON row with its contract fields typed (`pih.rows.parse_row_line`),
    and no two lines may hold the same (trial, arm, variant): InputError naming the line (both lines for a
    duplicate) with `fix(line)`, what repairs it.
    """
    lines = raw.split(b"\n")
    complete, tail = lines[:-1], lines[-1]
    rows: list[Row] = []
    seen: dict[RowKey, int] = {}
    for number, line in enumerate(complete, start=1):
        if not line.strip():
            continue
        try:
            row = parse_row_line(line)
        except ValueError as exc:
            raise InputError(f"{path}:{number}: corrupt trial row ({exc}). {fix(number)}") from None
        key = row_key(row)
        if key in seen:
            raise InputError(
                f"{path}:{number}: a second row for {describe_key(key)}, which line {seen[key]} already holds: a "
                f"corrupt run (one row per trial, arm and variant). {fix(number)}"
            )
        seen[key] = number
        rows.append(row)
    if not tail.strip():
        return rows, None
    if not allow_cut:
        raise InputError(f"{path}:{len(complete) + 1}: corrupt trial row (cut short: no line end). "
                         f"{fix(len(complete) + 1)}")  # fmt: skip
    return rows, _cut_line(len(complete) + 1, tail)


def _cut_line(number: int, tail: bytes) -> CutLine:
    match = _CUT_TRIAL.match(tail.decode(errors="replace"))
    if match is None:
        return CutLine(number, None, None)
    return CutLine(number, int(match.group(1)), json.loads(match.group(2)))


def manifest_problem(manifest: Any) -> str | None:
    """What a manifest lacks that every reader needs, or None: the resolved campaign (a mapping with its name,
    seed, trials and strategies) and, where recorded, the arms (each a mapping with a label and a strategy)."""
    if not isinstance(manifest, dict):
        return f"not a JSON object but {type(manifest).__name__}"
    campaign = manifest.get("campaign")
    if not isinstance(campaign, dict):
        return (
            "no 'campaign' mapping" if campaign is None else f"'campaign' is {type(campaign).__name__}, not a mapping"
        )
    for key, kind, ok in (("name", "a string", str), ("seed", "an integer", int), ("trials", "an integer", int),
                          ("strategies", "a list", list)):  # fmt: skip
        if not isinstance(campaign.get(key), ok) or isinstance(campaign.get(key), bool):
            return f"campaign.{key} is {json.dumps(campaign.get(key))[:40]}, not {kind}"
    arms = manifest.get("arms", [])
    if not isinstance(arms, list):
        return f"'arms' is {type(arms).__name__}, not a list"
    for i, arm in enumerate(arms):
        if not isinstance(arm, dict) or not all(isinstance(arm.get(k), str) for k in ("label", "strategy")):
            return f"arms[{i}] is not a mapping with a 'label' and a 'strategy'"
    if "status" in manifest and not isinstance(manifest["status"], str):
        return f"'status' is {json.dumps(manifest['status'])[:40]}, not a string"
    return None


def _leftover(path: Path) -> bool:
    return path.name == LOCK or path.name.endswith(TMP_SUFFIX)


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
        problem = manifest_problem(data)
        if problem is not None:
            raise InputError(f"{self.manifest_path}: corrupt manifest: {problem}")
        return data

    def write_text(self, name: str, text: str) -> Path:
        """Write a file of the run directory atomically: a temporary file renamed over the old one."""
        return self.write_bytes(name, text.encode())

    def write_bytes(self, name: str, data: bytes) -> Path:
        """Write `name` atomically; a write that fails (a full disk) leaves the old file and no temporary."""
        target = self.path / name
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.with_name(target.name + TMP_SUFFIX)
        try:
            tmp.write_bytes(data)
            os.replace(tmp, target)
        except BaseException:
            with contextlib.suppress(OSError):
                tmp.unlink()
            raise
        return target

    def write_manifest_in_place(self, manifest: dict[str, Any]) -> None:
        """Rewrite the manifest where it is, for when the disk is too full for an atomic write's temporary: the
        blocks the old file holds take the new text (not atomic, so only the last resort of a run that must
        record that it stopped)."""
        text = (json.dumps(manifest, indent=2, sort_keys=True) + "\n").encode()
        with self.manifest_path.open("r+b") as handle:
            handle.write(text)
            handle.truncate(len(text))
            handle.flush()
            os.fsync(handle.fileno())

    def holds_files(self) -> bool:
        """Whether the directory holds anything but its lock and temporaries a stopped write left."""
        return self.path.is_dir() and any(not _leftover(p) for p in self.path.iterdir())

    def remove_leftovers(self) -> list[Path]:
        """Delete the temporaries (`*.tmp`) an interrupted write left here and in the artifact folders."""
        removed = []
        for folder in (self.path, *(self.path / f for f in ARTIFACT_FOLDERS)):
            for path in folder.glob(f"*{TMP_SUFFIX}") if folder.is_dir() else ():
                with contextlib.suppress(OSError):
                    path.unlink()
                    removed.append(path)
        return removed

    # ------------------------------------------------------------------ trials

    def read_rows(self, *, repair: bool = False) -> tuple[list[dict[str, Any]], CutLine | None]:
        """The finished rows, and the last line if a kill cut it short (its trial reruns on resume).

        With `repair` the cut line is also removed from the file. Any other unreadable line, a row whose contract
        fields are missing or mistyped, or two rows of one (trial, arm, variant) is a corrupt results file:
        InputError saying how to repair it, and nothing changed.
        """
        if not self.trials_path.exists():
            return [], None
        raw = self.trials_path.read_bytes()
        rows, cut = parse_rows(raw, self.trials_path, fix=self._fix)
        if cut is not None and repair:
            with self.trials_path.open("r+b") as handle:
                handle.truncate(len(raw) - len(raw.split(b"\n")[-1]))
        return rows, cut

    def _fix(self, number: int) -> str:
        return (
            f"Only a cut-short last line is repaired by itself; to redo this trial, delete line {number} "
            f"(sed -i '{number}d' {self.trials_path}) and finish the run with --resume"
        )

    def append(self, row: dict[str, Any]) -> None:
        """Append one row (trial and strategy first) and flush it to disk before the next trial is recorded."""
        ordered = {"trial": row["trial"], "strategy": row["strategy"]}
        ordered.update(sorted((k, v) for k, v in row.items() if k not in ordered))
        line = strict_json(ordered) + "\n"  # before the file is opened: a row that cannot be written leaves no trace
        with self.trials_path.open("a") as handle:
            handle.write(line)
            handle.flush()
            os.fsync(handle.fileno())

    def write_artifact(self, artifact: Artifact) -> Path:
        """`traces/<name>` or `images/<name>`, written atomically (before its trial's row is appended)."""
        if artifact.folder not in ARTIFACT_FOLDERS or "/" in artifact.name or artifact.name.startswith("."):
            raise ValueError(f"artifact {artifact.folder}/{artifact.name}: not a file name in {ARTIFACT_FOLDERS}")
        return self.write_bytes(f"{artifact.folder}/{artifact.name}", artifact.data)

    # ------------------------------------------------------------------ locking

    @contextlib.contextmanager
    def lock(self) -> Iterator[bool]:
        """Hold an exclusive lock on the directory (created if need be); a second writer is refused at once.

        Yields whether this call created the directory, so a writer that fails before writing anything can
        leave no trace (`discard`).
        """
        created = False
        if not self.path.is_dir():
            self.path.parent.mkdir(parents=True, exist_ok=True)
            try:
                self.path.mkdir()
                created = True
            except FileExistsError:
                if not self.path.is_dir():
                    raise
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
                yield created
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)

    def discard(self) -> None:
        """Remove the lock and the temporaries a writer left before it wrote anything (the folder stays)."""
        self.remove_leftovers()
        with contextlib.suppress(OSError):
            (self.path / LOCK).unlink()
