"""The wrist force/torque sensor as a robot controller sees it.

MuJoCo's sensor `noise` attribute does nothing, so sampling period, bias, white noise and a first-order
low-pass filter are applied here, drawing noise from the sensor's own seeded stream. Besides the white noise, each
tare may leave a systematic error: the zero it takes is off by an offset drawn uniformly within ± the
`tare_bias_*` half-widths per axis, from a stream spawned off the sensor's own (so its noise is the same with or
without it), held until the next tare. Convention: the reading is the load the world puts on the tool, in the
sensor frame (the tool's: aligned with the world while the peg is upright and its sixth joint, if any, at zero),
moments about the sensor origin; pressing the peg down on the plate reads as positive F_z after taring.
"""

from __future__ import annotations

import math
from typing import ClassVar

import mujoco
import numpy as np
from pydantic import NonNegativeFloat, PositiveFloat

from pih.config import Vector3
from pih.config.base import added_key
from pih.sim.sensors import Sensor, SensorParams

_BLOCK = 1024


class WrenchParams(SensorParams):
    """Sampling, seeded white noise (1 sigma), constant bias (which a tare removes), low-pass, the tare at the
    start, and the zero error each tare leaves (`tare_bias_*`: half-widths of a uniform draw per axis)."""

    sample_period_s: PositiveFloat = 0.001
    noise_force_n: NonNegativeFloat = 0.0
    noise_moment_nm: NonNegativeFloat = 0.0
    bias_force_n: Vector3 = (0.0, 0.0, 0.0)
    bias_moment_nm: Vector3 = (0.0, 0.0, 0.0)
    lowpass_hz: PositiveFloat | None = None
    tare_s: NonNegativeFloat = 0.05
    tare_bias_force_n: NonNegativeFloat = added_key(0.0)
    tare_bias_moment_nm: NonNegativeFloat = added_key(0.0)

    # The zero error is the sensor's condition on the day (its drift since the lab last trained on it): a model
    # trained at one size may be tested at another (`pih.sim.conditions`); the card records the size it saw.
    test_time_keys: ClassVar[frozenset[str]] = frozenset({"tare_bias_force_n", "tare_bias_moment_nm"})


def site_name(sensor: str) -> str:
    return f"{sensor}_ft"


