"""Every CaR campaign (paper 001) end to end through the CLI with one or two trials per arm."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from pih.cli import app
from tests.conftest import REPO


def run(campaign: str, out: Path, trials: int) -> str:
    path = REPO / "campaigns" / f"{campaign}.yaml"
    result = CliRunner().invoke(app, ["run", "campaign", str(path), "--trials", str(trials), "--out", str(out)])
    assert result.exit_code == 0, result.output
    return (out / "report.md").read_text()


def test_car_vertical_writes_table_ii_and_figures_14_15_9(tmp_path: Path) -> None:
    report = run("car_vertical", tmp_path / "run", trials=2)
    assert "### Table II: CaR" in report
    for row in ("| within 2 mm |", "| within 4 mm |", "| all | 2 |", "| after second correction | 2 |"):
        assert row in report
    assert "| 100.0 % | " in report and "| 7.89 |" in report  # the paper's row printed beside
    names = {p.name for p in (tmp_path / "run").glob("*.png")}
    assert {"fig14-start-CaR.png", "fig15-outcome-CaR.png", "fig9-path-trial-0-CaR.png"} <= names
    rows = pd.read_json(tmp_path / "run" / "trials.jsonl", lines=True)
    assert rows["status"].eq("ok").all() and (rows["max_penetration_mm"] < 0.01).all()


def test_car_contact_estimation_writes_table_i(tmp_path: Path) -> None:
    report = run("car_contact_estimation", tmp_path / "run", trials=2)
    assert "### Table I: contact-direction estimate" in report
    for label, paper in (("16 mm, 20 N, 5°", "11.10 | 6.50"), ("16 mm, 10 N, 5°", "18.90"),
                         ("40 mm, 20 N, 5°", "8.70"), ("16 mm, 20 N, 10°", "6.49")):  # fmt: skip
        assert f"| estimate [{label}] | 2 of 2 |" in report and paper in report
    summary = pd.read_csv(tmp_path / "run" / "summary.csv")
    assert summary["success_rate"].isna().all()  # a measurement: no success rate to show


@pytest.mark.parametrize(
    ("campaign", "labels"),
    [
        ("car_horizontal", ["CaR"]),
        ("car_correction_angle", ["CaR [2°]", "CaR [3°]", "CaR [4°]", "CaR [5°]"]),
        ("car_friction", ["CaR [μ 0.2]", "CaR [μ 0.3]", "CaR [μ 0.5]", "CaR [μ 0.8]", "CaR [μ 0.5 5 N]"]),
        ("car_spiral_baseline", ["CaR", "Archimedes spiral"]),
    ],
)
def test_car_sweeps_and_baseline_run(campaign: str, labels: list[str], tmp_path: Path) -> None:
    report = run(campaign, tmp_path / "run", trials=1)
    summary = pd.read_csv(tmp_path / "run" / "summary.csv")
    assert summary["strategy"].tolist() == labels
    assert summary["trials"].eq(1).all() and summary["errors"].eq(0).all()
    assert all(f"### Table II: {label}" in report for label in labels if label.startswith("CaR"))
