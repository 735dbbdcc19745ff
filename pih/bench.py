"""Speed measurements (never timed tests): real-time factor, overhead over raw stepping, parallel scaling."""

from __future__ import annotations

import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace
from pathlib import Path

import mujoco
import numpy as np

from pih.config import CampaignSpec
from pih.run.plan import plan
from pih.run.runner import run_campaign
from pih.sim.rig import Rig
from pih.store import RunDirectory
from pih.trial import TrialTask, open_rig, place, run_trial, scene_for


class RecordingRig(Rig):
    """A rig that keeps the control vector of every physics step (after the robot's control hooks wrote it),
    and any state set between steps (a start that teaches the sagging tool's position moves the mount), so
    the same steps can be replayed bare. It also times the control hooks (the controller's share)."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.initial_qpos: np.ndarray | None = None
        self.controls: list[np.ndarray] = []
        self.state_writes: dict[int, tuple[np.ndarray, np.ndarray]] = {}  # step index -> (qpos, qvel) set before it
        self.control_seconds = 0.0
        self._timed: dict[Callable[[], None], Callable[[], None]] = {}
        self._stepped: tuple[np.ndarray, np.ndarray] | None = None
        self._mj_step = self._recorded_step
        self._mj_step1 = self._recorded_step1
        self._mj_step2 = self._recorded_step2

    def add_control(self, hook: Callable[[], None], *, reads_kinematics: bool = False) -> None:
        def timed() -> None:
            start = time.perf_counter()
            hook()
            self.control_seconds += time.perf_counter() - start

        self._timed[hook] = timed
        super().add_control(timed, reads_kinematics=reads_kinematics)

    def remove_control(self, hook: Callable[[], None]) -> None:
        super().remove_control(self._timed.pop(hook, hook))

    def _note_state(self, data: mujoco.MjData) -> None:
        if self.initial_qpos is None:  # the state the trial's first step starts from
            self.initial_qpos = data.qpos.copy()
        elif not (np.array_equal(data.qpos, self._stepped[0]) and np.array_equal(data.qvel, self._stepped[1])):
            self.state_writes[len(self.controls)] = (data.qpos.copy(), data.qvel.copy())

    def _recorded_step(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self._note_state(data)
        self.controls.append(data.ctrl.copy())
        mujoco.mj_step(model, data)
        self._stepped = (data.qpos.copy(), data.qvel.copy())

    def _recorded_step1(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self._note_state(data)
        mujoco.mj_step1(model, data)

    def _recorded_step2(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.controls.append(data.ctrl.copy())  # what the hooks wrote between the two halves
        mujoco.mj_step2(model, data)
        self._stepped = (data.qpos.copy(), data.qvel.copy())


@dataclass
class RawReplay:
    seconds: float  # wall time of the bare steps
    steps: int
    reproduces: bool  # the bare replay ends in the trial's own final state, bit for bit
    control_share: float  # fraction of the recorded trial's wall time spent in the robot's control hooks


def raw_step_seconds(task: TrialTask) -> RawReplay:
    """Wall time of bare mj_step over the very steps of the trial (same model, start and controls).

    This is the physics limit the rig's overhead is measured against: no sensor, no checks, no Python
    control law, just the recorded control vector written before each step (and the state where the trial
    set it between steps). `reproduces` checks that the replay is the trial's physics: its final state
    equals the trial's.
    """
    recorded: list[RecordingRig] = []

    def factory(*args, **kwargs) -> RecordingRig:
        recorded.append(RecordingRig(*args, **kwargs))
        return recorded[-1]

    result = run_trial(task, rig_class=factory)  # type: ignore[arg-type]
    recorded_wall = result.row["wall_s"]
    if result.row["status"] != "ok":
        raise RuntimeError(f"the recorded trial did not run cleanly: {result.row['reason']}")
    rig = recorded[0]
    model = scene_for(task.scenario).model
    data = mujoco.MjData(model)
    data.qpos[:] = rig.initial_qpos
    mujoco.mj_forward(model, data)
    controls, writes = rig.controls, rig.state_writes
    start = time.perf_counter()
    for k, ctrl in enumerate(controls):
        if k in writes:
            data.qpos[:], data.qvel[:] = writes[k]
        data.ctrl[:] = ctrl
        mujoco.mj_step(model, data)
    seconds = time.perf_counter() - start
    reproduces = bool(np.array_equal(data.qpos, rig.data.qpos) and np.array_equal(data.qvel, rig.data.qvel))
    return RawReplay(seconds, len(controls), reproduces, rig.control_seconds / recorded_wall)


def _is_dual_arm(spec: CampaignSpec) -> bool:
    """The dual-arm robot computes an operational-space law every step: its goal is stated for it (issue 9)."""
    return spec.scenario.robot.kind == "dual_arm"


FRAMES_TIMED = 20


def camera_lines(spec: CampaignSpec, task: TrialTask) -> Iterator[str]:
    """Render time per frame of each camera sensor, and inference time per frame of each learned segmentation
    net the campaign's strategies name (after one warm frame each)."""
    from pih.sim.robots.carriage import Carriage
    from pih.sim.sensors.camera import Camera

    cameras = [name for name, sensor in spec.scenario.sensors.items() if sensor.kind == Camera.name]
    if not cameras:
        return
    rig, robot = open_rig(spec.scenario, limits=task.limits, seed=task.seed, label="bench")
    place(rig, robot, task.initial_error)
    assert isinstance(robot, Carriage)
    for name in cameras:
        sensor = robot.cameras[name]
        sensor.capture(rig.data, time_s=0.0)
        start = time.perf_counter()
        for _ in range(FRAMES_TIMED):
            sensor.capture(rig.data, time_s=0.0)
        seconds = (time.perf_counter() - start) / FRAMES_TIMED
        yield f"render {name} ({sensor.params.width}x{sensor.params.height}): {seconds * 1e3:.1f} ms per frame"
    nets = sorted({s.params["segmentation"] for s in spec.strategies if s.params.get("segmentation")})
    for path in nets:
        from pih.vision import segnet

        model, _ = segnet.load(Path(path))
        yield f"segmentation inference ({Path(path).name}): {segnet.time_per_frame(model) * 1e3:.1f} ms per frame"


