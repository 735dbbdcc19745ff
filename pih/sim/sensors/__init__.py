"""Sensors: each a kind registered through the `pih.sensors` entry-point group, named by the scenario.

A sensor kind is one class. On the model side, `attach` adds its MuJoCo elements where the scene offers a
mount of the name the sensor's `mount` key gives. On the trial side, an instance reads the simulation every
`every` physics steps (the rig's sensor schedule), with noise drawn from its own seeded stream.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar

import mujoco
import numpy as np

from pih.config import ScenarioSpec, Strict
from pih.registry import Registry
from pih.sim.lighting import LightCondition


class SensorParams(Strict):
    """Base of every sensor kind's parameters: where the scene mounts it.

    `test_time_keys`: keys that describe the sensor's condition on the day of a test (its drift since a model was
    trained), which a trained model may be tested under other values of (see `pih.sim.conditions`).
    """

    test_time_keys: ClassVar[frozenset[str]] = frozenset()

    mount: str = "wrist"


class Sensor(ABC):
    """One named sensor of a trial: its schedule, its reading, and what the rig's checks and traces need."""

    name: ClassVar[str]  # the kind, e.g. "wrench"
    Params: ClassVar[type[SensorParams]] = SensorParams
    every: int  # physics steps between samples

    @classmethod
    @abstractmethod
    def attach(cls, spec: mujoco.MjSpec, body: mujoco.MjsBody, pos: list[float], *, name: str,
               params: SensorParams) -> None:  # fmt: skip
        """Add this sensor's MuJoCo elements to `body` at `pos` (the scene's mount)."""

    @abstractmethod
    def sample(self, data: mujoco.MjData) -> None:
        """Take one reading of the simulation (called by the rig on this sensor's schedule)."""

    tare_steps: int = 0  # physics steps the rig settles for before taring (0: nothing to tare)

    def begin_window(self) -> None:  # noqa: B027 - most sensors keep no tare window
        """Start collecting the readings a later `tare` zeroes on."""

    def tare(self) -> None:  # noqa: B027
        """Zero on the readings collected since `begin_window`."""

    def set_lighting(self, name: str, condition: LightCondition) -> None:  # noqa: B027 - only cameras render
        """The trial's light condition (a sensor that renders applies it; others ignore it)."""

    def load(self) -> tuple[float, float] | None:
        """|F| (N) and |M| (N·m) of the latest reading, for the safety stop; None if this sensor reads no load."""
        return None

    def trace_columns(self) -> tuple[str, ...]:
        """Names of the values this sensor adds to a trace row (prefixed by the rig with the sensor's name)."""
        return ()

    def trace_values(self) -> np.ndarray | list[float]:
        return []


SENSORS: Registry[Sensor] = Registry("sensor", "pih.sensors")


def mount_sensors(spec: mujoco.MjSpec, scenario: ScenarioSpec, mount: str, body: mujoco.MjsBody,
                  pos: list[float]) -> None:  # fmt: skip
    """Attach every sensor of the scenario whose `mount` is `mount` to `body` at `pos`, in the scenario's order."""
    for name, sensor in scenario.sensors.items():
        cls = SENSORS.get(sensor.kind)
        params = cls.Params.model_validate(sensor.params)
        if params.mount == mount:
            cls.attach(spec, body, pos, name=name, params=params)
