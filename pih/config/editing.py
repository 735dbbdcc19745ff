"""Writing a campaign file's `expect:` block in place, keeping every other line (and its comments) as it is."""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import yaml

_TOP_LEVEL_KEY = re.compile(r"^[A-Za-z_][\w-]*\s*:")
HEADER = "# Written by `pih check --bless`; bless again after a deliberate change rather than editing the bands.\n"


def with_expect_block(text: str, block: dict[str, Any]) -> str:
    """`text` (a campaign file) with its top-level `expect:` block replaced by `block`, or `block` appended."""
    lines = text.splitlines(keepends=True)
    start = next((i for i, line in enumerate(lines) if re.match(r"^expect\s*:", line)), None)
    if start is not None:
        end = next((i for i in range(start + 1, len(lines)) if _TOP_LEVEL_KEY.match(lines[i])), len(lines))
        while start > 0 and lines[start - 1].startswith(HEADER.strip()):
            start -= 1
        lines = lines[:start] + lines[end:]
    body = "".join(lines).rstrip("\n") + "\n\n"
    dumped = yaml.safe_dump({"expect": block}, sort_keys=False, allow_unicode=True, width=120,
                            default_flow_style=None)  # fmt: skip
    return body + HEADER + dumped


def temporary_of(path: Path) -> Path:
    """The temporary `write_atomically` writes beside `path` before the rename: a dot-file, which no folder form
    of a command reads, so one a kill left behind is never taken for a campaign or a reference."""
    return path.with_name(f".{path.name}.tmp")


def write_atomically(path: Path, text: str) -> None:
    """Replace `path`'s content in one step (written, flushed to disk, renamed over it), so an interrupted write
    leaves the old file, and the new one is whole once it has its name."""
    tmp = temporary_of(path)
    with tmp.open("w", encoding="utf-8") as handle:
        handle.write(text)
        handle.flush()
        os.fsync(handle.fileno())
    os.replace(tmp, path)
