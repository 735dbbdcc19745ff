"""Campaign input that used to validate and then misbehave: non-finite numbers, a name that leaves results/, labels
no file name can hold or that overwrite each other's files, a plan too large for any disk. Each is exit 2 at
validation, naming the file, line, key and value, before anything runs."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from pih.cli import app
from tests.conftest import small_campaign


def validate(write_campaign, text: str) -> tuple[int, str]:
    path = write_campaign(text)
    result = CliRunner().invoke(app, ["validate", str(path)])
    return result.exit_code, result.stderr


BASE = """name: hostile
seed: 1
trials: 2
scenario: {scenario}
initial_error:
  position: {position}
strategies:
  - {strategy}
"""


def campaign(scenario: str = "round_60mm", position: str = "{kind: uniform_disc, radius_mm: 0.3}",
             strategy: str = "spiral_60mm") -> str:  # fmt: skip
    return BASE.format(scenario=scenario, position=position, strategy=strategy)


@pytest.mark.parametrize(
    ("text", "line", "key", "value"),
    [
        (campaign(position="{kind: uniform_disc, radius_mm: .inf}"), 6, "initial_error.position.radius_mm", "inf"),
        (campaign(position="{kind: fixed, x_mm: .nan}"), 6, "initial_error.position.x_mm", "nan"),
        (campaign(position="{kind: fixed, y_mm: -.inf}"), 6, "initial_error.position.y_mm", "-inf"),
        (campaign(strategy="{from: spiral_60mm, params: {press_n: .inf}}"), 8, "strategies[0].params.press_n", "inf"),
        (campaign(scenario="{from: round_60mm, geometry: {hole_diameter_mm: .inf}}"), 4,
         "scenario.geometry.hole_diameter_mm", "inf"),
        (campaign(scenario="{from: round_60mm, robot: {touch_force_n: .nan}}"), 4, "scenario.robot.touch_force_n",
         "nan"),
        (campaign(scenario="{from: round_60mm, physics: {timestep_s: .inf}}"), 4, "scenario.physics.timestep_s",
         "inf"),
    ],
)  # fmt: skip
def test_a_non_finite_number_is_refused_with_its_line(write_campaign, text, line, key, value) -> None:
    code, err = validate(write_campaign, text)
    assert code == 2
    assert f"campaign.yaml:{line}: {key}: Input should be a finite number (got {value})" in err, err


def test_a_non_finite_reference_figure_is_refused(write_campaign) -> None:
    text = campaign() + "reference:\n  source: x\n  strategies:\n    Archimedes spiral: {mean_time_s: .nan}\n"
    code, err = validate(write_campaign, text)
    assert code == 2 and "reference.strategies.Archimedes spiral.mean_time_s: Input should be a finite" in err, err


@pytest.mark.parametrize("name", ["..", ".", ".hidden", "-x", "a/b", "x" * 101])
def test_a_campaign_name_is_one_plain_path_component(write_campaign, name: str) -> None:
    code, err = validate(write_campaign, campaign().replace("name: hostile", f"name: '{name}'"))
    assert code == 2 and "campaign.yaml:1: name:" in err, err


def test_a_label_no_file_name_can_hold_is_refused_before_running(write_campaign) -> None:
    code, err = validate(write_campaign, campaign(strategy="{from: spiral_60mm, label: " + "L" * 5000 + "}"))
    assert code == 2 and "strategies[0].label: String should have at most 80 characters" in err, err


def test_labels_that_would_share_their_files_are_refused(write_campaign) -> None:
    text = campaign(strategy="{from: spiral_60mm, label: spiral A}") + "  - {from: spiral_60mm, label: spiral_A}\n"
    code, err = validate(write_campaign, text)
    assert code == 2
    assert "strategy labels 'spiral A' and 'spiral_A' both name their files 'spiral_A'" in err, err


def test_variant_labels_are_checked_as_the_arms_they_make(write_campaign) -> None:
    text = campaign() + "variants:\n  - {name: 'a b'}\n  - {name: 'a-b'}\n"
    code, err = validate(write_campaign, text)
    assert code == 2 and "'Archimedes spiral [a b]' and 'Archimedes spiral [a-b]'" in err, err


def test_a_label_without_a_letter_or_digit_is_refused(write_campaign) -> None:
    code, err = validate(write_campaign, campaign(strategy="{from: spiral_60mm, label: '+++'}"))
    assert code == 2 and "strategy label '+++' has no letter or digit" in err, err


def test_a_plan_larger_than_a_run_can_hold_is_refused_at_its_line(write_campaign) -> None:
    code, err = validate(write_campaign, campaign().replace("trials: 2", "trials: 1000000000"))
    assert code == 2
    assert "campaign.yaml:3: trials: 1000000000 trials × 1 arm(s) = 1,000,000,000 rows; a run holds at most" in err


def test_trials_given_on_the_command_line_are_held_to_the_same_limit(write_campaign, tmp_path) -> None:
    import yaml

    path = write_campaign(yaml.safe_dump(small_campaign()))
    result = CliRunner().invoke(app, ["run", "campaign", str(path), "--trials", "2000000", "--out",
                                      str(tmp_path / "run")])  # fmt: skip
    assert result.exit_code == 2 and "2,000,000 rows; a run holds at most 1,000,000" in result.stderr
    assert not (tmp_path / "run").exists()
