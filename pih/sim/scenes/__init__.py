"""Scene builders: each turns a scenario's geometry into an MjSpec plus the facts the rig needs.

A builder is registered under a name through the `pih.scenes` entry-point group, like strategies.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import ClassVar

import mujoco
from pydantic import BaseModel

from pih.errors import InputError
from pih.registry import Registry
from pih.sim.carriage import DriveGains
from pih.spec import InitialErrorSpec, ScenarioSpec


@dataclass(frozen=True)
class SceneFacts:
    """Geometry the rig and the success test read, in metres, hole axis at x = y = 0."""

    radial_clearance_m: float
    polygon_error_m: float
    insertion_depth_m: float
    surface_z_m: float
    sensor_height_m: float  # wrist sensor origin above the peg tip, along the peg axis

    @property
    def success_radius_m(self) -> float:
        """Largest offset of an inserted peg: the clearance, plus what the polygonal hole adds at its corners."""
        return self.radial_clearance_m + self.polygon_error_m


@dataclass
class BuiltScene:
    spec: mujoco.MjSpec
    model: mujoco.MjModel
    facts: SceneFacts
    gains: DriveGains


class Scene(ABC):
    """A scene builder: `Params` validates the scenario's `geometry:`; `build` makes the model."""

    name: ClassVar[str]
    Params: ClassVar[type[BaseModel]]
    supports_orientation_error: ClassVar[bool] = False

    @classmethod
    def check_supports(cls, initial_error: InitialErrorSpec, *, where: str) -> None:
        """Reject starting errors this scene cannot apply, before anything runs."""
        if initial_error.orientation is not None and not cls.supports_orientation_error:
            raise InputError(
                f"{where}: initial_error.orientation: scene {cls.name!r} has no rotational freedom "
                f"to apply a tilt (got {initial_error.orientation.model_dump()})"
            )

    @abstractmethod
    def build(self, scenario: ScenarioSpec) -> BuiltScene: ...


SCENES: Registry[Scene] = Registry("scene", "pih.scenes")


def build_scene(scenario: ScenarioSpec) -> BuiltScene:
    """Build the scenario's scene with its registered builder."""
    return SCENES.get(scenario.scene)().build(scenario)
