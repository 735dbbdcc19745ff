"""The layered peg-in-hole paper's figures from a run (paper 002): 6 (RMS joint torque and velocity per joint of
each robot arm, one bar per campaign arm) and 7 (both end-effector paths in the search plane for one trial)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from pih.report.frames import ok_rows
from pih.report.papers.layered_tables import ARMS

JOINTS = 7
RMS_QUANTITIES = (  # row field stem, axis label
    ("rms_torque", "RMS joint torque (N·m)"),
    ("rms_velocity", "RMS joint velocity (rad/s)"),
)
RMS_UNITS = {"rms_torque": "nm", "rms_velocity": "rad_s"}
PATH_COLUMNS = {arm: (f"{arm}_x_m", f"{arm}_y_m") for arm in ARMS}


def _joint_values(value: object) -> np.ndarray | None:
    """A row's per-joint list as 7 finite floats, or None (missing, null, wrong length, not numbers)."""
    if not isinstance(value, list | tuple) or len(value) != JOINTS:
        return None
    try:
        values = np.array(value, dtype=float)
    except (TypeError, ValueError):
        return None
    return values if np.isfinite(values).all() else None


def joint_means(group: pd.DataFrame, field: str) -> tuple[np.ndarray, np.ndarray, int] | None:
    """Mean and standard deviation per joint over the status-ok rows whose `field` is 7 finite numbers."""
    if field not in group:
        return None
    rows = [v for v in map(_joint_values, ok_rows(group)[field]) if v is not None]
    if not rows:
        return None
    values = np.array(rows)
    return values.mean(axis=0), values.std(axis=0, ddof=1) if len(values) > 1 else np.zeros(JOINTS), len(values)


def rms_joints_figure(groups: list[tuple[str, pd.DataFrame]], title: str, target: Path) -> Path | None:
    """Figure 6: RMS torque and velocity per joint, rows task/assist arm, one bar per campaign arm (± 1 sd).

    None when no campaign arm has any of the RMS lists.
    """
    panels = {
        (arm, stem): [(label, m) for label, group in groups if (m := joint_means(group, f"{stem}_{arm}_{unit}"))]
        for arm in ARMS
        for stem, unit in RMS_UNITS.items()
    }
    if not any(panels.values()):
        return None
    fig = Figure(figsize=(11, 6.5), layout="constrained")
    axes = fig.subplots(len(ARMS), len(RMS_QUANTITIES), sharex=True)
    joints = np.arange(1, JOINTS + 1)
    width = 0.8 / max(1, len(groups))
    colours = {label: f"C{i}" for i, (label, _) in enumerate(groups)}
    for row, arm in enumerate(ARMS):
        for col, (stem, ylabel) in enumerate(RMS_QUANTITIES):
            ax = axes[row][col]
            for k, (label, (mean, std, n)) in enumerate(panels[(arm, stem)]):
                offset = (k - (len(panels[(arm, stem)]) - 1) / 2) * width
                ax.bar(joints + offset, mean, width=width, yerr=std, capsize=2, color=colours[label],
                       error_kw={"lw": 0.7}, label=f"{label} ({n} trials)")  # fmt: skip
            ax.set(ylabel=ylabel, title=f"{arm} arm", xticks=joints)
            ax.title.set_fontsize(9)
            if row == len(ARMS) - 1:
                ax.set_xlabel("joint")
            if panels[(arm, stem)]:
                ax.legend(fontsize=7)
    fig.suptitle(f"{title}: RMS joint torque and velocity per joint (mean over status-ok trials, bars ± 1 sd)")
    fig.savefig(target, dpi=120)
    return target


def paths_figure(trace_csv: Path, title: str, target: Path, detected_at_s: float | None = None) -> Path | None:
    """Figure 7: both end-effector paths in the search plane, each relative to its own start (task solid, assist
    dashed), with the last detection marked when the row gives one. None when the trace lacks a path column."""
    trace = pd.read_csv(trace_csv)
    needed = [c for pair in PATH_COLUMNS.values() for c in pair]
    if any(c not in trace for c in needed) or trace.empty:
        return None
    fig = Figure(figsize=(5.5, 5), layout="constrained")
    ax = fig.add_subplot()
    at = None
    if detected_at_s is not None and "t_s" in trace and np.isfinite(detected_at_s):
        at = int(np.argmin(np.abs(trace["t_s"].to_numpy(dtype=float) - detected_at_s)))
    for arm, style, colour in (("task", "-", "tab:blue"), ("assist", "--", "tab:orange")):
        x_col, y_col = PATH_COLUMNS[arm]
        x = (trace[x_col] - trace[x_col].iloc[0]) * 1e3
        y = (trace[y_col] - trace[y_col].iloc[0]) * 1e3
        ax.plot(x, y, style, color=colour, lw=1.2, label=f"{arm} arm end effector")
        if at is not None:
            ax.plot(x.iloc[at], y.iloc[at], "o", color=colour, mfc="none", ms=7)
    ax.plot(0, 0, "go", ms=5, label="start (each its own)")
    if at is not None:
        ax.plot([], [], "ko", mfc="none", ms=7, label=f"last detection ({detected_at_s:.2f} s)")
    ax.set(xlabel="x from start (mm)", ylabel="y from start (mm)", aspect="equal", title=title)
    ax.title.set_fontsize(9)
    ax.legend(fontsize=7)
    fig.savefig(target, dpi=120)
    return target
