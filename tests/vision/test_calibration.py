"""The plane calibration on checkerboards drawn exactly through a known homography: the fit gives the homography
back, the board's first corner is found whichever way the picture is turned or mirrored, and a picture that
cannot calibrate is refused."""

from __future__ import annotations

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")

from pih.vision.calibration import CalibrationError, calibrate_plane  # noqa: E402

H, W = 150, 200
SQUARES = (10, 7)  # columns along x, rows along y: 9 x 6 inner corners
SQUARE_MM = 4.0


def corners_mm(squares: tuple[int, int] = SQUARES) -> np.ndarray:
    columns, rows = squares
    xs = SQUARE_MM * (np.arange(1, columns) - columns / 2)
    ys = SQUARE_MM * (np.arange(1, rows) - rows / 2)
    return np.stack(np.meshgrid(xs, ys), axis=-1)


def picture(image_from_board: np.ndarray, squares: tuple[int, int] = SQUARES, samples: int = 4) -> np.ndarray:
    """The board (square (0, 0) at −x, −y black, a white margin a square wide, black beyond) as a camera with
    this homography (board mm -> pixels, pih's pixel convention) sees it, each pixel averaged over samples²."""
    columns, rows = squares
    board_from_image = np.linalg.inv(image_from_board)
    offsets = (np.arange(samples) + 0.5) / samples
    v, u = np.mgrid[0:H, 0:W].astype(float)
    level = np.zeros((H, W))
    for du in offsets:
        for dv in offsets:
            points = np.stack([u + du, v + dv, np.ones_like(u)], axis=-1) @ board_from_image.T
            x, y = points[..., 0] / points[..., 2], points[..., 1] / points[..., 2]
            c = np.floor(x / SQUARE_MM + columns / 2)
            r = np.floor(y / SQUARE_MM + rows / 2)
            on_board = (c >= 0) & (c < columns) & (r >= 0) & (r < rows)
            in_margin = (c >= -1) & (c <= columns) & (r >= -1) & (r <= rows)
            white = np.where(on_board, (r + c) % 2 == 1, in_margin)
            level += white
    grey = np.rint(255 * level / samples**2).astype(np.uint8)
    return np.repeat(grey[..., None], 3, axis=2)


def camera_above(turn_deg: float = 20.0, tilt: float = 0.002) -> np.ndarray:
    """A homography as a camera above the board gives: the board's y up the screen (v down), turned and slightly
    in perspective, 2.8 px per mm, centred in the image."""
    a = np.radians(turn_deg)
    scale = 2.8
    rotate = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    linear = scale * np.array([[1.0, 0.0], [0.0, -1.0]]) @ rotate
    return np.array([[linear[0, 0], linear[0, 1], W / 2], [linear[1, 0], linear[1, 1], H / 2], [tilt, 0.001, 1.0]])


def mapped(homography: np.ndarray, points: np.ndarray) -> np.ndarray:
    h = np.column_stack([points, np.ones(len(points))]) @ homography.T
    return h[:, :2] / h[:, 2:]


PROBES_PX = np.array([[40.0, 30.0], [100.0, 75.0], [170.0, 120.0], [60.0, 130.0]])


@pytest.mark.parametrize("turn_deg", [20.0, 200.0, 110.0])
def test_the_fit_gives_the_homography_back_whichever_way_the_board_is_turned(turn_deg: float) -> None:
    image_from_board = camera_above(turn_deg)
    calibration = calibrate_plane(picture(image_from_board), corners_mm(), viewed_from_above=True)
    truth = mapped(np.linalg.inv(image_from_board), PROBES_PX)
    assert np.abs(calibration.to_plane_mm(PROBES_PX) - truth).max() < 0.05  # a seventh of a pixel
    assert calibration.rms_px < 0.1 and calibration.corners_found == 54


def test_a_camera_below_sees_the_board_mirrored_and_still_gets_its_corners_right() -> None:
    mirror = np.diag([-1.0, 1.0, 1.0])  # seen from below, the board's x runs the other way on screen
    image_from_board = camera_above(35.0) @ mirror
    image = picture(image_from_board)
    calibration = calibrate_plane(image, corners_mm(), viewed_from_above=False)
    truth = mapped(np.linalg.inv(image_from_board), PROBES_PX)
    assert np.abs(calibration.to_plane_mm(PROBES_PX) - truth).max() < 0.05
    # the side is the one fact the picture cannot give: stated wrongly, the board is read mirrored, millimetres off
    misread = calibrate_plane(image, corners_mm(), viewed_from_above=True)
    assert np.abs(misread.to_plane_mm(PROBES_PX) - truth).max() > 5.0


def test_a_board_whose_corner_counts_are_both_odd_or_both_even_is_refused() -> None:
    squares = (10, 8)  # 9 x 7 inner corners: it reads the same turned half round
    with pytest.raises(CalibrationError, match="half round"):
        calibrate_plane(picture(camera_above(), squares), corners_mm(squares), viewed_from_above=True)


def test_a_picture_without_the_whole_board_is_refused() -> None:
    image = picture(camera_above())
    image[:, :70] = 0  # a third of the board out of view
    with pytest.raises(CalibrationError, match="not all found"):
        calibrate_plane(image, corners_mm(), viewed_from_above=True)
