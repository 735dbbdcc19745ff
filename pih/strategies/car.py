"""Contact and Rotation (CaR) with orientation correction (paper 001, II and III-C)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from pydantic import Field, NonNegativeInt, PositiveFloat

from pih.sim.robots.carriage import Carriage
from pih.strategies import Outcome, Strategy, StrategyParams

MM = 1e-3


class CaRParams(StrategyParams):
    press_n: PositiveFloat = 10.0
    free_band_n: PositiveFloat = 1.0
    spin_speed_deg_s: PositiveFloat = 180.0
    spin_turn_deg: PositiveFloat = 60.0
    estimate_after_s: PositiveFloat = 0.1
    correction_deg: float = Field(default=3.0, ge=0)
    max_corrections: NonNegativeInt = 2
    retract_mm: PositiveFloat = 2.0
    retract_force_n: PositiveFloat = 5.0
    tilt_time_s: PositiveFloat = 0.3
    drop_mm: PositiveFloat = 0.5
    insert_timeout_s: PositiveFloat = 2.0
    settle_timeout_s: PositiveFloat = 1.0


def contact_direction(moment_before: np.ndarray, moment_after: np.ndarray) -> np.ndarray:
    """Unit vector toward the contact, from (M_x, M_y) at contact and shortly into a counterclockwise turn.

    The paper's simplified estimate: the peg's movement is read from the change in the wrist moments (a
    lateral load F on the tool at lever h reads as M = (h F_y, −h F_x), so the movement is along
    (−ΔM_y, ΔM_x)), and while turning counterclockwise the contact lies on the left of that movement.
    """
    change = np.asarray(moment_after) - np.asarray(moment_before)
    movement = np.array([-change[1], change[0]])
    left = np.array([-movement[1], movement[0]])
    norm = np.linalg.norm(left)
    return left / norm if norm > 0 else left


class CaR(Strategy):
    """Press, turn the peg counterclockwise then clockwise; if it did not slip in, tilt away from the contact.

    Each attempt: touch down, press with `press_n` and hold the height; turn `spin_turn_deg` counterclockwise,
    then twice that clockwise (through the start to as far the other way), watching the axial reading: within
    `free_band_n` of the free reading f_free means the joint let go of its stored press and the peg slipped in
    (paper 001, III-C); the peg is then pushed to depth.
    On failure, the contact direction is estimated from the moments at contact and `estimate_after_s` into
    the counterclockwise turn; the peg is withdrawn, the wrist tilted `correction_deg` away from the
    contact, and the next attempt starts. At most `max_corrections` corrections. Randomised: the start
    position and tilt (by the campaign) and the sensor noise. Success (judged by the rig): tip below the
    insertion depth within the clearance of the hole axis. Rows record the attempt that succeeded, every
    contact-direction estimate, and the depth of each release that stalled short of the insertion depth.
    """

    name = "car"
    Params = CaRParams
    needs = frozenset({"spin", "tilt"})
    params: CaRParams

    def run(self, rig: Carriage, rng: np.random.Generator) -> Outcome:
        p = self.params
        f_free = float(rig.measure(0.05)[2])
        speed = math.radians(p.spin_speed_deg_s)
        turn_s = p.spin_turn_deg / p.spin_speed_deg_s
        estimates: list[float] = []
        info = rig.notes
        stalls: list[float] = []  # depth (mm) where a released peg stopped short of the insertion depth
        info.update(f_free_n=f_free, attempts=0, success_attempt=None, estimates_deg=estimates, stalled_mm=stalls)

        def released() -> bool:
            return abs(rig.wrench()[2] - f_free) <= p.free_band_n

        for attempt in range(1, p.max_corrections + 2):
            info["attempts"] = attempt
            slipped = not rig.touch_down(p.press_n) or self._turn(rig, speed, turn_s, released, estimates)
            if slipped:
                if rig.insert(p.press_n, p.insert_timeout_s) and rig.axial_travel() >= p.drop_mm * MM:
                    info["success_attempt"] = attempt
                    info["found_at_s"] = rig.time
                    return Outcome(True, "", info)
                stalls.append((rig.facts.surface_z_m - rig.tip_z()) / MM)
            if attempt > p.max_corrections:
                break
            rig.retract(p.retract_mm * MM, p.retract_force_n, timeout_s=2.0)
            if estimates:
                away = -np.array([math.cos(math.radians(estimates[-1])), math.sin(math.radians(estimates[-1]))])
                rig.tilt_to(rig.commanded_tilt() + math.radians(p.correction_deg) * away, p.tilt_time_s)
        stalled = f"; released but stalled short of the depth {len(stalls)}x" if stalls else "; never released"
        return Outcome(False, f"not inserted after {info['attempts']} CaR attempts{stalled}", info)

    def _turn(self, rig: Carriage, speed: float, turn_s: float, released, estimates: list[float]) -> bool:
        """Counterclockwise then clockwise; True when the press was released. Records the contact estimate."""
        p = self.params
        settle_and_hold(rig, p.press_n, p.free_band_n / 2, p.settle_timeout_s)
        estimate, slipped = estimate_contact(rig, speed, p.estimate_after_s, until=released)
        if slipped:
            return True
        estimates.append(estimate)
        return rig.spin(speed, turn_s - p.estimate_after_s, until=released) or rig.spin(
            -speed, 2 * turn_s, until=released
        )


def settle_and_hold(rig: Carriage, force_n: float, tolerance_n: float, timeout_s: float) -> None:
    """Press until the axial reading is within `tolerance_n` of `force_n`, then hold the carriage's height.

    The flexible joint (7.15 N/mm axially) takes a few tenths of a second to load through the press axis'
    damper; holding height afterwards is what lets the joint's stored press fall away when the peg slips in.
    """
    rig.press(force_n, timeout_s, until=lambda: rig.wrench()[2] >= force_n - tolerance_n)
    rig.hold_height()


def estimate_contact(
    rig: Carriage, speed_rad_s: float, after_s: float, until: Callable[[], bool] | None = None
) -> tuple[float, bool]:
    """Turn counterclockwise for `after_s` and estimate the contact azimuth (degrees) from the wrist moments
    before and after (paper 001, III-C); the flag says `until` fired first (then there is no estimate)."""
    before = rig.wrench()[3:5].copy()
    if rig.spin(speed_rad_s, after_s, until=until):
        return math.nan, True
    direction = contact_direction(before, rig.wrench()[3:5])
    return math.degrees(math.atan2(direction[1], direction[0])), False
