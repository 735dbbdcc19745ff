"""Archimedes spiral search: the blind baseline of the keyed-peg paper (000, Table 2)."""

from __future__ import annotations

import math

import numpy as np
from pydantic import PositiveFloat

from pih.sim.robots.carriage import Carriage
from pih.strategies import Outcome, Strategy, StrategyParams

MM = 1e-3


class SpiralParams(StrategyParams):
    pitch_mm: PositiveFloat = 0.08
    speed_mm_s: PositiveFloat | None = None  # None: the robot's move speed (the scenario's robot.move_speed_mm_s)
    press_n: PositiveFloat = 10.0
    max_radius_mm: PositiveFloat = 1.0
    drop_mm: PositiveFloat = 0.2
    insert_timeout_s: PositiveFloat = 2.0


def archimedes_spiral(
    *, pitch_m: float, speed_m_s: float, dt_s: float, max_radius_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Points and velocities, one per `dt_s`, of ρ = p/(2π)·θ travelled at constant speed from its centre.

    Arc length s(θ) = a/2·(θ√(1+θ²) + asinh θ) with a = p/(2π) is tabulated and inverted, so the speed is
    exactly `speed_m_s` everywhere, the centre included (dθ/dt = v / (a√(1+θ²))). The path ends where ρ
    reaches `max_radius_m`; a start at distance d is passed after about π·d²/(p·v) seconds.
    """
    a = pitch_m / (2 * math.pi)
    theta_end = max_radius_m / a
    theta_grid = np.linspace(0.0, theta_end, max(1000, math.ceil(theta_end * 50)))
    arc = 0.5 * a * (theta_grid * np.sqrt(1 + theta_grid**2) + np.arcsinh(theta_grid))
    s = np.arange(1, math.floor(arc[-1] / (speed_m_s * dt_s)) + 1) * speed_m_s * dt_s
    theta = np.interp(s, arc, theta_grid)
    cos, sin = np.cos(theta), np.sin(theta)
    path = np.column_stack((a * theta * cos, a * theta * sin))
    theta_rate = speed_m_s / (a * np.sqrt(1 + theta**2))
    velocity = np.column_stack((cos - theta * sin, sin + theta * cos)) * (a * theta_rate)[:, None]
    return path, velocity


class Spiral(Strategy):
    """Press the peg on the surface and trace an Archimedes spiral around the start until it drops in.

    It moves at the robot's move speed unless `speed_mm_s` says otherwise, and never stops to read the sensor
    (the drop is watched every step), so the robot's settle-and-measure dwell never applies to it; a start d from
    the hole is passed after about π·d²/(p·v) seconds.
    Randomised: only the start (by the campaign) and the sensor's noise and zero error. The hole is detected by
    the peg dropping `drop_mm` along the insertion axis (in-plane force thresholds are unreliable on a ring of
    boxes, DESIGN.md 5); the peg is then let comply in the plane and pushed to the insertion depth.
    Success (judged by the rig): tip below the insertion depth, within the clearance of the hole axis.
    """

    name = "spiral"
    Params = SpiralParams
    params: SpiralParams

    def run(self, rig: Carriage, rng: np.random.Generator) -> Outcome:
        p = self.params
        if rig.touch_down(p.press_n):
            path, velocity = archimedes_spiral(
                pitch_m=p.pitch_mm * MM,
                speed_m_s=(p.speed_mm_s or rig.params.move_speed_mm_s) * MM,
                dt_s=rig.dt,
                max_radius_m=p.max_radius_mm * MM,
            )
            caught = rig.follow(rig.commanded_xy() + path, velocity, until=lambda: rig.axial_travel() >= p.drop_mm * MM)
            if not caught:
                return Outcome(False, f"spiral reached {p.max_radius_mm:g} mm without the peg dropping")
        found_at = rig.time
        inserted = rig.insert(p.press_n, p.insert_timeout_s)
        info = {"found_at_s": found_at}
        if not inserted:
            return Outcome(False, "peg dropped but did not reach the insertion depth", info)
        return Outcome(True, "", info)
