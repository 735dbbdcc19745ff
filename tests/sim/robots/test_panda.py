"""The Panda arm: kinematics against an independent DH chain, Gaz et al.'s masses, torque limits, gravity, IK."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from pih.sim.robots.panda import (
    JOINT_RANGES_RAD,
    JOINTS,
    READY_POSTURE_RAD,
    TORQUE_LIMITS_NM,
    ArmIndex,
    PandaNames,
    add_panda,
    solve_ik,
)

# Franka's modified DH table, written out again here so the check does not lean on the module's copy
DH = [(0, 0.333, 0), (0, 0, -math.pi / 2), (0, 0.316, math.pi / 2), (0.0825, 0, math.pi / 2)]
DH += [(-0.0825, 0.384, -math.pi / 2), (0, 0, math.pi / 2), (0.088, 0, math.pi / 2)]
FLANGE_D = 0.107
GAZ_MASSES = (4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522)
GAZ_COMS = [
    (0.003875, 0.002081, -0.04762),
    (-0.003141, -0.02872, 0.003495),
    (0.027518, 0.039252, -0.066502),
    (-0.05317, 0.104419, 0.027454),
    (-0.011953, 0.041065, -0.038437),
    (0.060149, -0.014117, -0.010517),
    (0.010517, -0.004252, 0.061597),
]
MOUNT_POS = (0.3, -0.2, 0.75)
MOUNT_QUAT = (math.cos(0.3), 0.0, 0.0, math.sin(0.3))  # 0.6 rad about z: a mount that is not the identity
DOWN = np.diag([1.0, -1.0, -1.0])  # a flange whose z axis points down


def _transform(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = rotation, translation
    return t


def _rot_x(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def dh_flange(q: np.ndarray) -> np.ndarray:
    """Flange pose in the base frame: the product of Rx(alpha) Tx(a) Rz(theta) Tz(d) over the joints."""
    pose = np.eye(4)
    for (a, d, alpha), theta in zip(DH, q, strict=True):
        pose = pose @ _transform(_rot_x(alpha), np.zeros(3)) @ _transform(np.eye(3), np.array([a, 0, 0]))
        pose = pose @ _transform(_rot_z(theta), np.zeros(3)) @ _transform(np.eye(3), np.array([0, 0, d]))
    return pose @ _transform(np.eye(3), np.array([0, 0, FLANGE_D]))


def build(pos=(0.0, 0.0, 0.0), quat=(1.0, 0.0, 0.0, 0.0)) -> tuple[mujoco.MjModel, mujoco.MjData, ArmIndex]:
    spec = mujoco.MjSpec()
    _, names = add_panda(spec, prefix="arm/", pos=pos, quat=quat)
    model = spec.compile()
    return model, mujoco.MjData(model), ArmIndex.resolve(model, names)


def flange_in_base(model: mujoco.MjModel, data: mujoco.MjData, arm: ArmIndex, q) -> np.ndarray:
    data.qpos[arm.qpos] = q
    mujoco.mj_kinematics(model, data)
    base = model.body("arm/link0").id
    world_base = _transform(data.xmat[base].reshape(3, 3), data.xpos[base])
    world_flange = _transform(data.site_xmat[arm.site].reshape(3, 3), data.site_xpos[arm.site])
    return np.linalg.inv(world_base) @ world_flange


def random_postures(count: int) -> np.ndarray:
    low, high = np.array(JOINT_RANGES_RAD).T
    return np.random.default_rng(0).uniform(low, high, size=(count, JOINTS))


def test_names_follow_the_prefix() -> None:
    names = PandaNames.of("left/")
    assert names.joints == tuple(f"left/joint{i}" for i in range(1, 8))
    assert names.actuators == tuple(f"left/torque{i}" for i in range(1, 8))
    assert names.flange_body == names.flange_site == "left/flange"


def test_straight_up_the_flange_is_at_the_hand_computed_point_pointing_down() -> None:
    model, data, arm = build()
    pose = flange_in_base(model, data, arm, np.zeros(JOINTS))
    np.testing.assert_allclose(pose[:3, 3], [0.088, 0.0, 0.333 + 0.316 + 0.384 - 0.107], atol=1e-12)
    np.testing.assert_allclose(pose[:3, 2], [0.0, 0.0, -1.0], atol=1e-12)


@pytest.mark.parametrize("q", [np.zeros(JOINTS), np.array(READY_POSTURE_RAD), *random_postures(5)])
def test_forward_kinematics_matches_the_dh_table(q: np.ndarray) -> None:
    model, data, arm = build(MOUNT_POS, MOUNT_QUAT)
    pose = flange_in_base(model, data, arm, q)
    expected = dh_flange(q)
    np.testing.assert_allclose(pose[:3, 3], expected[:3, 3], atol=1e-9)
    np.testing.assert_allclose(pose[:3, :3], expected[:3, :3], atol=1e-9)


def test_joint_ranges_are_the_datasheet_radians() -> None:
    model, _, arm = build()
    np.testing.assert_allclose(model.jnt_range[model.dof_jntid[arm.dofs]], JOINT_RANGES_RAD, atol=1e-12)
    assert model.jnt_limited[model.dof_jntid[arm.dofs]].all()


def test_masses_and_centres_of_mass_are_gaz_et_al() -> None:
    model, _, _ = build()
    links = [model.body(f"arm/link{i}").id for i in range(1, 8)]
    np.testing.assert_allclose(model.body_mass[links], GAZ_MASSES, atol=1e-12)
    np.testing.assert_allclose(model.body_ipos[links], GAZ_COMS, atol=1e-12)
    base = model.body("arm/link0").id
    assert model.body_subtreemass[base] == pytest.approx(sum(GAZ_MASSES) + model.body_mass[base], abs=1e-12)


def test_torque_commands_are_clamped_to_the_datasheet_limits() -> None:
    model, data, arm = build()
    np.testing.assert_allclose(model.actuator_forcerange[arm.actuators], [(-t, t) for t in TORQUE_LIMITS_NM])
    np.testing.assert_allclose(model.actuator_ctrlrange[arm.actuators], [(-t, t) for t in TORQUE_LIMITS_NM])
    for sign in (1.0, -1.0):
        data.ctrl[arm.actuators] = sign * 1000.0
        mujoco.mj_forward(model, data)
        np.testing.assert_allclose(data.actuator_force[arm.actuators], np.multiply(sign, TORQUE_LIMITS_NM))
    data.ctrl[arm.actuators] = 5.0
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.actuator_force[arm.actuators], 5.0)


def gravity_from_centres_of_mass(model: mujoco.MjModel, data: mujoco.MjData, arm: ArmIndex) -> np.ndarray:
    """The torque each joint must give to hold the links' weights, from the COMs and the joint axes."""
    torque = np.zeros(JOINTS)
    for k, dof in enumerate(arm.dofs):
        joint = model.dof_jntid[dof]
        joint_body = model.jnt_bodyid[joint]
        for body in range(model.nbody):
            ancestor = body
            while ancestor not in (0, joint_body):
                ancestor = model.body_parentid[ancestor]
            if ancestor == joint_body:
                weight = model.body_mass[body] * model.opt.gravity
                lever = data.xipos[body] - data.xanchor[joint]
                torque[k] -= np.cross(lever, weight) @ data.xaxis[joint]
    return torque


