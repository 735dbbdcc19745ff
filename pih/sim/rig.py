"""The rig: one trial's simulation clock, whatever robot and sensors the scene has.

Every physics step runs the robots' control hooks, steps MuJoCo, checks penetration, samples each sensor on
its own schedule, and watches the trial: the time budget and the safety stop (on any sensor that reads a
load) raise `TrialStop`, a failed trial with its reason; a non-finite state, any MuJoCo warning (a state it
reset or corrupted: bad qpos, qvel, qacc or ctrl, a full contact or constraint arena) or a penetration beyond a
fraction of the radial clearance raises `InvalidSimulation`. The robot's primitives (`pih.sim.robots`) are
built on `step` and `run`. Ground truth (where the peg tip is against the hole: the scene's `Goal`) is read
here for the row and the success test, never handed to a strategy as a reading.

Once the strategy has the rig, the rig also knows the state its last physics step left (what MuJoCo integrates
or applies: time, qpos, qvel, act, applied forces, mocap, equality flags, user data; controls are the robot's
commands and may change between steps) and a fingerprint of the model: a state changed between
steps (a teleport, a velocity reset, a `mj_resetData`, a strategy stepping MuJoCo itself) or a model changed
during the trial (a moved hole, a collision switched off, another timestep) raises `StateTampered`, and the
trial ends as an `error` row naming what changed. The model is fingerprinted every `MODEL_CHECK_STEPS` steps
and when the trial ends.
"""

from __future__ import annotations

import csv
import ctypes
import io
import math
import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from pih.config import LimitsSpec, ValiditySpec
from pih.sim.scenes import BuiltScene
from pih.sim.sensors import Sensor


class TrialStop(Exception):
    """The trial ends as a failure with this reason (budget, safety stop)."""


class BudgetExceeded(TrialStop):
    pass


class SafetyStop(TrialStop):
    pass


class InvalidSimulation(Exception):
    """The physics stopped being trustworthy: the trial's row gets status `invalid`."""


class StateTampered(Exception):
    """The simulation was changed other than by its physics step and the robot's commands: an `error` row."""


# What mj_step integrates or applies besides the controls (the robot's commands, written between steps by design)
# and the time: MjData arrays, watched through views that stay valid for the MjData's life (an empty one is not
# watched). The solver's warm start is left out: a hint to the solver, not a state of the world.
WATCHED_STATE = ("qpos", "qvel", "act", "qfrc_applied", "xfrc_applied", "mocap_pos", "mocap_quat", "eq_active",
                 "userdata", "plugin_state")  # fmt: skip
MODEL_CHECK_STEPS = 1000  # steps between model fingerprints (one costs 0.2-0.3 ms, as much as a few steps)
WARNINGS = {
    "mjWARN_INERTIA": "a (near) singular inertia matrix",
    "mjWARN_CONTACTFULL": "the contact arena is full (contacts were dropped)",
    "mjWARN_CNSTRFULL": "the constraint arena is full (constraints were dropped)",
    "mjWARN_BADQPOS": "NaN, Inf or a huge value in qpos (MuJoCo reset the state)",
    "mjWARN_BADQVEL": "NaN, Inf or a huge value in qvel (MuJoCo reset the state)",
    "mjWARN_BADQACC": "NaN, Inf or a huge value in qacc (MuJoCo reset the state)",
    "mjWARN_BADCTRL": "NaN, Inf or a huge value in ctrl (MuJoCo zeroed the controls)",
}
_NON_FINITE_WARNINGS = frozenset({"mjWARN_BADQPOS", "mjWARN_BADQVEL", "mjWARN_BADQACC", "mjWARN_BADCTRL"})


_MUJOCO_SAID: list[str] = []  # MuJoCo's latest warning text in this process (for the row's reason)


def _hear_mujoco(text: str) -> None:
    """MuJoCo's warning handler while pih runs trials: kept for the row's reason instead of printed and appended
    to a MUJOCO_LOG.TXT in the current directory (the rig reads the warning counters itself)."""
    _MUJOCO_SAID[:] = [text.strip()]


