"""The robot every planar scene shares: a carriage on x/y/z slides that carries the peg.

In the plane the carriage is a stiff position servo with velocity feed-forward (a position actuator
plus a velocity actuator per axis). Along the insertion axis it is force-controlled: a motor gives the
press force and a damper sets the free approach speed (force / damping), so contact starts gently and
a peg over the hole falls in at a bounded speed. Gravity is compensated, as a robot holding a tool does;
the wrist sensor still feels the peg's weight, which is tared away at the start.

A scene may give the carriage a tilting wrist (feature `tilt`), a rotating palm (feature `spin`, speed
driven) and a position-servoed axis about the peg's axis, as a robot's sixth joint (feature `turn`).
`Carriage` is the typed interface strategies drive: it knows where the robot commands the peg (as a robot
does); the true offset from the hole is ground truth, kept for rows, never a reading to steer by.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, ClassVar

import mujoco
import numpy as np
from pydantic import NonNegativeFloat, PositiveFloat

from pih.config.base import added_key
from pih.sim.calibration_board import BoardPicture, BoardSpec, board_image
from pih.sim.contact_slip import SlipMeter
from pih.sim.contact_state import peg_contact_state
from pih.sim.rig import Rig
from pih.sim.robots import Robot, RobotParams
from pih.sim.sensors import Sensor
from pih.sim.sensors.camera import Camera, Frame
from pih.sim.sensors.wrench import WrenchSensor, contact_point

MM = 1e-3
CARRIAGE = "carriage"
SLIDES = ("x", "y", "z")
SERVO = {"x": "servo_x", "y": "servo_y"}
FEED = {"x": "feed_x", "y": "feed_y"}
AXIAL_DAMPER = "damp_z"
PRESS = "press_z"
TILT = {"x": "tilt_x", "y": "tilt_y"}
TILT_SERVO = {"x": "servo_tilt_x", "y": "servo_tilt_y"}
SPIN = "spin"
SPIN_DRIVE = "drive_spin"
CARRIAGE_MASS_KG = 0.5
WRIST = "wrist"
TILT_STIFFNESS_NM_PER_RAD = 2000.0  # a robot wrist holding its pose: stiff next to any flexible joint it carries
SPIN_DAMPING_NMS_PER_RAD = 0.2  # the palm's speed loop: with the rotor's inertia, a 1 ms time constant
SPIN_ARMATURE_KG_M2 = 2e-4  # a geared servo's rotor inertia seen at the palm (gear² × rotor): it, not the
# 6e-6 kg·m² peg, sets how the palm answers a torque; without it the speed loop chattered the contact
SPIN_TORQUE_LIMIT_NM = 0.3  # a small gripper servo stalls here: a jammed peg is not wrenched at kN
TURN = "turn"
TURN_SERVO = "servo_turn"
TURN_ARMATURE_KG_M2 = 0.05  # an industrial arm's sixth joint: rotor inertia times gear ratio squared
# (~2e-5 kg·m² × 50²); it, not the 1e-3 kg·m² shaft, sets how the joint answers a torque
TURN_STIFFNESS_NM_PER_RAD = 2000.0  # a 200 rad/s (32 Hz) position loop on that inertia; the 0.1 N·m of a
# pressed key sliding on the gear face then lags it by 5e-5 rad, 2 µm at the key's corner
_FREE_FALL_MARGIN_M = 2e-3  # travel past the surface that means the peg went straight into the hole
_HOLD_STIFFNESS_N_PER_M = 1.0e5  # a position-held robot axis, as stiff as the in-plane servo
_TAUGHT_TOLERANCE_M = 1e-6  # the start puts the hanging peg's tip this close to the sampled offset
_MAX_SETTLE_PERIODS = 20


MOVE_SPEED_MM_S = 2.0
MOTION_TIME_KEYS = ("acceleration_m_s2", "angular_acceleration_rad_s2", "command_latency_s", "command_cycle_s",
                    "settle_after_motion_s")  # fmt: skip
SETTLE_S = 0.1
MEASURE_WINDOW_S = 0.05


class CarriageParams(RobotParams):
    """The robot holding the peg: a stiff in-plane position servo and an axial force (admittance) axis.

    Its motion is one robot's for every strategy on it: `move_speed_mm_s` for moves in the plane, and the
    settle-and-measure dwell (`settle_s`, then a `measure_window_s` mean) wherever a strategy stops to read the
    wrist (`settle_and_measure`).

    How long a real robot takes to move is a model of its own, off (zero) by default, the ideal robot: each
    motion command (`move_to`, `follow`, `turn_to`, `tilt_to`, `touch_down`, `retract`, `insert`) waits
    `command_latency_s` (the controller's dead time from a command to motion), then for the next boundary of the
    controller's `command_cycle_s`, moves, and waits `settle_after_motion_s` (an in-position check) before it
    returns; moves in the plane and turns of the sixth joint follow a trapezoidal speed profile under
    `acceleration_m_s2` and `angular_acceleration_rad_s2` (zero: the speed changes at once). The robot holds
    its pose and press through every wait. None of it changes what a trained model saw, so all are test-time keys.
    """

    servo_stiffness_n_per_m: PositiveFloat = 1.0e5
    servo_damping_ratio: PositiveFloat = 1.0
    axial_damping_n_s_per_m: PositiveFloat = 1000.0
    approach_gap_mm: PositiveFloat = 0.5
    touch_force_n: PositiveFloat = 2.0
    press_ramp_s: PositiveFloat = 0.1
    spin_ramp_s: PositiveFloat = 0.2
    wrench_sensor: str = "wrist"
    move_speed_mm_s: PositiveFloat = added_key(MOVE_SPEED_MM_S)
    settle_s: PositiveFloat = added_key(SETTLE_S)
    measure_window_s: PositiveFloat = added_key(MEASURE_WINDOW_S)
    acceleration_m_s2: NonNegativeFloat = added_key(0.0)
    angular_acceleration_rad_s2: NonNegativeFloat = added_key(0.0)
    command_latency_s: NonNegativeFloat = added_key(0.0)
    command_cycle_s: NonNegativeFloat = added_key(0.0)
    settle_after_motion_s: NonNegativeFloat = added_key(0.0)

    # Keys a model trained on this robot's scenario may be tested under other values of (`pih.sim.conditions`):
    # no training sample moves in the plane (each presses at one offset), so the move speed and the motion-time
    # model (which only waits, holding still, or shapes a move's speed) are the test's alone.
    test_time_keys: ClassVar[frozenset[str]] = frozenset({"move_speed_mm_s", *MOTION_TIME_KEYS})


# --------------------------------------------------------------------------- building the model


def add_carriage(spec: mujoco.MjSpec) -> mujoco.MjsBody:
    """The carriage on three slides; its origin is the peg tip's mount, so the slides' qpos is the tip position."""
    body = spec.worldbody.add_body(name=CARRIAGE, pos=[0.0, 0.0, 0.0])
    body.gravcomp = 1.0
    body.add_geom(
        type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.005, 0, 0], contype=0, conaffinity=0, mass=CARRIAGE_MASS_KG
    )
    for name, axis in zip(SLIDES, ((1, 0, 0), (0, 1, 0), (0, 0, 1)), strict=True):
        body.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=list(axis))
    return body


def add_wrist(spec: mujoco.MjSpec, carriage: mujoco.MjsBody) -> mujoco.MjsBody:
    """A wrist that tilts the tool about the carriage origin (the peg tip's mount): two position-held hinges."""
    body = carriage.add_body(name=WRIST)
    body.gravcomp = 1.0
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.005, 0, 0], contype=0, conaffinity=0, mass=0.1)
    for axis, vector in (("x", (1, 0, 0)), ("y", (0, 1, 0))):
        body.add_joint(name=TILT[axis], type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(vector))
    return body


