"""A round peg over a fixed plate with a round through-hole: the keyed-peg paper's circular stage, no key."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
from pydantic import Field, PositiveFloat, ValidationInfo, field_validator

from pih.config import PhysicsSpec, ScenarioSpec, Strict
from pih.sim.physics import apply_options, set_contact
from pih.sim.robots import carriage
from pih.sim.scenes import BuiltScene, Scene, SceneFacts, View, hole_views
from pih.sim.scenes.rings import add_box_ring, boxes_for_polygon_error, polygon_error
from pih.sim.sensors import mount_sensors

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


@dataclass(frozen=True)
class Slot:
    """A rectangular gap cut into the plate along +x: the keyway (half-width and reach from the axis, m)."""

    half_width_m: float
    reach_m: float


def build_round_scene(
    scenario: ScenarioSpec,
    g: RoundPegParams,
    *,
    slot: Slot | None = None,
    add_to_peg: Callable[[mujoco.MjSpec, mujoco.MjsBody], None] | None = None,
    prepare: Callable[[mujoco.MjSpec], None] | None = None,
    finish: Callable[[mujoco.MjSpec], None] | None = None,
    facts: SceneFacts | None = None,
) -> BuiltScene:
    """Plate with a polygonal hole (and optional keyway slot), peg on the carriage, compiled.

    A scene built on this one may `prepare` the empty spec (materials, lights), add to the peg body
    (`add_to_peg`: a key, a joint, a camera), `finish` the spec before it compiles, and state its own `facts`.
    """
    physics = scenario.physics
    margin = physics.margin_mm * MM
    spec = mujoco.MjSpec()
    spec.modelname = scenario.name
    apply_options(spec, physics)
    if prepare is not None:
        prepare(spec)

    hole_r, boxes = hole_polygon(scenario, g)
    add_plate(spec, g, physics, hole_r=hole_r, boxes=boxes, margin=margin, slot=slot)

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
    if add_to_peg is not None:
        add_to_peg(spec, peg)
    peg.add_site(name="tip", pos=[0, 0, 0])
    mount_sensors(spec, scenario, "wrist", peg, [0, 0, length])
    if finish is not None:
        finish(spec)
    return compile_scene(spec, scenario, facts or polygon_facts(scenario, g, sensor_height_m=length))


def hole_polygon(scenario: ScenarioSpec, g: RoundPegParams) -> tuple[float, int]:
    """The ring's inner radius (the hole radius plus the contact margin) and its number of boxes."""
    hole_r = g.hole_diameter_mm * MM / 2 + scenario.physics.margin_mm * MM
    return hole_r, max(g.min_boxes, boxes_for_polygon_error(hole_r, g.polygon_error_um * 1e-6))


def polygon_facts(scenario: ScenarioSpec, g: RoundPegParams, *, sensor_height_m: float) -> SceneFacts:
    """The facts of a peg over a polygonal hole, plate top at z = 0."""
    hole_r, boxes = hole_polygon(scenario, g)
    return SceneFacts(
        radial_clearance_m=(g.hole_diameter_mm - g.peg_diameter_mm) * MM / 2,
        polygon_error_m=polygon_error(hole_r, boxes),
        insertion_depth_m=g.insertion_depth_mm * MM,
        surface_z_m=0.0,
        sensor_height_m=sensor_height_m,
        peg_length_m=g.peg_length_mm * MM,
        hole_radius_m=g.hole_diameter_mm * MM / 2,
    )


def compile_scene(spec: mujoco.MjSpec, scenario: ScenarioSpec, facts: SceneFacts) -> BuiltScene:
    """Add the carriage's drives and compile."""
    model = carriage.compile_with_drives(spec, carriage.CarriageParams.model_validate(scenario.robot.params))
    return BuiltScene(spec=spec, model=model, facts=facts)