class ModelPrint:
    """CRC-32 of every array of a model and of its options, by name: what a trial may not change.

    The arrays are found once (views of the model's memory). MuJoCo keeps them in one buffer, so `take` reads
    that span in one pass (tens of µs); if they do not lie in one span, it reads them one by one. The options are
    read field by field (their repr costs half a millisecond)."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        found = ((name, getattr(model, name, None)) for name in dir(model) if not name.startswith("_"))
        self.arrays = [(n, v) for n, v in found if isinstance(v, np.ndarray) and v.flags.c_contiguous and v.nbytes]
        self.options = [n for n in dir(model.opt) if not n.startswith("_") and not callable(getattr(model.opt, n))]
        starts = [(v.__array_interface__["data"][0], v.nbytes) for _, v in self.arrays]
        low, high = min(a for a, _ in starts), max(a + n for a, n in starts)
        one_buffer = high - low <= sum(n for _, n in starts) + 64 * len(starts)  # no gap beyond alignment
        self.span = (ctypes.c_char * (high - low)).from_address(low) if one_buffer else None
        self._array_prints: dict[str, int] = {}  # each array's CRC at `remember`, to name what changed

    def take(self) -> dict[str, int]:
        if self.span is not None:
            prints = {"arrays": zlib.crc32(self.span)}
        else:
            prints = {name: zlib.crc32(array) for name, array in self.arrays}
        opt = self.model.opt
        prints["opt"] = zlib.crc32(b"".join(np.asarray(getattr(opt, n)).tobytes() for n in self.options))
        return prints

    def changed(self, before: dict[str, int]) -> list[str]:
        """The names of what changed since `before` (another `take`), each array by name."""
        now = self.take()
        if now == before:
            return []
        names = ["opt"] if now.get("opt") != before.get("opt") else []
        if any(now[k] != before.get(k) for k in now if k != "opt"):
            names += [name for name, array in self.arrays if self._array_prints.get(name) != zlib.crc32(array)]
        return names or ["the model's memory"]

    def remember(self) -> dict[str, int]:
        """A `take`, with each array's own CRC kept to name what changed later."""
        self._array_prints = {name: zlib.crc32(array) for name, array in self.arrays}
        return self.take()


@dataclass
class Trace:
    """Time series, one row per sample of the rig's most frequent sensor: time, then each source's columns."""

    columns: list[str] = field(default_factory=lambda: ["t_s"])
    rows: list[list[float]] = field(default_factory=list)

    def to_csv(self) -> bytes:
        text = io.StringIO(newline="")
        writer = csv.writer(text)
        writer.writerow(self.columns)
        writer.writerows(self.rows)
        return text.getvalue().encode()


TraceSource = Callable[[], Sequence[float]]


