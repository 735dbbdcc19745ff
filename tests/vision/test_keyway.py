"""The square stage's geometry: α = 2·arcsin(PQ / 2·OP) and the corner picks, against angles set by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("cv2")

from pih.vision.keyway import chord_angle, outer_clockwise_corner, outer_corners, vertical_opening

MM = 1e-3
AXIS = np.zeros(2)


def at(radius_mm: float, angle_deg: float) -> np.ndarray:
    a = math.radians(angle_deg)
    return np.array([math.cos(a), math.sin(a)]) * radius_mm * MM


@pytest.mark.parametrize("deflection_deg", [71.96, 30.0, 2.0, 0.5, -15.0])
def test_alpha_turns_q_onto_p(deflection_deg: float) -> None:
    p = at(35.2, -14.8)  # the keyway's clockwise outer corner
    q = at(35.2, -14.8 + deflection_deg)  # the key's, turned counterclockwise by the deflection
    assert math.degrees(chord_angle(q, p, AXIS)) == pytest.approx(-deflection_deg, abs=1e-9)


def test_alpha_takes_the_radius_at_p() -> None:
    # Q 0.4 mm further out than P: the paper's formula uses OP, and is off by the radial difference's share
    p, q = at(35.6, 0.0), at(36.0, 40.0)
    exact = 40.0
    assert abs(math.degrees(abs(chord_angle(q, p, AXIS))) - exact) < 1.0


def test_the_outer_clockwise_corner_of_a_key() -> None:
    key_angle = 50.0
    corners = [at(math.hypot(30, 9), key_angle - math.degrees(math.atan2(9, 30))),
               at(math.hypot(34, 9), key_angle - math.degrees(math.atan2(9, 34))),
               at(math.hypot(34, 9), key_angle + math.degrees(math.atan2(9, 34))),
               at(math.hypot(30, 9), key_angle + math.degrees(math.atan2(9, 30)))]  # fmt: skip
    corners = np.array(corners)
    q = outer_clockwise_corner(corners, AXIS)
    assert np.allclose(q, corners[1])
    first, second = outer_corners(corners, AXIS)
    assert np.allclose(second, corners[2]) and np.allclose(first, corners[1])


def test_vertical_opening_keeps_a_gap_and_drops_the_clearance_line() -> None:
    mask = np.zeros((60, 80), bool)
    mask[10:13, 5:75] = True  # a 3 px line across (the key's top clearance)
    mask[10:40, 20:22] = True  # a 2 px gap down the image
    kept = vertical_opening(mask, 9)
    assert kept[10:40, 20:22].all()
    assert not kept[10:13, 30:75].any()
