"""The keyed-peg Table 2 campaign end to end: 2 trials per method, tiny classifiers, through the CLI."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import yaml
from typer.testing import CliRunner

from pih.cli import app
from tests.conftest import REPO


def test_huang_circular_runs_end_to_end(tiny_models, write_campaign, tmp_path: Path) -> None:
    _, _, models = tiny_models
    campaign = yaml.safe_load((REPO / "campaigns" / "huang_circular.yaml").read_text())
    for entry, method in zip(campaign["strategies"][:3], ("ga", "pso", "grid"), strict=True):
        campaign["strategies"][campaign["strategies"].index(entry)] = {
            "from": entry,
            "params": {"classifier": str(models[method].path)},
        }
    out = tmp_path / "run"
    result = CliRunner().invoke(
        app, ["run", "campaign", str(write_campaign(campaign)), "--trials", "2", "--out", str(out), "--jobs", "2"]
    )
    assert result.exit_code == 0, result.output
    summary = pd.read_csv(out / "summary.csv")
    assert list(summary["strategy"]) == [
        "Position vector (GA-SVM)", "Position vector (PSO-SVM)", "Position vector (GS-SVM)", "Archimedes spiral",
    ]  # fmt: skip
    assert summary["trials"].tolist() == [2, 2, 2, 2]
    assert summary["accuracy"][:3].between(0, 1).all() and pd.isna(summary["accuracy"][3])
    assert summary["paper_accuracy"].tolist()[:3] == [0.9, 0.8667, 0.7334]
    report = (out / "report.md").read_text()
    assert "| strategy | trials | accuracy | paper accuracy | success (95 % CI)" in report
    assert (out / "final_offset.png").stat().st_size > 10_000
    traces = sorted(p.name for p in (out / "traces").glob("*.csv"))
    assert len(traces) == 4 and traces[0].startswith("trial-0-")
    for trace in traces:
        assert (out / trace.replace(".csv", ".png")).is_file()
        assert f"({trace.replace('.csv', '.png')})" in report
