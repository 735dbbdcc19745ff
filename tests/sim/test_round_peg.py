"""Round-peg scene: the polygon bound, and physics facts computable by hand."""

from __future__ import annotations

import math

import pytest

from pih.load import load_campaign
from pih.sim.scenes.round_peg import boxes_for_polygon_error, polygon_error
from pih.trial import scene_for
from tests.conftest import REPO, open_carriage, without_noise

MM = 1e-3


@pytest.fixture(scope="module")
def scenario():
    return load_campaign(REPO / "campaigns" / "spiral_60mm.yaml").scenario


def make_rig(scenario, *, noise: bool = False):
    """The rig (ground truth, checks) and the carriage (primitives) of a fresh trial on the scene."""
    return open_carriage(scenario if noise else without_noise(scenario))


@pytest.mark.parametrize("radius_mm, error_um", [(30.055, 10.0), (8.05, 5.0), (30.055, 2.0)])
def test_box_count_keeps_polygon_error_under_bound(radius_mm: float, error_um: float) -> None:
    n = boxes_for_polygon_error(radius_mm * MM, error_um * 1e-6)
    assert n % 8 == 0
    assert polygon_error(radius_mm * MM, n) <= error_um * 1e-6
    assert polygon_error(radius_mm * MM, n - 8) > error_um * 1e-6 or n == 8


def test_scene_has_the_bounded_ring(scenario) -> None:
    scene = scene_for(scenario)
    assert scene.facts.polygon_error_m <= 10e-6
    assert scene.facts.radial_clearance_m == pytest.approx(0.05 * MM)
    ring = [scene.model.geom(i).name for i in range(scene.model.ngeom) if scene.model.geom(i).name.startswith("ring_")]
    assert len(ring) == 128  # DESIGN.md: 128 boxes keep a 60 mm hole within 10 µm
    assert "<mujoco" in scene.spec.to_xml()


def test_aligned_peg_drops_in(scenario) -> None:
    rig, carriage = make_rig(scenario)
    carriage.start(x_m=0.0, y_m=0.0)
    assert carriage.touch_down(10.0) is False  # never touches the plate: falls past the surface
    assert carriage.insert(10.0, timeout_s=1.0)
    assert rig.is_inserted()
    assert rig.max_penetration_m < 1e-6


@pytest.mark.parametrize("offset_mm", [0.1, 0.3])
def test_peg_beyond_clearance_rests_on_plate(scenario, offset_mm: float) -> None:
    rig, carriage = make_rig(scenario)
    carriage.start(x_m=offset_mm * MM, y_m=0.0)
    assert carriage.touch_down(10.0) is True
    carriage.press(10.0, 0.5)
    assert abs(rig.tip_z()) < 10e-6, "the tip stays on the plate top (z = 0) within the 5 µm margin"
    assert rig.max_penetration_m < 0.1 * rig.facts.radial_clearance_m
    assert carriage.wrench()[2] == pytest.approx(10.0, abs=0.2)  # the plate carries the whole press
    assert not rig.is_inserted()


@pytest.mark.parametrize("azimuth_deg", [0.0, 57.3, 135.0, 200.0, 290.0])
def test_wrist_moments_place_contact_on_the_offset_side(scenario, azimuth_deg: float) -> None:
    _, carriage = make_rig(scenario, noise=True)
    a = math.radians(azimuth_deg)
    carriage.start(x_m=0.4 * MM * math.cos(a), y_m=0.4 * MM * math.sin(a))
    carriage.touch_down(10.0)
    carriage.press(10.0, 0.3)
    cx, cy = carriage.contact_point()
    error = math.degrees(math.atan2(cy, cx)) - azimuth_deg
    assert abs((error + 180) % 360 - 180) < 5.0
    # the crescent of overlap is near the rim, on the offset side
    assert 0.5 * 30 * MM < math.hypot(cx, cy) < 30.1 * MM
