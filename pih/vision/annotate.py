"""Saved camera frames: the image as the strategy saw it, its detected corners and the true ones drawn on.

Detected points are red crosses; the true landmarks of the same names (projected from the model geometry
through the camera) are green circles. Written with matplotlib's PNG writer, so saving needs no vision extra.
"""

from __future__ import annotations

import io
from typing import Any

import matplotlib.image
import numpy as np

DETECTED = (255, 40, 40)
TRUE = (40, 220, 40)


def annotated_png(frame: Any, truth: dict[str, np.ndarray]) -> bytes:
    """A `pih.sim.sensors.camera.Frame` as PNG bytes: each mark's points (crosses) and the true landmarks of the
    same names (circles)."""
    image = frame.image.copy()
    for mark in frame.marks:
        for u, v in mark.points_px:
            _cross(image, u, v, DETECTED)
    marked = {mark.label for mark in frame.marks}
    for name, point in truth.items():
        if name not in marked:
            continue
        try:
            ((u, v),) = frame.model.project(point)
        except ValueError:  # behind the camera
            continue
        _circle(image, u, v, TRUE)
    buffer = io.BytesIO()
    matplotlib.image.imsave(buffer, image, format="png")
    return buffer.getvalue()


def _cross(image: np.ndarray, u: float, v: float, colour: tuple[int, int, int], half: int = 3) -> None:
    col, row = int(np.floor(u)), int(np.floor(v))
    h, w = image.shape[:2]
    for d in range(-half, half + 1):
        for r, c in ((row + d, col), (row, col + d)):
            if 0 <= r < h and 0 <= c < w:
                image[r, c] = colour


def _circle(image: np.ndarray, u: float, v: float, colour: tuple[int, int, int], radius: float = 3.5) -> None:
    h, w = image.shape[:2]
    rows, cols = np.mgrid[0:h, 0:w]
    ring = np.abs(np.hypot(cols + 0.5 - u, rows + 0.5 - v) - radius) < 0.6
    image[ring] = colour
