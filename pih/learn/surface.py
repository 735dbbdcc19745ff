"""The CV-accuracy surface the three searches climb, for the figure that shows why they agree.

It is evaluated through the searches' own `Fitness` (the same folds, the same cache), on a log grid the training
file states (`cv_surface:`), and drawn with each search's optimum and the paper's marked. No search reads it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from pih.learn.config import SurfaceSpec, TrainingSpec
from pih.learn.search import Fitness, Progress, SearchResult
from pih.report.papers.huang_circular_figures import cv_surface_figure

SURFACE_CSV, SURFACE_PNG = "cv_surface.csv", "cv_surface.png"


def surface_values(spec: SurfaceSpec) -> np.ndarray:
    """The grid's values on each axis: `points` log-spaced from `low` to `high`."""
    return np.geomspace(spec.low, spec.high, spec.points)


def cv_surface(fitness: Fitness, spec: SurfaceSpec, *, on_step: Progress | None = None) -> pd.DataFrame:
    """CV accuracy at every (C, gamma) of the grid, one row each."""
    values = surface_values(spec)
    rows = []
    for C in values:  # a row of the grid at a time: its points' folds run together
        line = [(float(C), float(gamma)) for gamma in values]
        for (c, gamma), accuracy in zip(line, fitness.many(line), strict=True):
            rows.append({"C": c, "gamma": gamma, "cv_accuracy": accuracy})
        if on_step is not None:
            on_step(len(rows), len(values) ** 2)
    return pd.DataFrame(rows)


def write_surface(spec: TrainingSpec, surface: pd.DataFrame, results: list[SearchResult], out: Path) -> Path:
    """Write `cv_surface.csv` and the figure `cv_surface.png` (with its PDF and SVG beside; the searches' optima and
    the paper's marked) into `out`; return the PNG's path."""
    surface.to_csv(out / SURFACE_CSV, index=False)
    optima = {r.method: (r.C, r.gamma, r.cv_accuracy) for r in results}
    paper = {method: (ref.C, ref.gamma) for method, ref in spec.reference.items()}
    grid = (spec.searches.grid.C, spec.searches.grid.gamma) if spec.searches.grid else None
    figure = cv_surface_figure(
        surface, optima=optima, paper=paper, grid=grid, folds=spec.cv_folds, target=out / SURFACE_PNG
    )
    return figure.png