def add_plate(
    spec: mujoco.MjSpec,
    g: RoundPegParams,
    physics: PhysicsSpec,
    *,
    hole_r: float,
    boxes: int,
    margin: float,
    slot: Slot | None,
    contact: Callable[[mujoco.MjsGeom, float], None] | None = None,
) -> None:
    """The plate: a ring of boxes whose inner faces form the hole polygon, less any keyway slot.

    `contact` sets a geom's contact parameters (default: the preset's, with the scene's friction).
    """
    half_radial = g.ring_width_mm * MM / 2
    outer_r = hole_r + 2 * half_radial
    half_thick = g.plate_thickness_mm * MM / 2
    plate = spec.worldbody.add_body(name="plate")

    def configure(geom: mujoco.MjsGeom) -> None:
        if contact is None:
            set_contact(geom, physics, friction=g.friction, margin_m=margin)
        else:
            contact(geom, margin)

    def add_box(name: str, centre: tuple[float, float], half: tuple[float, float], angle: float) -> None:
        configure(plate.add_geom(
            name=name,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[half[0], half[1], half_thick],
            pos=[centre[0], centre[1], -half_thick],
            quat=[math.cos(angle / 2), 0, 0, math.sin(angle / 2)],
        ))  # fmt: skip

    add_box_ring(plate, prefix="ring", inner_r=hole_r, width=2 * half_radial, z_bottom=-2 * half_thick,
                 thickness=2 * half_thick, boxes=boxes, configure=configure,
                 keep=None if slot is None else lambda box: not _overlaps_slot(*box, slot))  # fmt: skip
    if slot is not None:
        # walls: their inner faces are the slot's sides, starting where those sides meet the bore
        wall_from = math.sqrt(hole_r**2 - slot.half_width_m**2)
        width = 5e-3  # reaches past the first remaining ring box; x >= wall_from, |y| >= w never enters the bore
        for side, sign in (("left", 1), ("right", -1)):
            centre = ((wall_from + outer_r) / 2, sign * (slot.half_width_m + width / 2))
            add_box(f"keyway_{side}", centre, ((outer_r - wall_from) / 2, width / 2), 0.0)
        bottom = ((slot.reach_m + outer_r) / 2, 0.0)
        add_box("keyway_bottom", bottom, ((outer_r - slot.reach_m) / 2, slot.half_width_m + width), 0.0)


def _overlaps_slot(centre: tuple[float, float], half: tuple[float, float], angle: float, slot: Slot) -> bool:
    """Whether a rotated box's footprint meets the slot rectangle [0, reach] × [-w, w] (separating axes)."""
    c, s = math.cos(angle), math.sin(angle)
    box_axes = ((c, s), (-s, c))
    box = [
        (centre[0] + i * half[0] * c - j * half[1] * s, centre[1] + i * half[0] * s + j * half[1] * c)
        for i in (-1, 1)
        for j in (-1, 1)
    ]
    rect = [(x, y) for x in (0.0, slot.reach_m) for y in (-slot.half_width_m, slot.half_width_m)]
    for axis in ((1.0, 0.0), (0.0, 1.0), *box_axes):
        a = [p[0] * axis[0] + p[1] * axis[1] for p in box]
        b = [p[0] * axis[0] + p[1] * axis[1] for p in rect]
        if max(a) <= min(b) or max(b) <= min(a):
            return False
    return True


class RoundPeg(Scene):
    """Cylindrical peg on the carriage above a plate whose hole is a ring of boxes (MuJoCo is convex-only).

    The boxes' inner faces sit at the hole radius plus the contact margin, so contacts, which start at the
    margin, act at the nominal radius. The plate top is z = 0; the peg tip starts above it.
    """

    name = "round_peg"
    Params = RoundPegParams

    @classmethod
    def facts(cls, scenario: ScenarioSpec) -> SceneFacts:
        g = RoundPegParams.model_validate(scenario.geometry)
        return polygon_facts(scenario, g, sensor_height_m=g.peg_length_mm * MM)

    @classmethod
    def views(cls, scenario: ScenarioSpec) -> dict[str, View]:
        """1.75 hole diameters high around the hole (the plate's ring and the peg's lower end); the rim 10 mm high:
        the sub-millimetre offsets and the drop into the hole."""
        facts = cls.facts(scenario)
        return hole_views(facts, span_m=3.5 * facts.hole_radius_m, rim_span_m=10 * MM)

    def build(self, scenario: ScenarioSpec) -> BuiltScene:
        return build_round_scene(scenario, RoundPegParams.model_validate(scenario.geometry))
