"""The layered peg-in-hole of paper 002 (Lee et al., V-A): a coil (the hole), a through-hole ring, and a peg.

Two Franka Panda arms (`pih.sim.robots.panda`) stand on a common base on either side of the coil, facing each
other across it along x: the task arm holds the peg by its centre, the assist arm holds the ring by its rim.
Each holds its part rigidly: a Franka Hand (0.73 kg) on the flange and the part at its fingertips, the grasp
done once before the trial. The coil is fixed with its axis at x = y = 0. Only the workpieces collide: the peg
with the ring and with the coil (never the ring with the coil, nor any link).

`stage` sets where a trial starts and what success is (`LayeredGoal`):
- `p_phase`: the ring held above the coil (`ring_offset_mm` off its axis), the peg above the ring; success is
  the peg through the ring;
- `d_phase`: the peg already through the ring (paper V-D), both over the coil; success is the peg in the coil
  at depth with the ring still on it;
- `full`: Algorithm 1 from the p_phase start to the d_phase success.
"""

from __future__ import annotations

import math
from functools import partial
from typing import Any, Literal

import mujoco
from pydantic import PositiveFloat, model_validator

from pih.config import Pair, ScenarioSpec, Strict, Vector3
from pih.sim.goal import Goal
from pih.sim.physics import apply_options, set_contact
from pih.sim.robots import panda
from pih.sim.robots.dual_arm import ASSIST, TASK, DualArmLayout, arm_prefix
from pih.sim.scenes import BuiltScene, Scene, SceneFacts, View, hole_views
from pih.sim.scenes.rings import add_box_ring, boxes_for_polygon_error, polygon_error
from pih.sim.sensors import mount_sensors

MM = 1e-3
HAND_MASS_KG = 0.73  # Franka Hand datasheet
HAND_LENGTH_M = 0.1034  # flange to the fingertips' centre (Franka Hand datasheet): where the part is held
# collision bits: the peg meets the coil and the ring; the ring and the coil never meet each other
COIL_BIT, RING_BIT = 1, 2
# a held part's frame is world-aligned (z up) when the flange points down with its x along world x (the task
# arm) or along world -x (the assist arm, which faces it)
FLIP_ABOUT_X = (0.0, 1.0, 0.0, 0.0)
# Only a lip of each bore collides: the peg's edge never reaches past the spiral's 7 mm plus the clearance,
# and narrow boxes there each meet few of the peg's capsules. The rest of each part is there for its mass.
LIP_WIDTH_M = 0.015
PEG_EDGE_SEGMENTS = 72  # capsules round the peg's edge: the chain dips 0.1 mm inside the circle, like the bores
FLIP_ABOUT_Y = (0.0, 0.0, 1.0, 0.0)


class LayeredParams(Strict):
    """Workpieces (paper 002, V-A) and the cell's layout; each unstated value is commented in the YAML."""

    stage: Literal["p_phase", "d_phase", "full"]
    peg_diameter_mm: PositiveFloat = 200.0
    peg_depth_mm: PositiveFloat = 30.0
    peg_mass_kg: PositiveFloat = 1.0
    peg_edge_radius_mm: PositiveFloat = 0.5
    hole_diameter_mm: PositiveFloat = 202.0
    hole_outer_diameter_mm: PositiveFloat = 500.0
    hole_depth_mm: PositiveFloat = 30.0
    ring_thickness_mm: PositiveFloat = 3.0
    ring_mass_kg: PositiveFloat = 1.34
    ring_grip_radius_mm: PositiveFloat = 225.0
    polygon_error_um: PositiveFloat = 100.0
    friction: PositiveFloat = 0.3
    coil_top_mm: PositiveFloat = 100.0
    ring_gap_mm: PositiveFloat = 5.0
    d_phase_ring_gap_mm: PositiveFloat = 1.0
    ring_offset_mm: Pair = (2.12, 2.12)
    approach_gap_mm: PositiveFloat = 2.0
    insertion_depth_mm: PositiveFloat = 10.0
    through_depth_mm: PositiveFloat = 2.0
    task_base_mm: Vector3 = (-550.0, 0.0, 0.0)
    assist_base_mm: Vector3 = (750.0, 0.0, 0.0)

    @model_validator(mode="after")
    def _fits(self) -> LayeredParams:
        if self.hole_diameter_mm <= self.peg_diameter_mm:
            raise ValueError(
                f"hole_diameter_mm ({self.hole_diameter_mm}) must exceed peg_diameter_mm ({self.peg_diameter_mm}) "
                "for a positive clearance"
            )
        if self.hole_outer_diameter_mm <= self.hole_diameter_mm:
            raise ValueError(f"hole_outer_diameter_mm ({self.hole_outer_diameter_mm}) must exceed hole_diameter_mm")
        if not self.hole_diameter_mm / 2 < self.ring_grip_radius_mm < self.hole_outer_diameter_mm / 2:
            raise ValueError(f"ring_grip_radius_mm ({self.ring_grip_radius_mm}) must lie on the ring")
        ring_reach = self.peg_depth_mm - self.d_phase_ring_gap_mm - self.ring_thickness_mm
        if self.insertion_depth_mm >= min(self.hole_depth_mm, ring_reach):
            raise ValueError(
                f"insertion_depth_mm ({self.insertion_depth_mm}) must be less than the coil's depth and leave the "
                f"peg in the ring (peg_depth_mm - d_phase_ring_gap_mm - ring_thickness_mm = {ring_reach:g})"
            )
        return self

    @property
    def radial_clearance_m(self) -> float:
        return (self.hole_diameter_mm - self.peg_diameter_mm) * MM / 2


