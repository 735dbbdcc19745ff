"""report.md: the summary table in the paper's shape, simulated beside reported, and what failed."""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path
from typing import Any

import pandas as pd

from pih.report.car_tables import car_sections
from pih.report.cells import num, pct
from pih.report.summary import arm_labels, rows_frame


def summary_table(summary: pd.DataFrame) -> tuple[list[str], list[list[str]]]:
    """The report's table, shared by report.md and the console: header and one list of cells per strategy.

    Classification accuracy (simulated beside the paper's) appears when a strategy classifies.
    """
    with_accuracy = bool(summary["accuracy"].notna().any()) if len(summary) else False
    header = ["strategy", "trials"]
    header += ["accuracy", "paper accuracy"] if with_accuracy else []
    header += ["success (95 % CI)", "paper success", "mean time s", "median s", "std s", "paper mean s"]
    header += ["invalid/errors"]
    rows = []
    for r in summary.itertuples():
        cells = [r.strategy, str(r.trials)]
        cells += [pct(r.accuracy), pct(r.paper_accuracy)] if with_accuracy else []
        cells += [
            "–" if math.isnan(r.success_rate) else f"{pct(r.success_rate)} [{pct(r.ci_low)}, {pct(r.ci_high)}]",
            pct(r.paper_success_rate),
            num(r.mean_time_s),
            num(r.median_time_s),
            num(r.std_time_s),
            num(r.paper_mean_time_s),
            f"{r.invalid}/{r.errors}",
        ]
        rows.append(cells)
    return header, rows


def render_report(
    summary: pd.DataFrame, rows: list[dict[str, Any]], manifest: dict[str, Any], figures: list[Path] = ()
) -> str:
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
    ]
    header, cells = summary_table(summary)
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in cells]
    reference = campaign.get("reference")
    if reference:
        lines += ["", f"Paper figures: {reference['source']}."]
        notes = [f"- {label}: {row['note']}" for label, row in reference["strategies"].items() if row.get("note")]
        lines += notes
    lines += car_sections(rows_frame(rows), campaign, arm_labels(campaign))
    if figures:
        lines += ["", "## Figures", ""] + [f"![{f.stem}]({f.name})" for f in figures]
    failures = Counter(
        (r["strategy"], r["status"], r["reason"].splitlines()[0] if r["reason"] else "")
        for r in rows
        if not r["success"]
    )
    if failures:
        lines += ["", "## Failures", "", "| strategy | status | reason | trials |", "|---|---|---|---|"]
        lines += [f"| {s} | {st} | {reason} | {n} |" for (s, st, reason), n in sorted(failures.items())]
    return "\n".join(lines) + "\n"
