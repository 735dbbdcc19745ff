"""Scene builders: each turns a scenario into an MjSpec with its robot and sensors, plus the facts of the scene.

A builder is registered under a name through the `pih.scenes` entry-point group, like strategies. It names
the robot kinds it can mount its peg on (`robots`), the optional primitives its robot has there (`features`,
e.g. a tilting wrist), and the mounts it offers sensors (`mounts`). `facts` needs no compiled model, so a run
can record every arm's facts in its manifest, where the report reads them.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import ClassVar

import mujoco
from pydantic import BaseModel

from pih.config import ScenarioSpec
from pih.registry import Registry


@dataclass(frozen=True)
class SceneFacts:
    """Geometry the rig, the success test and the report read, in metres, hole axis at x = y = 0."""

    radial_clearance_m: float
    polygon_error_m: float
    insertion_depth_m: float
    surface_z_m: float
    sensor_height_m: float  # wrist sensor origin above the peg tip, along the peg axis
    peg_length_m: float
    hole_radius_m: float  # nominal (the circle the polygon approximates)

    @property
    def success_radius_m(self) -> float:
        """Largest offset of an inserted peg: the clearance, plus what the polygonal hole adds at its corners."""
        return self.radial_clearance_m + self.polygon_error_m


@dataclass
class BuiltScene:
    spec: mujoco.MjSpec
    model: mujoco.MjModel
    facts: SceneFacts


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

    @abstractmethod
    def build(self, scenario: ScenarioSpec) -> BuiltScene: ...


SCENES: Registry[Scene] = Registry("scene", "pih.scenes")


def build_scene(scenario: ScenarioSpec) -> BuiltScene:
    """Build the scenario's scene with its registered builder."""
    return SCENES.get(scenario.scene)().build(scenario)