def hole_boxes(scenario: ScenarioSpec, g: LayeredParams) -> tuple[float, int]:
    """Inner radius of both rings of boxes (the hole radius plus the contact margin) and their box count."""
    hole_r = g.hole_diameter_mm * MM / 2 + scenario.physics.margin_mm * MM
    return hole_r, boxes_for_polygon_error(hole_r, g.polygon_error_um * 1e-6)


class LayeredGoal(Goal):
    """Ground truth of the layered task: the peg against the ring it must pass and the coil it must enter."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, facts: SceneFacts, *, g: LayeredParams) -> None:
        super().__init__(model, data, facts)
        self.g = g
        self._tip = model.site("tip").id
        self._ring = model.site("ring_bottom").id
        self._coil_top = g.coil_top_mm * MM

    def tip_z(self) -> float:
        return float(self.data.site_xpos[self._tip, 2])

    def ring_offset(self) -> tuple[float, float]:
        """The peg axis's offset (m) from the ring's axis."""
        tip, ring = self.data.site_xpos[self._tip], self.data.site_xpos[self._ring]
        return float(tip[0] - ring[0]), float(tip[1] - ring[1])

    def coil_offset(self) -> tuple[float, float]:
        x, y, _ = self.data.site_xpos[self._tip]
        return float(x), float(y)

    def through_ring(self) -> bool:
        """The peg's tip at least `through_depth` below the ring's underside, within the clearance of its axis."""
        below = self.data.site_xpos[self._ring, 2] - self.tip_z()
        return below >= self.g.through_depth_mm * MM - 1e-9 and math.hypot(*self.ring_offset()) <= (
            self.facts.success_radius_m
        )

    def ring_on_peg(self) -> bool:
        """The ring's underside between the peg's tip and top, its axis within the clearance of the peg's."""
        ring_z, tip_z = self.data.site_xpos[self._ring, 2], self.tip_z()
        return tip_z < ring_z < tip_z + self.g.peg_depth_mm * MM and math.hypot(*self.ring_offset()) <= (
            self.facts.success_radius_m
        )

    def in_coil(self) -> bool:
        return self._coil_top - self.tip_z() >= self.facts.insertion_depth_m - 1e-9 and math.hypot(
            *self.coil_offset()
        ) <= (self.facts.success_radius_m)

    def true_offset(self) -> tuple[float, float]:
        return self.ring_offset() if self.g.stage == "p_phase" else self.coil_offset()

    def depth(self) -> float:
        if self.g.stage == "p_phase":
            return float(self.data.site_xpos[self._ring, 2]) + self.g.ring_thickness_mm * MM - self.tip_z()
        return self._coil_top - self.tip_z()

    def is_inserted(self) -> bool:
        return bool(self.through_ring() if self.g.stage == "p_phase" else self.in_coil() and self.ring_on_peg())

    def shortfall(self) -> str:
        if self.g.stage == "p_phase":
            return "it is not through the ring"
        if not self.in_coil():
            return "it is not in the coil at depth, within the clearance"
        return "the ring is no longer on it (the peg went on past the ring)"

    def offsets(self) -> dict[str, tuple[float, float]]:
        return {"ring": self.ring_offset(), "coil": self.coil_offset()}

    def extra_fields(self) -> dict[str, Any]:
        return {
            "through_ring": bool(self.through_ring()),
            "ring_on_peg": bool(self.ring_on_peg()),
            "ring_offset_mm": math.hypot(*self.ring_offset()) / MM,
            "coil_offset_mm": math.hypot(*self.coil_offset()) / MM,
            "coil_depth_mm": (self._coil_top - self.tip_z()) / MM,
        }


