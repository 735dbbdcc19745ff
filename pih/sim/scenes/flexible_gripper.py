"""The CaR paper's gripper (paper 001, II-A): a peg held through a 6-DOF flexible joint and a rotating palm.

Chain from the robot: carriage (x, y, z) → wrist (tilt about the peg tip) → F/T sensor → 95.7 mm → flexible
joint (six spring-damper joints with the paper's stiffness K) → 55.7 mm → palm (turns without limit about
the peg axis) → peg. The sensor is on the robot side of the flexible joint, so it feels the joint's load.
Everything beyond the joint keeps its weight (it loads the joint: the vertical and horizontal set-ups differ
there); the robot side is gravity-compensated.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

import mujoco
import numpy as np
from pydantic import Field, PositiveFloat

from pih.config import AsTuple, ScenarioSpec
from pih.sim.physics import apply_options, set_contact
from pih.sim.robots import carriage
from pih.sim.scenes import BuiltScene, Scene, SceneFacts, View, hole_views
from pih.sim.scenes.round_peg import RoundPegParams, add_plate, compile_scene, hole_polygon, polygon_facts
from pih.sim.sensors import mount_sensors

MM = 1e-3
FLEX_JOINTS = ("flex_x", "flex_y", "flex_z", "flex_rx", "flex_ry", "flex_rz")
# Horizontal: gravity across the insertion axis along the joint's x, its stiffer lateral pair (k_fx = 3.62 N/mm,
# k_my = 6.00 N·m/rad): paper 001 (II-A, IV) says the joint was arranged for horizontal use, and along y the
# tool's weight alone would tip the peg 3° and sag its tip 7 mm.
GRAVITY = {"vertical": (0.0, 0.0, -9.81), "horizontal": (-9.81, 0.0, 0.0)}


class FlexibleGripperParams(RoundPegParams):
    peg_diameter_mm: PositiveFloat = 16.0
    hole_diameter_mm: PositiveFloat = 16.1
    peg_length_mm: PositiveFloat = 50.0
    ring_width_mm: PositiveFloat = 15.0
    insertion_depth_mm: PositiveFloat = 5.0
    hole: bool = True
    orientation: Literal["vertical", "horizontal"] = "vertical"
    condim: Literal[3, 4, 6] = 3
    torsional_friction_m: float = Field(default=0.0, ge=0)
    stiffness_n_per_mm: Annotated[tuple[PositiveFloat, PositiveFloat, PositiveFloat], AsTuple] = (3.62, 0.828, 7.15)
    stiffness_nm_per_rad: Annotated[tuple[PositiveFloat, PositiveFloat, PositiveFloat], AsTuple] = (1.84, 6.00, 3.41)
    joint_damping_ratio: PositiveFloat = 0.2
    sensor_to_joint_mm: PositiveFloat = 95.7
    joint_to_palm_mm: PositiveFloat = 55.7
    actuator_mass_kg: PositiveFloat = 0.3


class FlexibleGripper(Scene):
    """16 mm peg on the flexible-joint gripper over a plate with a 16.1 mm hole (or a flat floor).

    `orientation: horizontal` turns gravity across the insertion axis (the hole's axis stays the model's z).
    """

    name = "flexible_gripper"
    Params = FlexibleGripperParams
    features = frozenset({"tilt", "spin"})

    @classmethod
    def facts(cls, scenario: ScenarioSpec) -> SceneFacts:
        g = FlexibleGripperParams.model_validate(scenario.geometry)
        return polygon_facts(scenario, g, sensor_height_m=_heights(g)[2])

    @classmethod
    def views(cls, scenario: ScenarioSpec) -> dict[str, View]:
        """60 mm around a point 10 mm over the hole: the peg's lower end over the whole ±4 mm of paper 001's starts,
        tilted up to 5 degrees, and the plate around the hole; the rim 8 mm high."""
        return hole_views(cls.facts(scenario), span_m=60 * MM, rim_span_m=8 * MM, above_m=10 * MM)

    def build(self, scenario: ScenarioSpec) -> BuiltScene:
        g = FlexibleGripperParams.model_validate(scenario.geometry)
        physics = scenario.physics
        margin = physics.margin_mm * MM
        spec = mujoco.MjSpec()
        spec.modelname = scenario.name
        apply_options(spec, physics)
        spec.option.gravity = list(GRAVITY[g.orientation])

        def contact(geom: mujoco.MjsGeom, margin_m: float = 0.0) -> None:
            set_contact(geom, physics, friction=g.friction, margin_m=margin_m)
            geom.condim = g.condim
            geom.friction = [g.friction, g.torsional_friction_m, 0.0001]

        hole_r, boxes = hole_polygon(scenario, g)
        if g.hole:
            add_plate(spec, g, physics, hole_r=hole_r, boxes=boxes, margin=margin, slot=None, contact=contact)
        else:
            floor = spec.worldbody.add_body(name="plate")
            half = g.ring_width_mm * MM * 4
            contact(floor.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_BOX, size=[half, half, 0.01],
                                   pos=[0, 0, -0.01]), margin)  # fmt: skip

        length = g.peg_length_mm * MM
        palm_z, joint_z, sensor_z = _heights(g)
        wrist = carriage.add_wrist(spec, carriage.add_carriage(spec))
        sensor = wrist.add_body(name="sensor", pos=[0, 0, sensor_z])
        sensor.gravcomp = 1.0
        sensor.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.005, 0, 0], contype=0, conaffinity=0, mass=0.05)
        mount_sensors(spec, scenario, "wrist", sensor, [0, 0, 0])

        gripper = sensor.add_body(name="gripper", pos=[0, 0, joint_z - sensor_z])
        gripper.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.02, 0.02, 0.015], contype=0, conaffinity=0,
                         mass=g.actuator_mass_kg)  # fmt: skip
        stiffness = [k * 1e3 for k in g.stiffness_n_per_mm] + list(g.stiffness_nm_per_rad)
        kinds = [mujoco.mjtJoint.mjJNT_SLIDE] * 3 + [mujoco.mjtJoint.mjJNT_HINGE] * 3
        for name, kind, axis, k in zip(FLEX_JOINTS, kinds, np.vstack([np.eye(3), np.eye(3)]), stiffness, strict=True):
            joint = gripper.add_joint(name=name, type=kind, axis=list(axis))
            joint.stiffness = [k, 0, 0]

        palm = gripper.add_body(name="palm", pos=[0, 0, palm_z - joint_z])
        spin = palm.add_joint(name=carriage.SPIN, type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])
        spin.armature = carriage.SPIN_ARMATURE_KG_M2
        palm.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.012, 0.005, 0], pos=[0, 0, 0.005],
                      contype=0, conaffinity=0, mass=0.05)  # fmt: skip
        peg = palm.add_geom(name="peg", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                            size=[g.peg_diameter_mm * MM / 2, length / 2, 0], pos=[0, 0, -length / 2],
                            density=g.peg_density_kg_m3)  # fmt: skip
        contact(peg)
        palm.add_site(name="tip", pos=[0, 0, -length])
        _set_joint_damping(spec, stiffness, g.joint_damping_ratio)

        return compile_scene(spec, scenario, polygon_facts(scenario, g, sensor_height_m=sensor_z))


def _heights(g: FlexibleGripperParams) -> tuple[float, float, float]:
    """Palm, flexible joint and F/T sensor above the peg tip (m)."""
    palm_z = g.peg_length_mm * MM
    joint_z = palm_z + g.joint_to_palm_mm * MM
    return palm_z, joint_z, joint_z + g.sensor_to_joint_mm * MM


def _set_joint_damping(spec: mujoco.MjSpec, stiffness: list[float], ratio: float) -> None:
    """Damping c = 2ζ√(k·M) per flexible joint, M the joint's own diagonal of the mass matrix at rest."""
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    for name, k in zip(FLEX_JOINTS, stiffness, strict=True):
        dof = model.joint(name).dofadr[0]
        next(j for j in spec.joints if j.name == name).damping = [2 * ratio * math.sqrt(k * full[dof, dof]), 0, 0]
