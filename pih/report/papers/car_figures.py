"""The CaR paper's figures from a run (paper 001): 14 (start positions by the attempt that succeeded),
15 (outcome against inclination and distance) and 9 (the peg-centre path while turning each way); and one the
paper does not have, the contact at the start of each attempt of a traced trial (its Fig. 2 (c) question).
In pih's style, written with captions (pih.report.figure_file)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.ticker import MaxNLocator

from pih.report.figure_file import COLOURS, DOUBLE_COLUMN, SINGLE_COLUMN, FigureFile, new_figure, save_figure
from pih.report.papers.car_tables import released_attempt

OUTCOMES = (  # first, second, third success (the paper's criterion); failure below. One colour, one meaning.
    ("first attempt", 1.0, COLOURS["blue"], "o"),
    ("second attempt", 2.0, COLOURS["sky"], "^"),
    ("third attempt", 3.0, COLOURS["green"], "s"),
)
FAILURE_COLOUR = COLOURS["vermillion"]
CRITERION = "released within three attempts, the paper's criterion"


def start_positions_figure(label: str, group: pd.DataFrame, target: Path) -> FigureFile:
    """Figure 14: the top of the peg at the start, coloured by the attempt that succeeded by the paper's criterion,
    ringed in black where that peg was not inserted (ground truth); circles at 2 and 4 mm."""
    fig = new_figure(DOUBLE_COLUMN * 0.8, 3.6)
    ax = fig.add_subplot()
    outcome = released_attempt(group)
    for name, k, colour, marker in OUTCOMES:
        hit = outcome == k
        ax.scatter(group.loc[hit, "top_x_mm"], group.loc[hit, "top_y_mm"], c=colour, marker=marker, s=18,
                   label=f"{name} ({int(hit.sum())})")  # fmt: skip
    failed = outcome.isna()
    ax.scatter(group.loc[failed, "top_x_mm"], group.loc[failed, "top_y_mm"], c=FAILURE_COLOUR, marker="x", s=18,
               label=f"failure ({int(failed.sum())})")  # fmt: skip
    false = outcome.notna() & ~group["success"].astype(bool)
    ax.scatter(group.loc[false, "top_x_mm"], group.loc[false, "top_y_mm"], facecolors="none", edgecolors="black",
               s=60, linewidths=0.8, label=f"released, not inserted ({int(false.sum())})")  # fmt: skip
    angle = np.linspace(0, 2 * math.pi, 200)
    for radius, style in ((2.0, ":"), (4.0, "--")):
        ax.plot(radius * np.cos(angle), radius * np.sin(angle), color=COLOURS["grey"], ls=style, lw=0.8,
                label=f"{radius:g} mm from the hole axis")  # fmt: skip
    ax.set(xlabel="x (mm)", ylabel="y (mm)", aspect="equal")
    ax.margins(0.05)
    ax.xaxis.set_major_locator(MaxNLocator(nbins=5))  # an equal-aspect panel may be narrow: labels must not touch
    fig.legend(loc="outside right upper")
    caption = (
        f"{label}: where the top of the peg started, for {len(group)} trials, by the attempt that succeeded "
        f"({CRITERION}); a black ring marks a peg that was released but not inserted (ground truth). The grey "
        "circles are 2 mm (dotted) and 4 mm (dashed) from the hole axis (paper 001, Fig. 14)."
    )
    return save_figure(fig, target, caption)


def success_distribution_figure(label: str, group: pd.DataFrame, target: Path) -> FigureFile:
    """Figure 15: share of trials by outcome (the paper's criterion), against the inclination (1° bins) and the
    top's distance (1 mm), each bar topped by its number of trials."""
    fig = new_figure(DOUBLE_COLUMN, 2.8)
    outcome = released_attempt(group)
    columns = [(name, colour, outcome == k) for name, k, colour, _ in OUTCOMES]
    columns.append(("failure", FAILURE_COLOUR, outcome.isna()))
    tilt = group.get("initial_error.tilt_deg", pd.Series(0.0, index=group.index)).fillna(0.0)
    for ax, values, width, xlabel, panel in zip(
        fig.subplots(1, 2),
        (tilt, group["top_distance_mm"]),
        (1.0, 1.0),
        ("inclination (°)", "distance of the peg top from the hole axis (mm)"),
        ("(a)", "(b)"),
        strict=True,
    ):
        bins = np.floor(values / width).astype(int)
        edges = np.arange(bins.min(), bins.max() + 1) if len(bins) else np.array([], dtype=int)
        centres = edges * width + width / 2
        bottom = np.zeros(len(edges))
        totals = np.array([(bins == e).sum() for e in edges], dtype=float)
        for name, colour, mask in columns:
            share = np.array([((bins == e) & mask).sum() for e in edges]) / np.where(totals > 0, totals, 1)
            ax.bar(centres, 100 * share, width=0.9 * width, bottom=100 * bottom, color=colour, label=name)
            bottom += share
        for x, n in zip(centres, totals, strict=True):
            if n:
                ax.annotate(f"{int(n)}", (x, 100), xytext=(0, 1.5), textcoords="offset points", ha="center",
                            va="bottom", fontsize=6)  # fmt: skip
        ax.set(xlabel=xlabel, ylabel="share of trials (%)", ylim=(0, 112), title=panel)
        ax.set_yticks([0, 25, 50, 75, 100])
    handles, names = fig.axes[0].get_legend_handles_labels()
    fig.legend(handles, names, loc="outside right upper")
    caption = (
        f"{label}: share of the {len(group)} trials by outcome ({CRITERION}: success at the first, second or "
        "third attempt, or failure), (a) against the inclination in 1° bins and (b) against the start distance of "
        "the peg top from the hole axis in 1 mm bins; the number above each bar is its trials (paper 001, Fig. 15)."
    )
    return save_figure(fig, target, caption)


def _top_view(fig: Any, ax: Any) -> None:
    """A view from above, the hole axis marked +, in millimetres at equal scale, its legend to the right."""
    ax.plot(0, 0, ls="none", marker="+", color=COLOURS["black"], ms=7)
    ax.set(xlabel="x (mm)", ylabel="y (mm)", aspect="equal")
    ax.margins(0.05)
    ax.xaxis.set_major_locator(MaxNLocator(nbins=5))  # an equal-aspect panel may be narrow: labels must not touch
    fig.legend(loc="outside right upper")


def turning_path_figure(trace_csv: Path, hole_radius_mm: float | None, subject: str,
                        target: Path) -> FigureFile | None:  # fmt: skip
    """Figure 9: the peg-centre path while the palm turns counterclockwise and clockwise, hole edge drawn."""
    trace = pd.read_csv(trace_csv)
    if "spin_rad_s" not in trace or not (trace["spin_rad_s"] != 0).any():
        return None
    fig = new_figure(SINGLE_COLUMN * 1.6, 3.0)
    ax = fig.add_subplot()
    x, y = trace["x_m"] * 1e3, trace["y_m"] * 1e3
    for sign, colour, width, name in ((1, "blue", 3.0, "counterclockwise"), (-1, "orange", 1.0, "clockwise")):
        turning = np.sign(trace["spin_rad_s"]) == sign  # the broad ccw line shows under a cw path that retraces it
        ax.plot(x.where(turning), y.where(turning), color=COLOURS[colour], lw=width, alpha=0.8,
                label=f"turning {name}")  # fmt: skip
    ax.plot(x.iloc[0], y.iloc[0], ls="none", marker="o", color=COLOURS["green"], ms=4, label="start")
    if hole_radius_mm:
        angle = np.linspace(0, 2 * math.pi, 200)
        ax.plot(hole_radius_mm * np.cos(angle), hole_radius_mm * np.sin(angle), color=COLOURS["black"], lw=0.8,
                label="hole edge")  # fmt: skip
    _top_view(fig, ax)
    caption = (
        f"{subject}: the peg centre's path in the plane while the palm turns counterclockwise (broad line) and "
        "clockwise (narrow), from the trial's trace; + is the hole axis (paper 001, Fig. 9)."
    )
    return save_figure(fig, target, caption)


ATTEMPT_COLOURS = ("blue", "orange", "green", "purple")


def contact_moves_figure(subject: str, attempts: list[dict], trace_csv: Path | None, hole_radius_mm: float,
                         peg_radius_mm: float, target: Path) -> FigureFile | None:  # fmt: skip
    """Top view of each attempt's start: the peg's end face, its lowest rim point and the contact, over the hole's
    edge, with the tip's path from the trace. Shows whether a correction moved the contact from the plate onto the
    hole's edge (paper 001, Fig. 2 (c) and II-D). None when no attempt pressed and turned."""
    pressed = [a for a in attempts if a.get("axis_xy_mm") is not None]
    if not pressed:
        return None
    fig = new_figure(DOUBLE_COLUMN, 3.6)
    ax = fig.add_subplot()
    angle = np.linspace(0, 2 * math.pi, 200)
    ax.plot(hole_radius_mm * np.cos(angle), hole_radius_mm * np.sin(angle), color=COLOURS["black"], lw=1.0,
            label="hole edge")  # fmt: skip
    if trace_csv is not None and trace_csv.is_file():
        trace = pd.read_csv(trace_csv)
        if "spin_rad_s" in trace:
            turning = trace["spin_rad_s"] != 0
            ax.plot((trace["x_m"] * 1e3).where(turning), (trace["y_m"] * 1e3).where(turning), color=COLOURS["grey"],
                    lw=0.6, label="tip path while turning")  # fmt: skip
    for attempt in pressed:
        colour = COLOURS[ATTEMPT_COLOURS[(attempt["attempt"] - 1) % len(ATTEMPT_COLOURS)]]
        cx, cy = attempt["axis_xy_mm"]
        ax.plot(cx + peg_radius_mm * np.cos(angle), cy + peg_radius_mm * np.sin(angle), color=colour, lw=0.8, ls="--")
        outcome = "released" if attempt.get("released") else "no release"
        ax.plot(*attempt["contact_xy_mm"], marker="*", ms=9, color=colour, ls="none",
                label=f"attempt {attempt['attempt']}: {attempt.get('contact_type')} contact,\nrim over the "
                      f"{attempt.get('rim_landed')} ({outcome})")  # fmt: skip
        if attempt.get("lowest_rim_xy_mm") is not None:
            ax.plot(*attempt["lowest_rim_xy_mm"], marker="v", ms=5, color=colour, ls="none")
    _top_view(fig, ax)
    caption = (
        f"{subject}: top view of the start of each attempt that pressed and turned. Dashed circles are the peg's end "
        "face at the start, stars the contact, triangles the lowest rim point, all in the attempt's colour; the "
        "black circle is the hole's edge and the grey line the tip's path while turning (paper 001, Fig. 2 (c))."
    )
    return save_figure(fig, target, caption)
