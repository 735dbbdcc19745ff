"""Position-vector trajectory (paper 000, III-A.2): classify the deviation domain from the wrench, step, repeat."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import numpy as np
from pydantic import PositiveFloat, PositiveInt

from pih.config import CampaignSpec, ModelFile
from pih.learn.artifact import load_model, read_card
from pih.learn.domains import DomainSpec, domain_of, feed
from pih.learn.protocol import feature_vector, press_and_measure
from pih.sim.robots.carriage import Carriage
from pih.strategies import Outcome, Strategy, StrategyParams, require_trained_on

MM = 1e-3


class PositionVectorParams(StrategyParams):
    classifier: Annotated[str, ModelFile()]  # relative to the models folder (--models, $PIH_MODELS, models/)
    drop_mm: PositiveFloat = 0.2
    max_classifications: PositiveInt = 40
    insert_timeout_s: PositiveFloat = 2.0
    completion_force_n: PositiveFloat = 0.10
    completion_moment_nm: PositiveFloat = 0.01


class PositionVector(Strategy):
    """Press, measure the wrench, let a trained classifier name the deviation domain, step by its feed.

    Each step moves the peg by the domain's feed step (D_L, D_S, D_0) along its feed azimuth (δi, δj)
    while pressing, at the robot's move speed; each reading is the robot's settle-and-measure dwell (both from
    the scenario's `robot:`, as for every strategy on it); the hole is found when the peg drops `drop_mm`
    (checked during every settle, window and move), then the peg is pushed to depth. The row also says whether
    the reading at depth is under the paper's completion thresholds (F ≤ 0.10 N, M ≤ 0.01 N·m), a criterion the
    paper uses and pih reports.
    Randomised: the start (by the campaign) and the sensor's noise and zero error.
    Success (judged by the rig): tip below the insertion depth, within the clearance of the hole axis.
    The row records every prediction beside the true domain (known in simulation) for the accuracy column.
    The press force and domains are the classifier card's and the dwell the scenario's (in the hash the card
    must match), so queries match training.
    """

    name = "position_vector"
    Params = PositionVectorParams
    params: PositionVectorParams

    @classmethod
    def check_campaign(cls, params: PositionVectorParams, campaign: CampaignSpec) -> None:
        path = Path(params.classifier)
        require_trained_on(read_card(path), campaign, path, "classifier")

    def run(self, rig: Carriage, rng: np.random.Generator) -> Outcome:
        p = self.params
        card = read_card(Path(p.classifier))
        model = load_model(p.classifier, card["sha256"])
        domains = DomainSpec.model_validate(card["domains"])
        press_n = float(card["measurement"]["press_n"])
        speed_m_s = rig.params.move_speed_mm_s * MM

        def caught() -> bool:
            return rig.axial_travel() >= p.drop_mm * MM

        predicted: list[str] = []
        truth: list[str] = []
        distances: list[float] = []
        info = rig.notes
        info.update(classifications=0, correct=0, predicted=predicted, true=truth, rho_mm=distances)
        if rig.touch_down(press_n):
            while True:
                if len(predicted) >= p.max_classifications:
                    return Outcome(False, f"no drop after {p.max_classifications} classifications", info)
                wrench = press_and_measure(rig, press_n, until=caught)
                if wrench is None:
                    break
                features = feature_vector(wrench, card["features"], lever_m=rig.facts.sensor_height_m)
                label = str(model.predict(features)[0])
                x, y = rig.true_offset()
                predicted.append(label)
                truth.append(domain_of(x / MM, y / MM, domains))  # ground truth, for the row's accuracy only
                distances.append(math.hypot(x, y) / MM)
                info.update(classifications=len(predicted), correct=sum(map(str.__eq__, predicted, truth)))
                step, azimuth = feed(label, domains)
                if step > 0:
                    a = math.radians(azimuth)
                    goal = rig.commanded_xy() + step * MM * np.array([math.cos(a), math.sin(a)])
                    if rig.move_to(goal, speed_m_s, until=caught):
                        break
        info["found_at_s"] = rig.time
        inserted = rig.insert(press_n, p.insert_timeout_s)
        force, moment = (float(np.linalg.norm(part)) for part in np.split(rig.wrench(), 2))
        info.update(completion_force_n=force, completion_moment_nm=moment)
        info["completion_thresholds_met"] = force <= p.completion_force_n and moment <= p.completion_moment_nm
        if not inserted:
            return Outcome(False, "peg dropped but did not reach the insertion depth", info)
        return Outcome(True, "", info)
