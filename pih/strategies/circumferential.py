"""Circumferential search for the keyway (paper 000, III-B.2 and IV-B): the blind baseline, and the pressed
step-and-check that the vision strategy's fine stage shares with it.

The peg is in the bore and the key presses on the gear face. A step turns the sixth joint by a fixed arc at
the key's corner; the robot then holds and watches the peg: the key has dropped into the keyway when the
axial reading falls to the paper's completion thresholds (F ≤ 0.10 N, M ≤ 0.01 N·m, paper 000 IV), or when
the peg has sunk `drop_mm` below where the key met the face. The second is the one that fires in the
simulation: a key sliding down the keyway's wall carries a few tenths of a newton of friction, above the
0.10 N threshold, and a search that kept stepping then would turn the key into the wall. Then the peg is
pushed to depth, and the row records whether the reading there met the paper's thresholds.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import PositiveFloat, PositiveInt

from pih.sim.robots.carriage import Carriage
from pih.strategies import Outcome, Strategy, StrategyParams

MM = 1e-3
CLOCKWISE = -1.0


class CircumferentialParams(StrategyParams):
    press_n: PositiveFloat = 10.0
    step_mm: PositiveFloat = 0.04
    arc_radius_mm: PositiveFloat = 35.2
    step_time_s: PositiveFloat = 0.01
    dwell_s: PositiveFloat = 0.04
    completion_force_n: PositiveFloat = 0.10
    completion_moment_nm: PositiveFloat = 0.01
    drop_mm: PositiveFloat = 0.2
    insert_timeout_s: PositiveFloat = 2.0
    max_steps: PositiveInt = 6000


def completion_met(rig: Carriage, p: CircumferentialParams) -> bool:
    """The paper's completion test on the latest wrist reading: axial force and bending moment near zero."""
    _, _, fz, mx, my, _ = rig.wrench()
    return bool(abs(fz) <= p.completion_force_n and math.hypot(mx, my) <= p.completion_moment_nm)


def dropped(rig: Carriage, p: CircumferentialParams) -> bool:
    """The key has left the gear face: the paper's completion reading, or the peg `drop_mm` lower."""
    return rig.axial_travel() >= p.drop_mm * MM or completion_met(rig, p)


def step_until_dropped(rig: Carriage, p: CircumferentialParams, direction: float, *, max_steps: int) -> int | None:
    """Step the arc `step_mm` at a time in `direction` (+1 counterclockwise), holding `dwell_s` after each;
    the number of steps taken when the key dropped, or None after `max_steps`."""
    step_rad = p.step_mm / p.arc_radius_mm
    speed = step_rad / p.step_time_s

    def done() -> bool:
        return dropped(rig, p)

    for k in range(1, max_steps + 1):
        if rig.turn_to(rig.commanded_turn() + direction * step_rad, speed, until=done):
            return k
        if rig.press(p.press_n, p.dwell_s, until=done):
            return k
    return None


def push_in(rig: Carriage, p: CircumferentialParams, info: dict) -> Outcome:
    """The key has dropped: record when, push the peg to depth, and say whether it got there."""
    info["found_at_s"] = rig.time
    inserted = rig.insert(p.press_n, p.insert_timeout_s)
    info["completion_thresholds_met"] = bool(completion_met(rig, p))
    if not inserted:
        return Outcome(False, "the key dropped but the peg did not reach depth", info)
    return Outcome(True, "", info)


class BlindCircumferential(Strategy):
    """Blind circumferential search (paper 000, Table 3's baseline): step clockwise until the key drops.

    From where the key rests, turn `step_mm` of arc at a time, pressing and checking after each step.

    Randomised: the start (the key's deflection, by the campaign) and the sensor noise. Success (judged by the
    rig): the key `key_insertion_depth_mm` into the keyway.
    """

    name = "blind_circumferential"
    Params = CircumferentialParams
    needs = frozenset({"turn"})
    params: CircumferentialParams

    def run(self, rig: Carriage, rng: np.random.Generator) -> Outcome:
        p = self.params
        info = rig.notes
        if not rig.touch_down(p.press_n):
            return Outcome(False, "the key met no face: it fell in before the search", info)
        steps = step_until_dropped(rig, p, CLOCKWISE, max_steps=p.max_steps)
        info["steps"] = steps if steps is not None else p.max_steps
        if steps is None:
            return Outcome(False, f"no drop after {p.max_steps} steps", info)
        return push_in(rig, p, info)
