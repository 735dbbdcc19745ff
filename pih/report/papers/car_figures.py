"""The CaR paper's figures from a run (paper 001): 14 (start positions by the attempt that succeeded),
15 (outcome against inclination and distance) and 9 (the peg-centre path while turning each way); and one the
paper does not have, the contact at the start of each attempt of a traced trial (its Fig. 2 (c) question)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from pih.report.papers.car_tables import released_attempt

OUTCOMES = (  # the paper's colours: first, second, third success, failure
    ("first attempt", 1.0, "tab:blue", "o"),
    ("second attempt", 2.0, "lightskyblue", "^"),
    ("third attempt", 3.0, "tab:green", "s"),
)
FAILURE_COLOUR = "tab:red"


def start_positions_figure(label: str, group: pd.DataFrame, target: Path) -> Path:
    """Figure 14: the top of the peg at the start, coloured by the attempt that succeeded by the paper's criterion,
    ringed in black where that peg was not inserted (ground truth); circles at 2 and 4 mm."""
    fig = Figure(figsize=(5.5, 5), layout="constrained")
    ax = fig.add_subplot()
    outcome = released_attempt(group)
    for name, k, colour, marker in OUTCOMES:
        hit = outcome == k
        ax.scatter(group.loc[hit, "top_x_mm"], group.loc[hit, "top_y_mm"], c=colour, marker=marker, s=22,
                   label=f"{name} ({int(hit.sum())})")  # fmt: skip
    failed = outcome.isna()
    ax.scatter(group.loc[failed, "top_x_mm"], group.loc[failed, "top_y_mm"], c=FAILURE_COLOUR, marker="x", s=22,
               label=f"failure ({int(failed.sum())})")  # fmt: skip
    false = outcome.notna() & ~group["success"].astype(bool)
    ax.scatter(group.loc[false, "top_x_mm"], group.loc[false, "top_y_mm"], facecolors="none", edgecolors="black",
               s=70, label=f"released, not inserted ({int(false.sum())})")  # fmt: skip
    angle = np.linspace(0, 2 * math.pi, 200)
    for radius, colour in ((2.0, "red"), (4.0, "green")):
        ax.plot(radius * np.cos(angle), radius * np.sin(angle), color=colour, lw=1, label=f"{radius:g} mm")
    ax.set(xlabel="x (mm)", ylabel="y (mm)", aspect="equal",
           title=f"{label}: start of the peg top by the attempt that succeeded ({len(group)} trials)")  # fmt: skip
    ax.title.set_fontsize(9)
    ax.legend(fontsize=7, loc="upper right")
    fig.savefig(target, dpi=120)
    return target


def success_distribution_figure(label: str, group: pd.DataFrame, target: Path) -> Path:
    """Figure 15: share of trials by outcome (the paper's criterion), against the inclination (1° bins) and the
    top's distance (1 mm), each bar topped by its number of trials."""
    fig = Figure(figsize=(10, 3.8), layout="constrained")
    outcome = released_attempt(group)
    columns = [(name, colour, outcome == k) for name, k, colour, _ in OUTCOMES]
    columns.append(("failure", FAILURE_COLOUR, outcome.isna()))
    tilt = group.get("initial_error.tilt_deg", pd.Series(0.0, index=group.index)).fillna(0.0)
    for ax, values, width, xlabel in zip(
        fig.subplots(1, 2),
        (tilt, group["top_distance_mm"]),
        (1.0, 1.0),
        ("inclination (°)", "distance of the peg top from the hole axis (mm)"),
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
                ax.annotate(f"n={int(n)}", (x, 100), xytext=(0, 2), textcoords="offset points", ha="center",
                            fontsize=7)  # fmt: skip
        ax.set(xlabel=xlabel, ylabel="share of trials (%)", ylim=(0, 110))
    fig.axes[0].legend(fontsize=7, loc="lower left")
    fig.suptitle(f"{label}: outcome by inclination and by distance ({len(group)} trials; n = trials per bar)")
    fig.savefig(target, dpi=120)
    return target


def turning_path_figure(trace_csv: Path, hole_radius_mm: float | None, title: str, target: Path) -> Path | None:
    """Figure 9: the peg-centre path while the palm turns counterclockwise and clockwise, hole edge drawn."""
    trace = pd.read_csv(trace_csv)
    if "spin_rad_s" not in trace or not (trace["spin_rad_s"] != 0).any():
        return None
    fig = Figure(figsize=(5.5, 5), layout="constrained")
    ax = fig.add_subplot()
    x, y = trace["x_m"] * 1e3, trace["y_m"] * 1e3
    for sign, colour, width, name in ((1, "tab:blue", 3.0, "counterclockwise"), (-1, "tab:orange", 1.0, "clockwise")):
        turning = np.sign(trace["spin_rad_s"]) == sign  # the broad ccw line shows under a cw path that retraces it
        ax.plot(x.where(turning), y.where(turning), color=colour, lw=width, alpha=0.8, label=f"turning {name}")
    ax.plot(x.iloc[0], y.iloc[0], "go", ms=5, label="start")
    if hole_radius_mm:
        angle = np.linspace(0, 2 * math.pi, 200)
        ax.plot(hole_radius_mm * np.cos(angle), hole_radius_mm * np.sin(angle), "k", lw=0.8, label="hole edge")
    ax.plot(0, 0, "k+", ms=8)
    ax.set(xlabel="x (mm)", ylabel="y (mm)", aspect="equal", title=title)
    ax.title.set_fontsize(9)
    ax.legend(fontsize=7)
    fig.savefig(target, dpi=120)
    return target


ATTEMPT_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple")


def contact_moves_figure(title: str, attempts: list[dict], trace_csv: Path | None, hole_radius_mm: float,
                         peg_radius_mm: float, target: Path) -> Path | None:  # fmt: skip
    """Top view of each attempt's start: the peg's end face, its lowest rim point and the contact, over the hole's
    edge, with the tip's path from the trace. Shows whether a correction moved the contact from the plate onto the
    hole's edge (paper 001, Fig. 2 (c) and II-D). None when no attempt pressed and turned."""
    pressed = [a for a in attempts if a.get("axis_xy_mm") is not None]
    if not pressed:
        return None
    fig = Figure(figsize=(6, 7), layout="constrained")
    ax = fig.add_subplot()
    angle = np.linspace(0, 2 * math.pi, 200)
    ax.plot(hole_radius_mm * np.cos(angle), hole_radius_mm * np.sin(angle), "k", lw=1.2, label="hole edge")
    if trace_csv is not None and trace_csv.is_file():
        trace = pd.read_csv(trace_csv)
        if "spin_rad_s" in trace:
            turning = trace["spin_rad_s"] != 0
            ax.plot((trace["x_m"] * 1e3).where(turning), (trace["y_m"] * 1e3).where(turning), color="0.5", lw=0.8,
                    label="tip path while turning (trace)")  # fmt: skip
    for attempt in pressed:
        colour = ATTEMPT_COLOURS[(attempt["attempt"] - 1) % len(ATTEMPT_COLOURS)]
        cx, cy = attempt["axis_xy_mm"]
        ax.plot(cx + peg_radius_mm * np.cos(angle), cy + peg_radius_mm * np.sin(angle), color=colour, lw=1, ls="--")
        outcome = "released" if attempt.get("released") else "no release"
        ax.plot(*attempt["contact_xy_mm"], marker="*", ms=12, color=colour, ls="none",
                label=f"attempt {attempt['attempt']}: contact, {attempt.get('contact_type')}, rim over the "
                      f"{attempt.get('rim_landed')} ({outcome})")  # fmt: skip
        if attempt.get("lowest_rim_xy_mm") is not None:
            ax.plot(*attempt["lowest_rim_xy_mm"], marker="v", ms=7, color=colour, ls="none")
    ax.plot(0, 0, "k+", ms=8)
    ax.set(xlabel="x (mm)", ylabel="y (mm)", aspect="equal", title=title)
    ax.title.set_fontsize(8)
    fig.legend(fontsize=7, loc="outside lower center", title="dashed: end face at the start; ▼ lowest rim point",
               title_fontsize=7)  # fmt: skip
    fig.savefig(target, dpi=120)
    return target
