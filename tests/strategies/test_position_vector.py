"""Position-vector strategy: steps toward the hole from a known offset; refuses a mismatched model."""

from __future__ import annotations

import dataclasses
import math

import pytest
from typer.testing import CliRunner

from pih.cli import app
from pih.load import load_campaign
from pih.run.plan import plan
from pih.trial import run_trial
from tests.conftest import small_campaign


def pv_campaign(model_path: str, **overrides) -> dict:
    strategy = {"from": "pv_ga_svm", "params": {"classifier": model_path}}
    return small_campaign(
        **{"trials": 1, "reference": None, "scenario": "keyed_60mm", "strategies": [strategy], **overrides}
    )


def test_steps_toward_the_hole_and_finds_it(tiny_models, write_campaign) -> None:
    _, _, models = tiny_models
    task = plan(load_campaign(write_campaign(pv_campaign(str(models["ga"].path))), models=models["ga"].path.parent))[0]
    # a start in the middle of sector 0 of the large domain: hole at θ = 22.5°, 0.45 mm away
    x, y = -0.45 * math.cos(math.radians(22.5)), -0.45 * math.sin(math.radians(22.5))
    row = run_trial(dataclasses.replace(task, initial_error={"x_mm": x, "y_mm": y})).row
    assert row["status"] == "ok" and row["success"], row["reason"]
    assert row["true"][0] == "large-S0" and row["rho_mm"][0] == pytest.approx(0.45, abs=0.02)
    assert row["classifications"] >= 1 and 0 <= row["correct"] <= row["classifications"]
    if len(row["rho_mm"]) > 1:
        assert row["rho_mm"][1] < row["rho_mm"][0], "the first step moved the peg closer to the hole"
    assert row["final_offset_mm"] < 0.06


def test_model_trained_on_another_scenario_is_refused(tiny_models, write_campaign, tmp_path) -> None:
    _, _, models = tiny_models
    data = pv_campaign(str(models["ga"].path), scenario={"from": "keyed_60mm", "geometry": {"friction": 0.5}})
    args = ["run", "campaign", str(write_campaign(data)), "--out", str(tmp_path / "r")]
    result = CliRunner().invoke(app, [*args, "--models", str(models["ga"].path.parent)])
    assert result.exit_code == 2 and "was trained on another scenario: 'keyed_60mm' with hash" in result.stderr
    assert not (tmp_path / "r").exists()


def test_missing_model_is_a_warning_that_names_the_campaign_and_the_training(
    write_campaign, tmp_path, monkeypatch
) -> None:
    from tests.conftest import REPO

    monkeypatch.chdir(REPO)
    path = write_campaign(pv_campaign("huang_circular/no_such_svm.skops"))
    expected = "no_such_svm.skops not found; train it with: pih train configs/training/huang_circular.yaml"
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.output
    assert f"(named at {path}:" in result.stderr and expected.split(" not found")[0] in result.stderr
    assert "train it with: pih train configs/training/huang_circular.yaml" in result.stderr
    strict = CliRunner().invoke(app, ["validate", "--strict", str(path)])
    assert strict.exit_code == 2 and expected in strict.stderr
    run = CliRunner().invoke(app, ["run", "campaign", str(path), "--out", str(tmp_path / "r")])
    assert run.exit_code == 2 and expected in run.stderr and not (tmp_path / "r").exists()
