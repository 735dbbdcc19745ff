"""PNG figures of a run: the final offset of every trial (paper 000, figure 9) and, for each saved trace,
the peg-centre path in the plane beside the wrench over time (figure 8). Matplotlib's object API only:
no pyplot, no global backend state."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from pih.report.summary import arm_labels, rows_frame


def radial_clearance_mm(manifest: dict[str, Any]) -> float | None:
    geometry = manifest["campaign"]["scenario"]["geometry"]
    if "hole_diameter_mm" in geometry and "peg_diameter_mm" in geometry:
        return (geometry["hole_diameter_mm"] - geometry["peg_diameter_mm"]) / 2
    return None


def final_offset_figure(rows: list[dict[str, Any]], manifest: dict[str, Any], target: Path) -> Path | None:
    """Final offset of the peg axis from the hole axis, per trial and strategy, with the clearance marked."""
    frame = rows_frame(rows)
    if frame.empty or "final_offset_mm" not in frame:
        return None
    fig = Figure(figsize=(7, 3.5), layout="constrained")
    ax = fig.add_subplot()
    order = arm_labels(manifest["campaign"])
    for label in [x for x in order if x in set(frame["strategy"])]:
        group = frame[frame["strategy"] == label]
        ok = group["success"].astype(bool)
        ax.plot(group["trial"], group["final_offset_mm"], "o", ms=4, label=label)
        ax.plot(group.loc[~ok, "trial"], group.loc[~ok, "final_offset_mm"], "kx", ms=7)
    clearance = radial_clearance_mm(manifest)
    if clearance is not None:
        ax.axhline(clearance, color="k", ls="--", lw=0.8, label=f"radial clearance {clearance:g} mm")
    ax.set(xlabel="trial", ylabel="final offset from hole axis (mm)", title="Final position error (x: failed)")
    ax.legend(fontsize=7)
    fig.savefig(target, dpi=120)
    return target


def trace_figure(trace_csv: Path, manifest: dict[str, Any], target: Path) -> Path:
    """Peg-centre path in the plane (true and commanded) and the tared wrench over time, for one trial."""
    trace = pd.read_csv(trace_csv)
    fig = Figure(figsize=(10, 4), layout="constrained")
    path_ax, force_ax = fig.subplots(1, 2, width_ratios=[1, 1.6])
    path_ax.plot(trace["x_m"] * 1e3, trace["y_m"] * 1e3, lw=1.2, label="peg centre")
    path_ax.plot(trace["cmd_x_m"] * 1e3, trace["cmd_y_m"] * 1e3, "--", lw=0.8, label="commanded")
    path_ax.plot(trace["x_m"].iloc[0] * 1e3, trace["y_m"].iloc[0] * 1e3, "go", ms=5, label="start")
    clearance = radial_clearance_mm(manifest)
    if clearance is not None:
        angle = np.linspace(0, 2 * math.pi, 100)
        path_ax.plot(clearance * np.cos(angle), clearance * np.sin(angle), "k", lw=0.8, label="capture circle")
    path_ax.plot(0, 0, "k+", ms=8)
    path_ax.set(xlabel="x (mm)", ylabel="y (mm)", aspect="equal", title="path in the plane (hole at 0, 0)")
    path_ax.legend(fontsize=7)
    moment_ax = force_ax.twinx()
    for column, color in (("fx_n", "C0"), ("fy_n", "C1"), ("fz_n", "C2")):
        force_ax.plot(trace["t_s"], trace[column], color=color, lw=0.8, label=column[:2].upper())
    for column, color in (("mx_nm", "C3"), ("my_nm", "C4")):
        moment_ax.plot(trace["t_s"], trace[column], color=color, lw=0.8, label=column[:2].upper())
    force_ax.set(xlabel="simulated time (s)", ylabel="force (N)", title=trace_csv.stem)
    moment_ax.set_ylabel("moment (N·m)")
    handles = force_ax.get_legend_handles_labels()[0] + moment_ax.get_legend_handles_labels()[0]
    force_ax.legend(handles=handles, fontsize=7, loc="upper right")
    fig.savefig(target, dpi=120)
    return target


def write_figures(run_path: Path, rows: list[dict[str, Any]], manifest: dict[str, Any]) -> list[Path]:
    """Every figure the run's data allows, written into the run directory; returns their paths."""
    figures = []
    if (final := final_offset_figure(rows, manifest, run_path / "final_offset.png")) is not None:
        figures.append(final)
    for trace_csv in sorted((run_path / "traces").glob("*.csv")):
        figures.append(trace_figure(trace_csv, manifest, run_path / f"{trace_csv.stem}.png"))
    return figures
