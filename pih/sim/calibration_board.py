"""A checkerboard held in front of a scene's camera: the picture a user takes to calibrate it.

A user who maps a camera's pixels onto a plane of the cell (the key's top, the gear face) lays a printed
checkerboard in that plane and photographs it. Here the board is built of boxes in the camera's mount frame,
at the plane the strategy names, and rendered alone (MuJoCo's geom group 4 only, so the peg and the gear do
not cover it) from the camera as the scene built it. The strategy gets the image and fits the mapping itself
(`pih.vision.calibration`): it learns where the plane is only from the board's corners in the picture.

The frame is rendered without the camera's imaging model or noise, under the board's own light (its white
squares emit): the mapping depends on the camera's pose and lens, not on its sensor. One board model and
image per process, camera and board: a calibration is taken once, before the trials, and costs no trial time.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

import mujoco
import numpy as np
from pydantic import Field, PositiveFloat

from pih.config import Strict, Vector3
from pih.config.base import AsTuple
from pih.sim.sensors.camera import CameraParams

MM = 1e-3
BOARD_GROUP = 4  # a geom group MuJoCo does not draw by default: the board is invisible to every other frame
_THICKNESS_M = 1e-4


class BoardSpec(Strict):
    """A checkerboard in a camera mount's frame: `squares` (columns along the mount's x, rows along its y) of
    `square_mm`, centred at `centre_mm`, lying in that point's horizontal plane. Square (row 0, column 0), at
    the board's −x, −y corner, is black; a white margin one square wide surrounds the board."""

    centre_mm: Vector3
    squares: Annotated[tuple[Annotated[int, Field(ge=3)], Annotated[int, Field(ge=3)]], AsTuple] = (10, 7)
    square_mm: PositiveFloat

    def inner_corners_mm(self) -> np.ndarray:
        """The inner corners (x, y) in the mount frame, row by row (rows along y, columns along x): (R, C, 2)."""
        columns, rows = self.squares
        s = self.square_mm
        x0 = self.centre_mm[0] - columns * s / 2
        y0 = self.centre_mm[1] - rows * s / 2
        xs = x0 + s * np.arange(1, columns)
        ys = y0 + s * np.arange(1, rows)
        return np.stack(np.meshgrid(xs, ys), axis=-1)


@dataclass(frozen=True, eq=False)
class BoardPicture:
    """A camera's picture of a board, and whether it looks down at the board (from the cell's drawing: the
    camera's place above or below the board's plane, which a user knows without a picture)."""

    image: np.ndarray
    from_above: bool


def board_image(spec: mujoco.MjSpec, model: mujoco.MjModel, camera: str, params: CameraParams,
                board: BoardSpec) -> np.ndarray:  # fmt: skip
    """The camera's RGB frame of `board`, the scene's model at its reference pose (the mount where the scene
    puts it at rest). A mount is its body's axes moved to where the scene attached the camera's mount, so the
    mount's origin is the camera's place on its body less its `pos_mm`. Cached per process by what the picture
    depends on (it holds the board alone): the camera's pose on its body, its field of view and image size,
    and the board."""
    index = model.camera(camera).id
    body = model.body(int(model.cam_bodyid[index])).name
    key = (body, *model.cam_pos[index], *model.cam_quat[index], params.fovy_deg, params.width, params.height,
           board.model_dump_json())  # fmt: skip
    if key not in _IMAGES:
        mount_origin = model.cam_pos[index] - np.asarray(params.pos_mm) * MM  # in the body's frame
        _IMAGES[key] = _render(spec, body, mount_origin, camera, params, board)
    return _IMAGES[key]


def _render(spec: mujoco.MjSpec, body: str, mount_origin: np.ndarray, camera: str, params: CameraParams,
            board: BoardSpec) -> np.ndarray:  # fmt: skip
    """The board alone (geom group 4 only) from `camera`, in a copy of the scene's spec at its reference pose."""
    with_board = spec.copy()
    parent = with_board.worldbody if body in ("", "world") else with_board.body(body)
    _add_board(with_board, parent, mount_origin, board)
    board_model = with_board.compile()
    data = mujoco.MjData(board_model)
    mujoco.mj_forward(board_model, data)
    option = mujoco.MjvOption()
    option.geomgroup[:] = 0
    option.geomgroup[BOARD_GROUP] = 1
    with mujoco.Renderer(board_model, params.height, params.width) as renderer:
        renderer.update_scene(data, camera=camera, scene_option=option)
        image = renderer.render().copy()
    image.setflags(write=False)
    return image


def _add_board(spec: mujoco.MjSpec, parent: mujoco.MjsBody, origin_m: np.ndarray, board: BoardSpec) -> None:
    """The board's squares and its margin (four strips a square wide around them) as thin boxes on `parent`, in
    geom group 4; white ones emit. Nothing overlaps, so the board reads the same from either side."""
    white = spec.add_material(name="calibration_white", rgba=[1, 1, 1, 1], emission=1.0, specular=0.0)
    black = spec.add_material(name="calibration_black", rgba=[0, 0, 0, 1], emission=0.0, specular=0.0)
    columns, rows = board.squares
    s = board.square_mm * MM
    centre = origin_m + np.asarray(board.centre_mm) * MM

    def box(name: str, x: float, y: float, half_x: float, half_y: float, material: str) -> None:
        parent.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=[half_x, half_y, _THICKNESS_M],
                        pos=[centre[0] + x, centre[1] + y, centre[2]], material=material, group=BOARD_GROUP,
                        contype=0, conaffinity=0)  # fmt: skip

    for r in range(rows):
        for c in range(columns):
            x, y = (c + 0.5 - columns / 2) * s, (r + 0.5 - rows / 2) * s
            box(f"calibration_{r}_{c}", x, y, s / 2, s / 2, black.name if (r + c) % 2 == 0 else white.name)
    half_x, half_y = columns * s / 2, rows * s / 2
    for side in (-1, 1):
        box(f"calibration_margin_y{side:+d}", 0.0, side * (half_y + s / 2), half_x + s, s / 2, white.name)
        box(f"calibration_margin_x{side:+d}", side * (half_x + s / 2), 0.0, s / 2, half_y, white.name)


_IMAGES: dict[tuple[object, ...], np.ndarray] = {}
