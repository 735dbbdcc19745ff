"""Paper sections of a report, registered by the strategy name they report on (`pih.report_sections`).

The core report (summary table, failures, final offsets, traces) fits every strategy; a paper's own tables
and figures (CaR's Table II, figures 14, 15, 9) come from a section registered under its strategy's name,
called with the labels of the run's arms that run that strategy. A third-party strategy registers its own
the same way.
"""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar

from pih.registry import Registry
from pih.report.view import RunView


class PaperSection:
    """What a paper adds to the report of its strategy's arms: markdown lines and figure files."""

    name: ClassVar[str]  # the strategy name it reports on

    def markdown(self, view: RunView, labels: list[str]) -> list[str]:
        return []

    def figures(self, view: RunView, labels: list[str], folder: Path) -> list[Path]:
        return []


SECTIONS: Registry[PaperSection] = Registry("report section", "pih.report_sections")


def sections_for(view: RunView) -> list[tuple[PaperSection, list[str]]]:
    """Each registered section the run's strategies have, with the labels of their arms, in campaign order."""
    by_strategy: dict[str, list[str]] = {}
    for label in view.labels():
        by_strategy.setdefault(view.arm(label).strategy, []).append(label)
    known = set(SECTIONS.names())
    return [(SECTIONS.get(name)(), labels) for name, labels in by_strategy.items() if name in known]
