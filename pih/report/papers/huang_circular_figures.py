"""Figures of paper 000's circular stage that the paper leaves open: spiral time against p·v, classification
accuracy and time against the sensor's zero error, and the CV-accuracy surface the three searches climb.
Matplotlib's object API only."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

SEARCH_MARKERS = {"ga": ("GA", "o"), "pso": ("PSO", "s"), "grid": ("GS", "^")}


def spiral_time_figure(points: pd.DataFrame, *, paper_time_s: float | None, implied_pv: float | None,
                       default_pv: float | None, target: Path) -> Path:  # fmt: skip
    """Mean spiral time (95 % interval) against p·v on log axes, with the geometric π·E[d²]/(p·v) of the run's own
    starts, the paper's time and the p·v it implies, and pih's default p·v.

    `points`: one row per arm, columns `pv_mm2_s`, `mean_time_s`, `ci_low`, `ci_high`, `predicted_s`, `label`.
    """
    fig = Figure(figsize=(7, 4.5), layout="constrained")
    ax = fig.add_subplot()
    points = points.sort_values("pv_mm2_s")
    err = np.vstack([points["mean_time_s"] - points["ci_low"], points["ci_high"] - points["mean_time_s"]])
    ax.errorbar(points["pv_mm2_s"], points["mean_time_s"], yerr=np.nan_to_num(err), fmt="o", capsize=3,
                label="simulated mean time (95 % interval)")  # fmt: skip
    ax.plot(points["pv_mm2_s"], points["predicted_s"], "k--", lw=0.8, label="π·mean(d²)/(p·v) of these starts")
    if paper_time_s is not None:
        ax.axhline(paper_time_s, color="C3", lw=0.8, label=f"paper 000, Table 2: {paper_time_s:g} s")
    if implied_pv is not None:
        ax.axvline(
            implied_pv, color="C3", ls=":", lw=1.0, label=f"p·v the paper's time implies: {implied_pv:.3g} mm²/s"
        )
    if default_pv is not None:
        ax.axvline(default_pv, color="C2", ls=":", lw=1.0, label=f"pih's default p·v: {default_pv:g} mm²/s")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set(xlabel="pitch × speed p·v (mm²/s, log)", ylabel="mean time to insert (s, log)",
           title="Archimedes spiral: mean time against p·v (successful trials)")  # fmt: skip
    ax.legend(fontsize=7)
    fig.savefig(target, dpi=120)
    return target


def bias_sweep_figure(points: pd.DataFrame, *, target: Path) -> Path:
    """Classification accuracy and mean time against the zero error's moment half-width, one line per method.

    `points`: columns `method`, `bias_moment_nm`, `accuracy` with `accuracy_low`, `accuracy_high` (its 95 %
    interval), `mean_time_s` with `ci_low`, `ci_high`.
    """
    fig = Figure(figsize=(10, 4), layout="constrained")
    accuracy_ax, time_ax = fig.subplots(1, 2)
    for method, group in points.groupby("method", sort=False):
        group = group.sort_values("bias_moment_nm")
        x = group["bias_moment_nm"] * 1e3
        spread = np.vstack([group["accuracy"] - group["accuracy_low"], group["accuracy_high"] - group["accuracy"]])
        accuracy_ax.errorbar(x, 100 * group["accuracy"], yerr=100 * np.nan_to_num(spread), fmt="o-", capsize=3,
                             label=str(method))  # fmt: skip
        err = np.vstack([group["mean_time_s"] - group["ci_low"], group["ci_high"] - group["mean_time_s"]])
        time_ax.errorbar(x, group["mean_time_s"], yerr=np.nan_to_num(err), fmt="o-", capsize=3, label=str(method))
    accuracy_ax.set(xlabel="zero error per tare, moment half-width ΔM_b (mN·m)", ylabel="classification accuracy (%)",
                    title="accuracy (95 % interval, clustered by trial)")  # fmt: skip
    time_ax.set(xlabel="zero error per tare, moment half-width ΔM_b (mN·m)", ylabel="mean time (s)",
                title="mean time (95 % interval), successful trials")  # fmt: skip
    for ax in (accuracy_ax, time_ax):
        ax.legend(fontsize=7)
    fig.savefig(target, dpi=120)
    return target


def cv_surface_figure(surface: pd.DataFrame, *, optima: dict[str, tuple[float, float, float]],
                      paper: dict[str, tuple[float, float]], grid: tuple[list[float], list[float]] | None,
                      folds: int, target: Path) -> Path:  # fmt: skip
    """Cross-validated accuracy over (C, gamma) on log axes, each search's optimum (filled) and the paper's
    (hollow) marked, the grid search's points dotted, and contours 1 and 5 points below the best.

    `surface`: columns `C`, `gamma`, `cv_accuracy` on a full grid. `optima`: method → (C, gamma, CV accuracy);
    `paper`: method → (C, gamma) as reported; methods are `ga`, `pso`, `grid`.
    """
    table = surface.pivot_table(index="gamma", columns="C", values="cv_accuracy")
    C, gamma, z = table.columns.to_numpy(float), table.index.to_numpy(float), 100 * table.to_numpy(float)
    fig = Figure(figsize=(7.5, 6), layout="constrained")
    ax = fig.add_subplot()
    mesh = ax.pcolormesh(C, gamma, z, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label=f"{folds}-fold CV accuracy (%)")
    best = float(np.nanmax(z))
    levels = sorted({best - 5.0, best - 1.0})
    lines = ax.contour(C, gamma, z, levels=levels, colors="w", linewidths=0.8)
    ax.clabel(lines, fmt=lambda v: f"{v:.1f} %", fontsize=7)
    if grid is not None:
        gc, gg = np.meshgrid(*grid)
        ax.plot(gc.ravel(), gg.ravel(), "w.", ms=3, label="grid-search points")
    for method, (c, g, accuracy) in optima.items():
        name, marker = SEARCH_MARKERS.get(method, (method, "o"))
        ax.plot(c, g, marker, ms=10, mec="k", mfc="C1", label=f"{name}: C {c:.2f}, g {g:.2f}, {100 * accuracy:.2f} %")
    for method, (c, g) in paper.items():
        name, marker = SEARCH_MARKERS.get(method, (method, "o"))
        ax.plot(c, g, marker, ms=10, mec="C3", mfc="none", mew=1.5, label=f"paper's {name}: C {c:g}, g {g:g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set(xlabel="C (log)", ylabel="gamma g (log)", title="CV accuracy of the RBF SVM and each search's optimum")
    ax.legend(fontsize=7, loc="lower left", framealpha=0.8)
    fig.savefig(target, dpi=120)
    return target
