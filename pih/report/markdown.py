"""report.md: the summary table in the paper's shape, simulated beside reported, and what failed."""

from __future__ import annotations

import math
from collections import Counter
from typing import Any

import pandas as pd


def _pct(value: float) -> str:
    return "–" if value is None or math.isnan(value) else f"{100 * value:.1f} %"


def _sec(value: float) -> str:
    return "–" if value is None or math.isnan(value) else f"{value:.2f}"


def table_rows(summary: pd.DataFrame) -> list[list[str]]:
    """The report's table, shared by report.md and the console: one list of cells per strategy."""
    return [
        [
            r.strategy,
            str(r.trials),
            f"{_pct(r.success_rate)} [{_pct(r.ci_low)}, {_pct(r.ci_high)}]",
            _pct(r.paper_success_rate),
            _sec(r.mean_time_s),
            _sec(r.median_time_s),
            _sec(r.std_time_s),
            _sec(r.paper_mean_time_s),
            f"{r.invalid}/{r.errors}",
        ]
        for r in summary.itertuples()
    ]


TABLE_HEADER = [
    "strategy", "trials", "success (95 % CI)", "paper success",
    "mean time s", "median s", "std s", "paper mean s", "invalid/errors",
]  # fmt: skip


def render_report(summary: pd.DataFrame, rows: list[dict[str, Any]], manifest: dict[str, Any]) -> str:
    campaign = manifest["campaign"]
    code = manifest.get("code", {})
    commit = (code.get("commit") or "no git") + (", dirty" if code.get("dirty") else "")
    mujoco_version = manifest.get("versions", {}).get("mujoco")
    lines = [
        f"# {campaign['name']}",
        "",
        campaign.get("description", "").strip(),
        "",
        f"- seed {campaign['seed']}, {campaign['trials']} trials per strategy, "
        f"scenario `{campaign['scenario']['name']}`",
        f"- code {code.get('version')} ({commit}), mujoco {mujoco_version}",
        "- times are simulated seconds of successful trials; success is the peg at depth within the clearance",
        "",
        "| " + " | ".join(TABLE_HEADER) + " |",
        "|" + "---|" * len(TABLE_HEADER),
    ]
    lines += ["| " + " | ".join(cells) + " |" for cells in table_rows(summary)]
    reference = campaign.get("reference")
    if reference:
        lines += ["", f"Paper figures: {reference['source']}."]
        notes = [f"- {label}: {row['note']}" for label, row in reference["strategies"].items() if row.get("note")]
        lines += notes
    failures = Counter(
        (r["strategy"], r["status"], r["reason"].splitlines()[0] if r["reason"] else "")
        for r in rows
        if not r["success"]
    )
    if failures:
        lines += ["", "## Failures", "", "| strategy | status | reason | trials |", "|---|---|---|---|"]
        lines += [f"| {s} | {st} | {reason} | {n} |" for (s, st, reason), n in sorted(failures.items())]
    return "\n".join(lines) + "\n"
