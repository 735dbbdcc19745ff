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


Box = tuple[tuple[float, float], tuple[float, float], float]  # footprint: centre (x, y), half sizes, angle about z


def add_box_ring(
    body: mujoco.MjsBody,
    *,
    prefix: str,
    inner_r: float,
    width: float,
    z_bottom: float,
    thickness: float,
    boxes: int,
    configure: Callable[[mujoco.MjsGeom], None],
    keep: Callable[[Box], bool] | None = None,
) -> None:
    """`boxes` boxes `width` wide whose inner faces form the N-gon of apothem `inner_r`, overlapping at their outer
    corners; `keep` may leave some out (a keyway's slot)."""
    half_radial = width / 2
    half_tangential = (inner_r + width) * math.tan(math.pi / boxes)
    centre = inner_r + half_radial
    for i in range(boxes):
        angle = 2 * math.pi * i / boxes
        box = ((centre * math.cos(angle), centre * math.sin(angle)), (half_radial, half_tangential), angle)
        if keep is not None and not keep(box):
            continue
        geom = body.add_geom(
            name=f"{prefix}_{i}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[half_radial, half_tangential, thickness / 2],
            pos=[*box[0], z_bottom + thickness / 2],
            quat=[math.cos(angle / 2), 0, 0, math.sin(angle / 2)],
        )
        configure(geom)
