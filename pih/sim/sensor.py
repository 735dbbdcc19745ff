"""The wrist force/torque sensor as a robot controller sees it.

MuJoCo's sensor `noise` attribute does nothing, so sampling period, bias, white noise and a first-order
low-pass filter are applied here, drawing noise from the trial's own generator. Convention: the reading is
the load the world puts on the tool, in the sensor frame (aligned with the world while the peg is upright),
moments about the sensor origin; pressing the peg down on the plate reads as positive F_z after taring.
"""

from __future__ import annotations

import math

import numpy as np

from pih.spec import SensorSpec

_BLOCK = 1024


class WristSensor:
    def __init__(self, spec: SensorSpec, *, timestep_s: float, rng: np.random.Generator) -> None:
        self.every = max(1, round(spec.sample_period_s / timestep_s))
        self.period_s = self.every * timestep_s
        self.alpha = 1.0 if spec.lowpass_hz is None else 1.0 - math.exp(-2 * math.pi * spec.lowpass_hz * self.period_s)
        self.sigma = np.array([spec.noise_force_n] * 3 + [spec.noise_moment_nm] * 3)
        self.bias = np.array([*spec.bias_force_n, *spec.bias_moment_nm])
        self.tare_samples = max(1, round(spec.tare_s / self.period_s))
        self._rng = rng
        self._noise = np.empty((0, 6))
        self._next = 0
        self.filtered = np.zeros(6)
        self.offset = np.zeros(6)
        self._primed = False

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

    def tare(self, mean_reading: np.ndarray) -> None:
        """Zero the reading at `mean_reading` (filtered, untared), as done with the tool hanging free."""
        self.offset = mean_reading.copy()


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
