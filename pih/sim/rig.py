"""The rig: motion and sensing primitives that strategies use, advancing simulated time.

Every primitive steps the physics, samples the wrist sensor at its own period, and watches the trial:
the time budget and the safety stop raise `TrialStop` (a failed trial with its reason); a non-finite
state or a penetration beyond a fraction of the radial clearance raises `InvalidSimulation`.
The rig knows where the robot commands the peg (as a robot does); the true offset from the hole is only
used for ground truth (`is_inserted`, the row's final offset), never handed to a strategy as a reading.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from pih.sim import carriage
from pih.sim.scenes import BuiltScene
from pih.sim.sensor import WristSensor, contact_point
from pih.spec import LimitsSpec, RigSpec, SensorSpec

MM = 1e-3
_FREE_FALL_MARGIN_M = 2e-3  # travel past the surface that means the peg went straight into the hole
_HOLD_STIFFNESS_N_PER_M = 1.0e5  # a position-held robot axis, as stiff as the in-plane servo
_TAUGHT_TOLERANCE_M = 1e-6  # the start puts the hanging peg's tip this close to the sampled offset
_MAX_SETTLE_PERIODS = 20


def tilt_angles(azimuth_deg: float, inclination_deg: float) -> tuple[float, float]:
    """Wrist hinge angles (about x, about y) that lean the tool's top toward `azimuth_deg` (small angles)."""
    a, i = math.radians(azimuth_deg), math.radians(inclination_deg)
    return -i * math.sin(a), i * math.cos(a)


def _uncompensated_weight_z(model: mujoco.MjModel) -> float:
    """Axial force (N, up) the press motor adds so the robot holds height: the weight of what the carriage
    carries without gravity compensation (a tool beyond a flexible joint); zero for a rigid, compensated tool."""
    root = model.body(carriage.CARRIAGE).id
    weight = 0.0
    for body in range(model.nbody):
        ancestor = body
        while ancestor not in (0, root):
            ancestor = model.body_parentid[ancestor]
        if ancestor == root:
            weight += model.body_mass[body] * (1.0 - model.body_gravcomp[body]) * -model.opt.gravity[2]
    return weight


class TrialStop(Exception):
    """The trial ends as a failure with this reason (budget, safety stop)."""


class BudgetExceeded(TrialStop):
    pass


class SafetyStop(TrialStop):
    pass


class InvalidSimulation(Exception):
    """The physics stopped being trustworthy: the trial's row gets status `invalid`."""


@dataclass
class Trace:
    """Time series at the sensor rate: time, commanded and true tip position, tared wrench, commanded palm speed."""

    rows: list[list[float]] = field(default_factory=list)
    columns: tuple[str, ...] = (
        "t_s", "cmd_x_m", "cmd_y_m", "x_m", "y_m", "z_m", "fx_n", "fy_n", "fz_n", "mx_nm", "my_nm", "mz_nm",
        "spin_rad_s",
    )  # fmt: skip