@pytest.mark.parametrize("q", [np.array(READY_POSTURE_RAD), *random_postures(5)])
def test_gravity_torques_follow_from_the_centres_of_mass(q: np.ndarray) -> None:
    model, data, arm = build()
    data.qpos[arm.qpos] = q
    mujoco.mj_forward(model, data)
    bias = data.qfrc_bias[arm.dofs]
    assert bias[0] == pytest.approx(0.0, abs=1e-9)  # a vertical first axis carries no weight
    np.testing.assert_allclose(bias, gravity_from_centres_of_mass(model, data, arm), atol=1e-9)


def test_ready_posture_gravity_is_hand_checkable() -> None:
    model, data, arm = build()
    data.qpos[arm.qpos] = READY_POSTURE_RAD
    mujoco.mj_forward(model, data)
    # joint 7's axis is vertical at the ready posture (the flange points straight down): it carries no weight
    assert data.qfrc_bias[arm.dofs[6]] == pytest.approx(0.0, abs=1e-9)
    # joint 1's axis is vertical on an upright base: no weight has a moment about it
    assert data.qfrc_bias[arm.dofs[0]] == pytest.approx(0.0, abs=1e-9)


def test_ik_reaches_a_pose_in_front_of_the_base_within_the_joint_ranges() -> None:
    model, data, arm = build(MOUNT_POS, MOUNT_QUAT)
    base = model.body("arm/link0").id
    mujoco.mj_kinematics(model, data)
    base_rot = data.xmat[base].reshape(3, 3)
    target_pos = data.xpos[base] + base_rot @ np.array([0.5, 0.0, 0.15])
    target_xmat = base_rot @ DOWN
    q = solve_ik(model, data, arm, target_pos=target_pos, target_xmat=target_xmat, q_rest=np.array(READY_POSTURE_RAD))
    np.testing.assert_array_equal(data.qpos[arm.qpos], q)
    mujoco.mj_kinematics(model, data)
    np.testing.assert_allclose(data.site_xpos[arm.site], target_pos, atol=1e-6)
    error = np.empty(3)
    site_quat, target_quat = np.empty(4), np.empty(4)
    mujoco.mju_mat2Quat(site_quat, data.site_xmat[arm.site])
    mujoco.mju_mat2Quat(target_quat, target_xmat.reshape(9))
    mujoco.mju_subQuat(error, target_quat, site_quat)
    assert np.linalg.norm(error) < 1e-6
    low, high = np.array(JOINT_RANGES_RAD).T
    assert np.all((low <= q) & (q <= high))


