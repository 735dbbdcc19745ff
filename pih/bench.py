"""Speed measurements (never timed tests): real-time factor, overhead over raw stepping, parallel scaling."""

from __future__ import annotations

import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import mujoco
import numpy as np

from pih.campaign import plan, run_campaign
from pih.spec import load_campaign
from pih.store import RunDirectory
from pih.trial import run_trial, scene_for


def raw_step_seconds(task, steps: int) -> float:
    """Wall time of `steps` bare mj_step calls on the trial's model, peg pressed on the plate at its start.

    This is the physics limit: the same model, contacts active as during the search, no Python control.
    """
    scene = scene_for(task.scenario)
    model = scene.model
    data = mujoco.MjData(model)
    x, y = task.initial_error["x_mm"] * 1e-3, task.initial_error["y_mm"] * 1e-3
    data.qpos[:3] = x, y, 0.0
    data.ctrl[model.actuator("servo_x").id], data.ctrl[model.actuator("servo_y").id] = x, y
    data.ctrl[model.actuator("press_z").id] = -10.0
    start = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(model, data)
    return time.perf_counter() - start


def bench_campaign(path: Path, *, trials: int, jobs: int) -> Iterator[str]:
    spec = load_campaign(path, trials=trials)
    tasks = plan(spec)
    run_trial(tasks[0])  # warm: build the scene, import everything
    sim = wall = raw = 0.0
    for task in tasks:
        row = run_trial(task)
        steps = round((row["time_s"] + task.scenario.sensor.tare_s) / task.scenario.physics.timestep_s)
        sim += row["time_s"]
        wall += row["wall_s"]
        raw += raw_step_seconds(task, steps)
    yield f"campaign {spec.name}: {len(tasks)} trials, {sim:.1f} simulated s"
    yield f"real-time factor (one core): {sim / wall:.2f}  (goal >= 5)"
    yield f"overhead over raw mj_step, same model and step count: {wall / raw:.2f}x  (goal <= 1.3x)"
    rates = {}
    for n in (1, jobs):
        with tempfile.TemporaryDirectory() as tmp:
            start = time.perf_counter()
            run_campaign(spec, RunDirectory(Path(tmp) / "run"), jobs=n)
            rates[n] = len(tasks) / (time.perf_counter() - start)
    speedup = rates[jobs] / rates[1]
    yield f"trials/s: --jobs 1 {rates[1]:.2f}, --jobs {jobs} {rates[jobs]:.2f}: {speedup:.2f}x  (goal >= 1.7x)"
    yield f"per-trial wall s: mean {wall / len(tasks):.3f}, simulated s per trial {np.mean(sim / len(tasks)):.2f}"
