"""Bad input: one message naming file, key path and value; exit 2; no run directory written."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from pih.cli import app
from pih.errors import InputError
from pih.spec import load_campaign
from tests.conftest import REPO, small_campaign

runner = CliRunner()


def run_and_expect_input_error(campaign: Path, tmp_path: Path, *fragments: str) -> str:
    out = tmp_path / "run"
    result = runner.invoke(app, ["run", "campaign", str(campaign), "--out", str(out), "--jobs", "1"])
    assert result.exit_code == 2, result.output
    assert not out.exists(), "a bad campaign must not create its run directory"
    for fragment in fragments:
        assert fragment in result.stderr, result.stderr
    return result.stderr


def test_every_shipped_campaign_validates(monkeypatch: pytest.MonkeyPatch) -> None:
    """Each campaign validates, or (in a fresh clone) stops only on an untrained model, naming the command."""
    monkeypatch.chdir(REPO)
    for path in sorted((REPO / "campaigns").glob("*.yaml")):
        try:
            spec = load_campaign(path)
        except InputError as exc:
            assert "train it with: pih train configs/training/" in str(exc), str(exc)
            continue
        assert spec.trials >= 1 and spec.strategies


def test_misspelt_key_names_file_line_and_close_match(write_campaign, tmp_path: Path) -> None:
    data = small_campaign()
    data["trails"] = data.pop("trials")
    path = write_campaign(data)
    message = run_and_expect_input_error(path, tmp_path, str(path), "trails", "did you mean 'trials'")
    assert "trials: required key is missing" in message


def test_misspelt_strategy_param_is_traced_to_its_key(write_campaign, tmp_path: Path) -> None:
    data = small_campaign(strategies=[{"from": "spiral_60mm", "params": {"pich_mm": 0.05}}])
    run_and_expect_input_error(
        write_campaign(data), tmp_path, "strategies[0].params.pich_mm", "did you mean 'pitch_mm'"
    )


def test_wrong_type_shows_value(write_campaign, tmp_path: Path) -> None:
    path = write_campaign(small_campaign(seed="eleven"))
    run_and_expect_input_error(path, tmp_path, f"{path}:2", "seed", "'eleven'")


@pytest.mark.parametrize("hole", [60.0, 59.9])
def test_zero_or_negative_clearance(write_campaign, tmp_path: Path, hole: float) -> None:
    data = small_campaign(scenario={"from": "round_60mm", "geometry": {"hole_diameter_mm": hole}})
    run_and_expect_input_error(
        write_campaign(data), tmp_path, "scenario.geometry.hole_diameter_mm", "positive clearance", str(hole)
    )


def test_negative_dimension_in_fragment_names_the_fragment(tmp_path: Path, write_campaign, monkeypatch) -> None:
    configs = tmp_path / "configs"
    for kind in ("physics", "scenarios", "strategies"):
        (configs / kind).mkdir(parents=True)
        for file in (REPO / "configs" / kind).glob("*.yaml"):
            (configs / kind / file.name).write_text(file.read_text())
    scenario = configs / "scenarios" / "round_60mm.yaml"
    scenario.write_text(scenario.read_text().replace("peg_length_mm: 100.0", "peg_length_mm: -100.0"))
    monkeypatch.setenv("PIH_CONFIGS", str(configs))
    run_and_expect_input_error(write_campaign(small_campaign()), tmp_path, str(scenario), "peg_length_mm", "-100")


def test_trials_below_one(write_campaign, tmp_path: Path) -> None:
    run_and_expect_input_error(write_campaign(small_campaign(trials=0)), tmp_path, "trials", "got 0")


def test_trials_override_below_one_is_a_usage_error(write_campaign, tmp_path: Path) -> None:
    result = runner.invoke(app, ["run", "campaign", str(write_campaign(small_campaign())), "--trials", "0"])
    assert result.exit_code == 2


def test_unknown_strategy_lists_known(write_campaign, tmp_path: Path) -> None:
    data = small_campaign(strategies=[{"name": "spirl"}])
    run_and_expect_input_error(write_campaign(data), tmp_path, "unknown strategy 'spirl'", "did you mean 'spiral'")


def test_unknown_scenario_fragment(write_campaign, tmp_path: Path) -> None:
    data = small_campaign(scenario="round_60")
    run_and_expect_input_error(write_campaign(data), tmp_path, "unknown scenario 'round_60'", "round_60mm")


def test_unknown_scene_builder(write_campaign, tmp_path: Path) -> None:
    data = small_campaign(scenario={"from": "round_60mm", "scene": "square_peg"})
    run_and_expect_input_error(write_campaign(data), tmp_path, "scenario.scene", "unknown scene 'square_peg'")


def test_missing_file(tmp_path: Path) -> None:
    run_and_expect_input_error(tmp_path / "nope.yaml", tmp_path, "nope.yaml: file not found")


def test_yaml_syntax_error_has_line(write_campaign, tmp_path: Path) -> None:
    path = write_campaign("name: x\nseed: [1, 2\ntrials: 3\n")
    run_and_expect_input_error(path, tmp_path, f"{path}:3", "YAML syntax error")


def test_duplicate_key(write_campaign, tmp_path: Path) -> None:
    path = write_campaign("name: x\nseed: 1\nseed: 2\n")
    run_and_expect_input_error(path, tmp_path, f"{path}:3", "'seed' appears twice")


def test_reference_must_name_a_strategy(write_campaign, tmp_path: Path) -> None:
    data = small_campaign(reference={"source": "x", "strategies": {"Archimedes spirl": {"success_rate": 1.0}}})
    run_and_expect_input_error(write_campaign(data), tmp_path, "Archimedes spirl", "did you mean 'Archimedes spiral'")


def test_tilt_rejected_on_a_scene_without_rotation(write_campaign, tmp_path: Path) -> None:
    error = {
        "position": {"kind": "uniform_disc", "radius_mm": 0.3},
        "orientation": {"kind": "cone", "max_deg": 5},
    }
    run_and_expect_input_error(write_campaign(small_campaign(initial_error=error)), tmp_path, "no rotational freedom")


def test_sampler_key_inside_union(write_campaign, tmp_path: Path) -> None:
    error = {"position": {"kind": "uniform_disc", "radius": 0.3}}
    run_and_expect_input_error(
        write_campaign(small_campaign(initial_error=error)),
        tmp_path,
        "initial_error.position.radius",
        "radius_mm",
    )


def test_defaults_are_filled_into_the_resolved_spec(write_campaign) -> None:
    spec = load_campaign(write_campaign(small_campaign()))
    assert spec.strategies[0].params["pitch_mm"] == 0.08
    assert spec.scenario.geometry["hole_diameter_mm"] == 60.1
    with pytest.raises(InputError):
        load_campaign(write_campaign(small_campaign(strategies=[])))