class WrenchSensor(Sensor):
    """A 6-axis force/torque sensor between the robot and the tool: F in N, M in N·m about its origin."""

    name = "wrench"
    Params = WrenchParams

    @classmethod
    def attach(cls, spec: mujoco.MjSpec, body: mujoco.MjsBody, pos: list[float], *, name: str,
               params: SensorParams) -> None:  # fmt: skip
        """A site at the mount and a force and a torque sensor on it (`<name>_force`, `<name>_torque`)."""
        body.add_site(name=site_name(name), pos=pos)
        for suffix, kind in (("force", mujoco.mjtSensor.mjSENS_FORCE), ("torque", mujoco.mjtSensor.mjSENS_TORQUE)):
            spec.add_sensor(name=f"{name}_{suffix}", type=kind, objtype=mujoco.mjtObj.mjOBJ_SITE,
                            objname=site_name(name))  # fmt: skip

    @classmethod
    def named(cls, sensors: dict[str, Sensor], name: str, *, reader: str) -> WrenchSensor:
        """The trial's sensor `name`, which `reader` (a robot) reads as a wrench: refused if it is another kind."""
        sensor = sensors[name]
        if not isinstance(sensor, cls):
            raise TypeError(f"{reader} reads a wrench sensor, and {name!r} is {sensor.name!r}")
        return sensor

    def __init__(self, model: mujoco.MjModel, *, name: str, params: WrenchParams, rng: np.random.Generator) -> None:
        self.sensor_name = name
        timestep_s = model.opt.timestep
        self.every = max(1, round(params.sample_period_s / timestep_s))
        self.period_s = self.every * timestep_s
        self.alpha = (
            1.0 if params.lowpass_hz is None else 1.0 - math.exp(-2 * math.pi * params.lowpass_hz * self.period_s)
        )
        self.sigma = np.array([params.noise_force_n] * 3 + [params.noise_moment_nm] * 3)
        self.bias = np.array([*params.bias_force_n, *params.bias_moment_nm])
        self.tare_bias_width = np.array([params.tare_bias_force_n] * 3 + [params.tare_bias_moment_nm] * 3)
        self._tare_bias_rng = rng.spawn(1)[0] if self.tare_bias_width.any() else None
        self.tare_bias = np.zeros(6)  # the zero error the latest tare left (drawn in `tare`)
        self.tare_samples = max(1, round(params.tare_s / self.period_s))
        self.tare_steps = self.tare_samples * self.every
        force_adr, torque_adr = model.sensor(f"{name}_force").adr[0], model.sensor(f"{name}_torque").adr[0]
        self._index = np.r_[force_adr : force_adr + 3, torque_adr : torque_adr + 3]
        self._rng = rng
        self._noise = np.empty((0, 6))
        self._next = 0
        self.filtered = np.zeros(6)
        self.offset = np.zeros(6)
        self.reading = np.zeros(6)
        self._primed = False
        self._window: list[np.ndarray] | None = None

    def sample(self, data: mujoco.MjData) -> None:
        load = data.sensordata[self._index]
        np.negative(load, out=load)  # MuJoCo reports the wrist's pull on the peg; the reading is the reverse
        self.reading = self.update(load)
        if self._window is not None:
            self._window.append(self.filtered.copy())

    def update(self, true_load: np.ndarray) -> np.ndarray:
        """Take one sample of the true load (6,) and return the tared, filtered reading."""
        if self._next == len(self._noise):
            self._noise = self._rng.standard_normal((_BLOCK, 6)) * self.sigma + self.bias
            self._next = 0
        raw = true_load + self._noise[self._next]
        self._next += 1
        if self._primed:
            raw -= self.filtered
            raw *= self.alpha
            self.filtered += raw
        else:
            self.filtered[:] = raw
            self._primed = True
        return self.filtered - self.offset

    def begin_window(self) -> None:
        self._window = []

    def tare(self) -> None:
        """Zero the reading at the mean filtered reading of the window, as done with the tool hanging free; the
        zero is then off by this tare's own draw of the zero error (none when its half-widths are zero)."""
        self.offset = np.mean(self._window, axis=0).copy() if self._window else self.filtered.copy()
        if self._tare_bias_rng is not None:
            self.tare_bias = self._tare_bias_rng.uniform(-1.0, 1.0, 6) * self.tare_bias_width
            self.offset -= self.tare_bias
        self._window = None
        self.reading = self.filtered - self.offset

    def load(self) -> tuple[float, float]:
        fx, fy, fz, mx, my, mz = self.reading.tolist()
        return math.sqrt(fx * fx + fy * fy + fz * fz), math.sqrt(mx * mx + my * my + mz * mz)

    def trace_columns(self) -> tuple[str, ...]:
        return ("fx_n", "fy_n", "fz_n", "mx_nm", "my_nm", "mz_nm")

    def trace_values(self) -> np.ndarray:
        return self.reading


def moments_at_tip(wrench: np.ndarray, *, lever_m: float) -> tuple[float, float]:
    """M_x, M_y about the tip centre, from a reading taken `lever_m` above it: M_tip = M + (0, 0, L) × F.

    In-plane (friction) forces act in the tip plane and so drop out: what is left is the normal load's moment.
    """
    fx, fy, _, mx, my, _ = wrench
    return mx - lever_m * fy, my + lever_m * fx


def contact_point(wrench: np.ndarray, *, lever_m: float) -> tuple[float, float]:
    """Centre of the contact load on the tip plane, from a reading taken `lever_m` above the tip.

    A vertical load F_z at (c_x, c_y) on the tip plane gives M_tip = (c_y F_z, −c_x F_z), so
    c = (−M_y, M_x) / F_z. This is the paper's D = (M_y, M_x) / F_z (000, eqs. 2-3) with this frame's signs.
    """
    mx_tip, my_tip = moments_at_tip(wrench, lever_m=lever_m)
    return -my_tip / wrench[2], mx_tip / wrench[2]
