"""The pinhole model of a MuJoCo camera: world points to pixels and pixels back to a horizontal plane, so a corner
found in an image becomes a position in millimetres at the key (or keyway) plane.

Pixel convention (that of `mujoco.Renderer.render()`): row 0 is the top of the image, u is the column and v the row,
and pixel (row i, column j) covers [j, j + 1) x [i, i + 1) with its centre at (u, v) = (j + 0.5, i + 0.5).
World lengths are MuJoCo's metres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

_ORTHONORMAL_TOL = 1e-6
_PARALLEL_TOL = 1e-12


@dataclass(frozen=True, eq=False)
class PinholeCamera:
    """A perspective camera with square pixels and its principal point at the image centre.

    `rotation`'s columns are the camera's x, y, z axes in world coordinates (MuJoCo's `cam_xmat`): the camera looks
    along its -z, x points right in the image and y up. Arrays are stored as read-only float copies.
    """

    width: int
    height: int
    fovy_deg: float
    position: np.ndarray
    rotation: np.ndarray

    def __post_init__(self) -> None:
        if self.width <= 0 or self.height <= 0:
            raise ValueError(f"image size must be positive, got {self.width}x{self.height}")
        if not 0.0 < self.fovy_deg < 180.0:
            raise ValueError(f"fovy_deg must be in (0, 180), got {self.fovy_deg}")
        position = np.array(self.position, dtype=float)
        rotation = np.array(self.rotation, dtype=float)
        if position.shape != (3,) or not np.all(np.isfinite(position)):
            raise ValueError(f"position must be 3 finite numbers, got {self.position!r}")
        if rotation.shape != (3, 3) or not np.allclose(rotation.T @ rotation, np.eye(3), atol=_ORTHONORMAL_TOL):
            raise ValueError("rotation must be an orthonormal 3x3 matrix (was mj_forward run before reading cam_xmat?)")
        if np.linalg.det(rotation) < 0.0:
            raise ValueError("rotation must be right-handed (det +1)")
        position.setflags(write=False)
        rotation.setflags(write=False)
        object.__setattr__(self, "position", position)
        object.__setattr__(self, "rotation", rotation)

    @classmethod
    def from_mujoco(cls, model, data, camera: str | int, *, width: int, height: int) -> PinholeCamera:
        """The camera `camera` (name or id) of a model whose kinematics are current in `data` (after mj_forward)."""
        index = model.camera(camera).id if isinstance(camera, str) else int(camera)
        if not 0 <= index < model.ncam:
            raise ValueError(f"camera id {index} out of range (model has {model.ncam})")
        if int(model.cam_projection[index]) != 0:
            raise ValueError("orthographic cameras are not pinhole cameras")
        if np.any(model.cam_sensorsize[index] != 0.0):
            raise ValueError("cameras set by sensorsize/focal ignore fovy; only fovy cameras are supported")
        return cls(
            width=width,
            height=height,
            fovy_deg=float(model.cam_fovy[index]),
            position=data.cam_xpos[index].copy(),
            rotation=data.cam_xmat[index].reshape(3, 3).copy(),
        )

    @property
    def focal_px(self) -> float:
        """Focal length in pixels; MuJoCo's fovy is the vertical field of view."""
        return (self.height / 2.0) / math.tan(math.radians(self.fovy_deg) / 2.0)

    def project(self, points_world: np.ndarray) -> np.ndarray:
        """Pixel coordinates (u, v) of world points, (N, 3) or one (3,) point, as an (N, 2) array."""
        points = _rows(points_world, 3, "points_world")
        camera = (points - self.position) @ self.rotation  # each row is rotation.T @ (p - position)
        depth = -camera[:, 2]
        if np.any(depth <= 0.0):
            raise ValueError("a point is behind the camera (or in its image plane)")
        f = self.focal_px
        return np.column_stack(
            (self.width / 2.0 + f * camera[:, 0] / depth, self.height / 2.0 - f * camera[:, 1] / depth)
        )

    def ray(self, uv: np.ndarray) -> np.ndarray:
        """Unit world directions (N, 3) of the rays through pixel coordinates, (N, 2) or one (2,) pixel."""
        return self._rays(_rows(uv, 2, "uv"))

    def to_plane(self, uv: np.ndarray, z_world: float) -> np.ndarray:
        """World points (N, 3) where the rays through pixel coordinates, (N, 2) or (2,), meet the plane z = z_world."""
        directions = self._rays(_rows(uv, 2, "uv"))
        distance = self._distance_to_plane(directions, z_world)
        points = self.position + distance[:, None] * directions
        points[:, 2] = z_world
        return points

    def mm_per_px(self, z_world: float) -> float:
        """Ground sampling distance (mm per pixel) where the optical axis meets the plane z = z_world.

        Square to the plane this is the size of a pixel's footprint; tilted, the footprint stretches along the tilt,
        and this is the geometric mean of its two sides (the square root of its area).
        """
        axis = -self.rotation[:, 2]
        distance = float(self._distance_to_plane(axis[None, :], z_world)[0])
        return 1000.0 * distance / (self.focal_px * math.sqrt(abs(axis[2])))

    def _rays(self, pixels: np.ndarray) -> np.ndarray:
        f = self.focal_px
        camera = np.column_stack(
            ((pixels[:, 0] - self.width / 2.0) / f, (self.height / 2.0 - pixels[:, 1]) / f, -np.ones(len(pixels)))
        )
        directions = camera @ self.rotation.T
        return directions / np.linalg.norm(directions, axis=1, keepdims=True)

    def _distance_to_plane(self, directions: np.ndarray, z_world: float) -> np.ndarray:
        dz = directions[:, 2]
        if np.any(np.abs(dz) < _PARALLEL_TOL):
            raise ValueError("a ray is parallel to the plane")
        distance = (z_world - self.position[2]) / dz
        if np.any(distance <= 0.0):
            raise ValueError("the plane is behind the camera along a ray")
        return distance


def _rows(values: np.ndarray, width: int, name: str) -> np.ndarray:
    """`values`, (N, width) or one (width,) vector, as a float (N, width) array."""
    array = np.atleast_2d(np.asarray(values, dtype=float))
    if array.ndim != 2 or array.shape[1] != width:
        raise ValueError(f"{name} must have shape (N, {width}) or ({width},), got {np.shape(values)}")
    return array
