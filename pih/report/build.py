"""Turn a run directory's trials.jsonl (plus its manifest's reference block) into summary.csv and report.md."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from pih.report.car_figures import write_car_figures
from pih.report.figures import write_figures
from pih.report.markdown import render_report
from pih.report.summary import summarise
from pih.store import RunDirectory


@dataclass
class Report:
    summary: pd.DataFrame
    rows: list[dict[str, Any]]
    markdown: str
    truncated: bool
    figures: list[Path]


def build_report(run_dir: RunDirectory) -> Report:
    """Write summary.csv and report.md into the run directory and return what they hold."""
    manifest = run_dir.read_manifest()
    rows, truncated = run_dir.read_rows()
    summary = summarise(rows, manifest["campaign"])
    figures = write_figures(run_dir.path, rows, manifest) + write_car_figures(run_dir.path, rows, manifest)
    markdown = render_report(summary, rows, manifest, figures)
    run_dir.write_text("summary.csv", summary.to_csv(index=False))
    run_dir.write_text("report.md", markdown)
    return Report(summary=summary, rows=rows, markdown=markdown, truncated=truncated, figures=figures)
