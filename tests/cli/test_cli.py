"""The CLI through CliRunner (and as real subprocesses): help, version, list, validate, run, report, replay."""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from pih.cli import app
from tests.conftest import REPO, SQUARE_BOARDS, interruptible, small_campaign

runner = CliRunner()


@pytest.mark.parametrize(
    "command",
    [
        [],
        ["run"],
        ["run", "campaign"],
        ["run", "trial"],
        ["report"],
        ["validate"],
        ["list"],
        ["bench"],
        ["train"],
        ["check"],
        ["compare"],
        ["schema"],
    ],
)
def test_every_command_explains_itself_with_an_example(command: list[str]) -> None:
    result = runner.invoke(app, [*command, "--help"])
    assert result.exit_code == 0
    assert "Example" in result.stdout
    if "Commands:" in result.stdout:
        assert "..." not in result.stdout.split("Commands:")[-1], "a command's description cut short"
    assert not re.search(r"\{\w+\}|<(int|int range|float|text|path|list\[str\])>", result.stdout), (
        "metavars: PATH, INTEGER"
    )


def test_version() -> None:
    import pih

    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0 and result.stdout.strip() == f"pih {pih.__version__}"


def test_list_everything(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(Path(__file__).resolve().parents[2])
    assert "spiral: Press the peg" in runner.invoke(app, ["list", "strategies"]).stdout
    assert "round_60mm:" in runner.invoke(app, ["list", "scenarios"]).stdout
    campaigns = runner.invoke(app, ["list", "campaigns"]).stdout
    assert "spiral_60mm: 30 trials" in campaigns and "quickstart" in campaigns
    assert runner.invoke(app, ["list", "widgets"]).exit_code == 2


def test_list_works_from_any_directory_and_says_where_it_found_nothing(monkeypatch, tmp_path: Path) -> None:
    monkeypatch.delenv("PIH_CONFIGS")
    monkeypatch.chdir("/")
    result = runner.invoke(app, ["list", "campaigns"])
    assert result.exit_code == 0 and "quickstart: 12 trials" in result.stdout
    assert result.stdout.startswith(f"campaigns in {REPO / 'campaigns'}")
    (tmp_path / "configs" / "scenarios").mkdir(parents=True)
    empty = runner.invoke(app, ["list", "scenarios", "--configs", str(tmp_path / "configs")])
    assert empty.exit_code == 2 and f"no scenarios found in {tmp_path / 'configs' / 'scenarios'}" in empty.stderr


def test_validate_reports_ok_and_bad(write_campaign, tmp_path: Path) -> None:
    good = write_campaign(small_campaign(), "good.yaml")
    write_campaign(small_campaign(trials=-1), "bad.yaml")
    result = runner.invoke(app, ["validate", str(good)])
    assert result.exit_code == 0 and "ok:" in result.stdout
    result = runner.invoke(app, ["validate", str(tmp_path)])
    assert result.exit_code == 2
    assert "ok: " in result.stdout and "bad.yaml" in result.stderr and "trials" in result.stderr


@pytest.mark.slow  # a campaign run through the CLI, then more
def test_run_report_and_replay(write_campaign, tmp_path: Path) -> None:
    out = tmp_path / "run"
    result = runner.invoke(
        app,
        ["run", "campaign", str(write_campaign(small_campaign(trials=2))), "--out", str(out), "--jobs", "1"],
    )
    assert result.exit_code == 0, result.output
    assert result.stdout.strip().splitlines()[-1] == str(out)
    assert "Archimedes spiral" in result.stdout
    for name in ("manifest.json", "trials.jsonl", "summary.csv", "report.md", "scene.xml"):
        assert (out / name).is_file(), name
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["status"] == "complete" and manifest["versions"]["mujoco"].startswith("4.0")
    assert manifest["campaign"]["strategies"][0]["params"]["pitch_mm"] == 0.08
    (out / "summary.csv").unlink()
    report = runner.invoke(app, ["report", str(out)])
    summary_header = (out / "summary.csv").read_text().splitlines()[0]
    assert report.exit_code == 0 and summary_header.startswith("strategy,trials,criterion,headline_successes")
    replay = runner.invoke(app, ["run", "trial", str(out), "--trial", "1", "--strategy", "spiral", "--trace"])
    assert replay.exit_code == 0, replay.output
    assert "replay identical" in replay.stderr
    trace = (out / "traces" / "trial-1-Archimedes_spiral.csv").read_text().splitlines()
    assert trace[0].startswith("t_s,cmd_x_m") and len(trace) > 100


@pytest.mark.slow  # a campaign run through the CLI, then more
def test_replay_that_differs_exits_1(write_campaign, tmp_path: Path) -> None:
    out = tmp_path / "run"
    runner.invoke(
        app,
        ["run", "campaign", str(write_campaign(small_campaign(trials=1))), "--out", str(out), "--jobs", "1"],
    )
    row = json.loads((out / "trials.jsonl").read_text())
    row["time_s"] += 1.0
    (out / "trials.jsonl").write_text(json.dumps(row) + "\n")
    result = runner.invoke(app, ["run", "trial", str(out), "--trial", "0", "--strategy", "Archimedes spiral"])
    assert result.exit_code == 1 and "time_s" in result.stderr


def test_report_on_corrupt_results_exits_2_and_writes_nothing(tmp_path: Path, write_campaign) -> None:
    out = tmp_path / "run"
    runner.invoke(
        app,
        ["run", "campaign", str(write_campaign(small_campaign(trials=1))), "--out", str(out), "--jobs", "1"],
    )
    (out / "summary.csv").unlink()
    (out / "trials.jsonl").write_text("garbage\n")
    result = runner.invoke(app, ["report", str(out)])
    assert result.exit_code == 2 and "trials.jsonl:1: corrupt trial row" in result.stderr
    assert not (out / "summary.csv").exists()
    assert runner.invoke(app, ["report", str(tmp_path / "nowhere")]).exit_code == 2


def test_resume_needs_out_and_unknown_strategy_filter(write_campaign) -> None:
    campaign = str(write_campaign(small_campaign()))
    result = runner.invoke(app, ["run", "campaign", campaign, "--resume"])
    assert result.exit_code == 2 and "--resume needs --out" in result.stderr
    result = runner.invoke(app, ["run", "campaign", campaign, "--strategy", "spirl", "--out", "/nonexistent/x"])
    assert result.exit_code == 2 and "did you mean 'spiral'?" in result.stderr  # once, though two arms are spirals
    assert result.stderr.startswith("error:"), "no empty progress bar before an early error"


def test_an_unknown_executor_is_refused_before_anything_is_written(write_campaign, tmp_path: Path) -> None:
    out = tmp_path / "run"
    args = ["run", "campaign", str(write_campaign(small_campaign(trials=1))), "--out", str(out), "--executor", "ray"]
    result = runner.invoke(app, args)
    assert result.exit_code == 2 and "unknown executor 'ray'" in result.stderr
    assert "dask, process, serial" in result.stderr
    assert not out.exists()
    serial = runner.invoke(app, [*args[:-1], "serial"])
    assert serial.exit_code == 0, serial.output


@pytest.mark.slow  # a campaign run through the CLI, then more
def test_variant_run_replays_by_label_and_refuses_an_ambiguous_name(write_campaign, tmp_path: Path) -> None:
    variants = [{"name": "slow"}, {"name": "fast", "params": {"speed_mm_s": 4.0}}]
    out = tmp_path / "run"
    path = write_campaign(small_campaign(trials=1, reference=None, variants=variants))
    result = runner.invoke(app, ["run", "campaign", str(path), "--out", str(out), "--jobs", "1"])
    assert result.exit_code == 0, result.output
    rows = [json.loads(line) for line in (out / "trials.jsonl").read_text().splitlines()]
    assert sorted((r["strategy"], r["variant"]) for r in rows) == [
        ("Archimedes spiral [fast]", "fast"), ("Archimedes spiral [slow]", "slow"),
    ]  # fmt: skip
    replay = runner.invoke(app, ["run", "trial", str(out), "--trial", "0", "--strategy", "Archimedes spiral [fast]"])
    assert replay.exit_code == 0 and "replay identical" in replay.stderr, replay.output
    ambiguous = runner.invoke(app, ["run", "trial", str(out), "--trial", "0", "--strategy", "spiral"])
    assert ambiguous.exit_code == 2 and "give one label" in ambiguous.output


@pytest.mark.slow  # a real subprocess after a campaign: ~3 s
def test_pih_report_loads_no_mujoco_and_no_scikit_learn(write_campaign, tmp_path: Path) -> None:
    out = tmp_path / "run"
    runner.invoke(app, ["run", "campaign", str(write_campaign(small_campaign(trials=1))), "--out", str(out)])
    code = (
        "import sys, runpy; sys.argv = ['pih', 'report', sys.argv[1]]\n"
        "try:\n    runpy.run_module('pih', run_name='__main__')\nexcept SystemExit as e:\n    assert not e.code\n"
        "heavy = sorted(m for m in ('mujoco', 'sklearn', 'pymoo') if m in sys.modules)\n"
        "print('heavy:', heavy)"
    )
    result = subprocess.run([sys.executable, "-c", code, str(out)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "heavy: []" in result.stdout


def test_help_is_quick_and_imports_no_physics() -> None:
    code = (
        "import sys; from pih.cli import main; sys.argv = ['pih', '--help']\ntry:\n    main()\nexcept SystemExit:\n"
        "    pass\nprint('loaded:', sorted(m for m in ('mujoco', 'scipy', 'matplotlib', 'pandas') if m in sys.modules))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert "loaded: []" in result.stdout, result.stdout + result.stderr


@pytest.mark.slow
def test_ctrl_c_during_start_up_is_a_clean_exit(write_campaign, tmp_path: Path) -> None:
    """SIGINT while a real `pih run campaign` is still importing and loading: exit 130, no traceback.

    (In its first tens of milliseconds, longer on a loaded machine, the interpreter itself is starting and no
    program can catch a signal; the delays here land in pih's own imports.) Python may end a process whose
    interrupt passed through an embedded interpreter call by SIGINT itself rather than by the exit code: to a
    shell both read as 130.
    """
    campaign = str(write_campaign(small_campaign(trials=40)))  # long enough that no delay lands after the run
    for delay in (0.25, 0.4, 0.7):
        out = str(tmp_path / f"run-{delay}")
        process = subprocess.Popen([sys.executable, "-m", "pih", "run", "campaign", campaign, "--out", out],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                   preexec_fn=interruptible)  # fmt: skip
        time.sleep(delay)
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=60)
        assert "Traceback" not in stderr and "╭" not in stderr, stderr  # neither Python's nor Typer's
        assert process.returncode in (130, -signal.SIGINT), (process.returncode, stderr)


SWALLOWED_INTERRUPT = """
import signal, time, weakref
from pih.cli import install_interrupt_handling, interrupted
# SIGINT as a terminal leaves it, even where the suite itself runs with SIGINT ignored (a shell's background
# job): pih keeps an ignored SIGINT ignored, as under nohup, and would then install nothing to test here
signal.signal(signal.SIGINT, signal.default_int_handler)
install_interrupt_handling()
class Held: pass
def raise_interrupt(_): raise KeyboardInterrupt  # as the handler does when SIGINT lands in a weakref callback
held = Held()
reference = weakref.ref(held, raise_interrupt)
try:
    del held  # Python can only print what the callback raises ("Exception ignored in ...")
    for _ in range(2000):
        time.sleep(0.001)
    print("lost")
except KeyboardInterrupt:
    print("delivered", interrupted())
"""


def test_an_interrupt_raised_inside_a_callback_is_delivered_again_not_lost() -> None:
    """importlib's module-lock clean-up is a weakref callback: a Ctrl-C landing there must still stop pih."""
    done = subprocess.run([sys.executable, "-c", SWALLOWED_INTERRUPT], capture_output=True, text=True,
                          timeout=60, cwd=REPO)  # fmt: skip
    assert done.stdout.strip() == "delivered True", (done.stdout, done.stderr)
    assert "Traceback" not in done.stderr and "Exception ignored" not in done.stderr, done.stderr


SQUARE = {
    "scenario": "keyed_60mm_square",
    "strategies": ["square_blind"],
    "reference": None,
    "initial_error": {"position": {"kind": "fixed"},
                      "deflection": {"kind": "uniform_deflection", "min_deg": 1.0, "max_deg": 90.0},
                      "light": {"kind": "choice", "conditions": ["normal", "dusk"]}},
}  # fmt: skip


def test_an_unknown_light_condition_names_the_file_key_and_value(write_campaign) -> None:
    path = write_campaign(small_campaign(**SQUARE))
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert str(path) in result.stderr and "light.conditions" in result.stderr and "'dusk'" in result.stderr
    assert "normal" in result.stderr  # the known conditions


def test_a_deflection_on_a_scene_without_a_sixth_joint_is_refused(write_campaign) -> None:
    deflection = {"kind": "uniform_deflection", "min_deg": 1, "max_deg": 2}
    data = small_campaign(initial_error={"position": {"kind": "fixed"}, "deflection": deflection})
    result = runner.invoke(app, ["validate", str(write_campaign(data))])
    assert result.exit_code == 2 and "no sixth joint" in result.stderr and "keyed_peg_square" in result.stderr


def test_a_learned_detector_without_its_net_is_refused(write_campaign) -> None:
    data = small_campaign(
        **{**SQUARE, "strategies": [{"name": "keyway_vision", "params": {"detector": "learned", **SQUARE_BOARDS}}]}
    )
    data["initial_error"]["light"]["conditions"] = ["normal"]
    result = runner.invoke(app, ["validate", str(write_campaign(data))])
    assert result.exit_code == 2 and "needs `segmentation`" in result.stderr


@pytest.mark.slow
def test_train_renders_frames_and_writes_the_net_with_its_card(tmp_path: Path) -> None:
    pytest.importorskip("equinox")
    pytest.importorskip("cv2")
    import yaml

    from tests.conftest import TINY_SEGMENTATION

    config = tmp_path / "tiny.yaml"
    config.write_text(yaml.safe_dump({**TINY_SEGMENTATION, "out": "tiny"}))
    result = runner.invoke(app, ["train", str(config), "--models", str(tmp_path / "models")])
    assert result.exit_code == 0, result.output
    net = tmp_path / "models" / "tiny" / "segnet.eqx"
    assert result.stdout.strip().splitlines()[-1] == str(net)
    card = json.loads(net.with_suffix(".json").read_text())
    assert card["kind"] == "pih.segmentation_model" and card["dataset"]["train_images"] == 6
    assert "held-out mean IoU" in result.stdout


def test_validate_takes_a_shipped_campaigns_name_and_warns_once_per_missing_model(tmp_path: Path) -> None:
    empty = tmp_path / "models"
    empty.mkdir()
    result = runner.invoke(app, ["validate", "quickstart"])
    assert result.exit_code == 0 and "ok: " in result.stdout and "quickstart.yaml" in result.stdout
    campaigns = REPO / "campaigns"
    result = runner.invoke(app, ["validate", str(campaigns / "huang_circular.yaml"),
                                 str(campaigns / "huang_sensor_bias.yaml"), "--models", str(empty)])  # fmt: skip
    assert result.exit_code == 0, result.output
    warnings = [line for line in result.stderr.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 3, warnings  # three models, two campaigns each: one line per model
    ga = f"warning: {empty / 'huang_circular' / 'ga_svm.skops'} is not trained yet (named at {campaigns}/huang_circular"
    assert ga in result.stderr and f", {campaigns}/huang_sensor_bias.yaml:" in result.stderr
    assert all("train it with: pih train configs/training/huang_circular.yaml" in w for w in warnings)


def test_the_top_level_help_lists_commands_in_the_order_a_user_meets_them() -> None:
    lines = runner.invoke(app, ["--help"]).stdout.split("Commands:")[1].splitlines()
    names = [line.split()[0] for line in lines if line.startswith("  ") and not line.startswith("   ")]
    assert names == [
        "run",
        "reproduce",
        "report",
        "check",
        "compare",
        "sensitivity",
        "validate",
        "list",
        "train",
        "bench",
        "schema",
    ]


def test_help_texts_say_what_their_options_are_about() -> None:
    assert "above the training file" in " ".join(runner.invoke(app, ["train", "--help"]).stdout.split())
    options = " ".join(runner.invoke(app, ["list", "--help"]).stdout.split("Options:")[1].split())
    assert "campaign file" not in options and "the project the current directory is in" in options
    schema = runner.invoke(app, ["schema", "--help"]).stdout
    assert "\n  pih schema --out pih-campaign.schema.json\n" in schema  # the example's tokens are never broken


def test_a_replayed_trace_says_what_draws_it(write_campaign, tmp_path: Path) -> None:
    out = tmp_path / "run"
    assert runner.invoke(app, ["run", "campaign", str(write_campaign(small_campaign(trials=1))), "--out",
                               str(out)]).exit_code == 0  # fmt: skip
    result = runner.invoke(app, ["run", "trial", str(out), "--trial", "0", "--strategy", "Archimedes spiral",
                                 "--trace"])  # fmt: skip
    assert result.exit_code == 0 and f"pih report {out} draws it with the run's figures" in result.stderr