def bench_campaign(spec: CampaignSpec, *, jobs: int) -> Iterator[str]:
    """Lines of the report: real-time factor on one core, overhead over raw stepping, --jobs scaling, and for a
    scene with cameras the render and inference time per frame."""
    tasks = [replace(task, trace=False) for task in plan(spec)]  # the trial's own speed; traces cost extra
    yield from camera_lines(spec, tasks[0])
    run_trial(tasks[0])  # warm: build the scene, import everything
    sim = wall = raw = control = 0.0
    reproduced = 0
    for task in tasks:
        row = run_trial(task).row
        sim += row["time_s"]
        wall += row["wall_s"]
        replay = raw_step_seconds(task)
        raw += replay.seconds
        control += replay.control_share * row["wall_s"]
        reproduced += replay.reproduces
    goal_rtf, goal_overhead = (8, "") if _is_dual_arm(spec) else (5, "  (goal <= 1.3x)")
    yield f"campaign {spec.name}: {len(tasks)} trials, {sim:.1f} simulated s"
    yield f"real-time factor (one core): {sim / wall:.2f}  (goal >= {goal_rtf})"
    yield f"overhead over raw mj_step, same model and step count: {wall / raw:.2f}x{goal_overhead}"
    yield f"the robot's control law's share of the wall time: {control / wall:.0%}"
    yield f"raw replays that end in the trial's own final state: {reproduced} of {len(tasks)}"
    rates = {}
    for n in (1, jobs):
        with tempfile.TemporaryDirectory() as tmp:
            start = time.perf_counter()
            run_campaign(spec, RunDirectory(Path(tmp) / "run"), jobs=n)
            rates[n] = len(tasks) / (time.perf_counter() - start)
    speedup = rates[jobs] / rates[1]
    yield f"trials/s: --jobs 1 {rates[1]:.2f}, --jobs {jobs} {rates[jobs]:.2f}: {speedup:.2f}x  (goal >= 1.7x)"
    yield f"per trial: {wall / len(tasks):.3f} wall s, {sim / len(tasks):.2f} simulated s"
