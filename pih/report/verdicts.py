"""check.json: `pih check`'s verdicts on a run, kept in its run directory so the run's report.html shows them.

`pih check` writes it (atomically) after judging a run, then rebuilds the run's report; the page reads it back.
It records which rows it judged (the SHA-256 of trials.jsonl as it was), so a page built after the rows changed
(a resumed run) says the verdicts are of an earlier state instead of showing them as current.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pih.rows import strict_json

if TYPE_CHECKING:
    from pih.report.expectations import CheckResult
    from pih.store import RunDirectory

CHECK_JSON = "check.json"
VERDICT_FIELDS = ("name", "value", "expected", "passed", "detail", "detects")


def trials_sha256(run_path: Path) -> str:
    """SHA-256 of the run's trials.jsonl as it is now ("" when it has none)."""
    path = run_path / "trials.jsonl"
    return hashlib.sha256(path.read_bytes()).hexdigest() if path.is_file() else ""


def write_verdicts(run_dir: RunDirectory, *, campaign_file: Path, mode: str, results: list[CheckResult]) -> Path:
    """Write check.json into the run directory: the campaign file judged against, the mode that decided, every
    expectation's verdict, and the rows they were judged on (by SHA-256)."""
    record = {
        "campaign": results[0].campaign if results else "",
        "campaign_file": str(campaign_file),
        "mode": mode,
        "checked_at": datetime.now(UTC).isoformat(timespec="seconds"),
        "trials_sha256": trials_sha256(run_dir.path),
        "passed": all(r.passed for r in results),
        "results": [{k: v for k, v in dataclasses.asdict(r).items() if k in VERDICT_FIELDS} for r in results],
    }
    return run_dir.write_text(CHECK_JSON, strict_json(record, indent=2) + "\n")


@dataclasses.dataclass(frozen=True)
class Verdicts:
    """check.json as the report reads it; `problem` says why it could not be read (then nothing else is set)."""

    campaign: str = ""
    campaign_file: str = ""
    mode: str = ""
    checked_at: str = ""
    passed: bool = False
    results: tuple[dict[str, Any], ...] = ()
    stale: bool = False  # judged on other rows than trials.jsonl holds now
    problem: str = ""

    @property
    def failures(self) -> int:
        return sum(not r["passed"] for r in self.results)


def read_verdicts(run_path: Path) -> Verdicts | None:
    """The run's check.json (None when `pih check` never stored one here)."""
    path = run_path / CHECK_JSON
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        results = tuple(
            {"name": str(r["name"]), "value": str(r["value"]), "expected": str(r["expected"]),
             "passed": bool(r["passed"]), "detail": str(r.get("detail", "")), "detects": str(r.get("detects", ""))}
            for r in data["results"]
        )  # fmt: skip
        return Verdicts(
            campaign=str(data.get("campaign", "")),
            campaign_file=str(data.get("campaign_file", "")),
            mode=str(data.get("mode", "")),
            checked_at=str(data.get("checked_at", "")),
            passed=all(r["passed"] for r in results),
            results=results,
            stale=data.get("trials_sha256") != trials_sha256(run_path),
        )
    except (OSError, ValueError, KeyError, TypeError) as exc:
        return Verdicts(problem=f"{path.name} could not be read ({type(exc).__name__}: {exc})")