def compile_with_drives(spec: mujoco.MjSpec, params: CarriageParams) -> mujoco.MjModel:
    """Add the actuators, with the servo damping set from the moving mass for the asked damping ratio."""
    mass = float(spec.compile().body(CARRIAGE).subtreemass[0])
    stiffness = params.servo_stiffness_n_per_m
    damping = 2.0 * params.servo_damping_ratio * math.sqrt(stiffness * mass)
    for axis in ("x", "y"):
        spec.add_actuator(name=SERVO[axis], target=axis, trntype=mujoco.mjtTrn.mjTRN_JOINT).set_to_position(
            kp=stiffness
        )
        spec.add_actuator(name=FEED[axis], target=axis, trntype=mujoco.mjtTrn.mjTRN_JOINT).set_to_velocity(kv=damping)
    spec.add_actuator(name=AXIAL_DAMPER, target="z", trntype=mujoco.mjtTrn.mjTRN_JOINT).set_to_velocity(
        kv=params.axial_damping_n_s_per_m
    )
    spec.add_actuator(name=PRESS, target="z", trntype=mujoco.mjtTrn.mjTRN_JOINT).set_to_motor()
    joints = {j.name for j in spec.joints}
    if TILT["x"] in joints:
        for axis in ("x", "y"):
            actuator = spec.add_actuator(name=TILT_SERVO[axis], target=TILT[axis], trntype=mujoco.mjtTrn.mjTRN_JOINT)
            actuator.set_to_position(kp=TILT_STIFFNESS_NM_PER_RAD, dampratio=1.0)
    if TURN in joints:
        servo = spec.add_actuator(name=TURN_SERVO, target=TURN, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        servo.set_to_position(kp=TURN_STIFFNESS_NM_PER_RAD, dampratio=1.0)
    if SPIN in joints:
        drive = spec.add_actuator(name=SPIN_DRIVE, target=SPIN, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        drive.set_to_velocity(kv=SPIN_DAMPING_NMS_PER_RAD)
        drive.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        drive.forcerange = [-SPIN_TORQUE_LIMIT_NM, SPIN_TORQUE_LIMIT_NM]
    return spec.compile()


def add_turn_joint(peg: mujoco.MjsBody) -> None:
    """The sixth joint: a hinge about the peg's axis (through the tip), its rotor inertia as armature."""
    joint = peg.add_joint(name=TURN, type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])
    joint.armature = TURN_ARMATURE_KG_M2


def tilt_angles(azimuth_deg: float, inclination_deg: float) -> tuple[float, float]:
    """Wrist hinge angles (about x, about y) that lean the tool's top toward `azimuth_deg` (small angles)."""
    a, i = math.radians(azimuth_deg), math.radians(inclination_deg)
    return -i * math.sin(a), i * math.cos(a)


def trapezoid(distance: float, speed: float, acceleration: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """A rest-to-rest move of `distance` at most `speed` under `acceleration`, sampled every `dt` from dt to its
    end: the fraction of the distance covered and its rate (1/s) at each sample (the last is 1 and 0).

    Trapezoidal: accelerate for speed/acceleration, cruise, decelerate alike; a move too short to reach `speed`
    is a triangle peaking at √(distance · acceleration)."""
    if distance <= 0.0:
        return np.ones(1), np.zeros(1)
    peak = min(speed, math.sqrt(distance * acceleration))
    ramp = peak / acceleration
    total = 2 * ramp + (distance - peak * ramp) / peak
    t = np.arange(1, max(1, math.ceil(total / dt)) + 1) * dt
    t[-1] = total
    rising, falling = t < ramp, t > total - ramp
    covered = np.where(rising, 0.5 * acceleration * t**2, 0.5 * peak * ramp + peak * (t - ramp))
    left = total - t
    covered = np.where(falling, distance - 0.5 * acceleration * left**2, covered)
    rate = np.where(rising, acceleration * t, np.where(falling, acceleration * left, peak))
    return covered / distance, rate / distance


def _uncompensated_weight_z(model: mujoco.MjModel) -> float:
    """Axial force (N, up) the press motor adds so the robot holds height: the weight of what the carriage
    carries without gravity compensation (a tool beyond a flexible joint); zero for a rigid, compensated tool."""
    root = model.body(CARRIAGE).id
    weight = 0.0
    for body in range(model.nbody):
        ancestor = body
        while ancestor not in (0, root):
            ancestor = model.body_parentid[ancestor]
        if ancestor == root:
            weight += model.body_mass[body] * (1.0 - model.body_gravcomp[body]) * -model.opt.gravity[2]
    return weight


# --------------------------------------------------------------------------- the primitives strategies drive


class Carriage(Robot):
    """The planar carriage's primitives, each advancing simulated time through the rig.

    Core: `touch_down`, `ramp_press`, `press`, `measure`, `settle_and_measure`, `follow`, `move_to`, `comply`,
    `insert`, `retract`, `hold_height`, `press_force`, `wrench`, `contact_point`, `commanded_xy`, `tip_z`,
    `mount_height`, `axial_travel`, `time`, `dt`, `facts`, `notes`; ground truth, for records only:
    `true_offset`, `true_contact_state`. Feature `tilt` (a tilting wrist): `tilt_to`,
    `commanded_tilt`. Feature `spin` (a rotating palm): `spin`. Feature `turn` (a sixth joint): `turn_angle`,
    `commanded_turn`, `turn_to`. Feature `cameras` (camera sensors on the scene): `capture`. A strategy declares
    the features it uses (`Strategy.needs`).
    """

    name = "carriage"
    Params = CarriageParams
    optional_features = {
        "tilt": "a tilting wrist",
        "spin": "a rotating palm",
        "turn": "a sixth joint about the peg's axis",
        "cameras": "camera sensors",
    }
    params: CarriageParams

    def __init__(
        self, rig: Rig, params: CarriageParams, sensors: dict[str, Sensor], rng: np.random.Generator | None = None
    ) -> None:
        super().__init__(rig, params, sensors, rng)
        self._sensor = WrenchSensor.named(sensors, params.wrench_sensor, reader="the carriage")
        self._model, self._data = rig.model, rig.data
        self.facts = rig.facts
        self.dt = rig.dt
        m = self._model
        self._qx, self._qy, self._qz = (m.joint(n).qposadr[0] for n in SLIDES)
        self._servo = (m.actuator(SERVO["x"]).id, m.actuator(SERVO["y"]).id)
        self._feed = (m.actuator(FEED["x"]).id, m.actuator(FEED["y"]).id)
        self._press = m.actuator(PRESS).id
        names = {m.actuator(i).name for i in range(m.nu)}
        has_tilt = TILT_SERVO["x"] in names
        self._tilt = tuple(m.actuator(TILT_SERVO[a]).id for a in "xy") if has_tilt else None
        self._tilt_q = tuple(m.joint(TILT[a]).qposadr[0] for a in "xy") if has_tilt else None
        self._spin = m.actuator(SPIN_DRIVE).id if SPIN_DRIVE in names else None
        self._turn = m.actuator(TURN_SERVO).id if TURN_SERVO in names else None
        self._turn_q = m.joint(TURN).qposadr[0] if self._turn is not None else None
        self._cameras = {n: s for n, s in sensors.items() if isinstance(s, Camera)}
        self._tip = m.site("tip").id
        self._hold_z = _uncompensated_weight_z(m)
        self._contact_z: float | None = None
        # the turned peg's contact, pivoting or sliding: ground truth for the rows (sim.contact_slip)
        self._slip = SlipMeter(m, rig.data, self.facts, sample_period_s=1e-3) if self._spin is not None else None
        self._slip_every = max(1, round(1e-3 / self.dt))
        self._z_hold: float | None = None  # carriage height held by position control, or None (force control)
        self._z_hold_effort = 0.0  # the press effort when the hold began: the servo's feed-forward
        columns = ("cmd_x_m", "cmd_y_m", "x_m", "y_m", "z_m", "spin_rad_s")
        rig.add_trace(columns + (("turn_rad",) if self._turn is not None else ()), self._trace_values)

    @classmethod
    def required_sensors(cls, params: CarriageParams) -> dict[str, str]:
        return {params.wrench_sensor: WrenchSensor.name}

    # ------------------------------------------------------------------ set-up

    def place(self, initial_error: dict[str, float | str]) -> None:
        """Place the peg tip at the sampled offset, approach_gap above the surface, tilted if asked; tare."""
        self.start(
            x_m=float(initial_error["x_mm"]) * MM,
            y_m=float(initial_error["y_mm"]) * MM,
            tilt_azimuth_deg=float(initial_error.get("tilt_azimuth_deg", 0.0)),
            tilt_deg=float(initial_error.get("tilt_deg", 0.0)),
            turn_deg=float(initial_error.get("deflection_deg", 0.0)),
        )

    def start(self, *, x_m: float, y_m: float, tilt_azimuth_deg: float = 0.0, tilt_deg: float = 0.0,
              turn_deg: float = 0.0) -> None:  # fmt: skip
        """Place the peg tip at (x, y), approach_gap above the surface, tilted if asked; tare; start the clock.

        A tilt leans the peg's top toward `tilt_azimuth_deg` by `tilt_deg`, about the tip (a cone with its apex
        at the peg's base); it needs a scene with a wrist. `turn_deg` turns the sixth joint (counterclockwise
        seen from above); it needs a scene with one. A tool that hangs off a soft joint sags under its
        weight (sideways when horizontal or tilted); the mount is then moved so the settled tip is at (x, y),
        as a robot taught the hole with that tool in hand would be: the offset is the peg's, not the mount's.
        """
        rig, d = self._rig, self._data
        d.qpos[[self._qx, self._qy, self._qz]] = (
            x_m,
            y_m,
            self.facts.surface_z_m + self.params.approach_gap_mm * MM,
        )
        self._set_xy(x_m, y_m)
        if tilt_deg:
            angles = tilt_angles(tilt_azimuth_deg, tilt_deg)
            d.ctrl[list(self._require_tilt())] = angles
            d.qpos[list(self._tilt_q)] = angles
        if turn_deg:
            d.ctrl[self._require_turn()] = d.qpos[self._turn_q] = math.radians(turn_deg)
        self._set_press(0.0)
        mujoco.mj_forward(self._model, d)
        rig.settle()
        sag = np.array([x_m, y_m]) - self.true_offset()
        if np.hypot(*sag) > _TAUGHT_TOLERANCE_M:  # a soft tool hangs off its mount: teach where the peg is
            for _ in range(_MAX_SETTLE_PERIODS):  # the joint's slowest mode takes about a second
                before = self.true_offset()
                rig.settle()
                if np.hypot(*(np.subtract(self.true_offset(), before))) < _TAUGHT_TOLERANCE_M:
                    break
            d.qpos[[self._qx, self._qy]] += np.array([x_m, y_m]) - self.true_offset()
            self._set_xy(*d.qpos[[self._qx, self._qy]])
            rig.settle()
        rig.tare()
        rig.arm()

    # ------------------------------------------------------------------ state the robot knows

    @property
    def time(self) -> float:
        """Simulated seconds since the strategy started."""
        return self._rig.time

    def commanded_xy(self) -> np.ndarray:
        """Where the robot commands the peg tip in the plane (metres)."""
        return self._data.ctrl[list(self._servo)].copy()

    def tip_z(self) -> float:
        """Height of the peg tip (the centre of its end face) in the world."""
        return self._rig.tip_z()

    def axial_travel(self) -> float:
        """How far (m) the tip has moved along the insertion axis since contact was made."""
        reference = self.facts.surface_z_m if self._contact_z is None else self._contact_z
        return reference - self.tip_z()

    def wrench(self) -> np.ndarray:
        """The latest tared, filtered wrist reading (F in N, M in N·m about the sensor)."""
        return self._sensor.reading.copy()

    def contact_point(self) -> tuple[float, float]:
        """Contact centroid on the tip plane from the current reading (see sensors.wrench.contact_point)."""
        return contact_point(self._sensor.reading, lever_m=self.facts.sensor_height_m)

    def true_offset(self) -> tuple[float, float]:
        """Ground truth: the tip's true offset from the hole axis (m). For a strategy's records beside its own
        estimate (as the position vector's true domain), never to steer by."""
        return self._rig.true_offset()

    def true_contact_state(self) -> dict[str, Any]:
        """Ground truth: where the peg's lowest rim point is, the contact type and whether the pivot circle
        passes within the clearance (sim.contact_state). For a strategy's records, never to steer by."""
        return peg_contact_state(self._model, self._data, self.facts)

    def true_turn_contact(self) -> dict[str, dict[str, Any]]:
        """Ground truth: how the peg's contacts on the plate behaved while the palm turned it since the last
        touch-down, per direction: pivoting about the contact or sliding on it, and paper 001's eq. 6 at the
        contact (sim.contact_slip). For a strategy's records, never to steer by. Feature `spin`."""
        if self._slip is None:
            raise RuntimeError(f"this scene has no rotating palm (no '{SPIN}' joint)")
        return self._slip.summary()

    def mount_height(self) -> float:
        """The carriage's height (m): the robot's own encoder, which it knows, unlike the tip's height behind a
        flexible joint (paper 001, III-C: insertion "determined by the z-coordinate of the gripper")."""
        return float(self._data.qpos[self._qz])

    # ------------------------------------------------------------------ primitives

    def touch_down(self, force_n: float) -> bool:
        """Approach at the touch force until contact, then ramp to `force_n`; False if the peg fell in."""
        self._await_command()
        if self._slip is not None:
            self._slip.reset()
        touch = self.params.touch_force_n
        self._set_press(touch)
        speed = touch / self.params.axial_damping_n_s_per_m
        travel = self.params.approach_gap_mm * MM + _FREE_FALL_MARGIN_M
        steps = math.ceil(3 * travel / speed / self.dt)
        fell_below = self.facts.surface_z_m - _FREE_FALL_MARGIN_M
        sensor = self._sensor
        touched = self._run(steps, until=lambda: sensor.reading[2] >= 0.5 * touch or self.tip_z() < fell_below)
        if not touched or self.tip_z() < fell_below:
            return False
        self._contact_z = self.tip_z()
        self.ramp_press(force_n)
        self._settle_after_motion()
        return True

    def ramp_press(self, force_n: float) -> None:
        """Ramp the axial press linearly from its present value to `force_n` over the robot's ramp time."""
        start = self.press_force()
        steps = max(1, math.ceil(self.params.press_ramp_s / self.dt))
        self._run(steps, force=np.linspace(start, force_n, steps + 1)[1:])

    def press(self, force_n: float, duration_s: float, until: Callable[[], bool] | None = None) -> bool:
        """Hold the plane position and press with `force_n` for `duration_s`; True if `until` fired."""
        self._set_press(force_n)
        return self._run(math.ceil(duration_s / self.dt), until=until)

    def measure(self, window_s: float) -> np.ndarray:
        """Mean of the wrist readings over the next `window_s` (the press and position held)."""
        readings = []
        for _ in range(max(1, round(window_s / self._sensor.period_s))):
            self._run(self._sensor.every)
            readings.append(self._sensor.reading)
        return np.mean(readings, axis=0)

    def settle_and_measure(self, force_n: float, until: Callable[[], bool] | None = None) -> np.ndarray | None:
        """The robot's dwell to read the wrist: press with `force_n` for `settle_s` holding the plane position,
        then the mean reading over `measure_window_s`; None if `until` fired (checked every step of the settle
        and once after the window)."""
        if self.press(force_n, self.params.settle_s, until=until):
            return None
        wrench = self.measure(self.params.measure_window_s)
        return None if until is not None and until() else wrench

    def follow(self, path_m: np.ndarray, velocity_m_s: np.ndarray, until: Callable[[], bool] | None = None) -> bool:
        """Servo the tip along `path_m` (N, 2), one point per physics step, with velocity feed-forward.

        Stops early, holding the reached point, when `until()` becomes true; returns whether it did. One command:
        the motion-time model's waits come before and after the whole path.
        """
        self._await_command()
        fired = self._run(len(path_m), path=path_m, velocity=velocity_m_s, until=until)
        self._settle_after_motion()
        return fired

    def move_to(self, xy_m: np.ndarray, speed_m_s: float, until: Callable[[], bool] | None = None) -> bool:
        """Straight line to `xy_m` at `speed_m_s` (then stop), under the present press: at that speed throughout,
        or, with an acceleration limit, on a trapezoidal profile (a triangle where the move is too short)."""
        start = self.commanded_xy()
        delta = np.asarray(xy_m, dtype=float) - start
        length = float(np.hypot(*delta))
        acceleration = self.params.acceleration_m_s2
        if acceleration:
            fraction, rate = trapezoid(length, speed_m_s, acceleration, self.dt)
            return self.follow(start + fraction[:, None] * delta, rate[:, None] * delta, until=until)
        steps = max(1, math.ceil(length / speed_m_s / self.dt))
        s = np.arange(1, steps + 1)[:, None] / steps
        velocity = np.repeat((delta / (steps * self.dt))[None, :], steps, axis=0)
        velocity[-1] = 0.0
        return self.follow(start + s * delta, velocity, until=until)

    def comply(self) -> None:
        """Re-centre the plane servo on where the peg actually is, so a caught peg is not dragged on."""
        self._set_xy(self._data.qpos[self._qx], self._data.qpos[self._qy])

    def spin(self, speed_rad_s: float, duration_s: float, until: Callable[[], bool] | None = None) -> bool:
        """Turn the palm (and peg) about the peg axis at `speed_rad_s` (positive: counterclockwise seen from
        above) for `duration_s`, then stop; True if `until` fired first. Feature `spin`."""
        if self._spin is None:
            raise RuntimeError(f"this scene has no rotating palm (no '{SPIN}' joint)")
        steps = math.ceil(duration_s / self.dt)
        ramp = min(steps, max(1, math.ceil(self.params.spin_ramp_s / self.dt)))
        watched = self._watch_slip("ccw" if speed_rad_s > 0 else "cw", until)
        try:
            for k in range(1, ramp + 1):  # a servo accelerates; a step in speed would kick the soft joint
                self._data.ctrl[self._spin] = speed_rad_s * k / ramp
                if self._run(1, until=watched):
                    return True
            return self._run(steps - ramp, until=watched)
        finally:
            self._data.ctrl[self._spin] = 0.0

    def _watch_slip(self, direction: str, until: Callable[[], bool] | None) -> Callable[[], bool]:
        """`until`, with the slip meter sampling after every `_slip_every`-th step of the turn."""
        meter, every, ctrl, spin = self._slip, self._slip_every, self._data.ctrl, self._spin
        count = 0

        def watched() -> bool:
            nonlocal count
            count += 1
            if count % every == 0:
                meter.sample(direction, float(ctrl[spin]))
            return until is not None and until()

        return watched

    def turn_angle(self) -> float:
        """The sixth joint's angle (rad, counterclockwise seen from above): its encoder. Feature `turn`."""
        self._require_turn()
        return float(self._data.qpos[self._turn_q])

    def commanded_turn(self) -> float:
        """The sixth joint's commanded angle (rad). Feature `turn`."""
        return float(self._data.ctrl[self._require_turn()])

    def turn_to(self, angle_rad: float, speed_rad_s: float, until: Callable[[], bool] | None = None) -> bool:
        """Turn the sixth joint to `angle_rad` at constant commanded speed, under the present press; True if
        `until` fired first (the command then holds where the joint is). Feature `turn`."""
        actuator = self._require_turn()
        self._await_command()
        ctrl = self._data.ctrl
        start = float(ctrl[actuator])
        acceleration = self.params.angular_acceleration_rad_s2
        if acceleration:
            angles = start + (angle_rad - start) * trapezoid(abs(angle_rad - start), speed_rad_s, acceleration,
                                                             self.dt)[0]  # fmt: skip
        else:  # at the commanded speed throughout: (angle - start) * k / steps, as the ideal robot always turned
            steps = max(1, math.ceil(abs(angle_rad - start) / speed_rad_s / self.dt))
            angles = [start + (angle_rad - start) * k / steps for k in range(1, steps + 1)]
        for angle in angles:
            ctrl[actuator] = angle
            if self._run(1, until=until):
                ctrl[actuator] = self._data.qpos[self._turn_q]
                self._settle_after_motion()
                return True
        self._settle_after_motion()
        return False

    def capture(self, camera: str) -> Frame:
        """One frame of the camera sensor `camera`: the robot holds still for its exposure, then reads it.
        Feature `cameras`."""
        sensor = self._camera(camera)
        self._run(sensor.exposure_steps)
        frame = sensor.capture(self._data, time_s=self.time)
        self._rig.record_frame(frame)
        return frame

    def camera_mount(self, camera: str) -> str:
        """The mount the camera `camera` is fixed to (the cell's wiring: `table`, or a part of the robot)."""
        return self._camera(camera).params.mount

    def board_picture(self, camera: str, board: BoardSpec) -> BoardPicture:
        """The camera's picture of a checkerboard laid at `board` in its mount's frame, the scene at rest: what a
        user photographs to calibrate it (`pih.sim.calibration_board`). Taken before the trials: no time passes.
        Feature `cameras`."""
        sensor = self._camera(camera)
        image = board_image(self._rig.spec, self._model, camera, sensor.params, board)
        return BoardPicture(image, from_above=sensor.params.pos_mm[2] > board.centre_mm[2])

    def _camera(self, camera: str) -> Camera:
        if camera not in self._cameras:
            raise KeyError(f"no camera sensor {camera!r}; the scenario's cameras: {', '.join(self._cameras) or 'none'}")
        return self._cameras[camera]

    def commanded_tilt(self) -> np.ndarray:
        """The wrist's commanded tilt vector (rad): inclination times the unit vector of its azimuth. Feature
        `tilt`."""
        tx, ty = self._data.ctrl[list(self._require_tilt())]
        return np.array([ty, -tx])

    def tilt_to(self, tilt_vector_rad: np.ndarray, duration_s: float) -> None:
        """Move the wrist linearly to a tilt vector (see commanded_tilt) over `duration_s`. Feature `tilt`."""
        actuators = self._require_tilt()
        self._await_command()
        start = self.commanded_tilt()
        steps = max(1, math.ceil(duration_s / self.dt))
        ctrl = self._data.ctrl
        for k in range(1, steps + 1):
            vx, vy = start + (np.asarray(tilt_vector_rad) - start) * k / steps
            ctrl[actuators[0]], ctrl[actuators[1]] = -vy, vx
            self._run(1)
        self._settle_after_motion()

    def retract(self, distance_m: float, force_n: float, timeout_s: float) -> bool:
        """Pull the tool back along the insertion axis until the tip is `distance_m` above where it touched."""
        reference = self.facts.surface_z_m if self._contact_z is None else self._contact_z
        self._await_command()
        self._set_press(-force_n)
        done = self._run(math.ceil(timeout_s / self.dt), until=lambda: self.tip_z() >= reference + distance_m)
        self._set_press(0.0)
        self._contact_z = None
        self._settle_after_motion()
        return done

    def insert(self, force_n: float, timeout_s: float) -> bool:
        """Press down with `force_n`, complying in the plane, until the tip is at the insertion depth."""
        self._await_command()
        self.comply()
        self._set_press(force_n)
        target = self.facts.surface_z_m - self.facts.insertion_depth_m
        return self._run(math.ceil(timeout_s / self.dt), until=lambda: self.tip_z() <= target)

    def hold_height(self) -> None:
        """Hold the carriage at its present height (position control) until the next press command.

        A robot that pressed to a force and then stops keeps what the flexible joint stored: if the peg slips
        in, the joint extends and the axial reading falls toward its free value (paper 001, III-A, Fig. 10).
        """
        self._z_hold = float(self._data.qpos[self._qz])
        self._z_hold_effort = float(self._data.ctrl[self._press])
        self._rig.add_control(self._hold_height_law)

    def press_force(self) -> float:
        """The axial force (N, toward the surface) the robot is commanding beyond holding the tool's weight."""
        return self._hold_z - float(self._data.ctrl[self._press])

    # ------------------------------------------------------------------ stepping

    def _require_tilt(self) -> tuple[int, int]:
        if self._tilt is None:
            raise RuntimeError("this scene has no wrist to tilt (no 'tilt_x'/'tilt_y' joints)")
        return self._tilt

    def _require_turn(self) -> int:
        if self._turn is None:
            raise RuntimeError(f"this scene has no sixth joint (no '{TURN}' joint)")
        return self._turn

    def _await_command(self) -> None:
        """The motion-time model before a motion: the controller's dead time, then the rest of its cycle (the
        robot holds its pose and press). Nothing with the model off."""
        p = self.params
        latency = round(p.command_latency_s / self.dt)
        cycle = round(p.command_cycle_s / self.dt)
        wait = latency + ((-(round(self.time / self.dt) + latency)) % cycle if cycle else 0)
        if wait:
            self._run(wait)

    def _settle_after_motion(self) -> None:
        """The motion-time model after a motion: the in-position settle (holding)."""
        settle = round(self.params.settle_after_motion_s / self.dt)
        if settle:
            self._run(settle)

    def _set_press(self, force_n: float) -> None:
        if self._z_hold is not None:
            self._z_hold = None
            self._rig.remove_control(self._hold_height_law)
        self._data.ctrl[self._press] = self._hold_z - force_n

    def _set_xy(self, x_m: float, y_m: float) -> None:
        ctrl = self._data.ctrl
        ctrl[self._servo[0]], ctrl[self._servo[1]] = x_m, y_m
        ctrl[self._feed[0]] = ctrl[self._feed[1]] = 0.0

    def _hold_height_law(self) -> None:
        """Control hook while holding: a stiff height servo with the press effort as feed-forward."""
        d = self._data
        d.ctrl[self._press] = self._z_hold_effort + _HOLD_STIFFNESS_N_PER_M * (self._z_hold - d.qpos[self._qz])

    def _trace_values(self) -> list[float]:
        d = self._data
        spin = 0.0 if self._spin is None else d.ctrl[self._spin]
        turn = () if self._turn is None else (d.qpos[self._turn_q],)
        return [*d.ctrl[list(self._servo)], *d.site_xpos[self._tip], spin, *turn]

    def _run(
        self,
        steps: int,
        *,
        path: np.ndarray | None = None,
        velocity: np.ndarray | None = None,
        force: np.ndarray | None = None,
        until: Callable[[], bool] | None = None,
    ) -> bool:
        ctrl = self._data.ctrl
        sx, sy = self._servo
        fx, fy = self._feed
        press = self._press
        step = self._rig.step
        try:
            for k in range(steps):
                if path is not None:
                    ctrl[sx], ctrl[sy] = path[k]
                    ctrl[fx], ctrl[fy] = velocity[k]
                if force is not None:
                    ctrl[press] = self._hold_z - force[k]
                step()
                if until is not None and until():
                    return True
            return False
        finally:
            if path is not None:  # hold the reached point: no feed-forward left running
                ctrl[fx] = ctrl[fy] = 0.0
