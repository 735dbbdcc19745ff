"""A Franka Emika Panda 7-DOF arm, built with `mujoco.MjSpec`, to be mounted (twice) in a dual-arm scene.

Kinematics are the manufacturer's modified (Craig) DH parameters, Franka documentation "Robot and interface
specifications": body i sits at (a, -d sin(alpha), d cos(alpha)) in body i-1, rotated by alpha about x, and
turns about its own z, so every link frame is the DH frame. Joint, velocity and torque limits are the same
page's datasheet values. Dynamics (mass, centre of mass, inertia about the centre of mass, in the link's DH
frame) are Gaz, Cognetti, Oliva, Robuffo Giordano, De Luca, "Dynamic Identification of the Franka Emika Panda
Robot With Retrieval of Feasible Parameters Using Penalty-Based Optimization", IEEE RA-L 4(4), 2019; every
identified inertia is physically valid (positive definite, triangle inequality), so none was changed.

Each joint has a torque motor: the Panda is driven here through its torque interface. The link capsules only
show where the arm is: they never collide (only the workpieces do, as the scene sets). `ArmIndex` resolves
one arm's addresses by name once after compiling; `solve_ik` places its flange (or a held point) at a pose.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

JOINTS = 7
# (a m, d m, alpha rad) of joints 1-7, then the flange: Franka's modified DH table
_DH = (
    (0.0, 0.333, 0.0),
    (0.0, 0.0, -math.pi / 2),
    (0.0, 0.316, math.pi / 2),
    (0.0825, 0.0, math.pi / 2),
    (-0.0825, 0.384, -math.pi / 2),
    (0.0, 0.0, math.pi / 2),
    (0.088, 0.0, math.pi / 2),
)
_FLANGE_DH = (0.0, 0.107, 0.0)
# Gaz et al. 2019, joints 1-7: the identified friction τ_f(q̇) = φ1/(1+exp(-φ2(q̇+φ3))) - φ1/(1+exp(-φ2 φ3)) (N·m),
# as the authors publish it (github.com/marcocognetti/FrankaEmikaPandaDynModel, franka_model.h)
FRICTION_PHI1 = (0.54615, 0.87224, 0.64068, 1.2794, 0.83904, 0.30301, 0.56489)
FRICTION_PHI2 = (5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336)
FRICTION_PHI3 = (0.039533, 0.025882, -0.04607, 0.036194, 0.026226, -0.021047, 0.0035526)


def friction_torque(qd: np.ndarray) -> np.ndarray:
    """Gaz et al.'s identified joint friction at joint velocities `qd` (rad/s; any number of arms of 7 joints, one
    after another): the torque a motor spends on friction, zero at rest."""
    arms = len(qd) // JOINTS
    phi1, phi2, phi3 = (np.tile(np.asarray(v), arms) for v in (FRICTION_PHI1, FRICTION_PHI2, FRICTION_PHI3))
    return phi1 / (1 + np.exp(-phi2 * (qd + phi3))) - phi1 / (1 + np.exp(-phi2 * phi3))


# Gaz et al. 2019, links 1-7: mass kg, centre of mass m, inertia kg·m² about it (Ixx, Iyy, Izz, Ixy, Ixz, Iyz)
_INERTIALS = (
    (4.970684, (0.003875, 0.002081, -0.04762), (0.70337, 0.70661, 0.0091170, -0.00013900, 0.0067720, 0.019169)),
    (0.646926, (-0.003141, -0.02872, 0.003495), (0.0079620, 0.028110, 0.025995, -0.0039250, 0.010254, 0.00070400)),
    (3.228604, (0.027518, 0.039252, -0.066502), (0.037242, 0.036155, 0.010830, -0.0047610, -0.011396, -0.012805)),
    (3.587895, (-0.05317, 0.104419, 0.027454), (0.025853, 0.019552, 0.028323, 0.0077960, -0.0013320, 0.0086410)),
    (1.225946, (-0.011953, 0.041065, -0.038437), (0.035549, 0.029474, 0.0086270, -0.0021170, -0.0040370, 0.00022900)),
    (1.666555, (0.060149, -0.014117, -0.010517), (0.0019640, 0.0043540, 0.0054330, 0.00010900, -0.0011580, 0.00034100)),
    (0.735522, (0.010517, -0.004252, 0.061597), (0.012516, 0.010027, 0.0048150, -0.00042800, -0.0011960, -0.00074100)),
)
JOINT_RANGES_RAD = (
    (-2.8973, 2.8973),
    (-1.7628, 1.7628),
    (-2.8973, 2.8973),
    (-3.0718, -0.0698),
    (-2.8973, 2.8973),
    (-0.0175, 3.7525),
    (-2.8973, 2.8973),
)
VELOCITY_LIMITS_RAD_S = (2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100)  # MuJoCo does not enforce these
TORQUE_LIMITS_NM = (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)
READY_POSTURE_RAD = (0.0, -math.pi / 4, 0.0, -3 * math.pi / 4, 0.0, math.pi / 2, math.pi / 4)
JOINT_DAMPING_NMS_PER_RAD = 0.1  # residual viscous loss the torque loop leaves: 0.2 N·m at full speed, <2% of 12 N·m
JOINT_FRICTION_NM = 0.05  # residual Coulomb friction: ~5-15% of Gaz et al.'s 0.3-1.3 N·m before compensation
JOINT_ARMATURE_KG_M2 = 0.1  # reflected rotor inertia, (gear ~100)² × rotor ~1e-5 kg·m²; MuJoCo Menagerie's Panda too
_LINK_RADIUS_M = 0.06  # the capsules only show the links: the Panda's links are about 12 cm across
_VISUAL_GROUP = 1
_IK_DAMPING = 0.05  # damped least squares' lambda (m or rad): bounds steps near singular postures
_IK_NULL_GAIN = 0.5  # fraction of the way back toward q_rest per iteration, within the null space
_IK_MAX_STEP_RAD = 0.3  # largest joint change per iteration: keeps far-off starts on the linearised path


@dataclass(frozen=True)
class PandaNames:
    """The names one arm's elements have in the model, from its prefix."""

    prefix: str
    joints: tuple[str, ...]
    actuators: tuple[str, ...]
    flange_body: str
    flange_site: str

    @classmethod
    def of(cls, prefix: str) -> PandaNames:
        joints = tuple(f"{prefix}joint{i}" for i in range(1, JOINTS + 1))
        actuators = tuple(f"{prefix}torque{i}" for i in range(1, JOINTS + 1))
        return cls(prefix, joints, actuators, f"{prefix}flange", f"{prefix}flange")


