"""Figures of paper 000's circular stage that the paper leaves open: spiral time against p·v, classification
accuracy and time against the sensor's zero error, and the CV-accuracy surface the three searches climb.
In pih's style, written with captions (pih.report.figure_file); matplotlib's object API only."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from pih.report.figure_file import (
    COLOURS,
    DOUBLE_COLUMN,
    FigureFile,
    new_figure,
    plain_log_ticks,
    plain_number,
    save_figure,
)
from pih.report.figures import arm_style

SEARCH_MARKERS = {"ga": ("GA", "o"), "pso": ("PSO", "s"), "grid": ("GS", "^")}


def spiral_time_figure(points: pd.DataFrame, *, paper_time_s: float | None, implied_pv: float | None,
                       default_pv: float | None, target: Path) -> FigureFile:  # fmt: skip
    """Mean spiral time (95 % interval) against p·v on log axes, with the geometric π·E[d²]/(p·v) of the run's own
    starts, the paper's time and the p·v it implies, and pih's default p·v.

    `points`: one row per arm, columns `pv_mm2_s`, `mean_time_s`, `ci_low`, `ci_high`, `predicted_s`, `label`,
    `trials`.
    """
    fig = new_figure(DOUBLE_COLUMN, 3.2)
    ax = fig.add_subplot()
    points = points.sort_values("pv_mm2_s")
    mean = points["mean_time_s"].to_numpy(float)
    floor = 0.5 * np.nanmin(mean) if np.isfinite(mean).any() else 0.1  # a log axis cannot show an interval to 0
    low = np.clip(points["ci_low"].to_numpy(float), floor, None)
    high = points["ci_high"].to_numpy(float)
    err = np.nan_to_num(np.vstack([mean - low, high - mean]))
    ax.errorbar(points["pv_mm2_s"], mean, yerr=err, fmt="o", color=COLOURS["blue"], ms=4,
                label="simulated mean time (95 % interval)", zorder=3)  # fmt: skip
    ax.plot(points["pv_mm2_s"], points["predicted_s"], color=COLOURS["black"], ls="--", lw=0.8,
            label="π·mean(d²)/(p·v) of these starts")  # fmt: skip
    if paper_time_s is not None:
        ax.axhline(paper_time_s, color=COLOURS["vermillion"], lw=0.8, zorder=1,
                   label=f"paper 000, Table 2: {paper_time_s:g} s")  # fmt: skip
    if implied_pv is not None:
        ax.axvline(implied_pv, color=COLOURS["vermillion"], ls=":", lw=1.0, zorder=1,
                   label=f"p·v the paper's time implies: {implied_pv:.3g} mm²/s")  # fmt: skip
    if default_pv is not None:
        ax.axvline(default_pv, color=COLOURS["green"], ls="-.", lw=1.0, zorder=1,
                   label=f"pih's default p·v: {default_pv:g} mm²/s")  # fmt: skip
    ax.set_xscale("log")
    ax.set_yscale("log")
    xs = _positive([*points["pv_mm2_s"], implied_pv, default_pv])
    ys = _positive([*low, *high, *points["predicted_s"], paper_time_s])
    if len(xs):  # an arm without a success has no time: the limits come from what there is
        ax.set_xlim(xs.min() / 1.5, xs.max() * 1.5)
    if len(ys):
        ax.set_ylim(ys.min() / 1.5, ys.max() * 1.5)
    plain_log_ticks(ax.xaxis)
    plain_log_ticks(ax.yaxis)
    ax.set(xlabel="pitch × speed p·v (mm²/s)", ylabel="mean time to insert (s)")
    fig.legend(loc="outside right upper")
    trials = int(points["trials"].sum()) if "trials" in points else None
    counts = f" from {trials} trials over {len(points)} arms" if trials is not None else f" over {len(points)} arms"
    clipped = " Intervals reaching below the axis are cut at it." if (points["ci_low"] < floor).any() else ""
    caption = (
        f"Archimedes spiral: mean time to insert of the successful trials against the pitch × speed p·v, log axes"
        f"{counts}; bars are 95 % intervals. The dashed line is the geometric π·mean(d²)/(p·v) of the run's own "
        f"starts; the vermillion lines are the paper's time and the p·v it would imply, the dash-dotted line pih's "
        f"default p·v.{clipped}"
    )
    return save_figure(fig, target, caption)


def _positive(values: list[float | None]) -> np.ndarray:
    """The finite, positive values (what a log axis can show)."""
    array = np.array([np.nan if v is None else v for v in values], dtype=float)
    return array[np.isfinite(array) & (array > 0)]


def bias_sweep_figure(points: pd.DataFrame, *, target: Path) -> FigureFile:
    """Classification accuracy and mean time against the zero error's moment half-width, one line per method.

    `points`: columns `method`, `bias_moment_nm`, `accuracy` with `accuracy_low`, `accuracy_high` (its 95 %
    interval), `mean_time_s` with `ci_low`, `ci_high`.
    """
    fig = new_figure(DOUBLE_COLUMN, 2.8)
    accuracy_ax, time_ax = fig.subplots(1, 2)
    for i, (method, group) in enumerate(points.groupby("method", sort=False)):
        group = group.sort_values("bias_moment_nm")
        x = group["bias_moment_nm"] * 1e3
        style = arm_style(i)
        spread = np.vstack([group["accuracy"] - group["accuracy_low"], group["accuracy_high"] - group["accuracy"]])
        accuracy_ax.errorbar(x, 100 * group["accuracy"], yerr=100 * np.nan_to_num(spread), ms=4, label=str(method),
                             **style)  # fmt: skip
        err = np.vstack([group["mean_time_s"] - group["ci_low"], group["ci_high"] - group["mean_time_s"]])
        time_ax.errorbar(x, group["mean_time_s"], yerr=np.nan_to_num(err), ms=4, label=str(method), **style)
    xlabel = "zero error per tare, moment half-width ΔM_b (mN·m)"
    accuracy_ax.set(xlabel=xlabel, ylabel="classification accuracy (%)", title="(a) accuracy")
    time_ax.set(xlabel=xlabel, ylabel="mean time (s)", title="(b) mean time of successes")
    for ax in (accuracy_ax, time_ax):
        ax.margins(x=0.08, y=0.1)
    handles, labels = accuracy_ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside right upper")
    trials = int(points["trials"].sum()) if "trials" in points else None
    counts = f" ({trials} trials)" if trials is not None else ""
    caption = (
        f"Position-vector search against the wrist sensor's zero error{counts}, one line per classifier: (a) "
        "classification accuracy with its 95 % interval clustered by trial, (b) mean time of the successful trials "
        "with its 95 % interval."
    )
    return save_figure(fig, target, caption)


def cv_surface_figure(surface: pd.DataFrame, *, optima: dict[str, tuple[float, float, float]],
                      paper: dict[str, tuple[float, float]], grid: tuple[list[float], list[float]] | None,
                      folds: int, target: Path) -> FigureFile:  # fmt: skip
    """Cross-validated accuracy over (C, gamma) on log axes, each search's optimum (filled) and the paper's
    (hollow) marked, the grid search's points dotted, and contours 1 and 5 points below the best.

    `surface`: columns `C`, `gamma`, `cv_accuracy` on a full grid. `optima`: method → (C, gamma, CV accuracy);
    `paper`: method → (C, gamma) as reported; methods are `ga`, `pso`, `grid`.
    """
    table = surface.pivot_table(index="gamma", columns="C", values="cv_accuracy")
    C, gamma, z = table.columns.to_numpy(float), table.index.to_numpy(float), 100 * table.to_numpy(float)
    fig = new_figure(DOUBLE_COLUMN, 4.2)
    ax = fig.add_subplot()
    mesh = ax.pcolormesh(C, gamma, z, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label=f"{folds}-fold CV accuracy (%)")
    best = float(np.nanmax(z))
    levels = sorted({best - 5.0, best - 1.0})
    lines = ax.contour(C, gamma, z, levels=levels, colors="w", linewidths=0.8)
    ax.clabel(lines, fmt=lambda v: f"{v:.1f} %", fontsize=6)
    if grid is not None:
        gc, gg = np.meshgrid(*grid)
        ax.plot(gc.ravel(), gg.ravel(), ls="none", marker=".", color="w", ms=2, label="grid-search points")
    for method, (c, g, accuracy) in optima.items():
        name, marker = SEARCH_MARKERS.get(method, (method, "o"))
        label = f"{name}: C {plain_number(round(c, 2))}, g {plain_number(round(g, 2))}, {100 * accuracy:.2f} %"
        ax.plot(c, g, ls="none", marker=marker, ms=8, mec="k", mfc=COLOURS["orange"], label=label)
    for method, (c, g) in paper.items():
        name, marker = SEARCH_MARKERS.get(method, (method, "o"))
        ax.plot(c, g, ls="none", marker=marker, ms=8, mec=COLOURS["vermillion"], mfc="none", mew=1.5,
                label=f"paper's {name}: C {c:g}, g {g:g}")  # fmt: skip
    ax.set_xscale("log")
    ax.set_yscale("log")
    plain_log_ticks(ax.xaxis)
    plain_log_ticks(ax.yaxis)
    ax.set(xlabel="C (–)", ylabel="gamma g (–)")
    fig.legend(loc="outside right upper")
    caption = (
        f"{folds}-fold cross-validated accuracy of the RBF SVM over C and gamma (log axes), with the contours 1 and 5 "
        "points below the best; filled markers are each search's optimum, hollow vermillion markers the paper's."
    )
    return save_figure(fig, target, caption)
