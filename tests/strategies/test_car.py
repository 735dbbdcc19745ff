"""CaR's contact-direction estimate on a clean single-point contact (flat floor, tilted peg)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from pih.load import load_campaign
from pih.strategies.car import contact_direction
from pih.trial import TrialTask, run_trial
from tests.conftest import open_carriage, small_campaign


@pytest.fixture(scope="module")
def floor_scenario(tmp_path_factory):
    path = tmp_path_factory.mktemp("floor") / "c.yaml"
    scenario = {"from": "car_16mm", "geometry": {"hole": False}}
    path.write_text(yaml.safe_dump(small_campaign(scenario=scenario, reference=None)))
    return load_campaign(path).scenario


def test_contact_direction_is_left_of_the_movement() -> None:
    # a moment change (0, -0.1) reads as a movement along +x; turning counterclockwise, the contact is on
    # the left of the movement: +y
    np.testing.assert_allclose(contact_direction(np.zeros(2), np.array([0.0, -0.1])), [0.0, 1.0], atol=1e-12)


@pytest.mark.parametrize("azimuth_deg", [0.0, 45.0, 90.0, 180.0, 250.0])
def test_estimate_within_30_degrees_on_a_single_point_contact(floor_scenario, azimuth_deg: float) -> None:
    """Tilted 5° toward an azimuth, the lowest rim point (the contact) lies in that azimuth (paper 001, III-B)."""
    _, carriage = open_carriage(floor_scenario, budget_s=5, seed=1)
    carriage.start(x_m=0.0, y_m=0.0, tilt_azimuth_deg=azimuth_deg, tilt_deg=5.0)
    carriage.touch_down(20.0)
    carriage.press(20.0, 0.2)
    before = carriage.wrench()[3:5].copy()
    carriage.spin(math.pi, 0.1)
    c = contact_direction(before, carriage.wrench()[3:5])
    error = (math.degrees(math.atan2(c[1], c[0])) - azimuth_deg + 180) % 360 - 180
    assert abs(error) < 30.0


def car_row(x_mm: float, y_mm: float, tilt_azimuth_deg: float, tilt_deg: float, write_campaign) -> dict:
    """One CaR trial (the shipped scenario and strategy) from a chosen start."""
    spec = load_campaign(write_campaign(small_campaign(scenario="car_16mm", strategies=["car"], trials=1,
                                                       reference=None, limits={"time_budget_s": 30.0})))  # fmt: skip
    error = {"x_mm": x_mm, "y_mm": y_mm, "distance_mm": math.hypot(x_mm, y_mm), "azimuth_deg": 0.0,
             "tilt_azimuth_deg": tilt_azimuth_deg, "tilt_deg": tilt_deg}  # fmt: skip
    return run_trial(TrialTask(0, 3, spec.strategies[0], error, spec.scenario, spec.limits)).row


def test_with_no_error_the_peg_goes_straight_in(write_campaign) -> None:
    row = car_row(0.0, 0.0, 0.0, 0.0, write_campaign)
    assert row["status"] == "ok" and row["success"], row["reason"]
    assert row["success_attempt"] == 1 and row["estimates_deg"] == []  # no turn was needed
    assert row["max_penetration_mm"] < 0.2 * 0.05


@pytest.mark.parametrize(
    ("x_mm", "y_mm", "tilt_azimuth_deg", "tilt_deg"), [(1.0, 0.0, 180.0, 2.0), (0.5, 0.5, 225.0, 1.0)]
)
def test_small_offset_leaning_into_the_hole_inserts_in_one_attempt(
    write_campaign, x_mm: float, y_mm: float, tilt_azimuth_deg: float, tilt_deg: float
) -> None:
    """0.7-1 mm off, leaning toward the hole axis: the tilted face rests on the hole's edge (paper 001, Fig. 3),
    and turning walks the peg about its contact onto the axis, where the joint's stored press lets it drop."""
    row = car_row(x_mm, y_mm, tilt_azimuth_deg, tilt_deg, write_campaign)
    assert row["status"] == "ok" and row["success"], row["reason"]
    assert row["success_attempt"] == 1
    assert row["final_offset_mm"] < 0.05 + 0.01 and row["final_depth_mm"] >= 3.0
