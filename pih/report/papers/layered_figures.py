"""The layered peg-in-hole paper's figures from a run (paper 002): 6 (RMS joint torque and velocity per joint of
each robot arm, one bar per campaign arm) and 7 (both end-effector paths in the search plane for one trial).
In pih's style, written with captions (pih.report.figure_file)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.ticker import MaxNLocator

from pih.report.figure_file import COLOURS, DOUBLE_COLUMN, SINGLE_COLUMN, FigureFile, new_figure, save_figure
from pih.report.figures import arm_style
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


def rms_joints_figure(groups: list[tuple[str, pd.DataFrame]], subject: str, target: Path) -> FigureFile | None:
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
    fig = new_figure(DOUBLE_COLUMN, 4.4)
    axes = fig.subplots(len(ARMS), len(RMS_QUANTITIES), sharex=True, squeeze=False)
    joints = np.arange(1, JOINTS + 1)
    width = 0.8 / max(1, len(groups))
    colours = {label: arm_style(i)["color"] for i, (label, _) in enumerate(groups)}
    counts: dict[str, tuple[int, int]] = {}
    letters = iter("abcdefgh")
    for row, arm in enumerate(ARMS):
        for col, (stem, ylabel) in enumerate(RMS_QUANTITIES):
            ax = axes[row][col]
            for k, (label, (mean, std, n)) in enumerate(panels[(arm, stem)]):
                offset = (k - (len(panels[(arm, stem)]) - 1) / 2) * width
                ax.bar(joints + offset, mean, width=width, yerr=std, color=colours[label],
                       error_kw={"lw": 0.6, "capsize": 1.5}, label=label)  # fmt: skip
                counts[label] = (n, len(dict(groups)[label]))
            ax.set(ylabel=ylabel, title=f"({next(letters)}) {arm} arm", xticks=joints)
            ax.margins(y=0.12)
            if row == len(ARMS) - 1:
                ax.set_xlabel("joint")
    handles, names = [], []
    for ax in axes.ravel():
        for handle, name in zip(*ax.get_legend_handles_labels(), strict=True):
            if name not in names:
                handles.append(handle)
                names.append(f"{name}")
    fig.legend(handles, [f"{n} ({counts[n][0]} of {counts[n][1]} trials)" for n in names],
               loc="outside right upper")  # fmt: skip
    caption = (
        f"{subject}: RMS joint torque and velocity per joint of the task and the assist arm, one bar per campaign "
        "arm: the mean over the trials that searched and recorded them (status ok; the legend gives how many of "
        "the arm's trials), error bars ± 1 standard deviation (paper 002, Fig. 6)."
    )
    return save_figure(fig, target, caption)


def paths_figure(trace_csv: Path, subject: str, target: Path, detected_at_s: float | None = None) -> FigureFile | None:
    """Figure 7: both end-effector paths in the search plane, each relative to its own start (task solid, assist
    dashed), with the last detection marked when the row gives one. None when the trace lacks a path column."""
    trace = pd.read_csv(trace_csv)
    needed = [c for pair in PATH_COLUMNS.values() for c in pair]
    if any(c not in trace for c in needed) or trace.empty:
        return None
    fig = new_figure(SINGLE_COLUMN * 1.6, 3.0)
    ax = fig.add_subplot()
    at = None
    if detected_at_s is not None and "t_s" in trace and np.isfinite(detected_at_s):
        at = int(np.argmin(np.abs(trace["t_s"].to_numpy(dtype=float) - detected_at_s)))
    for arm, style, colour in (("task", "-", COLOURS["blue"]), ("assist", "--", COLOURS["orange"])):
        x_col, y_col = PATH_COLUMNS[arm]
        x = (trace[x_col] - trace[x_col].iloc[0]) * 1e3
        y = (trace[y_col] - trace[y_col].iloc[0]) * 1e3
        ax.plot(x, y, ls=style, color=colour, lw=1.0, label=f"{arm} arm end effector")
        if at is not None:
            ax.plot(x.iloc[at], y.iloc[at], ls="none", marker="o", color=colour, mfc="none", ms=6)
    ax.plot(0, 0, ls="none", marker="o", color=COLOURS["green"], ms=4, label="start (each its own)")
    if at is not None:
        ax.plot([], [], ls="none", marker="o", color=COLOURS["black"], mfc="none", ms=6,
                label=f"last detection ({detected_at_s:.2f} s)")  # fmt: skip
    ax.set(xlabel="x from start (mm)", ylabel="y from start (mm)", aspect="equal")
    ax.margins(0.05)
    ax.xaxis.set_major_locator(MaxNLocator(nbins=5))  # an equal-aspect panel may be narrow: labels must not touch
    fig.legend(loc="outside right upper")
    detection = " Rings mark each arm at the last detection." if at is not None else ""
    caption = (
        f"{subject}: both end effectors' paths in the search plane, each from its own start (task arm solid, assist "
        f"arm dashed), from the trial's trace (paper 002, Fig. 7).{detection}"
    )
    return save_figure(fig, target, caption)
