"""The core figures of a run: the final offset of every trial (paper 000, figure 9) and, for each saved trace,
the peg-centre path in the plane beside the wrench over time (figure 8). Drawn in pih's style and written as
PNG, PDF and SVG with a caption (pih.report.figure_file). Matplotlib's object API only: no pyplot, no global
backend state."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.ticker import MaxNLocator

from pih.report.figure_file import COLOURS, DOUBLE_COLUMN, FigureFile, new_figure, plain_log_ticks, save_figure
from pih.report.view import RunView
from pih.store import label_slug

OFFSET_FLOOR_MM = 1e-4  # 0.1 µm: an offset axis on a log scale shows exact zeros here
_TRACE_NAME = re.compile(r"^trial-(\d+)-(.*)$")
ARM_COLOURS = ("blue", "orange", "green", "purple", "sky", "vermillion", "yellow", "grey")
ARM_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "<")


LEGEND_BESIDE = 16  # legend entries that still fit beside the axes of a 2.8 in high figure


def arm_style(index: int) -> dict[str, Any]:
    """Colour and marker of the index-th arm of a figure (colour-blind safe, one meaning each)."""
    return {"color": COLOURS[ARM_COLOURS[index % len(ARM_COLOURS)]], "marker": ARM_MARKERS[index % len(ARM_MARKERS)]}


def final_offset_figure(view: RunView, target: Path) -> FigureFile | None:
    """Final offset of the peg axis from the hole axis, per trial and arm, on a log axis with each arm's success
    radius (the clearance plus what the polygonal hole adds at its corners)."""
    frame = view.frame
    if frame.empty or "final_offset_mm" not in frame:
        return None
    offsets = frame["final_offset_mm"].astype(float).clip(lower=OFFSET_FLOOR_MM)
    labels = view.labels()
    # a legend of many arms (a sweep) goes below the axes in columns, the figure growing to hold it
    entries = 2 * len(labels) + 1
    columns = 1 if entries <= LEGEND_BESIDE else 3 if max(map(len, labels)) <= 20 else 2
    fig = new_figure(DOUBLE_COLUMN, 2.8 if columns == 1 else 2.8 + 0.2 * math.ceil(entries / columns))
    ax = fig.add_subplot()
    for i, label in enumerate(labels):
        group = view.group(label)
        ok = group["success"].astype(bool).to_numpy()
        style = arm_style(i)
        values = offsets[group.index].to_numpy()
        if ok.any():  # a legend entry only for what is drawn
            ax.plot(group["trial"][ok], values[ok], ls="none", ms=4, label=f"{label}: inserted", **style)
        if (~ok).any():
            ax.plot(group["trial"][~ok], values[~ok], ls="none", ms=5, mfc="none", mew=1.0,
                    label=f"{label}: not inserted", **style)  # fmt: skip
    radii = sorted({round(r, 6) for a in view.arms if (r := _success_radius_mm(a.facts)) is not None})
    for radius in radii:
        ax.axhline(radius, color=COLOURS["black"], ls="--", lw=0.7, label=f"success radius {radius:.4g} mm")
    ax.set_yscale("log")
    low = min([float(offsets.min()), *radii])
    high = max([float(offsets.max()), *radii])
    ax.set_ylim(low / 2, high * 2)
    plain_log_ticks(ax.yaxis)
    trials = frame["trial"].astype(int)
    ax.xaxis.set_major_locator(MaxNLocator(nbins=8, integer=True, min_n_ticks=1))
    ax.set_xlim(trials.min() - 0.6, trials.max() + 0.6)
    ax.set(xlabel="trial", ylabel="final offset from hole axis (mm)")
    if columns == 1:
        fig.legend(loc="outside right upper")
    else:
        fig.legend(loc="outside lower center", ncols=columns)
    exact_zero = int((frame["final_offset_mm"].astype(float) < OFFSET_FLOOR_MM).sum())
    zeros = f" Offsets below {OFFSET_FLOOR_MM:g} mm ({exact_zero} trials) are drawn at it." if exact_zero else ""
    caption = (
        f"Final offset of the peg tip from the hole axis for each of {len(frame)} trials ({len(labels)} arms; "
        f"log scale). Filled markers were inserted (ground truth: at depth, within the success radius), hollow ones "
        f"were not; the dashed line is the success radius, the radial clearance plus the polygonal hole's corner "
        f"error.{zeros}"
    )
    return save_figure(fig, target, caption)


def _success_radius_mm(facts: dict[str, float]) -> float | None:
    if "radial_clearance_m" not in facts:
        return None
    return (facts["radial_clearance_m"] + facts.get("polygon_error_m", 0.0)) * 1e3


def wrench_columns(trace: pd.DataFrame) -> list[str]:
    """The first wrench sensor's six columns (`<sensor>_fx_n` ... `<sensor>_mz_nm`)."""
    fx = next((c for c in trace.columns if c.endswith("fx_n")), None)
    if fx is None:
        return []
    prefix = fx[: -len("fx_n")]
    return [f"{prefix}{c}" for c in ("fx_n", "fy_n", "fz_n", "mx_nm", "my_nm", "mz_nm")]


