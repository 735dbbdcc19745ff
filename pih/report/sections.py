"""Paper sections of a report, registered by the strategy name they report on (`pih.report_sections`).

The core report (summary table, failures, final offsets, traces) fits every strategy; a paper's own tables
and figures (CaR's Table II, figures 14, 15, 9) come from a section registered under its strategy's name,
called with the labels of the run's arms that run that strategy. A third-party strategy registers its own
the same way.

A section returns blocks (`content`): Markdown lines and `Table`s, so `pih report --latex` typesets the same
tables report.md prints. A section that overrides `markdown` alone (lines only) still works; its tables are then
in report.md only.
"""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar

from pih.registry import Registry
from pih.report.figure_file import FigureFile
from pih.report.table import Block, markdown_lines
from pih.report.view import RunView


class PaperSection:
    """What a paper adds to the report of its strategy's arms: Markdown lines and tables, and figure files."""

    name: ClassVar[str]  # the strategy name it reports on

    def content(self, view: RunView, labels: list[str]) -> list[Block]:
        """Markdown lines and tables, in report order (by default, the lines of an overridden `markdown`)."""
        if type(self).markdown is PaperSection.markdown:
            return []
        return list(self.markdown(view, labels))

    def markdown(self, view: RunView, labels: list[str]) -> list[str]:
        """The section's lines in report.md."""
        return markdown_lines(self.content(view, labels))

    def figures(self, view: RunView, labels: list[str], folder: Path) -> list[FigureFile]:
        """The section's figures, written into `folder` through pih.report.figure_file.save_figure (pih's style,
        PNG, PDF and SVG, and a caption)."""
        return []


SECTIONS: Registry[PaperSection] = Registry("report section", "pih.report_sections")


def sections_for(view: RunView) -> list[tuple[PaperSection, list[str]]]:
    """Each registered section the run's strategies have, with the labels of their arms, in campaign order."""
    by_strategy: dict[str, list[str]] = {}
    for label in view.labels():
        by_strategy.setdefault(view.arm(label).strategy, []).append(label)
    known = set(SECTIONS.names())
    return [(SECTIONS.get(name)(), labels) for name, labels in by_strategy.items() if name in known]
