"""`pih compare RUN_A RUN_B --html FILE`: the paired comparison as one offline page.

Both runs' summary tables side by side (each with the paper's column), the per-arm comparison on the trials both
runs drew the same start for (McNemar's exact p-value, the paired bootstrap interval of the mean-time difference),
and every flipped trial with the command that replays it in either run. The figures are those of
pih.report.compare; this module only lays them out.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

from pih.report.cells import num, pct
from pih.report.compare import RunComparison
from pih.report.html import href, render_page, replay_command, table_context
from pih.report.markdown import summary_block
from pih.report.summary import summarise
from pih.report.table import Table
from pih.report.view import RunView

COMPARISON_NOTE = (
    "Paired on the trials both runs drew the same start for (status ok in both). Rates: McNemar's exact test on the "
    "trials only one run succeeded. Times: mean of the trials both succeeded; difference B − A with a 95 % paired "
    "bootstrap interval."
)


def comparison_table(result: RunComparison) -> Table:
    """One row per shared arm: B against A."""
    header = ["strategy", "paired", "success A", "success B", "McNemar p", "mean time A s", "mean time B s",
              "B − A s [95 %]"]  # fmt: skip
    rows = []
    for d in result.arms:
        difference = d.mean_time_b - d.mean_time_a
        rows.append([
            d.label, str(d.paired), f"{pct(d.rate_a)} ({d.successes_a})", f"{pct(d.rate_b)} ({d.successes_b})",
            "–" if math.isnan(d.p_value) else f"{d.p_value:.3g}", num(d.mean_time_a), num(d.mean_time_b),
            f"{num(difference)} [{num(0.0 - d.difference_high)}, {num(0.0 - d.difference_low)}]",
        ])  # fmt: skip
    return Table("comparison", header, rows, title="B against A, trial by trial", level=2, intro=[COMPARISON_NOTE])


def _report_link(run: Path, out: Path) -> str | None:
    page = run / "report.html"
    return href(os.path.relpath(page, out.parent)) if page.is_file() else None


def compare_page(result: RunComparison, a: RunView, b: RunView, *, run_a: Path, run_b: Path, out: Path) -> str:
    """The page's text (`out`: where it is written, for the links to each run's own report.html)."""
    sides: list[dict[str, Any]] = []
    for name, view, path in (("A", a, run_a), ("B", b, run_b)):
        block = summary_block(summarise(view), view)
        sides.append({
            "name": name, "path": str(path), "status": str(view.manifest.get("status", "?")),
            "campaign": str(view.campaign.get("name", "?")), "seed": view.campaign.get("seed"),
            "code": view.manifest.get("code") or {}, "table": table_context(block), "link": _report_link(path, out),
        })  # fmt: skip
    flips = [
        {"label": f.label, "trial": f.trial, "seed": f.seed, "a": f.a, "b": f.b,
         "replay_a": replay_command(str(run_a), f.trial, f.label),
         "replay_b": replay_command(str(run_b), f.trial, f.label)}
        for f in result.flips
    ]  # fmt: skip
    return render_page(
        "compare.html.j2",
        title=f"{run_b.name} against {run_a.name}",
        sides=sides,
        changes=result.campaign_changes,
        unfinished=result.unfinished,
        comparison=table_context(comparison_table(result)),
        flips=flips,
        other_starts=result.other_starts,
        only_one=result.only_one,
        has_plots=False,
    )
