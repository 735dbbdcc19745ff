"""A scenario: the scene (a registered builder and its geometry), the MuJoCo preset, the robot and the sensors.

Robot and sensors are plugins too, so the scenario holds only their `kind` and the keys beside it; `pih.load`
validates those keys against the plugin's own `Params` once the kind is known. Two arms or two cameras are two
entries of `sensors:` (or a robot kind that has two arms), never a new top-level key.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import ConfigDict, Field, NonNegativeFloat, PositiveFloat, PositiveInt

from pih.config.base import Pair, Strict, Vector3

SensorName = Annotated[str, Field(pattern=r"^[A-Za-z][A-Za-z0-9_]*$")]


class PhysicsSpec(Strict):
    """MuJoCo solver settings; the defaults are those measured stable at 0.1 mm clearance (DESIGN.md 5)."""

    timestep_s: PositiveFloat = 0.001
    integrator: Literal["implicitfast", "implicit", "euler", "rk4"] = "implicitfast"
    cone: Literal["elliptic", "pyramidal"] = "elliptic"
    impratio: PositiveFloat = 10.0
    solver: Literal["newton", "cg", "pgs"] = "newton"
    iterations: PositiveInt = 100
    tolerance: PositiveFloat = 1e-8
    solref: Pair = (0.002, 1.0)
    solimp: Vector3 = (0.95, 0.99, 0.0001)
    margin_mm: NonNegativeFloat = 0.005
    multiccd: bool = False


class ValiditySpec(Strict):
    """When a trial's physics stops being trustworthy (its row is then `invalid`, never a success)."""

    max_penetration_fraction: Annotated[float, Field(gt=0, le=1)] = 0.2


class PluginSpec(Strict):
    """A plugin's `kind` and, beside it, its own keys (checked by the plugin's `Params` in `pih.load`)."""

    model_config = ConfigDict(extra="allow")

    kind: str

    @property
    def params(self) -> dict[str, Any]:
        """The keys beside `kind`: what the plugin's `Params` validates."""
        return dict(self.model_extra or {})


class RobotSpec(PluginSpec):
    """What holds the peg: a registered robot kind (`pih.robots`) and its parameters."""


class SensorSpec(PluginSpec):
    """One sensor: a registered sensor kind (`pih.sensors`) and its parameters; its name is its key."""


class ScenarioSpec(Strict):
    """A scene (registered builder + its geometry), its physics preset, the robot and the named sensors."""

    name: str
    scene: str
    description: str = ""
    physics: PhysicsSpec = PhysicsSpec()
    geometry: dict[str, Any] = {}
    robot: RobotSpec
    sensors: dict[SensorName, SensorSpec] = {}
    validity: ValiditySpec = ValiditySpec()