def layered_facts(scenario: ScenarioSpec, g: LayeredParams) -> SceneFacts:
    hole_r, boxes = hole_boxes(scenario, g)
    return SceneFacts(
        radial_clearance_m=g.radial_clearance_m,
        polygon_error_m=polygon_error(hole_r, boxes),
        insertion_depth_m=g.insertion_depth_mm * MM,
        surface_z_m=g.coil_top_mm * MM,
        sensor_height_m=g.peg_depth_mm * MM,
        peg_length_m=g.peg_depth_mm * MM,
        hole_radius_m=g.hole_diameter_mm * MM / 2,
    )


def _add_hand(flange: mujoco.MjsBody, name: str) -> mujoco.MjsBody:
    hand = flange.add_body(name=name)
    hand.explicitinertial = True
    hand.mass, hand.ipos = HAND_MASS_KG, [0.0, 0.0, 0.04]
    hand.inertia = [0.003, 0.003, 0.002]  # a 0.2 x 0.06 x 0.08 m block of 0.73 kg, roughly
    return hand


def _no_contact(geom: mujoco.MjsGeom) -> None:
    geom.contype = geom.conaffinity = 0


def _peg_geoms(peg: mujoco.MjsBody, g: LayeredParams) -> list[mujoco.MjsGeom]:
    """The peg, for contact a sleeve with a rounded bottom edge: its wall (a cylinder above the round) and a chain
    of capsules along the edge (vertices on the circle, so the chain never stands proud of the peg's radius).
    The bottom's inside never touches anything: the peg is the bore's size, so whatever it rests on is a
    crescent at its edge.

    A sharp-edged cylinder resting on a ring of boxes meets each box's inner face at the two tips of the
    crescent it rests on, where the engine finds a sideways overlap thinner than the vertical one and reports
    a horizontal contact: a wall microns high that the arm pushes against (DESIGN.md 5). With the edge rounded
    the contact normal turns smoothly from vertical to horizontal as the edge passes over the bore's rim.
    """
    r, depth, edge = g.peg_diameter_mm * MM / 2, g.peg_depth_mm * MM, g.peg_edge_radius_mm * MM
    cylinder = mujoco.mjtGeom.mjGEOM_CYLINDER
    geoms = [
        peg.add_geom(name="peg", type=cylinder, size=[r, (depth - edge) / 2, 0], pos=[0, 0, (depth + edge) / 2],
                     mass=g.peg_mass_kg),
    ]  # fmt: skip
    for i in range(PEG_EDGE_SEGMENTS):
        a, b = (2 * math.pi * k / PEG_EDGE_SEGMENTS for k in (i, i + 1))
        ends = [(r - edge) * math.cos(a), (r - edge) * math.sin(a), edge,
                (r - edge) * math.cos(b), (r - edge) * math.sin(b), edge]  # fmt: skip
        geoms.append(peg.add_geom(name=f"peg_edge_{i}", type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=ends,
                                  size=[edge, 0, 0], mass=0))  # fmt: skip
    return geoms


