"""The calibration board: its corners where the layout puts them, its picture from each square-stage camera, and
the homography fitted to that picture against the camera's true rays (ground truth) in the board's plane."""

from __future__ import annotations

import numpy as np
import pytest

from pih.sim.calibration_board import BoardSpec
from tests.conftest import open_carriage, square_scenario

MM = 1e-3
END_BOARD = BoardSpec(centre_mm=(18.4, 18.4, 55.0), square_mm=4.0)  # the key's top plane, robot's end frame
BOTTOM_BOARD = BoardSpec(centre_mm=(32.2, 0.0, 20.0), square_mm=2.0)  # the gear face, table frame (20 mm below)


@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    return square_scenario(tmp_path_factory)


def test_the_inner_corners_are_where_the_layout_puts_them() -> None:
    board = BoardSpec(centre_mm=(1.0, 2.0, 3.0), squares=(10, 7), square_mm=4.0)
    corners = board.inner_corners_mm()
    assert corners.shape == (6, 9, 2)  # rows along y, columns along x
    np.testing.assert_allclose(corners[0, 0], [1.0 - 16.0, 2.0 - 10.0])  # one square in from the (-x, -y) corner
    np.testing.assert_allclose(corners[-1, -1], [1.0 + 16.0, 2.0 + 10.0])
    np.testing.assert_allclose(corners[0, 1] - corners[0, 0], [4.0, 0.0])
    np.testing.assert_allclose(corners[1, 0] - corners[0, 0], [0.0, 4.0])


@pytest.mark.parametrize(("camera", "board"), [("end_camera", END_BOARD), ("bottom_camera", BOTTOM_BOARD)])
def test_a_board_picture_calibrates_the_camera_onto_its_plane(scenario, camera, board) -> None:
    """At rest the robot's end (the carriage's origin, the tip's mount) is at the origin, so the end board's
    plane, 55 mm above it, is z = 55 mm in the world; the table frame's origin is 20 mm under the gear face, so
    the bottom board lies in the gear face, z = 0."""
    pytest.importorskip("cv2")
    import mujoco  # after pih, which picks MuJoCo's offscreen GL before mujoco is first imported

    from pih.vision.calibration import calibrate_plane

    rig, robot = open_carriage(scenario)
    ngeom = rig.model.ngeom
    picture = robot.board_picture(camera, board)
    assert picture.from_above == (camera == "end_camera")
    assert robot.board_picture(camera, board).image is picture.image  # taken once per process
    assert rig.model.ngeom == ngeom  # the board is built in a copy: the trial's model is as it was
    calibration = calibrate_plane(picture.image, board.inner_corners_mm(), viewed_from_above=picture.from_above)
    assert calibration.corners_found == 54 and calibration.rms_px < 0.3
    mujoco.mj_forward(rig.model, rig.data)
    truth_camera = rig.sensors[camera].camera_model(rig.data)
    board_z = (55 * MM) if camera == "end_camera" else 0.0
    pixels = np.array([[30.0, 30.0], [100.0, 75.0], [170.0, 120.0], [40.0, 120.0]])
    truth = truth_camera.to_plane(pixels, board_z)[:, :2] / MM
    error = np.hypot(*(calibration.to_plane_mm(pixels) - truth).T)
    assert error.max() < 0.1  # under a third of a pixel of either camera