class Rig:
    """One trial's MjModel/MjData, sensors, clock and checks; see the module docstring for the stops."""

    def __init__(
        self,
        scene: BuiltScene,
        *,
        sensors: dict[str, Sensor],
        limits: LimitsSpec,
        validity: ValiditySpec,
        trace: bool = False,
    ) -> None:
        self.model = scene.model
        self.spec = scene.spec  # what the scene was built from: a calibration board is added to a copy of it
        self.data = mujoco.MjData(self.model)
        self.facts = scene.facts
        self.layout = scene.layout  # what the scene tells its robot kind about placing itself
        self.lighting = scene.lighting
        self.dt = self.model.opt.timestep
        self.limits = limits
        self.sensors = sensors
        self.notes: dict[str, Any] = {}  # a strategy's running notes: they reach the row even if a stop ends it
        self.trace = Trace() if trace else None
        self._trace_sources: list[TraceSource] = []
        self.frames: list[tuple[Any, dict[str, np.ndarray]]] = []  # every captured frame, with the true landmarks
        self._schedule = [(s.every, s) for s in sensors.values()]
        self._check_every = math.gcd(*(s.every for s in sensors.values())) or 1  # steps between state checks
        # trace rows follow the samples of the most frequent sensor (the first of those): a camera, read on
        # demand, never clocks them, wherever a manifest's (sorted) sensors put it
        self._clock = min(sensors.values(), key=lambda s: s.every, default=None)
        self._controls: list[Callable[[], None]] = []
        self._split = False  # hooks run between mj_step1 and mj_step2 (on the current state's kinematics)
        self._mj_step = mujoco.mj_step  # an instrumented rig (pih bench) wraps these
        self._mj_step1 = mujoco.mj_step1
        self._mj_step2 = mujoco.mj_step2
        if mujoco.get_mju_user_warning() is None:
            mujoco.set_mju_user_warning(_hear_mujoco)
        self._warning_counts = self.data.warning.number  # a view: MuJoCo's counters as they rise
        self._no_warnings = self._warning_counts.tobytes()
        views = ((name, getattr(self.data, name, None)) for name in WATCHED_STATE)
        self._watched = [(name, view) for name, view in views if view is not None and view.size]
        self._after_step: bytes | None = None  # the watched state the last step left, once the strategy has the rig
        self._after_time = 0.0
        self._model_prints = ModelPrint(self.model)
        self._model_print: dict[str, int] = {}
        self.failure: InvalidSimulation | StateTampered | None = None  # the first, whoever catches it
        self.goal = scene.goal(self.model, self.data, scene.facts)
        self._pen_fraction = validity.max_penetration_fraction
        self._pen_limit = validity.max_penetration_fraction * self.facts.radial_clearance_m

        self.max_penetration_m = 0.0
        self.max_force_n = 0.0
        self.max_moment_nm = 0.0
        self.finite = True
        self._steps = 0
        self._t0 = 0.0
        self._deadline = math.inf
        self._armed = False  # safety stop, budget and trace apply once the strategy has the rig

    # ------------------------------------------------------------------ set-up

    def add_control(self, hook: Callable[[], None], *, reads_kinematics: bool = False) -> None:
        """Run `hook` before every physics step (a robot's control law, e.g. a held axis) until removed.

        With `reads_kinematics` the rig steps as `mj_step1`, hooks, `mj_step2` from then on, so a law that
        reads Jacobians, the mass matrix or bias forces sees those of the state it acts on (a 1 kHz loop
        measuring, then commanding), not those of the step before.
        """
        self._split |= reads_kinematics
        if hook not in self._controls:
            self._controls.append(hook)

    def remove_control(self, hook: Callable[[], None]) -> None:
        if hook in self._controls:
            self._controls.remove(hook)

    def set_light(self, name: str) -> None:
        """Put every sensor that renders under the scene's light condition `name`."""
        if name not in self.lighting:
            known = ", ".join(sorted(self.lighting)) or "none"
            raise ValueError(f"light condition {name!r} is not one of the scene's ({known})")
        for sensor in self.sensors.values():
            sensor.set_lighting(name, self.lighting[name])

    def record_frame(self, frame: Any) -> None:
        """Keep a captured frame (a `sensors.camera.Frame`) with where the scene's landmarks truly were when it
        was taken: ground truth for the row's corner errors and the saved image, never handed to a strategy."""
        if self._armed:
            self.frames.append((frame, self.goal.landmarks()))

    def corner_errors(self) -> dict[str, float]:
        """For each landmark a strategy marked (its first mark of that name): how far (mm, in the plane of the
        true landmark) the marked pixel's ray lands from it. Ground truth: `<name>_corner_error_mm`."""
        errors: dict[str, float] = {}
        for frame, truth in self.frames:
            for mark in frame.marks:
                field = f"{mark.label.lower()}_corner_error_mm"
                if mark.label in truth and field not in errors:
                    point = truth[mark.label]
                    found = frame.model.to_plane(mark.points_px[:1], float(point[2]))[0]
                    errors[field] = float(np.hypot(*(found[:2] - point[:2]))) / 1e-3
        return errors

    def add_trace(self, columns: Sequence[str], values: TraceSource) -> None:
        """Add columns to the trace, filled by `values()` at each trace row."""
        if self.trace is not None:
            self.trace.columns += list(columns)
            self._trace_sources.append(values)

    def settle(self) -> None:
        """Step one tare period (the longest of the sensors') with nothing new commanded; sensors keep what
        they read in it for `tare`."""
        for sensor in self.sensors.values():
            sensor.begin_window()
        for _ in range(max((s.tare_steps for s in self.sensors.values()), default=0)):
            self.step()

    def tare(self) -> None:
        """Zero every sensor on what it read during the last `settle`."""
        for sensor in self.sensors.values():
            sensor.tare()

    def arm(self) -> None:
        """Hand the rig to the strategy: the clock starts, the budget, the safety stop and the trace apply."""
        self._t0 = self.data.time
        self._deadline = self.data.time + self.limits.time_budget_s
        self._armed = True
        self._model_print = self._model_prints.remember()
        self._after_step, self._after_time = self._watched_state(), self.data.time
        if self.trace is not None:
            for sensor_name, sensor in self.sensors.items():
                columns = sensor.trace_columns()
                if columns:
                    self.add_trace([f"{sensor_name}_{c}" for c in columns], sensor.trace_values)

    @property
    def armed(self) -> bool:
        """Whether the strategy has the rig (the clock, budget, safety stop and trace apply)."""
        return self._armed

    # ------------------------------------------------------------------ clock

    @property
    def time(self) -> float:
        """Simulated seconds since the strategy started."""
        return self.data.time - self._t0

    def run(self, steps: int, until: Callable[[], bool] | None = None) -> bool:
        """Step `steps` times with the controls as they are; True (at once) if `until()` becomes true."""
        for _ in range(steps):
            self.step()
            if until is not None and until():
                return True
        return False

    def step(self) -> None:
        """One physics step, with the control hooks before it and the checks and sensor samples after."""
        d = self.data
        watching = self._after_step is not None
        if watching and (d.time != self._after_time or self._watched_state() != self._after_step):
            raise self._fail(StateTampered(self._tampering("the simulation's state was changed between physics steps")))
        if self._split:
            self._mj_step1(self.model, d)
            for control in self._controls:
                control()
            self._mj_step2(self.model, d)
        else:
            for control in self._controls:
                control()
            self._mj_step(self.model, d)
        self._steps += 1
        if watching:
            self._after_step, self._after_time = self._watched_state(), d.time
            if self._steps % MODEL_CHECK_STEPS == 0:
                self.check_model()
        if d.ncon:
            contact = d.contact
            penetration = float((contact.includemargin - contact.dist).max())
            if penetration > self.max_penetration_m:
                self.max_penetration_m = penetration
                if penetration > self._pen_limit:
                    raise self._fail(
                        InvalidSimulation(
                            f"penetration {penetration * 1e6:.1f} µm exceeds {self._pen_fraction:g} "
                            f"of the radial clearance ({self._pen_limit * 1e6:.1f} µm) at t={self.time:.3f} s"
                        )
                    )
        if self._steps % self._check_every == 0:
            self._sample()
        if d.time > self._deadline:
            raise BudgetExceeded(f"time budget of {self.limits.time_budget_s:g} s used up")

    def _sample(self) -> None:
        """Check the state finite; the sensors due at this step read it; then the load checks and the trace.

        The state is checked whenever a sensor may sample (every step when there is none), so no non-finite
        reading ever reaches a strategy.
        """
        d = self.data
        self.check_warnings()
        if not np.isfinite(d.qpos).all():
            self.finite = False
            raise self._fail(InvalidSimulation(f"non-finite or diverging state at t={self.time:.3f} s"))
        stop = None
        clock_ticked = False
        for every, sensor in self._schedule:
            if self._steps % every:
                continue
            sensor.sample(d)
            clock_ticked |= sensor is self._clock
            if not self._armed:
                continue
            load = sensor.load()
            if load is None:
                continue
            force, moment = load
            if force > self.max_force_n:
                self.max_force_n = force
            if moment > self.max_moment_nm:
                self.max_moment_nm = moment
            if stop is None and (force >= self.limits.max_force_n or moment >= self.limits.max_moment_nm):
                stop = (force, moment)
        if self._armed and clock_ticked and self.trace is not None:
            row = [self.time]
            for values in self._trace_sources:
                row.extend(values())
            self.trace.rows.append(row)
        if stop is not None:
            raise SafetyStop(
                f"safety stop at t={self.time:.3f} s: |F| = {stop[0]:.1f} N, |M| = {stop[1]:.2f} N·m "
                f"(limits {self.limits.max_force_n:g} N, {self.limits.max_moment_nm:g} N·m)"
            )

    # ------------------------------------------------------------------ integrity

    def check_warnings(self) -> None:
        """InvalidSimulation naming every MuJoCo warning raised so far: each means MuJoCo reset, zeroed or dropped
        part of the state, so no result after it can be counted."""
        if self._warning_counts.tobytes() == self._no_warnings:
            return
        raised = [name for name in WARNINGS if self.data.warning[getattr(mujoco.mjtWarning, name)].number]
        if raised:
            self.finite = self.finite and not _NON_FINITE_WARNINGS.intersection(raised)
            said = "; ".join(f"{WARNINGS[n]} ({n}, {self.data.warning[getattr(mujoco.mjtWarning, n)].number}×)"
                             for n in raised)  # fmt: skip
            text = f" (MuJoCo: {_MUJOCO_SAID[0]})" if _MUJOCO_SAID else ""
            raise self._fail(InvalidSimulation(f"MuJoCo warned by t={self.time:.3f} s: {said}{text}"))

    def check_model(self) -> None:
        """StateTampered naming the model's arrays that changed since the strategy got the rig."""
        if not self._model_print:
            return
        changed = sorted(self._model_prints.changed(self._model_print))
        if changed:
            shown = ", ".join(changed[:6]) + (f" and {len(changed) - 6} more" if len(changed) > 6 else "")
            raise self._fail(
                StateTampered(
                    f"the model was changed during the trial ({shown}; noticed at t={self.time:.3f} s): a strategy may "
                    "not change the scene, the robot or the physics"
                )
            )

    def check_untouched(self) -> None:
        """At the trial's end: the state is the one the last physics step left, the model the one the trial began
        with, and MuJoCo raised no warning; StateTampered or InvalidSimulation otherwise."""
        if self._after_step is not None and (
            self.data.time != self._after_time or self._watched_state() != self._after_step
        ):
            raise self._fail(
                StateTampered(self._tampering("the simulation's state was changed after the last physics step"))
            )
        if self.failure is not None:  # a stop the strategy caught and went on from still ends the trial
            raise self.failure
        self.check_model()
        self.check_warnings()

    def _fail(self, failure: InvalidSimulation | StateTampered) -> InvalidSimulation | StateTampered:
        """Remember the first failure (it stands even if a strategy catches it) and return it to raise."""
        if self.failure is None:
            self.failure = failure
        return failure

    def _watched_state(self) -> bytes:
        return b"".join([view.tobytes() for _, view in self._watched])

    def _tampering(self, what: str) -> str:
        """`what`, with the parts of the state that differ from what the last step left."""
        assert self._after_step is not None
        changed = ["time"] if self.data.time != self._after_time else []
        offset = 0
        for name, view in self._watched:
            if self._after_step[offset : offset + view.nbytes] != view.tobytes():
                changed.append(name)
            offset += view.nbytes
        last = self._after_time - self._t0
        return (
            f"{what} ({', '.join(changed)} differ from what the step at t={last:.3f} s left): a strategy drives the "
            "robot only through its primitives; a teleport, a velocity reset or a step of its own is not a result"
        )

    # ------------------------------------------------------------------ ground truth

    def tip_z(self) -> float:
        """Height of the peg tip (the centre of its end face) in the world."""
        return self.goal.tip_z()

    def true_offset(self) -> tuple[float, float]:
        """The peg tip's true offset from the hole axis (m): for the success test and rows, not strategies."""
        return self.goal.true_offset()

    def is_inserted(self) -> bool:
        """Success, as the scene's goal defines it (a fixed hole: tip at depth, within the clearance)."""
        return self.goal.is_inserted()

    def ground_truth(self) -> dict[str, Any]:
        """The row's physics fields: simulated time, final offset and depth, penetration, finiteness, peak load,
        and any the scene's goal adds."""
        x, y = self.true_offset()
        return {
            "time_s": self.time,
            "final_offset_mm": (x**2 + y**2) ** 0.5 / 1e-3,
            "final_depth_mm": self.goal.depth() / 1e-3,
            "max_penetration_mm": self.max_penetration_m / 1e-3,
            "finite": self.finite,
            "max_force_n": self.max_force_n,
            "max_moment_nm": self.max_moment_nm,
            **self.goal.extra_fields(),
            **self.corner_errors(),
        }
