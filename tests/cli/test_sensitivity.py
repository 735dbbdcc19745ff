"""`pih sensitivity`: a real screening of a small campaign, refused and resumed runs, and its report."""

from __future__ import annotations

import json
from pathlib import Path

import yaml
from typer.testing import CliRunner

from pih.cli import app
from tests.conftest import small_campaign

runner = CliRunner()
FACTORS = {
    "trials": 2,
    "trajectories": 2,
    "seed": 4,
    "factors": [
        {"key": "scenario.geometry.friction", "low": 0.2, "high": 0.5, "reason": "dry to oiled"},
        {"key": "params.press_n", "low": 5.0, "high": 15.0, "scale": "log", "reason": "half to one and a half"},
    ],
    "metrics": [{"name": "mean press (N)", "field": "max_force_n", "arm": "Archimedes spiral"}],
}


def rows(run: Path) -> list[dict]:
    lines = (run / "trials.jsonl").read_text().splitlines()
    return sorted(({k: v for k, v in json.loads(x).items() if k != "wall_s"} for x in lines),
                  key=lambda r: (r["trial"], r["strategy"]))  # fmt: skip


def test_a_screening_runs_reports_and_resumes_to_the_same_rows(write_campaign, tmp_path: Path) -> None:
    campaign = write_campaign(small_campaign())
    factors = tmp_path / "factors.yaml"
    factors.write_text(yaml.safe_dump(FACTORS))
    out = tmp_path / "screen"
    args = ["sensitivity", str(campaign), "--factors", str(factors), "--out", str(out), "--jobs", "1"]

    dry = runner.invoke(app, [*args, "--dry-run"])
    assert dry.exit_code == 0, dry.output
    assert (
        "2 factors, 6 points (2 trajectories) and pih's own values, 1 strategies x 2 starts: 14 trial rows"
        in dry.stdout
    )
    assert not out.exists()

    done = runner.invoke(app, args)
    assert done.exit_code == 0, done.output
    assert done.stdout.strip().splitlines()[-1] == str(out / "sensitivity.md")
    report = json.loads((out / "sensitivity.json").read_text())
    assert report["method"]["library"] == "SALib" and len(report["points"]) == 6
    metrics = report["metrics"]
    assert set(metrics) == {"Archimedes spiral: success (ground truth)",
                            "Archimedes spiral: mean time of successes (s)", "mean press (N)"}  # fmt: skip
    assert all(len(m["values"]) == 6 for m in metrics.values())
    text = (out / "sensitivity.md").read_text()
    assert "## What this result hinges on" in text and "| friction | `scenario.geometry.friction` | 0.3 |" in text
    first = rows(out / "run")
    assert len(first) == 14 and {r["variant"] for r in first} == {"default"} | {f"p{j:03d}" for j in range(6)}

    again = runner.invoke(app, args)
    assert again.exit_code == 2 and "holds a screening already" in again.stderr

    trials = out / "run" / "trials.jsonl"
    kept = trials.read_text().splitlines()[:-3]  # as a killed run leaves it
    trials.write_text("\n".join(kept) + "\n")
    resumed = runner.invoke(app, [*args, "--resume"])
    assert resumed.exit_code == 0, resumed.output
    assert rows(out / "run") == first
    assert json.loads((out / "sensitivity.json").read_text())["metrics"] == metrics


def test_without_a_factors_file_it_names_where_it_looked(write_campaign, tmp_path: Path) -> None:
    campaign = write_campaign(small_campaign())
    result = runner.invoke(app, ["sensitivity", str(campaign), "--out", str(tmp_path / "s"), "--dry-run"])
    assert result.exit_code == 2
    assert "configs/sensitivity/small.yaml: no such factors file" in result.stderr


def test_resume_of_nothing_is_refused(write_campaign, tmp_path: Path) -> None:
    campaign = write_campaign(small_campaign())
    factors = tmp_path / "factors.yaml"
    factors.write_text(yaml.safe_dump(FACTORS))
    result = runner.invoke(app, ["sensitivity", str(campaign), "--factors", str(factors), "--out",
                                 str(tmp_path / "none"), "--resume"])  # fmt: skip
    assert result.exit_code == 2 and "no screening to resume" in result.stderr
