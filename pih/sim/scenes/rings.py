"""Holes as rings of boxes (MuJoCo collides convex shapes only): how many boxes, and building the ring."""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco


def boxes_for_polygon_error(radius_m: float, error_m: float, *, multiple_of: int = 8) -> int:
    """Fewest boxes whose N-gon (apothem = radius) stays within `error_m` of the circle at its corners.

    The corner of an N-gon with apothem r lies at r / cos(π/N); N is rounded up to a multiple of 8 so the
    ring is symmetric about both axes and both diagonals.
    """
    n = math.ceil(math.pi / math.acos(radius_m / (radius_m + error_m)))
    return multiple_of * math.ceil(n / multiple_of)


def polygon_error(radius_m: float, boxes: int) -> float:
    return radius_m * (1.0 / math.cos(math.pi / boxes) - 1.0)


def add_box_ring(
    body: mujoco.MjsBody,
    *,
    prefix: str,
    inner_r: float,
    outer_r: float,
    z_bottom: float,
    thickness: float,
    boxes: int,
    configure: Callable[[mujoco.MjsGeom], None],
) -> None:
    """`boxes` boxes whose inner faces form the N-gon of apothem `inner_r`, overlapping at their outer corners."""
    half_radial = (outer_r - inner_r) / 2
    half_tangential = outer_r * math.tan(math.pi / boxes)
    centre = inner_r + half_radial
    for i in range(boxes):
        angle = 2 * math.pi * i / boxes
        geom = body.add_geom(
            name=f"{prefix}_{i}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[half_radial, half_tangential, thickness / 2],
            pos=[centre * math.cos(angle), centre * math.sin(angle), z_bottom + thickness / 2],
            quat=[math.cos(angle / 2), 0, 0, math.sin(angle / 2)],
        )
        configure(geom)
