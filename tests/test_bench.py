"""The benchmark's raw-stepping baseline replays the very steps of a trial (a measurement, not a timed test)."""

from __future__ import annotations

from pih.bench import raw_step_seconds
from pih.campaign import plan
from pih.spec import load_campaign
from pih.trial import run_trial
from tests.conftest import small_campaign


def test_raw_baseline_replays_every_step_of_the_trial(write_campaign) -> None:
    task = plan(load_campaign(write_campaign(small_campaign(trials=1))))[0]
    seconds, steps = raw_step_seconds(task)
    row = run_trial(task)
    tare_steps = round(task.scenario.sensor.tare_s / task.scenario.physics.timestep_s)
    assert steps == round(row["time_s"] / task.scenario.physics.timestep_s) + tare_steps
    assert seconds > 0
