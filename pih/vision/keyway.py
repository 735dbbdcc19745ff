"""From corners on the table to the square stage's geometry (paper 000, III-B.2): the outer corners, and the
coarse and fine deflection angles α = 2·arcsin(PQ / 2·OP) and β = 2·arcsin(e1e2 / 2·Oe1).

Angles are counterclockwise seen from above, about the hole axis O. The key's corner Q and the keyway's corner
P are each the outer corner on the clockwise side of their region, so turning by α carries Q onto P.
"""

from __future__ import annotations

import math

import cv2
import numpy as np


def outer_corners(corners_xy: np.ndarray, axis_xy: np.ndarray) -> np.ndarray:
    """The two corners farthest from the axis, clockwise one first (seen from above)."""
    radii = np.hypot(*(corners_xy - axis_xy).T)
    a, b = corners_xy[np.argsort(radii)[-2:]]
    return np.array([a, b]) if _cross(a - axis_xy, b - axis_xy) > 0 else np.array([b, a])


def outer_clockwise_corner(corners_xy: np.ndarray, axis_xy: np.ndarray) -> np.ndarray:
    """Q of a key region, P of a keyway region: the outer corner on the clockwise side."""
    return outer_corners(corners_xy, axis_xy)[0]


def chord_angle(start: np.ndarray, end: np.ndarray, axis_xy: np.ndarray) -> float:
    """Signed angle (rad) that turns `start` onto `end` about the axis: 2·arcsin(chord / 2·radius), the radius
    taken at `end` (OP in the paper's α, Oe1 in its β), its sign from which side of `start` `end` lies."""
    chord = float(np.hypot(*(end - start)))
    radius = float(np.hypot(*(end - axis_xy)))
    magnitude = 2.0 * math.asin(min(1.0, chord / (2.0 * radius)))
    return math.copysign(magnitude, _cross(start - axis_xy, end - axis_xy))


def azimuth(point_xy: np.ndarray, axis_xy: np.ndarray) -> float:
    """Angle (rad) of a point about the axis."""
    dx, dy = point_xy - axis_xy
    return math.atan2(dy, dx)


def vertical_opening(mask: np.ndarray, height_px: int) -> np.ndarray:
    """Keep what is at least `height_px` tall along the image's columns: a gap between the key's side and the
    keyway's wall runs radially (up the bottom camera's image), while the key's top clearance in the keyway is
    a thin bright line across it that would otherwise join the gap into an L."""
    kernel = np.ones((height_px, 1), np.uint8)
    return cv2.morphologyEx(mask.astype(np.uint8), cv2.MORPH_OPEN, kernel).astype(bool)


def _cross(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])
