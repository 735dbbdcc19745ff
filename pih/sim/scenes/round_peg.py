"""A round peg over a fixed plate with a round through-hole: the keyed-peg paper's circular stage, no key."""

from __future__ import annotations

import math

import mujoco
from pydantic import Field, PositiveFloat, ValidationInfo, field_validator

from pih.sim import carriage
from pih.sim.physics import apply_options, set_contact
from pih.sim.scenes import BuiltScene, Scene, SceneFacts
from pih.spec import ScenarioSpec, Strict

MM = 1e-3


class RoundPegParams(Strict):
    peg_diameter_mm: PositiveFloat
    hole_diameter_mm: PositiveFloat
    peg_length_mm: PositiveFloat = 100.0
    peg_density_kg_m3: PositiveFloat = 7850.0
    plate_thickness_mm: PositiveFloat = 20.0
    ring_width_mm: PositiveFloat = 10.0
    polygon_error_um: PositiveFloat = 10.0
    friction: PositiveFloat = 0.3
    insertion_depth_mm: PositiveFloat = 2.0
    min_boxes: int = Field(default=8, ge=8)

    @field_validator("hole_diameter_mm")
    @classmethod
    def _positive_clearance(cls, hole: float, info: ValidationInfo) -> float:
        peg = info.data.get("peg_diameter_mm")
        if peg is not None and hole <= peg:
            raise ValueError(
                f"the hole must be wider than the peg for a positive clearance; "
                f"peg_diameter_mm is {peg}, radial clearance would be {(hole - peg) / 2:g} mm"
            )
        return hole

    @field_validator("insertion_depth_mm")
    @classmethod
    def _depth_within_peg(cls, depth: float, info: ValidationInfo) -> float:
        length = info.data.get("peg_length_mm")
        if length is not None and depth >= length:
            raise ValueError(f"must be shorter than the peg (peg_length_mm is {length})")
        return depth


def boxes_for_polygon_error(radius_m: float, error_m: float, *, multiple_of: int = 8) -> int:
    """Fewest boxes whose N-gon (apothem = radius) stays within `error_m` of the circle at its corners.

    The corner of an N-gon with apothem r lies at r / cos(π/N); N is rounded up to a multiple of 8 so the
    ring is symmetric about both axes and both diagonals.
    """
    n = math.ceil(math.pi / math.acos(radius_m / (radius_m + error_m)))
    return multiple_of * math.ceil(n / multiple_of)


def polygon_error(radius_m: float, boxes: int) -> float:
    return radius_m * (1.0 / math.cos(math.pi / boxes) - 1.0)


class RoundPeg(Scene):
    """Cylindrical peg on the rig's carriage above a plate whose hole is a ring of boxes (MuJoCo is convex-only).

    The boxes' inner faces sit at the hole radius plus the contact margin, so contacts, which start at the
    margin, act at the nominal radius. The plate top is z = 0; the peg tip starts above it.
    """

    name = "round_peg"
    Params = RoundPegParams

    def build(self, scenario: ScenarioSpec) -> BuiltScene:
        g = RoundPegParams.model_validate(scenario.geometry)
        physics = scenario.physics
        margin = physics.margin_mm * MM
        spec = mujoco.MjSpec()
        spec.modelname = scenario.name
        apply_options(spec, physics)

        hole_r = g.hole_diameter_mm * MM / 2 + margin
        boxes = max(g.min_boxes, boxes_for_polygon_error(hole_r, g.polygon_error_um * 1e-6))
        self._add_plate(spec, g, physics, hole_r=hole_r, boxes=boxes, margin=margin)

        body = carriage.add_carriage(spec)
        peg = body.add_body(name="peg")
        peg.gravcomp = 1.0
        length = g.peg_length_mm * MM
        geom = peg.add_geom(
            name="peg",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[g.peg_diameter_mm * MM / 2, length / 2, 0],
            pos=[0, 0, length / 2],
            density=g.peg_density_kg_m3,
        )
        set_contact(geom, physics, friction=g.friction)
        peg.add_site(name="tip", pos=[0, 0, 0])
        carriage.add_wrist_sensor(spec, peg, pos=[0, 0, length])

        model, gains = carriage.compile_with_drives(spec, scenario.rig)
        facts = SceneFacts(
            radial_clearance_m=(g.hole_diameter_mm - g.peg_diameter_mm) * MM / 2,
            polygon_error_m=polygon_error(hole_r, boxes),
            insertion_depth_m=g.insertion_depth_mm * MM,
            surface_z_m=0.0,
            sensor_height_m=length,
        )
        return BuiltScene(spec=spec, model=model, facts=facts, gains=gains)

    @staticmethod
    def _add_plate(spec: mujoco.MjSpec, g: RoundPegParams, physics, *, hole_r: float, boxes: int, margin: float):
        half_radial = g.ring_width_mm * MM / 2
        outer_r = hole_r + 2 * half_radial
        half_tangential = outer_r * math.tan(math.pi / boxes)  # overlap at the outer corners
        half_thick = g.plate_thickness_mm * MM / 2
        plate = spec.worldbody.add_body(name="plate")
        for i in range(boxes):
            angle = 2 * math.pi * i / boxes
            centre = hole_r + half_radial
            geom = plate.add_geom(
                name=f"ring_{i}",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[half_radial, half_tangential, half_thick],
                pos=[centre * math.cos(angle), centre * math.sin(angle), -half_thick],
                quat=[math.cos(angle / 2), 0, 0, math.sin(angle / 2)],
            )
            set_contact(geom, physics, friction=g.friction, margin_m=margin)
