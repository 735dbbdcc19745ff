"""What a video needs of a trial, taken while it runs: a copy of the state at each frame's simulated time.

`ObservedRig` is the trial's `Rig` with observers: read-only hooks called after each physics step once the strategy
has the rig, outside the physics and after the rig's own checks of the step. `FrameRecorder` is one: at every
`speed / fps` simulated seconds it copies the positions, the mocap poses and the force each load sensor read
(what its trace records, the tared reading the robot sees). It keeps copies only; nothing it does can reach the
simulation, and were a hook to write into it, the rig's watch would end the trial as an `error` at the next step.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from pih.sim.rig import Rig

FORCE_COLUMNS = ("fx_n", "fy_n", "fz_n")  # a sensor whose trace has these columns reads a force


class ObservedRig(Rig):
    """A `Rig` that calls its observers after every physics step the strategy's primitives take (none while the
    robot places itself). A step that ends the trial (the budget, a safety stop) raises before they are called:
    whoever observes reads the final state once the trial is over."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._observers: list[Callable[[], None]] = []

    def add_observer(self, hook: Callable[[], None]) -> None:
        """Call `hook()` after each physics step from now on. It may read `data`, never write it."""
        self._observers.append(hook)

    def step(self) -> None:
        super().step()
        if self.armed:
            for hook in self._observers:
                hook()


@dataclass(frozen=True)
class Snapshot:
    """What one frame shows: the trial's time, the kinematic state, and each load sensor's force reading."""

    time_s: float
    qpos: np.ndarray
    mocap_pos: np.ndarray
    mocap_quat: np.ndarray
    forces: dict[str, np.ndarray]


class FrameRecorder:
    """Copies of the trial's state every `interval_s` simulated seconds from the moment the strategy has the rig:
    frame k shows the first step at or after k · interval_s; `finish` gives the frames a trial that ended between
    steps of the schedule still owes, from its final state."""

    def __init__(self, rig: Rig, *, interval_s: float) -> None:
        self.rig = rig
        self.interval_s = interval_s
        self.snapshots: list[Snapshot] = []
        self._tolerance = 1e-9  # as VideoSpec.frames_for counts them
        names = [n for n, s in rig.sensors.items() if tuple(s.trace_columns()[:3]) == FORCE_COLUMNS]
        self._force_sensors = [(name, rig.sensors[name]) for name in names]

    def observe(self) -> None:
        """The observer hook: a copy of the state for every frame due by now (none before the strategy has the
        rig)."""
        if not self.rig.armed:
            return
        now = self.rig.time
        while len(self.snapshots) * self.interval_s <= now + self._tolerance:
            self._take(now)

    def finish(self) -> None:
        """At the trial's end (a stop raises inside a step, before its observers): the frames still due."""
        self.observe()

    def _take(self, now: float) -> None:
        if self.snapshots and self.snapshots[-1].time_s == now:  # a second frame due at one step: the same copy
            self.snapshots.append(self.snapshots[-1])
            return
        d = self.rig.data
        forces = {name: np.array(sensor.trace_values()[:3], dtype=float) for name, sensor in self._force_sensors}
        self.snapshots.append(Snapshot(now, d.qpos.copy(), d.mocap_pos.copy(), d.mocap_quat.copy(), forces))
