"""Turn a run directory's trials.jsonl and manifest into summary.csv, report.md and figures.

Reads rows and the manifest only (the manifest records each arm's scene facts): no MuJoCo, no plugin
beyond the paper sections registered for the run's strategies.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from pih.report.figures import write_figures
from pih.report.markdown import render_report
from pih.report.sections import sections_for
from pih.report.summary import summarise
from pih.report.view import RunView
from pih.store import CutLine, RunDirectory


@dataclass
class Report:
    summary: pd.DataFrame
    view: RunView
    markdown: str
    cut: CutLine | None
    figures: list[Path]


def build_report(run_dir: RunDirectory) -> Report:
    """Write summary.csv, report.md and the figures into the run directory and return what they hold."""
    manifest = run_dir.read_manifest()
    rows, cut = run_dir.read_rows()
    view = RunView(manifest, rows)
    summary = summarise(view)
    figures = write_figures(run_dir.path, view)
    sections: list[str] = []
    for section, labels in sections_for(view):
        sections += section.markdown(view, labels)
        figures += section.figures(view, labels, run_dir.path)
    markdown = render_report(summary, view, sections, figures)
    run_dir.write_text("summary.csv", summary.to_csv(index=False))
    run_dir.write_text("report.md", markdown)
    return Report(summary=summary, view=view, markdown=markdown, cut=cut, figures=figures)
