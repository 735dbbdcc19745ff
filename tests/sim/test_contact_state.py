"""The pressed peg's ground-truth contact state (sim.contact_state) against geometry worked out by hand: a 16 mm
peg (radius 8 mm) on a plate with a 16.1 mm hole (radius 8.05 mm), pressed with 10 N through the flexible joint."""

from __future__ import annotations

import math

import pytest
import yaml

from pih.load import load_campaign
from tests.conftest import open_carriage, small_campaign


@pytest.fixture(scope="module")
def scenarios(tmp_path_factory):
    def scenario(spec):
        path = tmp_path_factory.mktemp("contact") / "c.yaml"
        path.write_text(yaml.safe_dump(small_campaign(scenario=spec, reference=None)))
        return load_campaign(path).scenario

    return {"plate": scenario("car_16mm"), "floor": scenario({"from": "car_16mm", "geometry": {"hole": False}})}


def pressed_state(scenario, x_mm: float, y_mm: float, azimuth_deg: float, tilt_deg: float) -> dict:
    _, carriage = open_carriage(scenario, budget_s=5, seed=1)
    carriage.start(x_m=x_mm * 1e-3, y_m=y_mm * 1e-3, tilt_azimuth_deg=azimuth_deg, tilt_deg=tilt_deg)
    assert carriage.touch_down(10.0)
    carriage.press(10.0, 0.3)
    return carriage.true_contact_state()


def test_leaning_away_from_the_hole_the_rim_rests_on_the_plate(scenarios) -> None:
    """3 mm off along x, leaning 3° toward +x: the lowest rim point is at x = 3 + 8 = 11 mm, on the plate; the
    pivot circle (radius 8 about it) passes 11 - 8 = 3 mm from the hole axis."""
    state = pressed_state(scenarios["plate"], 3.0, 0.0, 0.0, 3.0)
    assert state["rim_landed"] == "plate" and state["contact_type"] == "single point"
    assert state["contact_xy_mm"][0] == pytest.approx(11.0, abs=0.05)
    assert state["pivot_miss_mm"] == pytest.approx(3.0, abs=0.05) and not state["pivot_within_clearance"]


def test_leaning_across_the_edge_the_rim_meets_the_hole_edge_at_one_point(scenarios) -> None:
    """3 mm off along x, leaning toward 135°: the lowest rim point (3 - 5.66, 5.66) is over the hole, so the face
    rests on the hole's edge (radius 8.05) at one point, and pivoting about it passes the axis within the
    clearance: 8.05 - 8 = 0.05 mm."""
    state = pressed_state(scenarios["plate"], 3.0, 0.0, 135.0, 3.0)
    assert state["rim_landed"] == "hole" and state["contact_type"] == "single point"
    assert math.hypot(*state["contact_xy_mm"]) == pytest.approx(8.05, abs=0.03)
    assert state["pivot_within_clearance"]


def test_leaning_along_the_offset_the_face_straddles_the_edge_at_two_points(scenarios) -> None:
    """1 mm off along x, leaning toward 180°: the end face (centre (1, 0), radius 8) crosses the hole's edge where
    x = (8.05² - 8² + 1²) / 2 = 0.90 mm, at two points symmetric about the x axis (paper 001, Fig. 7)."""
    state = pressed_state(scenarios["plate"], 1.0, 0.0, 180.0, 2.0)
    assert state["rim_landed"] == "hole" and state["contact_type"] == "two points"
    assert state["contact_xy_mm"] == pytest.approx([0.90, 0.0], abs=0.1)


def test_an_upright_peg_on_a_floor_is_a_surface_contact(scenarios) -> None:
    state = pressed_state(scenarios["floor"], 0.0, 0.0, 0.0, 0.0)
    assert state["contact_type"] == "surface" and state["rim_landed"] is None
