"""Paper 002's report section (Lee et al., layered peg-in-hole with two 7-DOF arms): Tables I and II, the paired
change in joint power, the bi split, and figures 6 and 7 for the arms running `layered_search`.

Which table an arm belongs to is read from its rows (`p_motion`, `d_mode`), not its label, so one section
serves the P-phase, D-phase and full campaigns; a table or figure whose columns are missing (older rows,
error rows) is left out rather than failing the report.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from pih.report.figure_file import FigureFile
from pih.report.figures import trace_subject
from pih.report.frames import ok_rows
from pih.report.papers.layered_figures import paths_figure, rms_joints_figure
from pih.report.papers.layered_power import power_definitions_blocks
from pih.report.papers.layered_tables import (
    NONE_MODE,
    arm_mode,
    power_change_blocks,
    split_markdown,
    table_i,
    table_ii,
)
from pih.report.sections import PaperSection
from pih.report.table import Block
from pih.report.view import RunView
from pih.store import label_slug, trace_name


def success_radius_mm(view: RunView, label: str) -> float | None:
    """The arm's success radius: radial clearance + polygon error (None without the clearance in the manifest)."""
    arm = view.arm(label)
    clearance = arm.fact_mm("radial_clearance")
    return None if clearance is None else clearance + (arm.fact_mm("polygon_error") or 0.0)


def arms_in_phase(groups: list[tuple[str, pd.DataFrame]], field: str) -> list[tuple[str, pd.DataFrame]]:
    """The campaign arms that run a phase: their `field` (p_motion or d_mode) is recorded and not "none"."""
    return [(label, group) for label, group in groups if arm_mode(group, field) not in (None, NONE_MODE)]


def uni_bi_pairs(view: RunView, groups: list[tuple[str, pd.DataFrame]]) -> list[tuple[tuple, tuple]]:
    """(uni, bi) campaign arms of the same variant, in campaign order: the pairs whose joint power is compared."""
    by_motion: dict[str, dict[str | None, tuple[str, pd.DataFrame]]] = {"uni": {}, "bi": {}}
    for label, group in groups:
        motion = arm_mode(group, "p_motion")
        if motion in by_motion:
            by_motion[motion].setdefault(view.arm(label).variant, (label, group))
    return [(uni, by_motion["bi"][variant]) for variant, uni in by_motion["uni"].items() if variant in by_motion["bi"]]


SUCCESS_DEFINITION = (
    "Success (ground truth, judged by the scene): after a P-phase alone, the peg through the ring (its tip"
    " `through_depth_mm` below the ring's underside, within the clearance of its axis); with a D-phase, the peg in"
    " the coil to the insertion depth within the clearance of its axis, with the ring still on it. The rows hold"
    " `through_ring`, `ring_on_peg`, `coil_depth_mm`."
)


class LayeredSection(PaperSection):
    """Table I (P-phase motion, joint power), the uni/bi change in joint power, Table II (D-phase mode, failures),
    the bi split, and figures 6 (RMS joint torque and velocity) and 7 (end-effector paths)."""

    name = "layered_search"

    def content(self, view: RunView, labels: list[str]) -> list[Block]:
        groups = [(label, view.group(label)) for label in labels]
        reference = view.reference
        strategies = reference.get("strategies", {})
        lines: list[Block] = []
        if p_arms := arms_in_phase(groups, "p_motion"):
            lines += ["", table_i(p_arms, strategies)]
        for uni, bi in uni_bi_pairs(view, groups):
            lines += ["", *power_change_blocks(uni, bi, reference)]
            lines += ["", *definitions] if (definitions := power_definitions_blocks(uni, bi, reference)) else []
        if d_arms := arms_in_phase(groups, "d_mode"):
            radii = {label: success_radius_mm(view, label) for label, _ in d_arms}
            lines += ["", table_ii(d_arms, radii, strategies)]
        for label, group in groups:
            if split := split_markdown(label, group):
                lines += ["", *split]
        return ["", SUCCESS_DEFINITION, *lines] if lines else []

    def figures(self, view: RunView, labels: list[str], folder: Path) -> list[FigureFile]:
        groups = [(label, view.group(label)) for label in labels]
        figures = []
        subject = ", ".join(labels)
        if (fig6 := rms_joints_figure(groups, subject, folder / "fig6-rms-joints.png")) is not None:
            figures.append(fig6)
        for label, group in groups:
            if (fig7 := self._paths_figure(view, label, group, folder)) is not None:
                figures.append(fig7)
        return figures

    @staticmethod
    def _paths_figure(view: RunView, label: str, group: pd.DataFrame, folder: Path) -> FigureFile | None:
        """Figure 7 for the arm's first traced trial whose trace has both paths."""
        for trial in sorted(int(t) for t in group["trial"]):
            trace_csv = folder / "traces" / trace_name(trial, label)
            if not trace_csv.is_file():
                continue
            _, _, outcome = trace_subject(view, trace_csv)
            row = ok_rows(group[group["trial"] == trial])
            detected = row["detected_at_s"].iloc[0] if len(row) and "detected_at_s" in row else None
            detected = None if detected is None or pd.isna(detected) else float(detected)
            subject = f"{label}, trial {trial} ({outcome})"
            target = folder / f"fig7-paths-{label_slug(label)}.png"
            if (figure := paths_figure(trace_csv, subject, target, detected)) is not None:
                return figure
        return None
