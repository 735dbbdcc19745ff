"""The robot side every planar scene shares: a carriage on x/y/z slides that carries the peg.

In the plane the carriage is a stiff position servo with velocity feed-forward (a position actuator
plus a velocity actuator per axis). Along the insertion axis it is force-controlled: a motor gives the
press force and a damper sets the free approach speed (force / damping), so contact starts gently and
a peg over the hole falls in at a bounded speed. Gravity is compensated, as a robot holding a tool does;
the wrist sensor still feels the peg's weight, which the rig tares away.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco

from pih.spec import RigSpec

CARRIAGE = "carriage"
SLIDES = ("x", "y", "z")
SERVO = {"x": "servo_x", "y": "servo_y"}
FEED = {"x": "feed_x", "y": "feed_y"}
AXIAL_DAMPER = "damp_z"
PRESS = "press_z"
FT_SITE = "ft"
FT_FORCE = "ft_force"
FT_TORQUE = "ft_torque"
TILT = {"x": "tilt_x", "y": "tilt_y"}
TILT_SERVO = {"x": "servo_tilt_x", "y": "servo_tilt_y"}
SPIN = "spin"
SPIN_DRIVE = "drive_spin"
CARRIAGE_MASS_KG = 0.5
WRIST = "wrist"
TILT_STIFFNESS_NM_PER_RAD = 2000.0  # a robot wrist holding its pose: stiff next to any flexible joint it carries
SPIN_DAMPING_NMS_PER_RAD = 0.2  # the palm's speed loop: with the rotor's inertia, a 1 ms time constant
SPIN_ARMATURE_KG_M2 = 2e-4  # a geared servo's rotor inertia seen at the palm (gear² × rotor): it, not the
# 6e-6 kg·m² peg, sets how the palm answers a torque; without it the speed loop chattered the contact
SPIN_TORQUE_LIMIT_NM = 0.3  # a small gripper servo stalls here: a jammed peg is not wrenched at kN


def add_carriage(spec: mujoco.MjSpec) -> mujoco.MjsBody:
    """The carriage on three slides; its origin is the peg tip's mount, so the slides' qpos is the tip position."""
    body = spec.worldbody.add_body(name=CARRIAGE, pos=[0.0, 0.0, 0.0])
    body.gravcomp = 1.0
    body.add_geom(
        type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.005, 0, 0], contype=0, conaffinity=0, mass=CARRIAGE_MASS_KG
    )
    for name, axis in zip(SLIDES, ((1, 0, 0), (0, 1, 0), (0, 0, 1)), strict=True):
        body.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=list(axis))
    return body


def add_wrist(spec: mujoco.MjSpec, carriage: mujoco.MjsBody) -> mujoco.MjsBody:
    """A wrist that tilts the tool about the carriage origin (the peg tip's mount): two position-held hinges."""
    body = carriage.add_body(name=WRIST)
    body.gravcomp = 1.0
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.005, 0, 0], contype=0, conaffinity=0, mass=0.1)
    for axis, vector in (("x", (1, 0, 0)), ("y", (0, 1, 0))):
        body.add_joint(name=TILT[axis], type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(vector))
    return body


def add_wrist_sensor(spec: mujoco.MjSpec, body: mujoco.MjsBody, *, pos: list[float]) -> None:
    """A force and a torque sensor at the wrist site on `body` (the peg side of the wrist)."""
    body.add_site(name=FT_SITE, pos=pos)
    for name, kind in (
        (FT_FORCE, mujoco.mjtSensor.mjSENS_FORCE),
        (FT_TORQUE, mujoco.mjtSensor.mjSENS_TORQUE),
    ):
        spec.add_sensor(name=name, type=kind, objtype=mujoco.mjtObj.mjOBJ_SITE, objname=FT_SITE)


@dataclass(frozen=True)
class DriveGains:
    stiffness: float
    damping: float
    axial_damping: float


def compile_with_drives(spec: mujoco.MjSpec, rig: RigSpec) -> tuple[mujoco.MjModel, DriveGains]:
    """Add the actuators, with the servo damping set from the moving mass for the asked damping ratio."""
    mass = float(spec.compile().body(CARRIAGE).subtreemass[0])
    gains = DriveGains(
        stiffness=rig.servo_stiffness_n_per_m,
        damping=2.0 * rig.servo_damping_ratio * math.sqrt(rig.servo_stiffness_n_per_m * mass),
        axial_damping=rig.axial_damping_n_s_per_m,
    )
    for axis in ("x", "y"):
        spec.add_actuator(name=SERVO[axis], target=axis, trntype=mujoco.mjtTrn.mjTRN_JOINT).set_to_position(
            kp=gains.stiffness
        )
        spec.add_actuator(name=FEED[axis], target=axis, trntype=mujoco.mjtTrn.mjTRN_JOINT).set_to_velocity(
            kv=gains.damping
        )
    spec.add_actuator(name=AXIAL_DAMPER, target="z", trntype=mujoco.mjtTrn.mjTRN_JOINT).set_to_velocity(
        kv=gains.axial_damping
    )
    spec.add_actuator(name=PRESS, target="z", trntype=mujoco.mjtTrn.mjTRN_JOINT).set_to_motor()
    joints = {j.name for j in spec.joints}
    if TILT["x"] in joints:
        for axis in ("x", "y"):
            actuator = spec.add_actuator(name=TILT_SERVO[axis], target=TILT[axis], trntype=mujoco.mjtTrn.mjTRN_JOINT)
            actuator.set_to_position(kp=TILT_STIFFNESS_NM_PER_RAD, dampratio=1.0)
    if SPIN in joints:
        drive = spec.add_actuator(name=SPIN_DRIVE, target=SPIN, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        drive.set_to_velocity(kv=SPIN_DAMPING_NMS_PER_RAD)
        drive.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        drive.forcerange = [-SPIN_TORQUE_LIMIT_NM, SPIN_TORQUE_LIMIT_NM]
    return spec.compile(), gains
