"""Scene builders: each turns a scenario into an MjSpec with its robot and sensors, plus the facts of the scene.

A builder is registered under a name through the `pih.scenes` entry-point group, like strategies. It names
the robot kinds it can mount its peg on (`robots`), the optional primitives its robot has there (`features`,
e.g. a tilting wrist), and the mounts it offers sensors (`mounts`). `facts` needs no compiled model, so a run
can record every arm's facts in its manifest, where the report reads them.
"""

from __future__ import annotations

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

    @abstractmethod
    def build(self, scenario: ScenarioSpec) -> BuiltScene: ...


SCENES: Registry[Scene] = Registry("scene", "pih.scenes")


def build_scene(scenario: ScenarioSpec) -> BuiltScene:
    """Build the scenario's scene with its registered builder."""
    return SCENES.get(scenario.scene)().build(scenario)
