"""The campaign JSON Schema (`pih schema`): every shipped campaign validates as written and with its fragments
expanded, a wrong key or a negative number does not, and the committed copy in docs/ is what `pih schema` prints."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
from typer.testing import CliRunner

from pih.cli import app
from pih.config.loading import load_document
from pih.config.project import find_project
from pih.config.schema import campaign_schema
from pih.config.source import read_yaml
from tests.conftest import REPO

CAMPAIGNS = sorted((REPO / "campaigns").rglob("*.yaml"))  # campaigns/regression/ too, once it exists
COMMITTED = REPO / "docs" / "campaign.schema.json"


@pytest.fixture(scope="module")
def validator() -> jsonschema.Draft202012Validator:
    schema = campaign_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def problems(validator: jsonschema.Draft202012Validator, data: object) -> list[str]:
    return [f"{'/'.join(map(str, e.absolute_path))}: {e.message}" for e in validator.iter_errors(data)]


@pytest.mark.parametrize("path", CAMPAIGNS, ids=lambda p: str(p.relative_to(REPO / "campaigns")))
def test_every_shipped_campaign_validates_as_written_and_expanded(validator, path: Path) -> None:
    data, _ = read_yaml(path)  # the loader pih reads campaigns with
    assert problems(validator, data) == []
    expanded = load_document(path, find_project(path)).data  # fragments written out, `physics:` among them
    assert problems(validator, expanded) == []


def small() -> dict:
    return {
        "name": "small",
        "seed": 1,
        "trials": 2,
        "scenario": {"from": "round_60mm", "physics": "default", "robot": {"move_speed_mm_s": 5.0}},
        "initial_error": {"position": {"kind": "uniform_disc", "radius_mm": 0.3}},
        "strategies": ["spiral_60mm", {"from": "spiral_60mm", "label": "fast", "params": {"speed_mm_s": 20.0}},
                       {"name": "spiral", "params": {"anything": [1, "goes"]}}],
    }  # fmt: skip


def test_fragment_references_validate_and_mistakes_do_not(validator) -> None:
    assert problems(validator, small()) == []
    wrong_key = small() | {"trails": 3}
    assert any("trails" in p for p in problems(validator, wrong_key))
    negative = small() | {"initial_error": {"position": {"kind": "uniform_disc", "radius_mm": -0.3}}}
    assert problems(validator, negative)
    assert problems(validator, small() | {"seed": -1})
    assert problems(validator, small() | {"limits": {"time_budget_s": -5.0}})
    assert problems(validator, small() | {"strategies": [{"from": "spiral_60mm", "lable": "x"}]})
    assert problems(validator, small() | {"scenario": {"from": "round_60mm", "physics": {"timestep": 0.001}}})
    assert problems(validator, small() | {"trials": "2"})  # strict, as pydantic is: "2" is not 2


def test_pih_schema_prints_valid_json_equal_to_the_committed_copy(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["schema"])
    assert result.exit_code == 0, result.output
    printed = json.loads(result.stdout)
    assert printed == campaign_schema() and printed["$schema"].endswith("/draft/2020-12/schema")
    assert json.loads(COMMITTED.read_text(encoding="utf-8")) == printed, (
        "docs/campaign.schema.json is stale: run `pih schema --out docs/campaign.schema.json`"
    )
    out = tmp_path / "campaign.schema.json"
    result = CliRunner().invoke(app, ["schema", "--out", str(out)])
    assert result.exit_code == 0 and result.stdout.strip() == str(out)
    assert out.read_text(encoding="utf-8") == COMMITTED.read_text(encoding="utf-8")
