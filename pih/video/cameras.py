"""Which camera films a trial: a free camera the scene declares (`Scene.views`, the first its default) or a camera
of the scene's model (the square stage's end and bottom cameras), by name."""

from __future__ import annotations

from collections.abc import Callable, Iterable

import mujoco

from pih.config import ScenarioSpec
from pih.errors import InputError
from pih.sim.scenes import SCENES, View


def scene_views(scenario: ScenarioSpec) -> dict[str, View]:
    """The free cameras the scenario's scene declares, by name, the default first."""
    return SCENES.get(scenario.scene).views(scenario)


def model_cameras(model: mujoco.MjModel) -> list[str]:
    """The named cameras of a compiled model."""
    names = (mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, i) for i in range(model.ncam))
    return [name for name in names if name]


def choose_camera(name: str | None, scenario: ScenarioSpec, model: mujoco.MjModel, *, what: str) -> View | str:
    """The view `name` stands for in this scenario (None: the scene's default), or the model's camera of that name;
    an InputError naming every camera there is otherwise."""
    views = scene_views(scenario)
    if name is None:
        return next(iter(views.values()))
    if name in views:
        return views[name]
    cameras = model_cameras(model)
    if name in cameras:
        return name
    raise InputError(f"{what} {name!r}: no camera of scenario {scenario.name!r}; {known(views, cameras)}")


def known(views: Iterable[str], cameras: Iterable[str]) -> str:
    """'its cameras: contact (the default), side, ...; the model's: end_camera' for a message."""
    names = [f"{v} (the default)" if i == 0 else v for i, v in enumerate(views)]
    model = list(cameras)
    return f"its cameras: {', '.join(names)}" + (f"; the model's: {', '.join(model)}" if model else "")


def refuse_unknown_cameras(name: str | None, scenarios: Iterable[ScenarioSpec],
                           model_of: Callable[[ScenarioSpec], mujoco.MjModel], *, what: str) -> None:  # fmt: skip
    """An InputError unless `name` is a camera of every scenario (a view its scene declares, else a camera of its
    model, which `model_of` builds only when the name is not a declared view)."""
    if name is None:
        return
    for scenario in scenarios:
        if name not in scene_views(scenario):
            choose_camera(name, scenario, model_of(scenario), what=what)
