"""Keyed peg, square stage: facts computable by hand about the key, the keyway and the sixth joint."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pih.sim.scenes.keyed_peg import KEY_FACE
from tests.conftest import open_carriage, square_scenario, without_noise

MM = 1e-3
PRESS_N = 10.0
KEY_CORNER_M = math.hypot(34.0, 9.0) * MM  # the key's outer corner: 4 mm proud of the 30 mm shaft, 9 mm aside


SQUARE_START = {
    "position": {"kind": "fixed"},
    "deflection": {"kind": "uniform_deflection", "min_deg": 10.0, "max_deg": 20.0},
    "light": {"kind": "choice", "conditions": ["normal"]},
}


@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    return without_noise(square_scenario(tmp_path_factory, SQUARE_START))


def pressed(scenario, *, deflection_deg: float, hold_s: float = 0.4):
    """The key turned `deflection_deg` off the keyway, lowered onto the gear face and pressed at 10 N."""
    rig, robot = open_carriage(scenario)
    robot.place({"x_mm": 0.0, "y_mm": 0.0, "deflection_deg": deflection_deg})
    touched = robot.touch_down(PRESS_N)
    robot.press(PRESS_N, hold_s)
    return rig, robot, touched


def test_a_key_turned_off_the_keyway_rests_on_the_gear_face(scenario) -> None:
    rig, robot, touched = pressed(scenario, deflection_deg=40.0)
    assert touched
    assert robot.tip_z() == pytest.approx(-5.0 * MM, abs=5e-6)  # the key's 5 mm above the tip, on the face at z=0
    assert robot.wrench()[2] == pytest.approx(PRESS_N, abs=0.3)
    assert not rig.is_inserted()
    assert rig.max_penetration_m < 0.2 * rig.facts.radial_clearance_m


def test_the_wrist_moment_puts_the_contact_under_the_key(scenario) -> None:
    # the gear face pushes up only under the key, so the contact point lies toward the key's azimuth; the sensor
    # turns with the flange, so its frame is the tool's, where the key is on +x whatever the turn
    for deflection in (30.0, 75.0):
        _, robot, _ = pressed(scenario, deflection_deg=deflection)
        x, y = robot.contact_point()
        assert math.degrees(math.atan2(y, x)) == pytest.approx(0.0, abs=5.0)
        assert math.degrees(robot.turn_angle()) == pytest.approx(deflection, abs=0.01)
        assert math.hypot(x, y) == pytest.approx(32.0 * MM, abs=3.0 * MM)  # under the key's 30-34 mm band


def test_a_key_turned_onto_the_keyway_drops_in(scenario) -> None:
    rig, robot, touched = pressed(scenario, deflection_deg=0.0, hold_s=0.0)
    assert not touched  # no face under the key: it went straight in
    assert robot.insert(PRESS_N, 1.0)
    assert rig.is_inserted()
    row = rig.ground_truth()
    assert abs(row["final_misalignment_mm"]) <= 0.025 + 0.01


def test_a_key_0_1_mm_off_the_keyway_does_not_drop(scenario) -> None:
    deflection = math.degrees(0.1 * MM / KEY_CORNER_M)
    rig, robot, touched = pressed(scenario, deflection_deg=deflection, hold_s=1.0)
    assert touched
    assert robot.tip_z() == pytest.approx(-5.0 * MM, abs=5e-6)
    assert not rig.is_inserted()


def test_a_key_within_the_fit_drops_when_pressed(scenario) -> None:
    deflection = math.degrees(0.015 * MM / KEY_CORNER_M)  # inside the 0.025 mm side clearance
    rig, robot, _ = pressed(scenario, deflection_deg=deflection, hold_s=0.0)
    assert robot.insert(PRESS_N, 1.0) and rig.is_inserted()


def test_the_sixth_joint_holds_its_angle_against_the_pressed_key(scenario) -> None:
    _, robot, _ = pressed(scenario, deflection_deg=20.0)
    target = robot.commanded_turn() - 0.04 * MM / KEY_CORNER_M  # one 0.04 mm step clockwise
    robot.turn_to(target, speed_rad_s=0.1)
    robot.press(PRESS_N, 0.05)
    assert (robot.turn_angle() - target) * KEY_CORNER_M == pytest.approx(0.0, abs=3e-6)  # within 3 µm of arc


def test_the_key_face_label_is_where_the_geometry_projects(scenario) -> None:
    """The key's proud top face is 4 x 18 mm = 72 mm²; the end camera's pixel covers 0.372² mm² of the key's plane
    where its axis meets it (`mm_per_px`), so the face fills about 520 pixels (within 15 %: the face lies off the
    axis, nearer or farther), and its true corners lie on the labelled pixels."""
    pytest.importorskip("cv2")
    rig, robot, _ = pressed(scenario, deflection_deg=40.0, hold_s=0.0)
    camera = robot._cameras["end_camera"]
    labels = camera.labels(rig.data)
    face = labels == rig.model.geom(KEY_FACE).id
    gsd = camera.camera_model(rig.data).mm_per_px(float(rig.goal.landmarks()["Q"][2]))
    assert abs(gsd - 0.372) < 0.002
    assert abs(face.sum() - 72.0 / gsd**2) < 0.15 * 72.0 / gsd**2
    frame = robot.capture("end_camera")
    corners = rig.goal.landmarks()
    for name in ("Q", "Q'"):
        ((u, v),) = frame.model.project(corners[name])
        rows, cols = np.nonzero(face)
        nearest = np.min(np.hypot(cols + 0.5 - u, rows + 0.5 - v))
        assert nearest < 1.5, f"{name} projects {nearest:.1f} px from the labelled key face"
