"""The contact-direction experiment of paper 001 (III-B, Fig. 11, Table I): press a tilted peg, turn, estimate.

No insertion is attempted: the row records the estimated contact azimuth by the method III-B tests (II-C: the
average of a counterclockwise and a clockwise turn's estimates) and by the simplified one (III-C: the
counterclockwise turn alone), and the report compares each with the true one (the azimuth the peg leans toward,
where its lowest rim point touches a flat floor).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import PositiveFloat

from pih.sim.robots.carriage import Carriage
from pih.strategies import Outcome, Strategy, StrategyParams
from pih.strategies.car import MM, estimate_contact_both_ways, settle_and_hold


class ContactEstimateParams(StrategyParams):
    press_n: PositiveFloat = 20.0
    settle_band_n: PositiveFloat = 0.5
    settle_timeout_s: PositiveFloat = 1.0
    spin_speed_deg_s: PositiveFloat = 180.0
    estimate_after_s: PositiveFloat = 0.1
    sensor_to_joint_mm: PositiveFloat = 95.7


class ContactEstimate(Strategy):
    """Touch down, press with `press_n`, hold, turn counterclockwise then clockwise `estimate_after_s` each.

    Deterministic apart from the sensor noise. Rows: `estimate_deg` (II-C), `estimate_ccw_deg` (III-C's
    simplified method) and `estimate_cw_deg`; the report takes their errors against the trial's tilt azimuth
    (ground truth the strategy never sees).
    """

    name = "contact_estimate"
    Params = ContactEstimateParams
    params: ContactEstimateParams
    inserts: ClassVar[bool] = False
    needs = frozenset({"spin"})

    def run(self, rig: Carriage, rng: np.random.Generator) -> Outcome:
        p = self.params
        if not rig.touch_down(p.press_n):
            return Outcome(False, "the peg fell past the surface: nothing to press on", {})
        settle_and_hold(rig, p.press_n, p.settle_band_n, p.settle_timeout_s)
        speed = math.radians(p.spin_speed_deg_s)
        estimates = estimate_contact_both_ways(rig, speed, p.estimate_after_s, p.sensor_to_joint_mm * MM)
        return Outcome(False, "measurement only: no insertion attempted", estimates)