def _dh_frame(a: float, d: float, alpha: float) -> tuple[list[float], list[float]]:
    """Position and orientation of a DH frame in its parent (modified DH, before the joint turns)."""
    return [a, -d * math.sin(alpha), d * math.cos(alpha)], [math.cos(alpha / 2), math.sin(alpha / 2), 0.0, 0.0]


def _add_link_geom(body: mujoco.MjsBody, to: Sequence[float]) -> None:
    """A massless, non-colliding capsule from the body's origin to its child's (a sphere where they meet)."""
    geom = body.add_geom(contype=0, conaffinity=0, density=0.0, mass=0.0, group=_VISUAL_GROUP)
    geom.rgba, geom.size = [0.9, 0.92, 0.93, 1.0], [_LINK_RADIUS_M, 0.0, 0.0]
    geom.type = mujoco.mjtGeom.mjGEOM_SPHERE
    if math.dist(to, (0.0, 0.0, 0.0)) > 1e-9:
        geom.type = mujoco.mjtGeom.mjGEOM_CAPSULE
        geom.fromto = [0.0, 0.0, 0.0, *to]


def add_panda(
    spec: mujoco.MjSpec, *, prefix: str, pos: Sequence[float], quat: Sequence[float] = (1, 0, 0, 0)
) -> tuple[mujoco.MjsBody, PandaNames]:
    """Add one arm on the worldbody at pos/quat; return its flange body (to weld a workpiece to: add child bodies)
    and its names. The base (link 0) is fixed, so it has no mass: nothing the simulation computes would use it."""
    names = PandaNames.of(prefix)
    body = spec.worldbody.add_body(name=f"{prefix}link0", pos=list(pos), quat=list(quat))
    rows = (*_DH, _FLANGE_DH)
    unit = math.degrees(1.0) if spec.compiler.degree else 1.0  # the spec's angle unit: MjSpec defaults to degrees
    _add_link_geom(body, _dh_frame(*rows[0])[0])
    for i, ((mass, com, inertia), limit, (low, high)) in enumerate(
        zip(_INERTIALS, TORQUE_LIMITS_NM, JOINT_RANGES_RAD, strict=True)
    ):
        link_pos, link_quat = _dh_frame(*rows[i])
        body = body.add_body(name=f"{prefix}link{i + 1}", pos=link_pos, quat=link_quat)
        body.explicitinertial = True
        body.mass, body.ipos, body.fullinertia = mass, list(com), list(inertia)
        body.add_joint(
            name=names.joints[i],
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=[0.0, 0.0, 1.0],
            limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            range=[low * unit, high * unit],
            damping=JOINT_DAMPING_NMS_PER_RAD,
            frictionloss=JOINT_FRICTION_NM,
            armature=JOINT_ARMATURE_KG_M2,
        )
        _add_link_geom(body, _dh_frame(*rows[i + 1])[0])
        actuator = spec.add_actuator(name=names.actuators[i], target=names.joints[i], trntype=mujoco.mjtTrn.mjTRN_JOINT)
        actuator.set_to_motor()
        actuator.gear = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        actuator.ctrllimited = actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        actuator.ctrlrange = actuator.forcerange = [-limit, limit]
    flange_pos, flange_quat = _dh_frame(*_FLANGE_DH)
    flange = body.add_body(name=names.flange_body, pos=flange_pos, quat=flange_quat)
    flange.add_site(name=names.flange_site)  # at the origin: its z axis is the flange's outward normal
    return flange, names


