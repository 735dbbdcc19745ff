"""`pih check` and `pih compare` through the CLI, on a small real campaign: bless, pass, fail in both modes,
JUnit XML, bad input, and the paired comparison of two runs."""

from __future__ import annotations

import json
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from pih.cli import app
from tests.conftest import small_campaign

runner = CliRunner()

TWO_PITCHES = small_campaign(
    name="small_check",
    strategies=["spiral_60mm", {"from": "spiral_60mm", "label": "coarse", "params": {"pitch_mm": 0.09}}],
    expect={"comparisons": [{"name": "coarse no worse", "metric": "success", "a": "coarse", "relation": ">=",
                             "b": "Archimedes spiral"}]},
)  # fmt: skip


@pytest.fixture(scope="module")
def blessed(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """A campaign file with a blessed expect: block, and the reference run it was blessed from."""
    folder = tmp_path_factory.mktemp("check")
    campaign = folder / "small_check.yaml"
    campaign.write_text(yaml.safe_dump(TWO_PITCHES, sort_keys=False))
    run = folder / "reference"
    assert runner.invoke(app, ["run", "campaign", str(campaign), "--out", str(run), "--jobs", "1"]).exit_code == 0
    result = runner.invoke(app, ["check", "--bless", str(run)])
    assert result.exit_code == 0, result.output
    return campaign, run


def copy_run(run: Path, to: Path, edit=None) -> Path:
    shutil.copytree(run, to)
    if edit:
        rows = [json.loads(line) for line in (to / "trials.jsonl").read_text().splitlines()]
        (to / "trials.jsonl").write_text("".join(json.dumps(edit(r)) + "\n" for r in rows))
    return to


def test_bless_writes_bands_and_keeps_the_comparison(blessed: tuple[Path, Path]) -> None:
    campaign, _ = blessed
    expect = yaml.safe_load(campaign.read_text())["expect"]
    assert set(expect["arms"]) == {"Archimedes spiral", "coarse"}
    assert expect["arms"]["coarse"]["success_rate"][1] == 1.0
    assert expect["comparisons"][0]["name"] == "coarse no worse"
    assert expect["blessed"]["rows"] == "small_check.reference.jsonl"
    assert len((campaign.parent / "small_check.reference.jsonl").read_text().splitlines()) == 8


def test_the_reference_passes_in_exact_mode_and_a_changed_row_fails(blessed, tmp_path: Path) -> None:
    campaign, run = blessed
    junit = tmp_path / "check.xml"
    result = runner.invoke(app, ["check", str(run), "--junit", str(junit)])
    assert result.exit_code == 0, result.output
    assert "exact (code, seed and libraries as blessed)" in result.stdout
    assert len(ET.parse(junit).getroot().findall("./testsuite/testcase")) >= 9

    def nudge(row: dict) -> dict:
        return {**row, "time_s": row["time_s"] + 0.01} if row["trial"] == 2 and row["strategy"] == "coarse" else row

    changed = copy_run(run, tmp_path / "changed", nudge)
    result = runner.invoke(app, ["check", str(changed), "--campaign", str(campaign)])
    assert result.exit_code == 1
    assert "trial 2 'coarse': time_s" in result.stdout


def test_bands_mode_fails_a_shifted_outcome(blessed, tmp_path: Path) -> None:
    campaign, run = blessed
    other_code = tmp_path / "other_code.yaml"
    text = campaign.read_text().replace("source_sha256: ", "source_sha256: 0")
    other_code.write_text(text)
    shutil.copy(campaign.with_name("small_check.reference.jsonl"), tmp_path)
    result = runner.invoke(app, ["check", str(run), "--campaign", str(other_code)])
    assert result.exit_code == 0, result.output
    assert "bands (the code differs from the reference's)" in result.stdout

    def fail(row: dict) -> dict:
        return {**row, "success": False, "reason": "shifted"} if row["strategy"] == "coarse" else row

    shifted = copy_run(run, tmp_path / "shifted", fail)
    result = runner.invoke(app, ["check", str(shifted), "--campaign", str(other_code)])
    assert result.exit_code == 1
    assert "FAIL coarse: success rate" in result.stdout and "FAIL coarse no worse" not in result.stdout


def test_bad_input_is_exit_2_and_writes_nothing(blessed, write_campaign, tmp_path: Path) -> None:
    no_expect = write_campaign(small_campaign(), "plain.yaml")
    result = runner.invoke(app, ["check", str(no_expect), "--out", str(tmp_path / "never")])
    assert result.exit_code == 2 and "no expect: block" in result.output
    bad = write_campaign({**TWO_PITCHES, "expect": {"arms": {"coarse": {"succes_rate": [0, 1]}}}}, "bad.yaml")
    result = runner.invoke(app, ["check", str(bad)])
    assert result.exit_code == 2 and "succes_rate" in result.output
    unknown = write_campaign({**TWO_PITCHES, "expect": {"arms": {"fine": {"errors_max": 0}}}}, "unknown.yaml")
    result = runner.invoke(app, ["check", str(unknown)])
    assert result.exit_code == 2 and "'fine'" in result.output
    assert not (tmp_path / "never").exists()


def test_compare_lists_the_flipped_trial(blessed, tmp_path: Path) -> None:
    _, run = blessed

    def flip(row: dict) -> dict:
        flipped = row["trial"] == 1 and row["strategy"] == "coarse"
        return {**row, "success": False, "reason": "stuck"} if flipped else row

    after = copy_run(run, tmp_path / "after", flip)
    result = runner.invoke(app, ["compare", str(run), str(after)])
    assert result.exit_code == 0, result.output
    assert "## Flipped trials (1)" in result.stdout
    assert f"pih run trial {after} --trial 1 --strategy 'coarse'" in result.stdout
    csv = runner.invoke(app, ["compare", str(run), str(after), "--csv"])
    assert csv.stdout.splitlines()[0].startswith("strategy,paired_trials,")


def test_a_folder_runs_every_campaign_and_checks_it(blessed, tmp_path: Path) -> None:
    campaign, _ = blessed
    folder = tmp_path / "regression"
    folder.mkdir()
    for name in (campaign.name, "small_check.reference.jsonl"):
        shutil.copy(campaign.with_name(name), folder)
    result = runner.invoke(app, ["check", str(folder), "--out", str(tmp_path / "runs"), "--jobs", "1",
                                 "--junit", str(tmp_path / "junit" / "check.xml")])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "small_check: exact (code, seed and libraries as blessed)" in result.stdout
    assert "0 changed" in result.stdout
    assert result.stdout.strip().splitlines()[-1] == str(tmp_path / "runs" / "small_check")
    assert ET.parse(tmp_path / "junit" / "check.xml").getroot().get("failures") == "0"
