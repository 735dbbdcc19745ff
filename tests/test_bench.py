"""The benchmark measures the trial's own physics: its bare replay ends where the trial ended; and with
`--executor dask` it reports every figure of the Dask executor (a measurement, not a timed test: nothing here
asserts a speed)."""

from __future__ import annotations

import re

import pytest
from typer.testing import CliRunner

from pih.bench import bench_dask, raw_step_seconds
from pih.cli import app
from pih.load import load_campaign
from pih.run.plan import plan
from pih.trial import run_trial
from tests.conftest import small_campaign

TILTED = {"position": {"kind": "uniform_square", "half_width_mm": 4.0}, "orientation": {"kind": "cone", "max_deg": 5.0}}


@pytest.mark.parametrize("scenario", ["round_60mm", "car_16mm"])
def test_raw_baseline_replays_every_step_of_the_trial(write_campaign, scenario: str) -> None:
    # on CaR's scene a tilted start sags the soft joint, and the start moves the mount between steps
    strategy, error = ("car", TILTED) if scenario == "car_16mm" else ("spiral_60mm", None)
    data = small_campaign(trials=1, scenario=scenario, strategies=[strategy], reference=None,
                          limits={"time_budget_s": 1.5}, **({"initial_error": error} if error else {}))  # fmt: skip
    task = plan(load_campaign(write_campaign(data)))[0]
    replay = raw_step_seconds(task)
    row = run_trial(task).row
    dt = task.scenario.physics.timestep_s
    tare_steps = round(task.scenario.sensors["wrist"].params["tare_s"] / dt)
    if scenario == "round_60mm":
        assert replay.steps == round(row["time_s"] / dt) + tare_steps
    else:  # a soft tool settles more than one tare period
        assert replay.steps > round(row["time_s"] / dt) + tare_steps
    assert replay.reproduces, "bare mj_step over the recorded controls must end in the trial's own final state"
    assert replay.seconds > 0


@pytest.mark.slow  # times real trials with --jobs 1 and 2: ~4 s
def test_bench_command_reports_every_figure(write_campaign) -> None:
    result = CliRunner().invoke(app, ["bench", str(write_campaign(small_campaign(trials=2))), "--trials", "2"])
    assert result.exit_code == 0, result.output
    text = result.stdout
    assert float(re.search(r"real-time factor \(one core\): ([\d.]+)", text).group(1)) > 0
    assert float(re.search(r"overhead over raw mj_step.*: ([\d.]+)x", text).group(1)) > 0
    assert "raw replays that end in the trial's own final state: 2 of 2" in text
    assert re.search(r"--jobs 2 [\d.]+: [\d.]+x", text)


def test_bench_executor_is_process_or_dask(write_campaign) -> None:
    result = CliRunner().invoke(app, ["bench", str(write_campaign(small_campaign(trials=1))), "--executor", "serial"])
    assert result.exit_code == 2 and "--executor 'serial': the bench measures process (the default) or dask" in (
        result.stderr
    )


@pytest.mark.slow  # three LocalClusters, a process pool and a scheduler process: ~6 s
def test_dask_bench_reports_every_figure(write_campaign) -> None:
    pytest.importorskip("distributed")
    spec = load_campaign(write_campaign(small_campaign(trials=2)))
    text = "\n".join(bench_dask(spec, jobs=2, queued=300, overhead_tasks=40, passes=1))
    overhead = re.search(r"process pool (-?[\d.]+) ms, dask ([\d.]+) ms", text)
    assert overhead and float(overhead.group(2)) > 0, text
    assert re.search(r"1 worker [\d.]+, 2 workers [\d.]+: [\d.]+x", text), text
    memory = re.search(r"scheduler memory for 300 queued trials: ([\d.]+) MB", text)
    assert memory and float(memory.group(1)) > 0, text
