"""Model paths and training `out:` values stay inside the models folder; `pih train --out DIR` may be anywhere."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from pih.cli import app
from pih.config.project import Project
from pih.errors import InputError
from tests.conftest import TINY_TRAINING, small_campaign

runner = CliRunner()


def pv_campaign(classifier: str, **overrides) -> dict:
    strategy = {"from": "pv_ga_svm", "params": {"classifier": classifier}}
    return small_campaign(trials=1, reference=None, scenario="keyed_60mm", strategies=[strategy], **overrides)


def test_model_path_stays_in_the_models_folder(tmp_path: Path) -> None:
    project = Project(configs=tmp_path / "configs", models=tmp_path / "models")
    assert project.model_path("a/b.skops") == tmp_path / "models" / "a" / "b.skops"
    assert project.model_path("a/../b.skops") == tmp_path / "models" / "b.skops"  # inside after all
    assert project.model_path(str(tmp_path / "models" / "c.skops")) == tmp_path / "models" / "c.skops"
    for value in ("../outside.skops", "a/../../outside.skops", str(tmp_path / "outside.skops"), "/etc/passwd"):
        expected = f"outside the models folder {tmp_path / 'models'} (got '{value}')"
        with pytest.raises(InputError, match=re.escape(expected)):
            project.model_path(value)


@pytest.mark.parametrize("where", ["relative", "absolute"])
def test_a_campaign_naming_a_model_outside_the_models_folder_is_refused(where: str, write_campaign, tmp_path):
    outside = tmp_path / "outside.skops"
    outside.write_bytes(b"present, so the refusal is not a missing file")
    value = "../outside.skops" if where == "relative" else str(outside)
    path = write_campaign(pv_campaign(value))
    for command in (["validate", str(path)], ["run", "campaign", str(path), "--out", str(tmp_path / "r")]):
        result = runner.invoke(app, [*command, "--models", str(tmp_path / "models")])
        assert result.exit_code == 2, result.output
        assert f"{path}:" in result.stderr and "strategies[0].params.classifier: names a place outside" in result.stderr
        assert f"(got '{value}')" in result.stderr
    assert not (tmp_path / "r").exists()


def test_a_variant_naming_a_model_outside_the_models_folder_is_refused(write_campaign, tmp_path) -> None:
    data = pv_campaign("ga_svm.skops", variants=[{"name": "away", "params": {"classifier": "../../x.skops"}}])
    result = runner.invoke(app, ["validate", str(write_campaign(data)), "--models", str(tmp_path / "models")])
    assert result.exit_code == 2, result.output
    assert "variants[0].params.classifier: names a place outside" in result.stderr
    assert "(got '../../x.skops')" in result.stderr


def test_a_training_out_outside_the_models_folder_is_refused(tmp_path: Path) -> None:
    config = tmp_path / "escape.yaml"
    config.write_text(yaml.safe_dump({**TINY_TRAINING, "out": "../x"}))
    result = runner.invoke(app, ["train", str(config), "--models", str(tmp_path / "models")])
    assert result.exit_code == 2, result.output
    assert f"{config}:" in result.stderr and "out: names a place outside the models folder" in result.stderr
    assert "(got '../x')" in result.stderr
    assert not (tmp_path / "x").exists()