def build_layered(scenario: ScenarioSpec, g: LayeredParams) -> BuiltScene:
    physics = scenario.physics
    margin = physics.margin_mm * MM
    spec = mujoco.MjSpec()
    spec.modelname = scenario.name
    spec.compiler.degree = False
    apply_options(spec, physics)
    hole_r, boxes = hole_boxes(scenario, g)
    outer_r = g.hole_outer_diameter_mm * MM / 2
    coil_top = g.coil_top_mm * MM

    def contact(bit: int) -> Any:
        def configure(geom: mujoco.MjsGeom) -> None:
            set_contact(geom, physics, friction=g.friction, margin_m=margin)
            geom.contype, geom.conaffinity = bit, 0

        return configure

    coil = spec.worldbody.add_body(name="coil")
    lip_r = hole_r + LIP_WIDTH_M
    coil_bottom = coil_top - g.hole_depth_mm * MM
    add_box_ring(coil, prefix="coil", inner_r=hole_r, width=LIP_WIDTH_M, z_bottom=coil_bottom,
                 thickness=g.hole_depth_mm * MM, boxes=boxes, configure=contact(COIL_BIT))  # fmt: skip
    add_box_ring(coil, prefix="coil_body", inner_r=lip_r, width=outer_r - lip_r, z_bottom=coil_bottom,
                 thickness=g.hole_depth_mm * MM, boxes=boxes, configure=_no_contact)  # fmt: skip
    floor = coil.add_geom(name="coil_floor", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[hole_r, 0.005, 0],
                          pos=[0, 0, coil_top - g.hole_depth_mm * MM - 0.005])  # fmt: skip
    contact(COIL_BIT)(floor)

    task_flange, task_names = panda.add_panda(spec, prefix=arm_prefix(TASK), pos=[v * MM for v in g.task_base_mm])
    assist_flange, assist_names = panda.add_panda(
        spec, prefix=arm_prefix(ASSIST), pos=[v * MM for v in g.assist_base_mm], quat=[0.0, 0.0, 0.0, 1.0]
    )  # turned half a turn about z: the two arms face each other across the coil

    depth = g.peg_depth_mm * MM
    peg = _add_hand(task_flange, "task_hand").add_body(name="peg", pos=[0, 0, HAND_LENGTH_M + depth],
                                                        quat=list(FLIP_ABOUT_X))  # fmt: skip
    for geom in _peg_geoms(peg, g):
        set_contact(geom, physics, friction=g.friction)
        geom.contype, geom.conaffinity = 0, COIL_BIT | RING_BIT
    peg.add_site(name="tip")
    mount_sensors(spec, scenario, "task_wrist", peg, [0.0, 0.0, depth])

    thickness = g.ring_thickness_mm * MM
    grip = g.ring_grip_radius_mm * MM
    # the assist arm faces the task arm, so its flange's x is world -x: the ring's centre lies `grip` along it
    ring = _add_hand(assist_flange, "assist_hand").add_body(name="ring", pos=[grip, 0, HAND_LENGTH_M + thickness],
                                                            quat=list(FLIP_ABOUT_Y))  # fmt: skip
    ring_configure = contact(RING_BIT)

    lip_area, area = lip_r**2 - hole_r**2, outer_r**2 - hole_r**2

    def lip_box(box: mujoco.MjsGeom) -> None:
        ring_configure(box)
        box.mass = g.ring_mass_kg * lip_area / area / boxes

    def body_box(box: mujoco.MjsGeom) -> None:
        _no_contact(box)
        box.mass = g.ring_mass_kg * (1 - lip_area / area) / boxes

    add_box_ring(ring, prefix="ring", inner_r=hole_r, width=LIP_WIDTH_M, z_bottom=0.0, thickness=thickness, boxes=boxes,
                 configure=lip_box)  # fmt: skip
    add_box_ring(ring, prefix="ring_body", inner_r=lip_r, width=outer_r - lip_r, z_bottom=0.0, thickness=thickness,
                 boxes=boxes, configure=body_box)  # fmt: skip
    ring.add_site(name="ring_bottom")

    ring_z = coil_top + (g.d_phase_ring_gap_mm if g.stage == "d_phase" else g.ring_gap_mm) * MM
    peg_z = coil_top + g.approach_gap_mm * MM if g.stage == "d_phase" else ring_z + thickness + g.approach_gap_mm * MM
    ring_xy = (0.0, 0.0) if g.stage == "d_phase" else tuple(v * MM for v in g.ring_offset_mm)
    spec.worldbody.add_site(name="coil_face", pos=[0.0, 0.0, coil_top])  # the fixed coil, as the cell is taught
    spec.worldbody.add_site(name="start_ring", pos=[*ring_xy, ring_z])
    spec.worldbody.add_site(name="start_peg", pos=[*ring_xy, peg_z])

    model = spec.compile()
    layout = DualArmLayout(
        arms={TASK: task_names, ASSIST: assist_names},
        held_sites={TASK: "tip", ASSIST: "ring_bottom"},
        start_sites={TASK: "start_peg", ASSIST: "start_ring"},
        error_moves=(TASK,) if g.stage != "d_phase" else (TASK, ASSIST),
        hole_face_site="coil_face",
    )
    return BuiltScene(spec=spec, model=model, facts=layered_facts(scenario, g), goal=partial(LayeredGoal, g=g),
                      layout=layout)  # fmt: skip


class Layered(Scene):
    """Paper 002's cell: the coil, the ring on the assist arm, the peg on the task arm (see the module docstring)."""

    name = "layered"
    Params = LayeredParams
    robots = ("dual_arm",)
    mounts = ("task_wrist",)

    @classmethod
    def facts(cls, scenario: ScenarioSpec) -> SceneFacts:
        return layered_facts(scenario, LayeredParams.model_validate(scenario.geometry))

    @classmethod
    def views(cls, scenario: ScenarioSpec) -> dict[str, View]:
        """Two bore diameters high around the coil's axis, from -y: the arms stand left and right of the peg, ring
        and coil rather than in front of them; the rim 30 mm high."""
        facts = cls.facts(scenario)
        return hole_views(facts, span_m=4 * facts.hole_radius_m, rim_span_m=30 * MM, azimuth_deg=90.0)

    def build(self, scenario: ScenarioSpec) -> BuiltScene:
        return build_layered(scenario, LayeredParams.model_validate(scenario.geometry))
