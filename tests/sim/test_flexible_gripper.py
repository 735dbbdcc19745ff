"""Flexible-joint gripper scene: the joint's static stiffness is the paper's K; an aligned peg goes in."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from pih.load import load_campaign
from pih.sim.scenes.flexible_gripper import FLEX_JOINTS
from pih.trial import scene_for
from tests.conftest import open_carriage, small_campaign

K = (3.62e3, 0.828e3, 7.15e3, 1.84, 6.00, 3.41)  # paper 001, II-A, in N/m and N·m/rad


@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    path = tmp_path_factory.mktemp("car") / "c.yaml"
    import yaml

    path.write_text(yaml.safe_dump(small_campaign(scenario="car_16mm", reference=None)))
    return load_campaign(path).scenario


@pytest.mark.parametrize("axis", range(6))
def test_static_stiffness_matches_k(scenario, axis: int) -> None:
    """A known load on the joint (force at it, or torque about it), no gravity: deflection = load / k."""
    model = scene_for(scenario).model
    data = mujoco.MjData(model)
    model_gravity = model.opt.gravity.copy()
    model.opt.gravity[:] = 0.0
    try:
        load = 0.5 if axis < 3 else 0.02  # N or N·m: small deflections, well inside the linear range
        wrench = np.zeros(6)
        wrench[axis] = load
        data.xfrc_applied[model.body("gripper").id] = wrench
        data.qpos[model.joint("z").qposadr[0]] = 0.02  # well clear of the plate
        mujoco.mj_forward(model, data)
        for _ in range(round(4.0 / model.opt.timestep)):  # 4 s: many periods of the slowest mode at ζ = 0.2
            mujoco.mj_step(model, data)
        deflection = data.qpos[model.joint(FLEX_JOINTS[axis]).qposadr[0]]
        assert deflection == pytest.approx(load / K[axis], rel=0.02)
        others = [data.qpos[model.joint(n).qposadr[0]] for i, n in enumerate(FLEX_JOINTS) if i != axis]
        assert max(map(abs, others)) < 0.05 * abs(deflection) + 1e-9
    finally:
        model.opt.gravity[:] = model_gravity


def test_aligned_peg_goes_straight_in(scenario) -> None:
    rig, carriage = open_carriage(scenario, budget_s=5)
    carriage.start(x_m=0.0, y_m=0.0)
    carriage.touch_down(10.0)
    assert carriage.insert(10.0, timeout_s=2.0)
    assert rig.is_inserted() and rig.max_penetration_m < 0.2 * rig.facts.radial_clearance_m


def test_tilt_leans_the_peg_about_its_tip(scenario) -> None:
    rig, carriage = open_carriage(scenario, budget_s=5)
    carriage.start(x_m=0.0, y_m=0.0, tilt_azimuth_deg=90.0, tilt_deg=5.0)
    # the robot side of the flexible joint leans exactly as commanded, about the mount (the tip's place)
    sensor = rig.data.xpos[rig.model.body("sensor").id] - rig.data.xpos[rig.model.body("carriage").id]
    assert np.degrees(np.arctan2(sensor[1], sensor[2])) == pytest.approx(5.0, abs=0.05), "top leans toward +y"
    # the leaning weight sags the soft joint sideways; the start moves the mount so the tip is where asked
    mount_y = rig.data.qpos[rig.model.joint("y").qposadr[0]]
    assert 1e-5 < abs(mount_y) < 2e-3
    assert np.hypot(*rig.true_offset()) < 5e-6
    np.testing.assert_allclose(carriage.commanded_tilt(), [0.0, np.radians(5.0)], atol=1e-9)


def test_held_height_keeps_the_press_the_joint_stored(scenario) -> None:
    """Pressed to 10 N on the plate and held: the carriage stays put and the joint keeps carrying ~10 N."""
    rig, carriage = open_carriage(scenario, budget_s=5)
    carriage.start(x_m=2e-3, y_m=0.0)  # 2 mm off the axis: the end face rests on the plate
    carriage.touch_down(10.0)
    carriage.press(10.0, 1.0, until=lambda: carriage.wrench()[2] >= 9.5)
    carriage.hold_height()
    qz = rig.model.joint("z").qposadr[0]
    z = rig.data.qpos[qz]
    carriage.press_force()  # reading the commanded press does not change the hold
    carriage.measure(0.5)
    assert abs(rig.data.qpos[qz] - z) < 20e-6  # 1e5 N/m: the joint settling by 1 N moves it 10 µm
    assert carriage.wrench()[2] == pytest.approx(9.5, abs=0.5)
