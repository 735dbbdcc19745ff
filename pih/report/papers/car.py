"""Paper 001's report sections: Table II and figures 14, 15, 9 for CaR arms; Table I for contact estimates."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from pih.report.figures import trace_subject
from pih.report.papers.car_figures import start_positions_figure, success_distribution_figure, turning_path_figure
from pih.report.papers.car_tables import table_i_markdown, table_ii_markdown, with_top_distance
from pih.report.sections import PaperSection
from pih.report.view import RunView
from pih.store import label_slug, trace_name


def _arm_frame(view: RunView, label: str) -> pd.DataFrame:
    """One arm's rows with the start position of the peg's top (the arm's own peg length)."""
    group = view.group(label)
    if "initial_error.x_mm" not in group:
        return group
    return with_top_distance(group, view.arm(label).fact_mm("peg_length") or 0.0)


class CaRSection(PaperSection):
    """Table II (within 2 mm, 4 mm, all; success after each correction; time by attempt) and figures 14, 15, 9."""

    name = "car"

    def markdown(self, view: RunView, labels: list[str]) -> list[str]:
        lines: list[str] = []
        for label in labels:
            lines += ["", *table_ii_markdown(label, _arm_frame(view, label), view.reference.get("table", {}))]
        return lines

    def figures(self, view: RunView, labels: list[str], folder: Path) -> list[Path]:
        figures = []
        for label in labels:
            group = _arm_frame(view, label)
            if "top_distance_mm" not in group:
                continue
            slug = label_slug(label)
            figures.append(start_positions_figure(label, group, folder / f"fig14-start-{slug}.png"))
            figures.append(success_distribution_figure(label, group, folder / f"fig15-outcome-{slug}.png"))
        for label in labels:
            hole = view.arm(label).fact_mm("hole_radius")
            for trial in sorted(view.group(label)["trial"]):
                trace_csv = folder / "traces" / trace_name(int(trial), label)
                if not trace_csv.is_file():
                    continue
                _, _, outcome = trace_subject(view, trace_csv)
                title = f"{label}, trial {int(trial)} ({outcome}): peg-centre path while turning"
                figure = turning_path_figure(trace_csv, hole, title, folder / f"fig9-path-{trace_csv.stem}.png")
                if figure is not None:
                    figures.append(figure)
        return figures


class ContactEstimateSection(PaperSection):
    """Table I: the error of the contact-direction estimate per set-up, beside the paper's."""

    name = "contact_estimate"

    def markdown(self, view: RunView, labels: list[str]) -> list[str]:
        groups = [(label, view.group(label)) for label in labels]
        return ["", *table_i_markdown(groups, view.reference.get("strategies", {}))]
