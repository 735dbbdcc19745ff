"""Ground truth: where the peg is against what it must enter, and what counts as inserted.

A scene says what success is by the `Goal` it builds with its model; the rig reads it for the row and the
success test after the strategy is done, never hands it to a strategy as a reading. Most scenes have one
fixed hole at x = y = 0 (`FixedHole`); a scene whose hole moves, or that has two (the layered task's
through-hole ring and coil), builds its own.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Any

import mujoco
import numpy as np

from pih.sim.facts import SceneFacts


class Goal(ABC):
    """One trial's ground truth, read from its MjData."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, facts: SceneFacts) -> None:
        self.model, self.data, self.facts = model, data, facts

    @abstractmethod
    def tip_z(self) -> float:
        """Height of the peg tip (the centre of its end face) in the world."""

    @abstractmethod
    def true_offset(self) -> tuple[float, float]:
        """The peg tip's offset (m) from the axis of the hole it must enter."""

    @abstractmethod
    def depth(self) -> float:
        """How far (m) the tip is below the surface of that hole."""

    @abstractmethod
    def is_inserted(self) -> bool:
        """Success, defined once for the scene."""

    def shortfall(self) -> str:
        """Why the peg is not in, for the reason of a trial whose strategy thought it was."""
        return "it is not within the clearance at depth"

    def offsets(self) -> dict[str, tuple[float, float]]:
        """The tip's offset (m) from the axis of each hole of the scene, by name (one fixed hole: "hole")."""
        return {"hole": self.true_offset()}

    def extra_fields(self) -> dict[str, Any]:
        """Ground-truth row fields beyond the common ones (reserved: no strategy may write them)."""
        return {}

    def landmarks(self) -> dict[str, np.ndarray]:
        """True positions (world, m) of the features a camera strategy looks for, drawn on saved frames."""
        return {}


class FixedHole(Goal):
    """A hole fixed at x = y = 0 with its surface at `facts.surface_z_m`; the peg tip is the site `tip`."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, facts: SceneFacts) -> None:
        super().__init__(model, data, facts)
        self._tip = model.site("tip").id

    def tip_z(self) -> float:
        return float(self.data.site_xpos[self._tip, 2])

    def true_offset(self) -> tuple[float, float]:
        x, y, _ = self.data.site_xpos[self._tip]
        return float(x), float(y)

    def depth(self) -> float:
        return self.facts.surface_z_m - self.tip_z()

    def is_inserted(self) -> bool:
        """Tip below the insertion depth, within the clearance of the hole axis."""
        return self.depth() >= self.facts.insertion_depth_m - 1e-9 and math.hypot(*self.true_offset()) <= (
            self.facts.success_radius_m
        )
