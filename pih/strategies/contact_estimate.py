"""The contact-direction experiment of paper 001 (III-B, Fig. 11, Table I): press a tilted peg, turn, estimate.

No insertion is attempted: the row records the estimated contact azimuth, and the report compares it with
the true one (the azimuth the peg leans toward, where its lowest rim point touches a flat floor).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import PositiveFloat

from pih.sim.robots.carriage import Carriage
from pih.strategies import Outcome, Strategy, StrategyParams
from pih.strategies.car import estimate_contact, settle_and_hold


class ContactEstimateParams(StrategyParams):
    press_n: PositiveFloat = 20.0
    settle_band_n: PositiveFloat = 0.5
    settle_timeout_s: PositiveFloat = 1.0
    spin_speed_deg_s: PositiveFloat = 180.0
    estimate_after_s: PositiveFloat = 0.1


class ContactEstimate(Strategy):
    """Touch down, press with `press_n`, hold, turn counterclockwise `estimate_after_s`: one estimate per row.

    Deterministic apart from the sensor noise. Rows: `estimates_deg` (one value); the report takes its error
    against the trial's tilt azimuth (ground truth the strategy never sees).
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
        estimate, _ = estimate_contact(rig, math.radians(p.spin_speed_deg_s), p.estimate_after_s)
        return Outcome(False, "measurement only: no insertion attempted", {"estimates_deg": [estimate]})