@dataclass(frozen=True)
class ArmIndex:
    """One arm's model addresses, resolved by name once after compiling."""

    qpos: np.ndarray
    dofs: np.ndarray
    actuators: np.ndarray
    site: int

    @classmethod
    def resolve(cls, model: mujoco.MjModel, names: PandaNames) -> ArmIndex:
        return cls(
            qpos=np.array([model.joint(n).qposadr[0] for n in names.joints]),
            dofs=np.array([model.joint(n).dofadr[0] for n in names.joints]),
            actuators=np.array([model.actuator(n).id for n in names.actuators]),
            site=model.site(names.flange_site).id,
        )


def solve_ik(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    arm: ArmIndex,
    *,
    site: int | None = None,
    target_pos: np.ndarray,
    target_xmat: np.ndarray,
    q_rest: np.ndarray,
    iterations: int = 200,
    tolerance_m: float = 1e-9,
) -> np.ndarray:
    """Joint angles putting `site` (default the flange) at target_pos with orientation target_xmat (3x3, world).

    Damped least squares from q_rest, pulled back toward q_rest in the Jacobian's null space, clipped to the
    joint ranges. `tolerance_m` bounds the position error (m) and the rotation error (rad, a 1 m lever). Leaves
    this arm's data.qpos at the solution (other joints untouched); raises ValueError naming the residual, with
    data.qpos as it was, if it does not converge.
    """
    site = arm.site if site is None else site
    low, high = model.jnt_range[model.dof_jntid[arm.dofs]].T
    rest = np.clip(np.asarray(q_rest, dtype=float), low, high)
    start = data.qpos[arm.qpos].copy()
    target_quat, quat, difference = np.empty(4), np.empty(4), np.empty(4)
    mujoco.mju_mat2Quat(target_quat, np.ascontiguousarray(target_xmat, dtype=float).reshape(9))
    jac = np.zeros((6, model.nv))
    arm_jac = np.empty((6, JOINTS))
    error = np.empty(6)
    q = rest.copy()
    position_error = rotation_error = math.inf
    for _ in range(iterations):
        data.qpos[arm.qpos] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        error[:3] = target_pos - data.site_xpos[site]
        mujoco.mju_mat2Quat(quat, data.site_xmat[site])
        mujoco.mju_negQuat(quat, quat)
        mujoco.mju_mulQuat(difference, target_quat, quat)
        mujoco.mju_quat2Vel(error[3:], difference, 1.0)
        position_error, rotation_error = np.linalg.norm(error[:3]), np.linalg.norm(error[3:])
        if position_error <= tolerance_m and rotation_error <= tolerance_m:
            return q
        mujoco.mj_jacSite(model, data, jac[:3], jac[3:], site)
        np.take(jac, arm.dofs, axis=1, out=arm_jac)
        u, s, vt = np.linalg.svd(arm_jac)
        step = vt[:6].T @ (s / (s**2 + _IK_DAMPING**2) * (u.T @ error))
        null = vt[6:]  # the seventh joint's freedom: moving along it leaves the site's pose unchanged
        step += _IK_NULL_GAIN * null.T @ (null @ (rest - q))
        step *= _IK_MAX_STEP_RAD / max(np.abs(step).max(), _IK_MAX_STEP_RAD)
        q = np.clip(q + step, low, high)
    data.qpos[arm.qpos] = start
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    raise ValueError(
        f"IK did not converge in {iterations} iterations: residual {position_error:.3g} m, {rotation_error:.3g} rad"
    )
