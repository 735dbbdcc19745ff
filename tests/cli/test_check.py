"""`pih check` and `pih compare` through the CLI, on a small real campaign: bless, pass, fail in both modes,
JUnit XML, bad input, the bless pair's consistency, another machine's floating point, the help's examples, and
the paired comparison of two runs."""

from __future__ import annotations

import hashlib
import json
import re
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from pih.cli import app
from tests.conftest import REPO, small_campaign

runner = CliRunner()
EXACT = "exact (code, seed, libraries and machine floating point as blessed)"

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
    rows = (campaign.parent / "small_check.reference.jsonl").read_bytes()
    assert len(rows.splitlines()) == 8
    assert expect["blessed"]["rows_sha256"] == hashlib.sha256(rows).hexdigest()
    identity = expect["blessed"]["float_identity"]
    assert len(identity["hash"]) == 16 and identity["machine"] and "flags" in identity


def test_the_reference_passes_in_exact_mode_and_a_changed_row_fails(blessed, tmp_path: Path) -> None:
    campaign, run = blessed
    junit = tmp_path / "check.xml"
    result = runner.invoke(app, ["check", str(run), "--junit", str(junit)])
    assert result.exit_code == 0, result.output
    assert EXACT in result.stdout
    assert len(ET.parse(junit).getroot().findall("./testsuite/testcase")) >= 9

    def nudge(row: dict) -> dict:
        return {**row, "time_s": row["time_s"] + 0.01} if row["trial"] == 2 and row["strategy"] == "coarse" else row

    changed = copy_run(run, tmp_path / "changed", nudge)
    result = runner.invoke(app, ["check", str(changed), "--campaign", str(campaign)])
    assert result.exit_code == 1
    assert "trial 2 of 'coarse': time_s" in result.stdout


def test_bands_mode_fails_a_shifted_outcome(blessed, tmp_path: Path) -> None:
    campaign, run = blessed
    other_code = tmp_path / "other_code.yaml"
    text = campaign.read_text().replace("source_sha256: ", "source_sha256: 0")
    other_code.write_text(text)
    shutil.copy(campaign.with_name("small_check.reference.jsonl"), tmp_path)
    result = runner.invoke(app, ["check", str(run), "--campaign", str(other_code)])
    assert result.exit_code == 0, result.output
    assert "bands and paired tests: the code differs from the reference's" in result.stdout
    assert "coarse: paired success (McNemar)" in result.stdout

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


@pytest.mark.slow
def test_a_folder_runs_every_campaign_and_checks_it(blessed, tmp_path: Path) -> None:
    campaign, _ = blessed
    folder = tmp_path / "regression"
    folder.mkdir()
    for name in (campaign.name, "small_check.reference.jsonl"):
        shutil.copy(campaign.with_name(name), folder)
    result = runner.invoke(app, ["check", str(folder), "--out", str(tmp_path / "runs"), "--jobs", "1",
                                 "--junit", str(tmp_path / "junit" / "check.xml")])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert f"small_check: {EXACT}" in result.stdout
    assert "0 changed" in result.stdout
    assert result.stdout.strip().splitlines()[-1] == str(tmp_path / "runs" / "small_check")
    for written in ("summary.csv", "report.md"):  # the report, as `pih report RUN_DIR` writes it
        assert (tmp_path / "runs" / "small_check" / written).is_file()
    assert ET.parse(tmp_path / "junit" / "check.xml").getroot().get("failures") == "0"


def blessed_copy(blessed: tuple[Path, Path], folder: Path) -> Path:
    """The blessed campaign and its reference rows copied into `folder` (so a test may re-bless or break them)."""
    campaign, _ = blessed
    folder.mkdir()
    for name in (campaign.name, "small_check.reference.jsonl"):
        shutil.copy(campaign.with_name(name), folder)
    return folder / campaign.name