def trace_subject(view: RunView, trace_csv: Path) -> tuple[str, int | None, str]:
    """The arm label, trial index and a short outcome ('inserted at 3.21 s', 'failed: ...') of a trace file."""
    match = _TRACE_NAME.match(trace_csv.stem)
    if match is None:
        return trace_csv.stem, None, ""
    trial, slug = int(match.group(1)), match.group(2)
    label = next((x for x in view.labels() if label_slug(x) == slug), slug)
    row = view.frame[(view.frame["strategy"] == label) & (view.frame["trial"] == trial)]
    if row.empty:
        return label, trial, "no recorded row"
    r = row.iloc[0]
    if bool(r["success"]):
        return label, trial, f"inserted at {float(r['time_s']):.2f} s"
    reason = str(r["reason"]).splitlines()[0] if r["reason"] else str(r["status"])
    return label, trial, f"{'failed' if r['status'] == 'ok' else r['status']}: {reason[:60]}"


FORCE_COLOURS = (("x", "blue"), ("y", "orange"), ("z", "green"))


def trace_figure(trace_csv: Path, view: RunView, target: Path) -> FigureFile:
    """Peg-centre path in the plane (true and commanded) beside the tared wrist force and moment over time, for one
    trial: force and moment on axes of their own, each with its unit."""
    trace = pd.read_csv(trace_csv)
    label, trial, outcome = trace_subject(view, trace_csv)
    columns = wrench_columns(trace)
    with_path = {"x_m", "y_m", "cmd_x_m", "cmd_y_m"} <= set(trace.columns)  # a robot with other paths (two arms)
    fig = new_figure(DOUBLE_COLUMN, 3.2)
    if with_path:
        path_grid, wrench_grid = fig.add_gridspec(1, 2, width_ratios=[1, 1.5])
        path_ax = fig.add_subplot(path_grid)
        circle = _path_panel(path_ax, trace, _success_radius_mm(view.arm(label).facts))
        force_ax, moment_ax = wrench_grid.subgridspec(2, 1).subplots(sharex=True)
    else:
        force_ax, moment_ax = fig.subplots(2, 1, sharex=True)
        circle = ""
    for column, (axis, colour) in zip(columns[:3], FORCE_COLOURS, strict=False):
        force_ax.plot(trace["t_s"], trace[column], color=COLOURS[colour], lw=0.8, label=f"F{axis}")
    for column, (axis, colour) in zip(columns[3:6], FORCE_COLOURS, strict=False):
        moment_ax.plot(trace["t_s"], trace[column], color=COLOURS[colour], lw=0.8, label=f"M{axis}")
    force_ax.set(ylabel="force (N)")
    moment_ax.set(xlabel="simulated time (s)", ylabel="moment (N·m)")
    if columns:
        force_ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
        moment_ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
    subject = f"{label}, trial {trial} ({outcome})" if trial is not None else label
    path = ("Left: the peg tip's path in the plane (solid) and the commanded path (dashed), the hole axis at the "
            f"origin{circle}. Right: ") if with_path else ""  # fmt: skip
    caption = f"{subject}. {path}the tared wrench at the wrist sensor over simulated time, force above, moment below."
    return save_figure(fig, target, caption)


def _path_panel(path_ax: Any, trace: pd.DataFrame, success_radius_mm: float | None) -> str:
    """The peg centre's true and commanded path in the plane; the success circle where it is large enough to see.
    Returns the caption's words for the circle."""
    x, y = trace["x_m"] * 1e3, trace["y_m"] * 1e3
    path_ax.plot(x, y, color=COLOURS["blue"], lw=1.0, label="peg tip")
    path_ax.plot(trace["cmd_x_m"] * 1e3, trace["cmd_y_m"] * 1e3, color=COLOURS["orange"], ls="--", lw=0.8,
                 label="commanded")  # fmt: skip
    path_ax.plot(x.iloc[0], y.iloc[0], ls="none", marker="o", color=COLOURS["green"], ms=4, label="start")
    path_ax.plot(0, 0, ls="none", marker="+", color=COLOURS["black"], ms=7)
    span = max(float(np.ptp(x)), float(np.ptp(y)), 1e-9)
    words = ""
    if success_radius_mm is not None and success_radius_mm > 0.02 * span:
        angle = np.linspace(0, 2 * math.pi, 100)
        path_ax.plot(success_radius_mm * np.cos(angle), success_radius_mm * np.sin(angle), color=COLOURS["black"],
                     lw=0.6)  # fmt: skip
        words = f", the circle its success radius ({success_radius_mm:.3g} mm)"
    elif success_radius_mm is not None:
        words = f" (+; the success radius, {success_radius_mm:.3g} mm, is too small to draw at this scale)"
    path_ax.set(xlabel="x (mm)", ylabel="y (mm)", aspect="equal")
    path_ax.margins(0.08)
    path_ax.xaxis.set_major_locator(MaxNLocator(nbins=4))  # a narrow panel: few ticks, or their labels run together
    return words


def write_figures(run_path: Path, view: RunView) -> list[FigureFile]:
    """Every core figure the run's data allows, written into the run directory."""
    figures = []
    if (final := final_offset_figure(view, run_path / "final_offset.png")) is not None:
        figures.append(final)
    for trace_csv in sorted((run_path / "traces").glob("*.csv")):
        figures.append(trace_figure(trace_csv, view, run_path / f"{trace_csv.stem}.png"))
    return figures
