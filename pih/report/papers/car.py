"""Paper 001's report sections: Table II, the per-attempt diagnosis and figures 14, 15, 9 and the contact moves
for CaR arms; Table I for contact estimates."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from pih.report.figure_file import FigureFile
from pih.report.figures import trace_subject
from pih.report.papers.car_diagnosis import diagnosis_blocks
from pih.report.papers.car_figures import (
    contact_moves_figure,
    start_positions_figure,
    success_distribution_figure,
    turning_path_figure,
)
from pih.report.papers.car_tables import table_i_table, table_ii_blocks, with_top_distance
from pih.report.sections import PaperSection
from pih.report.table import Block
from pih.report.view import RunView
from pih.store import label_slug, trace_name


def _arm_frame(view: RunView, label: str) -> pd.DataFrame:
    """One arm's rows with the start position of the peg's top (the arm's own peg length)."""
    group = view.group(label)
    if "initial_error.x_mm" not in group:
        return group
    return with_top_distance(group, view.arm(label).fact_mm("peg_length") or 0.0)


def _table_reference(view: RunView, label: str) -> dict[str, dict[str, float]]:
    """Table II's paper figures: the campaign's `reference.table`, and the arm's own reported rate on the "all" row
    where the table has none (a sweep's arms, the horizontal set-up): the paper's rates are by its criterion."""
    table = dict(view.reference.get("table", {}))
    arm = view.reference.get("strategies", {}).get(label, {})
    if "all" not in table and "success_rate" in arm:
        table["all"] = {"success_rate": arm["success_rate"]}
    return table


class CaRSection(PaperSection):
    """Table II (within 2 mm, 4 mm, all; success after each correction; time by attempt), the per-attempt
    diagnosis, figures 14, 15, 9 and each traced trial's contact moves."""

    name = "car"

    def content(self, view: RunView, labels: list[str]) -> list[Block]:
        lines: list[Block] = []
        for label in labels:
            group = _arm_frame(view, label)
            lines += ["", *table_ii_blocks(label, group, _table_reference(view, label))]
            hole = view.arm(label).fact_mm("hole_radius")
            clearance = view.arm(label).fact_mm("radial_clearance")
            diameters = {} if hole is None or clearance is None else {
                "hole_diameter_mm": 2 * hole, "peg_diameter_mm": 2 * (hole - clearance)}  # fmt: skip
            diagnosis = diagnosis_blocks(label, group, **diameters)
            lines += ["", *diagnosis] if diagnosis else []
        return lines

    def figures(self, view: RunView, labels: list[str], folder: Path) -> list[FigureFile]:
        figures = []
        for label in labels:
            group = _arm_frame(view, label)
            if "top_distance_mm" not in group:
                continue
            slug = label_slug(label)
            figures.append(start_positions_figure(label, group, folder / f"fig14-start-{slug}.png"))
            figures.append(success_distribution_figure(label, group, folder / f"fig15-outcome-{slug}.png"))
        for label in labels:
            arm = view.arm(label)
            hole = arm.fact_mm("hole_radius")
            group = view.group(label)
            for trial in sorted(group["trial"]):
                trace_csv = folder / "traces" / trace_name(int(trial), label)
                if not trace_csv.is_file():
                    continue
                _, _, outcome = trace_subject(view, trace_csv)
                subject = f"{label}, trial {int(trial)} ({outcome})"
                figure = turning_path_figure(trace_csv, hole, subject, folder / f"fig9-path-{trace_csv.stem}.png")
                if figure is not None:
                    figures.append(figure)
                attempts = group.loc[group["trial"] == trial, "attempts"].iloc[0] if "attempts" in group else None
                if hole is None or not isinstance(attempts, list):
                    continue
                peg = hole - (arm.fact_mm("radial_clearance") or 0.0)
                target = folder / f"contacts-{trace_csv.stem}.png"
                figure = contact_moves_figure(subject, attempts, trace_csv, hole, peg, target)
                if figure is not None:
                    figures.append(figure)
        return figures


class ContactEstimateSection(PaperSection):
    """Table I: the error of the contact-direction estimate per set-up, beside the paper's."""

    name = "contact_estimate"

    def content(self, view: RunView, labels: list[str]) -> list[Block]:
        groups = [(label, view.group(label)) for label in labels]
        return ["", table_i_table(groups, view.reference.get("strategies", {}))]
