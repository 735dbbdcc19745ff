"""A trial's frames, rendered offscreen from the copies `capture.FrameRecorder` took, once the trial is over.

Each copy goes into a rendering copy of the model and an MjData of its own, which only its kinematics (and the
cameras' and lights' poses) are computed on; the trial's model and data are never rendered from. The rendering
copy also makes the scene legible: a scene without lights gets a brighter headlight, and geoms the scene left in
MuJoCo's default grey, without a material, are coloured (the peg's body copper, what is fixed to the world
blue-grey). The renderer holds an OpenGL context, which cannot be pickled: it is made in the process that renders,
once per model and frame size, and reused (as the cameras' are, `pih.sim.sensors.camera`).
"""

from __future__ import annotations

import copy
from collections.abc import Iterator, Sequence

import mujoco
import numpy as np

from pih.config.campaign import VIDEO_FPS
from pih.sim.lighting import LightCondition
from pih.sim.scenes import FREE_CAMERA_FOVY_DEG, View
from pih.video.capture import Snapshot
from pih.video.encode import encode_mp4
from pih.video.overlay import draw_lines

WIDTH, HEIGHT = 640, 480  # even sides (yuv420p), MuJoCo's default offscreen buffer
TEXT_PX = 16
PEG_RGBA = (0.80, 0.52, 0.25, 1.0)
FIXED_RGBA = (0.50, 0.58, 0.68, 1.0)
_DEFAULT_RGBA = (0.5, 0.5, 0.5, 1.0)
_LIGHT_FIELDS = ("light_diffuse", "light_specular", "light_ambient", "mat_emission")


class Film:
    """This process's renderer for one model: its rendering copy, an MjData of its own and the OpenGL context."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        self.render_model = copy.copy(model)  # never the trial's model: colours and lights change this copy only
        vis = self.render_model.vis
        vis.global_.offwidth, vis.global_.offheight = max(vis.global_.offwidth, WIDTH), max(vis.global_.offheight,
                                                                                              HEIGHT)  # fmt: skip
        vis.global_.fovy = FREE_CAMERA_FOVY_DEG  # the free cameras' field of view, which the scenes' views assume
        _make_legible(self.render_model)
        self.data = mujoco.MjData(self.render_model)
        self.renderer = mujoco.Renderer(self.render_model, HEIGHT, WIDTH)

    def frames(self, snapshots: Sequence[Snapshot], *, camera: View | str, light: LightCondition | None,
               lines: Sequence[str] = (), speed: float = 1.0) -> Iterator[np.ndarray]:  # fmt: skip
        """Each snapshot rendered through `camera`, under `light` (None: the model's own lights), with `lines`,
        then the simulated time and the force each load sensor read, written on it."""
        for name in _LIGHT_FIELDS:
            getattr(self.render_model, name)[:] = getattr(self.model, name)
        if light is not None:
            light.apply(self.render_model)
        view = _free_camera(camera) if isinstance(camera, View) else camera
        pace = "real time" if speed == 1 else f"{speed:g}x real time"
        for snapshot in snapshots:
            self._pose(snapshot)
            self.renderer.update_scene(self.data, camera=view)
            text = [*lines, f"t = {snapshot.time_s:7.3f} s  ({pace})"]
            text += [_force_line(name, force, several=len(snapshot.forces) > 1) for name, force in
                     snapshot.forces.items()]  # fmt: skip
            yield draw_lines(self.renderer.render(), text, size_px=TEXT_PX)

    def _pose(self, snapshot: Snapshot) -> None:
        d, m = self.data, self.render_model
        d.qpos[:] = snapshot.qpos
        d.mocap_pos[:] = snapshot.mocap_pos
        d.mocap_quat[:] = snapshot.mocap_quat
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_camlight(m, d)


def film(model: mujoco.MjModel, snapshots: Sequence[Snapshot], *, camera: View | str,
         light: LightCondition | None = None, lines: Sequence[str] = (),
         speed: float = 1.0) -> tuple[bytes, int]:  # fmt: skip
    """The MP4 of a trial's snapshots at VIDEO_FPS (see `Film.frames`), and its frame count."""
    frames = _film_for(model).frames(snapshots, camera=camera, light=light, lines=lines, speed=speed)
    return encode_mp4(frames, fps=VIDEO_FPS, size=(WIDTH, HEIGHT))


def _film_for(model: mujoco.MjModel) -> Film:
    """The renderer for `model`, made once per process (trials reuse their compiled scene, so their renderer)."""
    found = _FILMS.get(id(model))
    if found is None or found.model is not model:  # an id a collected model had: a new renderer
        found = _FILMS[id(model)] = Film(model)
    return found


_FILMS: dict[int, Film] = {}


def _free_camera(view: View) -> mujoco.MjvCamera:
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    camera.lookat[:] = view.lookat
    camera.distance = view.distance_m
    camera.azimuth = view.azimuth_deg
    camera.elevation = view.elevation_deg
    return camera


def _force_line(name: str, force: np.ndarray, *, several: bool) -> str:
    magnitude = float(np.linalg.norm(force))
    return f"{name + ': ' if several else ''}|F| = {magnitude:6.2f} N   Fz = {float(force[2]):+7.2f} N"


def _make_legible(model: mujoco.MjModel) -> None:
    """Colour the geoms left in the default grey without a material, and light a scene that has no lights."""
    grey = np.all(model.geom_rgba == _DEFAULT_RGBA, axis=1) & (model.geom_matid < 0)
    fixed = model.body_weldid[model.geom_bodyid] == 0
    model.geom_rgba[grey & fixed] = FIXED_RGBA
    peg = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "peg")
    if peg >= 0:
        model.geom_rgba[grey & (model.geom_bodyid == model.geom_bodyid[peg])] = PEG_RGBA
    if model.nlight == 0:
        headlight = model.vis.headlight
        headlight.ambient[:], headlight.diffuse[:], headlight.specular[:] = 0.35, 0.65, 0.2