class Rig:
    """Primitives over one scene's MjModel/MjData for one trial; see the module docstring for the stops."""

    def __init__(
        self,
        scene: BuiltScene,
        *,
        rig: RigSpec,
        sensor: SensorSpec,
        limits: LimitsSpec,
        rng: np.random.Generator,
        trace: bool = False,
    ) -> None:
        self.model = scene.model
        self.data = mujoco.MjData(self.model)
        self.facts = scene.facts
        self.spec = rig
        self.limits = limits
        self.sensor = WristSensor(sensor, timestep_s=self.model.opt.timestep, rng=rng)
        self.dt = self.model.opt.timestep
        self.trace = Trace() if trace else None

        m = self.model
        self._qx, self._qy, self._qz = (m.joint(n).qposadr[0] for n in carriage.SLIDES)
        self._servo = (m.actuator(carriage.SERVO["x"]).id, m.actuator(carriage.SERVO["y"]).id)
        self._feed = (m.actuator(carriage.FEED["x"]).id, m.actuator(carriage.FEED["y"]).id)
        self._press = m.actuator(carriage.PRESS).id
        self._tip = m.site("tip").id
        names = {m.actuator(i).name for i in range(m.nu)}
        has_tilt = carriage.TILT_SERVO["x"] in names
        self._tilt = tuple(m.actuator(carriage.TILT_SERVO[a]).id for a in "xy") if has_tilt else None
        self._tilt_q = tuple(m.joint(carriage.TILT[a]).qposadr[0] for a in "xy") if has_tilt else None
        self._spin = m.actuator(carriage.SPIN_DRIVE).id if carriage.SPIN_DRIVE in names else None
        self._hold_z = _uncompensated_weight_z(m)
        force_adr, torque_adr = m.sensor(carriage.FT_FORCE).adr[0], m.sensor(carriage.FT_TORQUE).adr[0]
        self._ft_index = np.r_[force_adr : force_adr + 3, torque_adr : torque_adr + 3]
        self._diverged = self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC]
        self._pen_limit = rig.max_penetration_fraction * self.facts.radial_clearance_m

        self.reading = np.zeros(6)
        self.max_penetration_m = 0.0
        self.max_force_n = 0.0
        self.max_moment_nm = 0.0
        self.finite = True
        self.contact_z: float | None = None
        self.record: dict[str, Any] = {}  # a strategy's running notes: they reach the row even if a stop ends it
        self._steps = 0
        self._t0 = 0.0
        self._deadline = math.inf
        self._armed = False  # safety stop and budget apply once the strategy has the rig
        self._z_hold: float | None = None  # carriage height held by position control, or None (force control)
        self._z_hold_effort = 0.0  # the press effort when the hold began: the servo's feed-forward

    # ------------------------------------------------------------------ setup

    def start(self, *, x_m: float, y_m: float, tilt_azimuth_deg: float = 0.0, tilt_deg: float = 0.0) -> None:
        """Place the peg tip at (x, y), approach_gap above the surface, tilted if asked; tare; start the clock.

        A tilt leans the peg's top toward `tilt_azimuth_deg` by `tilt_deg`, about the tip (a cone with its apex
        at the peg's base); it needs a scene with a wrist. A tool that hangs off a soft joint sags under its
        weight (sideways when horizontal or tilted); the mount is then moved so the settled tip is at (x, y),
        as a robot taught the hole with that tool in hand would be: the offset is the peg's, not the mount's.
        """
        d = self.data
        d.qpos[[self._qx, self._qy, self._qz]] = (
            x_m,
            y_m,
            self.facts.surface_z_m + self.spec.approach_gap_mm * MM,
        )
        self._set_xy(x_m, y_m)
        if tilt_deg:
            angles = tilt_angles(tilt_azimuth_deg, tilt_deg)
            d.ctrl[list(self._require_tilt())] = angles
            d.qpos[list(self._tilt_q)] = angles
        self._set_press(0.0)
        mujoco.mj_forward(self.model, d)
        samples = self._settle()
        sag = np.array([x_m, y_m]) - self.true_offset()
        if np.hypot(*sag) > _TAUGHT_TOLERANCE_M:  # a soft tool hangs off its mount: teach where the peg is
            for _ in range(_MAX_SETTLE_PERIODS):  # the joint's slowest mode takes about a second
                before = self.true_offset()
                samples = self._settle()
                if np.hypot(*(np.subtract(self.true_offset(), before))) < _TAUGHT_TOLERANCE_M:
                    break
            d.qpos[[self._qx, self._qy]] += np.array([x_m, y_m]) - self.true_offset()
            self._set_xy(*d.qpos[[self._qx, self._qy]])
            samples = self._settle()
        self.sensor.tare(np.mean(samples, axis=0))
        self.reading = self.sensor.filtered - self.sensor.offset
        self._t0 = d.time
        self._deadline = d.time + self.limits.time_budget_s
        self._armed = True

    def _settle(self) -> list[np.ndarray]:
        """Step one tare period with nothing commanded; the filtered sensor readings it saw."""
        samples = []
        for _ in range(self.sensor.tare_samples * self.sensor.every):
            self._step()
            if self._steps % self.sensor.every == 0:
                samples.append(self.sensor.filtered.copy())
        return samples

    # ------------------------------------------------------------------ state the robot knows

    @property
    def time(self) -> float:
        """Simulated seconds since the strategy started."""
        return self.data.time - self._t0

    def commanded_xy(self) -> np.ndarray:
        """Where the robot commands the peg tip in the plane (metres)."""
        return self.data.ctrl[list(self._servo)].copy()

    def tip_z(self) -> float:
        """Height of the peg tip (the centre of its end face) in the world."""
        return float(self.data.site_xpos[self._tip, 2])

    def axial_travel(self) -> float:
        """How far (m) the tip has moved along the insertion axis since contact was made."""
        reference = self.facts.surface_z_m if self.contact_z is None else self.contact_z
        return reference - self.tip_z()

    def wrench(self) -> np.ndarray:
        """The latest tared, filtered wrist reading (F in N, M in N·m about the sensor)."""
        return self.reading.copy()

    def contact_point(self) -> tuple[float, float]:
        """Contact centroid on the tip plane from the current reading (see sensor.contact_point)."""
        return contact_point(self.reading, lever_m=self.facts.sensor_height_m)

    # ------------------------------------------------------------------ primitives

    def touch_down(self, force_n: float) -> bool:
        """Approach at the touch force until contact, then ramp to `force_n`; False if the peg fell in."""
        touch = self.spec.touch_force_n
        self._set_press(touch)
        speed = touch / self.spec.axial_damping_n_s_per_m
        travel = self.spec.approach_gap_mm * MM + _FREE_FALL_MARGIN_M
        steps = math.ceil(3 * travel / speed / self.dt)
        fell_below = self.facts.surface_z_m - _FREE_FALL_MARGIN_M
        touched = self._run(steps, until=lambda: self.reading[2] >= 0.5 * touch or self.tip_z() < fell_below)
        if not touched or self.tip_z() < fell_below:
            return False
        self.contact_z = self.tip_z()
        self.ramp_press(force_n)
        return True

    def ramp_press(self, force_n: float) -> None:
        """Ramp the axial press linearly from its present value to `force_n` over the rig's ramp time."""
        start = self.press_force()
        steps = max(1, math.ceil(self.spec.press_ramp_s / self.dt))
        self._run(steps, force=np.linspace(start, force_n, steps + 1)[1:])

    def press(self, force_n: float, duration_s: float, until: Callable[[], bool] | None = None) -> bool:
        """Hold the plane position and press with `force_n` for `duration_s`; True if `until` fired."""
        self._set_press(force_n)
        return self._run(math.ceil(duration_s / self.dt), until=until)

    def measure(self, window_s: float) -> np.ndarray:
        """Mean of the wrist readings over the next `window_s` (the press and position held)."""
        readings = []
        for _ in range(max(1, round(window_s / self.sensor.period_s))):
            self._run(self.sensor.every)
            readings.append(self.reading)
        return np.mean(readings, axis=0)

    def follow(self, path_m: np.ndarray, velocity_m_s: np.ndarray, until: Callable[[], bool] | None = None) -> bool:
        """Servo the tip along `path_m` (N, 2), one point per physics step, with velocity feed-forward.

        Stops early, holding the reached point, when `until()` becomes true; returns whether it did.
        """
        return self._run(len(path_m), path=path_m, velocity=velocity_m_s, until=until)

    def move_to(self, xy_m: np.ndarray, speed_m_s: float, until: Callable[[], bool] | None = None) -> bool:
        """Straight line to `xy_m` at constant speed (then stop), under the present press."""
        start = self.commanded_xy()
        delta = np.asarray(xy_m, dtype=float) - start
        steps = max(1, math.ceil(float(np.hypot(*delta)) / speed_m_s / self.dt))
        s = np.arange(1, steps + 1)[:, None] / steps
        velocity = np.repeat((delta / (steps * self.dt))[None, :], steps, axis=0)
        velocity[-1] = 0.0
        return self.follow(start + s * delta, velocity, until=until)

    def comply(self) -> None:
        """Re-centre the plane servo on where the peg actually is, so a caught peg is not dragged on."""
        self._set_xy(self.data.qpos[self._qx], self.data.qpos[self._qy])

    def spin(self, speed_rad_s: float, duration_s: float, until: Callable[[], bool] | None = None) -> bool:
        """Turn the palm (and peg) about the peg axis at `speed_rad_s` (positive: counterclockwise seen from
        above) for `duration_s`, then stop; True if `until` fired first."""
        if self._spin is None:
            raise RuntimeError(f"this scene has no rotating palm (no '{carriage.SPIN}' joint)")
        steps = math.ceil(duration_s / self.dt)
        ramp = min(steps, max(1, math.ceil(self.spec.spin_ramp_s / self.dt)))
        try:
            for k in range(1, ramp + 1):  # a servo accelerates; a step in speed would kick the soft joint
                self.data.ctrl[self._spin] = speed_rad_s * k / ramp
                if self._run(1, until=until):
                    return True
            return self._run(steps - ramp, until=until)
        finally:
            self.data.ctrl[self._spin] = 0.0

    def commanded_tilt(self) -> np.ndarray:
        """The wrist's commanded tilt vector (rad): inclination times the unit vector of its azimuth."""
        tx, ty = self.data.ctrl[list(self._require_tilt())]
        return np.array([ty, -tx])

    def tilt_to(self, tilt_vector_rad: np.ndarray, duration_s: float) -> None:
        """Move the wrist linearly to a tilt vector (see commanded_tilt) over `duration_s`."""
        actuators = self._require_tilt()
        start = self.commanded_tilt()
        steps = max(1, math.ceil(duration_s / self.dt))
        ctrl = self.data.ctrl
        for k in range(1, steps + 1):
            vx, vy = start + (np.asarray(tilt_vector_rad) - start) * k / steps
            ctrl[actuators[0]], ctrl[actuators[1]] = -vy, vx
            self._run(1)

    def retract(self, distance_m: float, force_n: float, timeout_s: float) -> bool:
        """Pull the tool back along the insertion axis until the tip is `distance_m` above where it touched."""
        reference = self.facts.surface_z_m if self.contact_z is None else self.contact_z
        self._set_press(-force_n)
        done = self._run(math.ceil(timeout_s / self.dt), until=lambda: self.tip_z() >= reference + distance_m)
        self._set_press(0.0)
        self.contact_z = None
        return done

    def _require_tilt(self) -> tuple[int, int]:
        if self._tilt is None:
            raise RuntimeError("this scene has no wrist to tilt (no 'tilt_x'/'tilt_y' joints)")
        return self._tilt

    def insert(self, force_n: float, timeout_s: float) -> bool:
        """Press down with `force_n`, complying in the plane, until the tip is at the insertion depth."""
        self.comply()
        self._set_press(force_n)
        target = self.facts.surface_z_m - self.facts.insertion_depth_m
        return self._run(math.ceil(timeout_s / self.dt), until=lambda: self.tip_z() <= target)

    # ------------------------------------------------------------------ ground truth

    def true_offset(self) -> tuple[float, float]:
        """The peg tip's true offset from the hole axis (m): for the success test and rows, not strategies."""
        x, y, _ = self.data.site_xpos[self._tip]
        return float(x), float(y)

    def is_inserted(self) -> bool:
        """Success, defined once: tip below the insertion depth, within the clearance of the hole axis."""
        depth = self.facts.surface_z_m - self.tip_z()
        return depth >= self.facts.insertion_depth_m - 1e-9 and math.hypot(*self.true_offset()) <= (
            self.facts.success_radius_m
        )

    # ------------------------------------------------------------------ stepping

    def hold_height(self) -> None:
        """Hold the carriage at its present height (position control) until the next press command.

        A robot that pressed to a force and then stops keeps what the flexible joint stored: if the peg slips
        in, the joint extends and the axial reading falls toward its free value (paper 001, III-A, Fig. 10).
        """
        self._z_hold = float(self.data.qpos[self._qz])
        self._z_hold_effort = float(self.data.ctrl[self._press])

    def press_force(self) -> float:
        """The axial force (N, toward the surface) the rig is commanding beyond holding the tool's weight."""
        return self._hold_z - float(self.data.ctrl[self._press])

    def _set_press(self, force_n: float) -> None:
        self._z_hold = None
        self.data.ctrl[self._press] = self._hold_z - force_n

    def _set_xy(self, x_m: float, y_m: float) -> None:
        ctrl = self.data.ctrl
        ctrl[self._servo[0]], ctrl[self._servo[1]] = x_m, y_m
        ctrl[self._feed[0]] = ctrl[self._feed[1]] = 0.0

    def _run(
        self,
        steps: int,
        *,
        path: np.ndarray | None = None,
        velocity: np.ndarray | None = None,
        force: np.ndarray | None = None,
        until: Callable[[], bool] | None = None,
    ) -> bool:
        ctrl = self.data.ctrl
        sx, sy = self._servo
        fx, fy = self._feed
        press = self._press
        try:
            for k in range(steps):
                if path is not None:
                    ctrl[sx], ctrl[sy] = path[k]
                    ctrl[fx], ctrl[fy] = velocity[k]
                if force is not None:
                    ctrl[press] = self._hold_z - force[k]
                self._step()
                if until is not None and until():
                    return True
            return False
        finally:
            if path is not None:  # hold the reached point: no feed-forward left running
                ctrl[fx] = ctrl[fy] = 0.0

    def _step(self) -> None:
        d = self.data
        if self._z_hold is not None:
            d.ctrl[self._press] = self._z_hold_effort + _HOLD_STIFFNESS_N_PER_M * (self._z_hold - d.qpos[self._qz])
        mujoco.mj_step(self.model, d)
        self._steps += 1
        if d.ncon:
            contact = d.contact
            penetration = float((contact.includemargin - contact.dist).max())
            if penetration > self.max_penetration_m:
                self.max_penetration_m = penetration
                if penetration > self._pen_limit:
                    raise InvalidSimulation(
                        f"penetration {penetration * 1e6:.1f} µm exceeds {self.spec.max_penetration_fraction:g} "
                        f"of the radial clearance ({self._pen_limit * 1e6:.1f} µm) at t={self.time:.3f} s"
                    )
        if self._steps % self.sensor.every == 0:
            self._sample()
        if d.time > self._deadline:
            raise BudgetExceeded(f"time budget of {self.limits.time_budget_s:g} s used up")

    def _sample(self) -> None:
        d = self.data
        if self._diverged.number or not np.isfinite(d.qpos).all():
            self.finite = False
            raise InvalidSimulation(f"non-finite or diverging state at t={self.time:.3f} s")
        load = d.sensordata[self._ft_index]
        np.negative(load, out=load)  # MuJoCo reports the wrist's pull on the peg; the reading is the reverse
        self.reading = self.sensor.update(load)
        if not self._armed:
            return
        fx, fy, fz, mx, my, mz = self.reading.tolist()
        force = math.sqrt(fx * fx + fy * fy + fz * fz)
        moment = math.sqrt(mx * mx + my * my + mz * mz)
        if force > self.max_force_n:
            self.max_force_n = force
        if moment > self.max_moment_nm:
            self.max_moment_nm = moment
        if self.trace is not None:
            self.trace.rows.append(
                [
                    self.time,
                    *d.ctrl[list(self._servo)],
                    *d.site_xpos[self._tip],
                    *self.reading,
                    0.0 if self._spin is None else d.ctrl[self._spin],
                ]
            )
        if force >= self.limits.max_force_n or moment >= self.limits.max_moment_nm:
            raise SafetyStop(
                f"safety stop at t={self.time:.3f} s: |F| = {force:.1f} N, |M| = {moment:.2f} N·m "
                f"(limits {self.limits.max_force_n:g} N, {self.limits.max_moment_nm:g} N·m)"
            )
