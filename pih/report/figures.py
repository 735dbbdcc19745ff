"""PNG figures of a run: the final offset of every trial (paper 000, figure 9) and, for each saved trace,
the peg-centre path in the plane beside the wrench over time (figure 8). Matplotlib's object API only:
no pyplot, no global backend state."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from pih.report.view import RunView
from pih.store import label_slug

OFFSET_FLOOR_MM = 1e-4  # 0.1 µm: an offset axis on a log scale shows exact zeros here
_TRACE_NAME = re.compile(r"^trial-(\d+)-(.*)$")


def final_offset_figure(view: RunView, target: Path) -> Path | None:
    """Final offset of the peg axis from the hole axis, per trial and arm, on a log axis with the clearance."""
    frame = view.frame
    if frame.empty or "final_offset_mm" not in frame:
        return None
    fig = Figure(figsize=(7, 3.8), layout="constrained")
    ax = fig.add_subplot()
    offsets = frame["final_offset_mm"].astype(float).clip(lower=OFFSET_FLOOR_MM)
    for label in view.labels():
        group = view.group(label)
        ok = group["success"].astype(bool)
        ax.plot(group["trial"], offsets[group.index], "o", ms=4, label=label)
        ax.plot(group.loc[~ok, "trial"], offsets[group.index][~ok], "kx", ms=7)
    if not frame["success"].astype(bool).all():
        ax.plot([], [], "kx", ms=7, label="failed")
    clearances = sorted({c for a in view.arms if (c := a.fact_mm("radial_clearance")) is not None})
    for clearance in clearances:
        ax.axhline(clearance, color="k", ls="--", lw=0.8, label=f"radial clearance {clearance:g} mm")
    ax.set_yscale("log")
    ax.set_ylim(min([offsets.min(), *clearances]) / 2, max([offsets.max(), *clearances]) * 2)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set(xlabel="trial", ylabel="final offset from hole axis (mm, log)",
           title=f"{view.campaign['name']}: final offset of the peg from the hole axis, per trial")  # fmt: skip
    ax.legend(fontsize=7)
    fig.savefig(target, dpi=120)
    return target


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


def trace_figure(trace_csv: Path, view: RunView, target: Path) -> Path:
    """Peg-centre path in the plane (true and commanded) and the tared wrench over time, for one trial."""
    trace = pd.read_csv(trace_csv)
    label, trial, outcome = trace_subject(view, trace_csv)
    fig = Figure(figsize=(10, 4), layout="constrained")
    if not {"x_m", "y_m", "cmd_x_m", "cmd_y_m"} <= set(trace.columns):  # a robot with other paths (two arms)
        force_ax = fig.subplots(1, 1)
    else:
        path_ax, force_ax = fig.subplots(1, 2, width_ratios=[1, 1.6])
        _path_panel(path_ax, trace, view.arm(label).fact_mm("radial_clearance"))
    moment_ax = force_ax.twinx()
    columns = wrench_columns(trace)
    for column, color in zip(columns[:3], ("C0", "C1", "C2"), strict=False):
        force_ax.plot(trace["t_s"], trace[column], color=color, lw=0.8, label=f"F{column[-3]} (N, left axis)")
    for column, color in zip(columns[3:5], ("C3", "C4"), strict=False):
        moment_ax.plot(trace["t_s"], trace[column], color=color, lw=0.8, ls="--",
                       label=f"M{column[-4]} (N·m, right axis)")  # fmt: skip
    force_ax.set(xlabel="simulated time (s)", ylabel="force (N)", title="tared wrist wrench")
    moment_ax.set_ylabel("moment (N·m)")
    handles = force_ax.get_legend_handles_labels()[0] + moment_ax.get_legend_handles_labels()[0]
    force_ax.legend(handles=handles, fontsize=7, loc="upper right")
    fig.suptitle(f"{label}, trial {trial}: {outcome}" if trial is not None else label)
    fig.savefig(target, dpi=120)
    return target


def _path_panel(path_ax: Any, trace: pd.DataFrame, clearance: float | None) -> None:
    """The peg centre's true and commanded path in the plane, around the capture circle."""
    path_ax.plot(trace["x_m"] * 1e3, trace["y_m"] * 1e3, lw=1.2, label="peg centre")
    path_ax.plot(trace["cmd_x_m"] * 1e3, trace["cmd_y_m"] * 1e3, "--", lw=0.8, label="commanded")
    path_ax.plot(trace["x_m"].iloc[0] * 1e3, trace["y_m"].iloc[0] * 1e3, "go", ms=5, label="start")
    if clearance is not None:
        angle = np.linspace(0, 2 * math.pi, 100)
        path_ax.plot(clearance * np.cos(angle), clearance * np.sin(angle), "k", lw=0.8, label="capture circle")
    path_ax.plot(0, 0, "k+", ms=8)
    path_ax.set(xlabel="x (mm)", ylabel="y (mm)", aspect="equal", title="path in the plane (hole at 0, 0)")
    path_ax.legend(fontsize=7)


def write_figures(run_path: Path, view: RunView) -> list[Path]:
    """Every core figure the run's data allows, written into the run directory; returns their paths."""
    figures = []
    if (final := final_offset_figure(view, run_path / "final_offset.png")) is not None:
        figures.append(final)
    for trace_csv in sorted((run_path / "traces").glob("*.csv")):
        figures.append(trace_figure(trace_csv, view, run_path / f"{trace_csv.stem}.png"))
    return figures
