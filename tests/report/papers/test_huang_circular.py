"""Paper 000's circular-stage sections from hand-made rows: the p·v the paper's time implies, the spiral sweep, the
position vector's classifications against the zero error, and the CV-surface figure."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from pih.report.papers.huang_circular import (
    PositionVectorSection,
    SpiralSection,
    classification_parts,
    implied_pv_mm2_s,
)
from pih.report.papers.huang_circular_figures import cv_surface_figure
from pih.report.stats import clustered_interval
from pih.report.view import RunView

CAMPAIGN = {
    "name": "sweep",
    "trials": 2,
    "initial_error": {"position": {"kind": "uniform_disc", "radius_mm": 0.6}},
    "variants": [{"name": "fast"}, {"name": "slow", "scenario": {"robot": {"move_speed_mm_s": 0.5}}}],
    "reference": {"source": "test", "strategies": {"spiral": {"mean_time_s": 228.1}, "pv": {"accuracy": 0.9}}},
}


def arm(label: str, variant: str, strategy: str, *, speed: float, bias_nm: float = 0.0076) -> dict:
    return {"label": f"{label} [{variant}]", "strategy": strategy, "variant": variant,
            "params": {"pitch_mm": 0.08} if strategy == "spiral" else {},
            "robot_params": {"move_speed_mm_s": speed, "wrench_sensor": "wrist"},
            "sensor_params": {"wrist": {"tare_bias_force_n": 0.0682, "tare_bias_moment_nm": bias_nm}}}  # fmt: skip


def row(trial: int, label: str, *, time_s: float, distance: float, **extra) -> dict:
    return {"trial": trial, "strategy": label, "status": "ok", "success": True, "time_s": time_s,
            "initial_error": {"distance_mm": distance}, **extra}  # fmt: skip


def test_the_papers_spiral_time_implies_its_pv() -> None:
    # π·E[d²]/(p·v) with E[d²] = R²/2 on the 0.6 mm disc: p·v = π·0.18 / 228.1
    assert implied_pv_mm2_s(228.1, 0.6) == pytest.approx(math.pi * 0.18 / 228.1)
    assert implied_pv_mm2_s(228.1, 0.6) == pytest.approx(0.00248, abs=1e-5)


def test_spiral_section_tabulates_time_against_pv_and_draws_the_sweep(tmp_path: Path) -> None:
    arms = [arm("spiral", "fast", "spiral", speed=2.0), arm("spiral", "slow", "spiral", speed=0.5)]
    times = {arms[0]["label"]: (2.0, 3.0), arms[1]["label"]: (7.0, 9.0)}
    rows = [row(t, label, time_s=s, distance=0.3) for label, each in times.items() for t, s in enumerate(each)]
    view = RunView({"campaign": CAMPAIGN, "arms": arms}, rows)
    labels = [a["label"] for a in arms]
    lines = SpiralSection().markdown(view, labels)
    fast = next(line for line in lines if line.startswith("| spiral [fast]"))
    cells = [c.strip() for c in fast.strip("|").split("|")]
    assert cells[1:5] == ["0.08", "2", "0.16", "2"]
    assert (
        cells[6] == "2.50 (n = 2: too few for an interval)"
        and cells[7] == f"{math.pi * 0.09 / 0.16:.2f}"
        and cells[8] == "228.10"
    )
    assert any("implies p·v = π·(R²/2)/T = 0.00248 mm²/s" in line for line in lines)
    figures = SpiralSection().figures(view, labels, tmp_path)
    assert [f.name for f in figures] == ["spiral-time-vs-pv.png"] and figures[0].png.stat().st_size > 10_000


def test_classifications_split_into_radial_and_angular_parts() -> None:
    group = pd.DataFrame({"predicted": [["large-S0", "small-S0", "coincidence"]],
                          "true": [["large-S1", "large-S0", "small-L0"]]})  # fmt: skip
    # right: none; radial right: the first (large); angular, where both have an angle: S0/S1 wrong, S0/S0 right
    assert classification_parts(group) == (3, 0, 1, 2, 1)


def test_accuracy_interval_is_clustered_by_trial() -> None:
    assert clustered_interval([1, 1, 1], [2, 2, 2]) == pytest.approx((0.5, 0.5))  # every trial alike: no spread
    low, high = clustered_interval([2, 0, 2, 0], [2, 2, 2, 2])
    assert low < 0.5 < high and high - low > 0.5  # all-or-nothing trials: four trials say little


def test_position_vector_section_reads_the_zero_error_of_each_arm(tmp_path: Path) -> None:
    arms = [arm("pv", "fast", "position_vector", speed=2.0, bias_nm=0.0),
            arm("pv", "slow", "position_vector", speed=0.5, bias_nm=0.0076)]  # fmt: skip
    rows = [
        row(0, arms[0]["label"], time_s=1.0, distance=0.3, predicted=["large-S0"], true=["large-S0"]),
        row(0, arms[1]["label"], time_s=2.0, distance=0.3, predicted=["small-S0", "coincidence"],
            true=["large-S0", "coincidence"]),
    ]  # fmt: skip
    view = RunView({"campaign": CAMPAIGN, "arms": arms}, rows)
    labels = [a["label"] for a in arms]
    lines = PositionVectorSection().markdown(view, labels)
    slow = [c.strip() for c in next(line for line in lines if line.startswith("| pv [slow]")).strip("|").split("|")]
    assert slow[1] == "0.0682, 0.0076" and slow[2] == "0.5" and slow[3] == "2"
    assert (
        slow[4] == "50.0 % (n = 1: too few for an interval)"
        and slow[5] == "90.0 %"
        and slow[6] == "50.0 %"
        and slow[7] == "100.0 %"
    )
    figures = PositionVectorSection().figures(view, labels, tmp_path)
    assert [f.name for f in figures] == ["accuracy-vs-zero-error.png"]


def test_cv_surface_figure_marks_each_search_and_the_papers(tmp_path: Path) -> None:
    values = np.geomspace(0.1, 100.0, 5)
    surface = pd.DataFrame([{"C": c, "gamma": g, "cv_accuracy": 0.5 + 0.1 * math.log10(c * g + 1)}
                            for c in values for g in values])  # fmt: skip
    target = cv_surface_figure(
        surface, optima={"ga": (50.0, 20.0, 0.88), "pso": (40.0, 30.0, 0.88), "grid": (100.0, 10.0, 0.88)},
        paper={"grid": (97.62, 99.36)}, grid=([1.0, 10.0], [1.0, 10.0]), folds=5, target=tmp_path / "s.png",
    )  # fmt: skip
    assert target.png.stat().st_size > 10_000 and "each search's optimum" in target.caption
