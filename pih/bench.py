"""Speed measurements (never timed tests): real-time factor, overhead over raw stepping, parallel scaling; and for
`--executor dask` the executor's own costs (per-task overhead, scaling over workers, the scheduler's memory)."""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from pih.config import CampaignSpec, ScenarioSpec
from pih.run.executors import Executor, ProcessPoolExecutor
from pih.run.plan import plan
from pih.run.runner import run_campaign
from pih.sim.rig import Rig
from pih.store import RunDirectory
from pih.trial import TrialResult, TrialTask, open_rig, place, run_trial, scene_for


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
        sensor = rig.sensors[name]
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


def echo_task(task: TrialTask) -> TrialResult:
    """A trial that does nothing: what an executor costs per task (the task shipped, a small row back)."""
    return TrialResult(row={"trial": task.trial, "strategy": task.strategy.label, "seed": task.seed, "status": "ok",
                            "success": False, "time_s": 0.0, "reason": "", "initial_error": {}, "wall_s": 0.0,
                            **({"variant": task.variant} if task.variant is not None else {})})  # fmt: skip


def warm_worker(scenario: ScenarioSpec) -> None:
    """Build the scene in this worker process, as its first trial would."""
    scene_for(scenario)


OVERHEAD_TASKS = 300  # no-op tasks timed per executor, after the first few (start-up, imports) are left out
QUEUED = 10_000


def _timed_map(executor: Executor, fn: Callable[[TrialTask], TrialResult], tasks: list[TrialTask]) -> float:
    start = time.perf_counter()
    for _ in executor.map_unordered(fn, tasks):
        pass
    return time.perf_counter() - start


def _per_task_s(executor: Executor, tasks: list[TrialTask], *, count: int, warm: int) -> float:
    """Seconds per no-op task through `executor` once it is warm, over `count` tasks: the time between the
    `warm`-th result and the last, over the results in between (start-up and first imports fall before it)."""
    batch = (tasks * (count // len(tasks) + 1))[:count]
    times = []
    try:
        for _ in executor.map_unordered(echo_task, batch):
            times.append(time.perf_counter())
    finally:
        executor.close()
    return (times[-1] - times[warm]) / (len(times) - 1 - warm)


def _best_rate(executor: Executor, tasks: list[TrialTask], passes: int = 2) -> float:
    """Trials/s of the best of `passes` runs of every task (the least disturbed by the rest of the machine)."""
    return max(len(tasks) / _timed_map(executor, run_trial, tasks) for _ in range(passes))


def bench_dask(
    spec: CampaignSpec, *, jobs: int, queued: int = QUEUED, overhead_tasks: int = OVERHEAD_TASKS, passes: int = 2
) -> Iterator[str]:
    """Lines of `pih bench --executor dask`: per-task overhead against the process pool, trials/s with 1 and `jobs`
    LocalCluster workers (warm: each worker has built the scene, start-up reported apart; best of `passes`),
    and the memory a scheduler process takes for `queued` queued trials (a test asks for fewer)."""
    import psutil

    from pih.run.dask_executor import WINDOW_PER_THREAD, DaskExecutor, run_task

    tasks = [replace(task, trace=False) for task in plan(spec)]
    yield f"campaign {spec.name}: {len(tasks)} trials; dask LocalCluster workers: one process, one thread each"
    pool_s = _per_task_s(ProcessPoolExecutor(jobs), tasks, count=overhead_tasks, warm=4 * jobs)
    dask_s = _per_task_s(DaskExecutor(jobs), tasks, count=overhead_tasks, warm=4 * jobs)
    yield (f"per-task overhead ({jobs} workers, a no-op task): process pool {pool_s * 1e3:.2f} ms, dask "
           f"{dask_s * 1e3:.2f} ms ({(dask_s - pool_s) * 1e3:+.2f} ms a trial)")  # fmt: skip
    rates, startup = {}, {}
    for n in (1, jobs):
        start = time.perf_counter()
        executor = DaskExecutor(n)
        try:
            executor.prepare(tasks)
            startup[n] = time.perf_counter() - start
            executor.client.run(warm_worker, spec.scenario)
            rates[n] = _best_rate(executor, tasks, passes)
        finally:
            executor.close()
    yield f"LocalCluster start-up (and the workers' checks): 1 worker {startup[1]:.1f} s, {jobs} {startup[jobs]:.1f} s"
    yield (f"dask trials/s (warm workers): 1 worker {rates[1]:.2f}, {jobs} workers {rates[jobs]:.2f}: "
           f"{rates[jobs] / rates[1]:.2f}x  (goal >= 1.8x)")  # fmt: skip
    arms = max(1, len(tasks) // spec.trials)
    waiting = plan(spec.model_copy(update={"trials": -(-queued // arms)}))[:queued]
    growth, size = _queued_scheduler_memory(waiting, run_task, psutil)
    yield (f"scheduler memory for {queued} queued trials: {growth / 1e6:.1f} MB ({growth / queued / 1e3:.1f} kB a "
           f"trial, its task {size / 1e3:.1f} kB pickled); the executor keeps {WINDOW_PER_THREAD} per worker "
           "thread in flight, never the whole campaign")  # fmt: skip


def _queued_scheduler_memory(tasks: list[TrialTask], run_task: Callable, psutil: Any) -> tuple[float, int]:
    """RSS growth of a `dask scheduler` process (no workers, so every task stays queued) for `tasks`, scaled from
    all but the first (which makes the scheduler import what unpickling a trial task needs, once), and one task's
    pickled size."""
    import pickle

    from distributed import Client

    with tempfile.TemporaryDirectory() as tmp:
        address_file = Path(tmp) / "scheduler.json"
        command = [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0",
                   "--no-dashboard", "--scheduler-file", str(address_file)]  # fmt: skip
        scheduler = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            client = Client(scheduler_address(address_file), timeout=30, set_as_default=False)
            try:
                process = psutil.Process(scheduler.pid)
                first = client.submit(run_task, run_trial, tasks[0], (), pure=False)  # the graph's imports, once
                _wait_for_tasks(client, 1)
                before = process.memory_info().rss
                n = len(tasks) - 1
                futures = client.map(run_task, [run_trial] * n, tasks[1:], [()] * n, pure=False)
                _wait_for_tasks(client, n + 1)
                growth = (process.memory_info().rss - before) * len(tasks) / max(1, n)
                client.cancel([first, *futures])
            finally:
                client.close()
        finally:
            scheduler.kill()
            scheduler.wait()
    return growth, len(pickle.dumps((run_trial, tasks[0], ())))


def scheduler_address(scheduler_file: Path, *, timeout_s: float = 60.0) -> str:
    """The address a starting `dask scheduler --scheduler-file` writes, once the file is whole."""
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            return json.loads(scheduler_file.read_text())["address"]
        except (OSError, ValueError, KeyError):
            if time.monotonic() > deadline:
                raise TimeoutError(f"{scheduler_file}: no scheduler address after {timeout_s:g} s") from None
            time.sleep(0.05)


def _wait_for_tasks(client: Any, count: int) -> None:
    """Until the scheduler holds `count` tasks, and a moment more for its memory to settle."""
    while client.run_on_scheduler(_task_count) < count:
        time.sleep(0.1)
    time.sleep(0.5)


def _task_count(dask_scheduler: Any) -> int:
    return len(dask_scheduler.tasks)
