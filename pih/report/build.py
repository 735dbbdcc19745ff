"""Turn a run directory's trials.jsonl and manifest into summary.csv, report.md and figures (and, asked, LaTeX).

Reads rows and the manifest only (the manifest records each arm's scene facts): no MuJoCo, no plugin
beyond the paper sections registered for the run's strategies.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from pih.report.figure_file import FigureFile
from pih.report.figures import write_figures
from pih.report.flat import write_trials_csv
from pih.report.html import write_html
from pih.report.markdown import report_blocks
from pih.report.sections import sections_for
from pih.report.summary import summarise
from pih.report.table import Block, markdown_text, tables_of
from pih.report.view import RunView
from pih.store import CutLine, RunDirectory


@dataclass
class Report:
    summary: pd.DataFrame
    view: RunView
    markdown: str
    cut: CutLine | None
    figures: list[FigureFile]
    latex: list[Path] = field(default_factory=list)  # tables/<name>.tex, with --latex
    html: Path | None = None  # report.html


def build_report(run_dir: RunDirectory, *, latex: bool = False) -> Report:
    """Write summary.csv, report.md and the figures into the run directory and return what they hold; with
    `latex`, also each table of report.md as tables/<name>.tex (pih.report.latex)."""
    manifest = run_dir.read_manifest()
    rows, cut = run_dir.read_rows()
    view = RunView(manifest, rows)
    summary = summarise(view)
    figures = write_figures(run_dir.path, view)
    sections: list[Block] = []
    for section, labels in sections_for(view):
        sections += section.content(view, labels)
        figures += section.figures(view, labels, run_dir.path)
    blocks = report_blocks(summary, view, sections, figures)
    markdown = markdown_text(blocks)
    run_dir.write_text("summary.csv", summary.to_csv(index=False))
    write_trials_csv(run_dir, rows)  # trials.csv (and trials-<field>.csv): the rows flattened
    run_dir.write_text("report.md", markdown)
    written = []
    if latex:
        from pih.report.latex import write_latex_tables

        title = str(view.campaign.get("name", run_dir.path.name))
        written = write_latex_tables(run_dir, tables_of(blocks), title=title)
    html = write_html(run_dir, view=view, blocks=blocks, figures=figures)  # report.html, from the same blocks
    return Report(summary=summary, view=view, markdown=markdown, cut=cut, figures=figures, latex=written, html=html)
