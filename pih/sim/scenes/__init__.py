"""Scene builders: each turns a scenario into an MjSpec with its robot and sensors, plus the facts of the scene.

A builder is registered under a name through the `pih.scenes` entry-point group, like strategies. It names
the robot kinds it can mount its peg on (`robots`), the optional primitives its robot has there (`features`,
e.g. a tilting wrist), and the mounts it offers sensors (`mounts`). `facts` needs no compiled model, so a run
can record every arm's facts in its manifest, where the report reads them. `views` names the free cameras a
video of a trial may film it from: data, not MJCF elements, so filming leaves the compiled model, its scene.xml
and every row as they are.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, ClassVar

import mujoco
from pydantic import BaseModel

from pih.config import ScenarioSpec
from pih.registry import Registry
from pih.sim.facts import SceneFacts
from pih.sim.goal import FixedHole, Goal
from pih.sim.lighting import LightCondition

GoalFactory = Callable[[mujoco.MjModel, mujoco.MjData, SceneFacts], Goal]


FREE_CAMERA_FOVY_DEG = 45.0  # MuJoCo's default `visual/global/fovy`, the free camera's (a video sets it on its copy)


@dataclass(frozen=True)
class View:
    """A free camera (MuJoCo's `MjvCamera`, type free): the point it looks at (m, world), its distance from it (m),
    its azimuth about the vertical and its elevation (deg; negative looks down). Rendering only: no part of the
    model."""

    lookat: tuple[float, float, float]
    distance_m: float
    azimuth_deg: float
    elevation_deg: float


def hole_views(facts: SceneFacts, *, span_m: float, rim_span_m: float, azimuth_deg: float = 135.0,
               above_m: float = 0.0) -> dict[str, View]:  # fmt: skip
    """The views of a peg over a hole on the axis x = y = 0, the hole's face at `facts.surface_z_m`, the frame's
    height about `span_m` at what each looks at: `contact` (the default) looks down at 20 degrees at the hole's
    axis `above_m` over the face, where the peg tip is; `rim` at the rim nearest the camera, `rim_span_m` high
    (the gap the peg drops through); `side` along the face; `wide` takes in three times as much as `contact`, from
    higher. (None looks down the axis: the peg hides the hole.)"""
    lookat = (0.0, 0.0, facts.surface_z_m + above_m)
    a = math.radians(azimuth_deg)
    rim = (-facts.hole_radius_m * math.cos(a), -facts.hole_radius_m * math.sin(a), facts.surface_z_m)
    return {
        "contact": View(lookat, _distance(span_m), azimuth_deg, -20.0),
        "rim": View(rim, _distance(rim_span_m), azimuth_deg, -15.0),
        "side": View(lookat, _distance(span_m), azimuth_deg, -2.0),
        "wide": View(lookat, _distance(3 * span_m), azimuth_deg, -35.0),
    }


def _distance(span_m: float) -> float:
    """How far a free camera stands for `span_m` to fill its frame's height."""
    return span_m / (2 * math.tan(math.radians(FREE_CAMERA_FOVY_DEG / 2)))


@dataclass
class BuiltScene:
    spec: mujoco.MjSpec
    model: mujoco.MjModel
    facts: SceneFacts
    goal: GoalFactory = FixedHole  # what success is in this scene (pih.sim.goal)
    layout: Any = None  # what the scene's robot kind needs to place itself (e.g. robots.dual_arm.DualArmLayout)
    lighting: dict[str, LightCondition] = field(default_factory=dict)  # light conditions a trial may draw


class Scene(ABC):
    """A scene builder: `Params` validates the scenario's `geometry:`; `build` makes the model."""

    name: ClassVar[str]
    Params: ClassVar[type[BaseModel]]
    robots: ClassVar[tuple[str, ...]] = ("carriage",)
    features: ClassVar[frozenset[str]] = frozenset()
    mounts: ClassVar[tuple[str, ...]] = ("wrist",)

    @classmethod
    @abstractmethod
    def facts(cls, scenario: ScenarioSpec) -> SceneFacts:
        """The scene's facts from the scenario alone (no model is built)."""

    @classmethod
    def light_conditions(cls, scenario: ScenarioSpec) -> set[str]:
        """Names of the light conditions a campaign may draw for its cameras (none for a scene without)."""
        return set()

    @classmethod
    def views(cls, scenario: ScenarioSpec) -> dict[str, View]:
        """The free cameras a video may film a trial from, by name (`pih.video`); the first is the default, and
        frames the hole and the peg tip. This one, for a scene that declares none, frames the hole with room for
        the peg's width on either side."""
        facts = cls.facts(scenario)
        return hole_views(facts, span_m=4 * facts.hole_radius_m, rim_span_m=facts.hole_radius_m / 3)

    @abstractmethod
    def build(self, scenario: ScenarioSpec) -> BuiltScene: ...


SCENES: Registry[Scene] = Registry("scene", "pih.scenes")


def build_scene(scenario: ScenarioSpec) -> BuiltScene:
    """Build the scenario's scene with its registered builder."""
    return SCENES.get(scenario.scene)().build(scenario)