@pytest.mark.slow
def test_a_bless_killed_between_its_writes_leaves_the_old_pair_or_a_clear_exit_2(
    blessed, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import pih.cli.check
    import pih.config.editing

    _, run = blessed
    campaign = blessed_copy(blessed, tmp_path / "regression")
    slower = copy_run(run, tmp_path / "slower", lambda r: {**r, "time_s": r["time_s"] + 0.5})
    before = {p.name: p.read_bytes() for p in campaign.parent.iterdir()}

    def killed(*args, **kwargs):
        raise RuntimeError("killed")

    # Killed during the first write (the rows file): the old pair, which still passes.
    with monkeypatch.context() as patch:
        patch.setattr(pih.config.editing, "write_atomically", killed)
        assert runner.invoke(app, ["check", "--bless", str(slower), "--campaign", str(campaign)]).exit_code == 1
    assert {p.name: p.read_bytes() for p in campaign.parent.iterdir()} == before
    assert runner.invoke(app, ["check", str(run), "--campaign", str(campaign)]).exit_code == 0

    # Killed between the writes: the new rows, the old campaign, and (a kill runs no clean-up) the temporary.
    with monkeypatch.context() as patch:
        patch.setattr(pih.cli.check, "install_campaign", killed)
        assert runner.invoke(app, ["check", "--bless", str(slower), "--campaign", str(campaign)]).exit_code == 1
    assert campaign.read_bytes() == before[campaign.name]
    assert campaign.with_name("small_check.reference.jsonl").read_bytes() != before["small_check.reference.jsonl"]
    leftover = campaign.with_name(".small_check.blessing.yaml")
    leftover.write_bytes(before[campaign.name])
    for target in ([str(run), "--campaign", str(campaign)], [str(campaign.parent), "--out", str(tmp_path / "x")]):
        result = runner.invoke(app, ["check", *target])
        assert result.exit_code == 2, result.output
        message = " ".join(result.output.split())
        assert "small_check.reference.jsonl: its SHA-256" in message and "differs from" in message
        assert "bless the campaign again: pih check --bless RUN_DIR" in message
    assert not (tmp_path / "x").exists()

    # Blessing again removes the temporary and makes a pair that passes; a dot-file in the folder is never read.
    result = runner.invoke(app, ["check", "--bless", str(slower), "--campaign", str(campaign)])
    assert result.exit_code == 0, result.output
    assert not leftover.exists() and "left behind by a bless cut short" in result.output
    assert runner.invoke(app, ["check", str(slower), "--campaign", str(campaign)]).exit_code == 0
    leftover.write_bytes(campaign.read_bytes())  # a second campaign of the same name, were it read
    validated = runner.invoke(app, ["validate", str(campaign.parent)])
    assert validated.exit_code == 0 and ".small_check" not in validated.output
    result = runner.invoke(app, ["check", str(campaign.parent), "--out", str(tmp_path / "runs"), "--jobs", "1"])
    assert result.exit_code == 1 and "share a name" not in result.output  # read one campaign, and ran it
    assert f"small_check: {EXACT}" in result.stdout and "8 changed" in result.stdout  # not the slower rows


@pytest.mark.parametrize(
    ("damage", "says"),
    [
        (lambda text: "", "is empty"),
        (lambda text: text[:-1], "cut short: no line end"),
        (lambda text: "".join(text.splitlines(keepends=True)[:-1]), "its SHA-256"),  # cut at a line end
        (lambda text: text + text.splitlines(keepends=True)[0], "a second row for trial 0"),
        (lambda text: text.replace('"success": true', '"success": 1', 1), "field 'success' is 1"),
    ],
    ids=["empty", "cut-mid-line", "cut-at-line-end", "duplicate", "mistyped"],
)
def test_a_corrupt_reference_is_exit_2(blessed, tmp_path: Path, damage, says: str) -> None:
    _, run = blessed
    campaign = blessed_copy(blessed, tmp_path / "regression")
    rows = campaign.with_name("small_check.reference.jsonl")
    rows.write_text(damage(rows.read_text()))
    result = runner.invoke(app, ["check", str(run), "--campaign", str(campaign)])
    assert result.exit_code == 2, result.output
    message = " ".join(result.output.split())
    assert str(rows) in message and says in message and "bless the campaign again" in message


def test_another_machine_is_judged_by_the_bands_and_paired_tests(blessed, tmp_path: Path) -> None:
    campaign, run = blessed
    other = copy_run(run, tmp_path / "other")
    manifest = json.loads((other / "manifest.json").read_text())
    identity = manifest["float_identity"]
    flags = [f for f in identity["flags"] if f != "fma"] + ["amx_tile"]
    manifest["float_identity"] = {**identity, "flags": flags, "hash": "0" * 16}
    (other / "manifest.json").write_text(json.dumps(manifest))
    result = runner.invoke(app, ["check", str(other), "--campaign", str(campaign), "--junit", str(tmp_path / "j.xml")])
    assert result.exit_code == 0, result.output
    assert "bands and paired tests: this machine's floating point differs from the reference's (" in result.stdout
    assert "+amx_tile" in result.stdout and "rows identical" not in result.stdout
    assert "coarse: paired time (t)" in result.stdout and "smallest change it detects" in result.stdout
    cases = {c.get("name"): c for c in ET.parse(tmp_path / "j.xml").getroot().iter("testcase")}
    assert "detects: a shift of ±" in cases["coarse: paired time (t)"].find("system-out").text

    del manifest["float_identity"]  # a run recorded before the identity was: unknown, so no exact mode
    (other / "manifest.json").write_text(json.dumps(manifest))
    result = runner.invoke(app, ["check", str(other), "--campaign", str(campaign)])
    assert result.exit_code == 0 and "the run's is unknown" in result.stdout


@pytest.mark.parametrize(
    ("band", "line"),
    [("[.nan, .nan]", "success_rate"), ("[-.inf, .inf]", "success_rate"), ("[1.5, 2.0]", "success_rate"),
     ("[-.inf, .inf]", "mean_time_s")],
)  # fmt: skip
def test_a_band_that_cannot_fail_is_refused_with_its_line(blessed, tmp_path: Path, band: str, line: str) -> None:
    campaign = blessed_copy(blessed, tmp_path / "regression")
    lines = campaign.read_text().splitlines(keepends=True)
    start = lines.index("expect:\n")
    number = next(i for i in range(start, len(lines)) if lines[i].strip().startswith(f"{line}:"))
    lines[number] = f"{lines[number].split(':')[0]}: {band}\n"
    campaign.write_text("".join(lines))
    for command in (["validate", str(campaign)], ["check", str(campaign), "--out", str(tmp_path / "never")]):
        result = runner.invoke(app, command)
        assert result.exit_code == 2, result.output
        assert f"{campaign}:{number + 1}: expect.arms." in result.output and line in result.output
    assert not (tmp_path / "never").exists()


def help_examples() -> list[str]:
    """The commands `pih check --help` shows as examples."""
    text = runner.invoke(app, ["check", "--help"], terminal_width=200).output
    return re.findall(r"^\s*(pih check .+?)\s*$", text.split("Examples", 1)[1], flags=re.M)


@pytest.mark.slow
@pytest.mark.examples  # with tests/test_examples.py: the CI step of its own
def test_every_example_of_the_help_works_as_written(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Run from a copy of the repository's root (so the bless example does not rewrite the shipped campaign),
    whose campaigns/regression/ holds the fastest of the real regression campaigns only."""
    examples = help_examples()
    assert len(examples) == 3 and any("--bless" in e for e in examples)
    fastest = "regression_layered"  # 8 trials × 2 arms, about 20 s on 2 cores
    folder = tmp_path / "campaigns" / "regression"
    folder.mkdir(parents=True)
    for name in (f"{fastest}.yaml", f"{fastest}.reference.jsonl"):
        shutil.copy(REPO / "campaigns" / "regression" / name, folder)
    monkeypatch.chdir(tmp_path)
    for example in examples:
        result = runner.invoke(app, example.split()[1:])
        assert result.exit_code == 0, f"{example}\n{result.output}"
    assert (tmp_path / "check.xml").is_file() and (tmp_path / "results" / "ci" / fastest / "report.md").is_file()
