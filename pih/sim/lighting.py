"""Light conditions a camera sees the scene under, set through MuJoCo's light and material settings.

A condition is applied to a camera's own copy of the model (rendering fields only), so physics never sees it:
intense light saturates the machined steel's highlights and low light buries its edges in the sensor's noise
because of how MuJoCo shades the scene, not because anything is painted onto the image.
"""

from __future__ import annotations

import mujoco
from pydantic import Field, NonNegativeFloat

from pih.config import Strict

BACKLIGHT_MATERIAL = "backlight"  # what a bottom camera sees through a gap: the room's light above the gear


class LightCondition(Strict):
    """One light condition: every light's diffuse, specular and ambient level, and the room light behind gaps."""

    diffuse: NonNegativeFloat
    specular: NonNegativeFloat
    ambient: NonNegativeFloat
    backlight: float = Field(ge=0, le=1)

    def apply(self, model: mujoco.MjModel) -> None:
        """Write the condition into `model`'s lights and into the backlight material's emission."""
        model.light_diffuse[:] = self.diffuse
        model.light_specular[:] = self.specular
        model.light_ambient[:] = self.ambient
        for i in range(model.nmat):
            if model.material(i).name == BACKLIGHT_MATERIAL:
                model.mat_emission[i] = self.backlight