def test_ik_can_place_a_held_point_instead_of_the_flange() -> None:
    spec = mujoco.MjSpec()
    flange, names = add_panda(spec, prefix="arm/", pos=(0, 0, 0))
    tip = flange.add_body(name="peg").add_site(name="tip", pos=[0.0, 0.0, 0.1])
    model = spec.compile()
    data, arm = mujoco.MjData(model), ArmIndex.resolve(model, names)
    site = model.site(tip.name).id
    target = np.array([0.45, 0.1, 0.1])
    solve_ik(model, data, arm, site=site, target_pos=target, target_xmat=DOWN, q_rest=np.array(READY_POSTURE_RAD))
    np.testing.assert_allclose(data.site_xpos[site], target, atol=1e-6)
    np.testing.assert_allclose(data.site_xpos[arm.site], target + np.array([0.0, 0.0, 0.1]), atol=1e-6)


def test_ik_refuses_an_unreachable_target_and_leaves_the_arm_as_it_was() -> None:
    model, data, arm = build()
    data.qpos[arm.qpos] = READY_POSTURE_RAD
    with pytest.raises(ValueError, match="residual"):
        solve_ik(model, data, arm, target_pos=np.array([2.0, 0, 0.15]), target_xmat=DOWN, q_rest=data.qpos[arm.qpos])
    np.testing.assert_allclose(data.qpos[arm.qpos], READY_POSTURE_RAD)


def test_two_arms_share_a_scene_and_nothing_of_either_collides() -> None:
    spec = mujoco.MjSpec()
    _, left = add_panda(spec, prefix="left/", pos=(0.0, 0.3, 0.0))
    _, right = add_panda(spec, prefix="right/", pos=(0.0, -0.3, 0.0), quat=(0.0, 0.0, 0.0, 1.0))
    model = spec.compile()
    data = mujoco.MjData(model)
    assert model.nu == model.njnt == 2 * JOINTS
    assert (model.geom_contype == 0).all() and (model.geom_conaffinity == 0).all()
    left_arm, right_arm = ArmIndex.resolve(model, left), ArmIndex.resolve(model, right)
    assert set(left_arm.qpos).isdisjoint(right_arm.qpos)
    data.qpos[left_arm.qpos] = data.qpos[right_arm.qpos] = (1.5, 0.5, 0.0, -1.0, 0.0, 1.5, 0.0)  # reaching across
    mujoco.mj_forward(model, data)
    assert data.ncon == 0
    right_before = data.qpos[right_arm.qpos].copy()
    target = np.array([0.5, 0.3, 0.15])
    solve_ik(model, data, left_arm, target_pos=target, target_xmat=DOWN, q_rest=np.array(READY_POSTURE_RAD))
    np.testing.assert_allclose(data.site_xpos[left_arm.site], target, atol=1e-6)
    np.testing.assert_array_equal(data.qpos[right_arm.qpos], right_before)
