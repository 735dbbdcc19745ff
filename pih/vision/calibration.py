"""A camera calibrated onto one plane, as a user calibrates it: the homography from a checkerboard's picture.

The board lies in the plane the strategy will measure in (the key's top, the gear face), its inner corners at
known positions (mm) in the camera mount's frame. OpenCV finds the corners in the picture (to a fraction of a
pixel); a least-squares homography then maps any pixel onto the plane. Nothing of the simulator's own camera
model enters: only the picture, the board's layout and which side of the board the camera looks from.

Which corner OpenCV lists first is not fixed: the grid it returns may run from any of the board's four corners.
Two facts pick the right one, as a user's "the black corner is at the board's origin" does: the mapping's
handedness (a camera above the board sees it as drawn, one below sees it mirrored) and the colour of the first
square, black at the board's (−x, −y) corner. With inner corners one odd and one even in number, the four
readings differ in one or both.

Pixel coordinates follow pih.vision.camera_model: pixel (row i, column j) is centred at (j + 0.5, i + 0.5);
OpenCV's corner coordinates put that centre at (j, i), so half a pixel is added.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

_SUBPIX_WINDOW = (3, 3)
_SUBPIX_CRITERIA = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 1e-4)


class CalibrationError(ValueError):
    """The board's picture gave no calibration (its corners were not all found, or the board is ambiguous)."""


@dataclass(frozen=True, eq=False)
class PlaneCalibration:
    """Pixels onto one plane of a camera's mount frame: `homography` maps (u, v, 1) to (x, y, w) in mm.

    `rms_px` is how far the board's corners, mapped back through the fit, land from where they were found.
    """

    homography: np.ndarray
    rms_px: float
    corners_found: int

    def to_plane_mm(self, uv: np.ndarray) -> np.ndarray:
        """Points (N, 2) in mm on the plane, in the mount frame, of pixel coordinates (N, 2) or one (2,)."""
        pixels = np.atleast_2d(np.asarray(uv, dtype=float))
        mapped = np.column_stack((pixels, np.ones(len(pixels)))) @ self.homography.T
        return mapped[:, :2] / mapped[:, 2:3]


def calibrate_plane(image: np.ndarray, corners_mm: np.ndarray, *, viewed_from_above: bool) -> PlaneCalibration:
    """The plane calibration from a board's picture.

    `corners_mm` (R, C, 2) are the board's inner corners in the mount frame, row r along its y, column c along its
    x, square (0, 0) black; `viewed_from_above` says the camera looks down at the board (down along the mount's
    −z), as the end camera does, or up at it, as the bottom camera does.
    """
    rows, columns = corners_mm.shape[:2]
    if (rows + columns) % 2 == 0:
        raise CalibrationError(f"a board of {columns} x {rows} inner corners reads the same turned half round: "
                               "make one count odd and the other even")  # fmt: skip
    grey = cv2.cvtColor(np.ascontiguousarray(image), cv2.COLOR_RGB2GRAY)
    flags = cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE
    found, corners = cv2.findChessboardCorners(grey, (columns, rows), flags=flags)
    if not found:
        raise CalibrationError(f"the board's {columns} x {rows} inner corners were not all found in the picture")
    corners = cv2.cornerSubPix(grey, corners, _SUBPIX_WINDOW, (-1, -1), _SUBPIX_CRITERIA)
    grid = corners.reshape(rows, columns, 2).astype(float) + 0.5
    grid = _as_board(grid, grey, viewed_from_above=viewed_from_above)
    pixels, plane = grid.reshape(-1, 2), corners_mm.reshape(-1, 2).astype(float)
    homography, _ = cv2.findHomography(pixels, plane, 0)
    if homography is None:
        raise CalibrationError("the board's corners gave no homography (are they in one line?)")
    back = cv2.perspectiveTransform(plane[None], np.linalg.inv(homography))[0]
    rms = float(np.sqrt(np.mean(np.sum((back - pixels) ** 2, axis=1))))
    homography.setflags(write=False)
    return PlaneCalibration(homography=homography, rms_px=rms, corners_found=len(pixels))


def _as_board(grid: np.ndarray, grey: np.ndarray, *, viewed_from_above: bool) -> np.ndarray:
    """The detected grid (R, C, 2) reordered so that grid[r, c] is the board's corner (r, c)."""
    for flip_rows in (False, True):
        for flip_columns in (False, True):
            candidate = grid[::-1] if flip_rows else grid
            candidate = candidate[:, ::-1] if flip_columns else candidate
            if _handed(candidate) == viewed_from_above and _first_square_dark(candidate, grey):
                return candidate
    raise CalibrationError("no reading of the board's corners has its black square first and the camera's side")


def _handed(grid: np.ndarray) -> bool:
    """True when the board's x (along a row) and y (down the columns) appear as a camera above sees them: with the
    image's v pointing down, x then y turn clockwise on screen, a negative cross product in (u, v)."""
    along_x = grid[0, -1] - grid[0, 0]
    along_y = grid[-1, 0] - grid[0, 0]
    return float(along_x[0] * along_y[1] - along_x[1] * along_y[0]) < 0.0


def _first_square_dark(grid: np.ndarray, grey: np.ndarray) -> bool:
    """Whether the square between corners (0, 0) and (1, 1), the board's square (1, 1), is darker than its
    neighbour (1, 2): square (1, 1) is black when square (0, 0) is."""
    return _level(grid[:2, :2], grey) < _level(grid[:2, 1:3], grey)


def _level(corners: np.ndarray, grey: np.ndarray) -> float:
    """The grey level at the centre of the square the four corners (2, 2, 2) bound."""
    u, v = corners.reshape(-1, 2).mean(axis=0)
    return float(grey[int(v), int(u)])
