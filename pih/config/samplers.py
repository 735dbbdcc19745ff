"""How a trial's starting error is drawn: position samplers and orientation samplers, tagged by `kind`."""

from __future__ import annotations

from typing import Annotated, Literal, Union

from pydantic import Field, PositiveFloat, model_validator

from pih.config.base import Strict


class UniformDisc(Strict):
    """Offset uniform over a disc (area-uniform, not radius-uniform)."""

    kind: Literal["uniform_disc"]
    radius_mm: PositiveFloat


class UniformDistance(Strict):
    """Offset whose distance from the hole axis is uniform in [0, max_mm] (radius-uniform), at a uniform angle:
    "a uniformly distributed random position error ranging from 0 to 5 mm" (paper 002, V-C)."""

    kind: Literal["uniform_distance"]
    max_mm: PositiveFloat


class UniformSquare(Strict):
    """Offset uniform over a square of side 2·half_width centred on the hole axis."""

    kind: Literal["uniform_square"]
    half_width_mm: PositiveFloat


class Normal(Strict):
    """Offset with independent normal x and y, optionally redrawn beyond max_mm."""

    kind: Literal["normal"]
    sigma_mm: PositiveFloat
    max_mm: PositiveFloat | None = None


class Fixed(Strict):
    """The same offset in every trial (a sweep over another error, or a floor with no hole)."""

    kind: Literal["fixed"]
    x_mm: float = 0.0
    y_mm: float = 0.0


class OrientationCone(Strict):
    """Tilt of the peg axis: azimuth uniform in [0, 360), inclination uniform in [0, max_deg]."""

    kind: Literal["cone"]
    max_deg: Annotated[float, Field(gt=0, lt=90)]


class AzimuthSweep(Strict):
    """Tilt of the peg axis by `inclination_deg` toward azimuths 0, step, 2·step, ... (trial i: (i mod n)·step),
    so trials = repetitions × 360/step covers each direction equally (paper 001, III-B)."""

    kind: Literal["azimuth_sweep"]
    inclination_deg: Annotated[float, Field(gt=0, lt=90)]
    azimuth_step_deg: Annotated[float, Field(gt=0, le=360)] = 10.0


PositionSampler = Union[UniformDisc, UniformDistance, UniformSquare, Normal, Fixed]  # noqa: UP007
PositionError = Annotated[PositionSampler, Field(discriminator="kind")]


class UniformDeflection(Strict):
    """The key's turn off the keyway (counterclockwise seen from above), uniform in [min_deg, max_deg]."""

    kind: Literal["uniform_deflection"]
    min_deg: Annotated[float, Field(ge=-180, le=180)]
    max_deg: Annotated[float, Field(ge=-180, le=180)]

    @model_validator(mode="after")
    def _ordered(self) -> UniformDeflection:
        if self.max_deg < self.min_deg:
            raise ValueError(f"max_deg ({self.max_deg}) is below min_deg ({self.min_deg})")
        return self


class LightChoice(Strict):
    """The light condition the cameras see a trial under: one of `conditions`, each equally likely."""

    kind: Literal["choice"]
    conditions: Annotated[list[str], Field(min_length=1)]


OrientationError = Annotated[Union[OrientationCone, AzimuthSweep], Field(discriminator="kind")]  # noqa: UP007
UNION_TAGS = frozenset(
    {
        "uniform_disc",
        "uniform_distance",
        "uniform_square",
        "normal",
        "fixed",
        "cone",
        "azimuth_sweep",
        "uniform_deflection",
        "choice",
    }
)


class InitialErrorSpec(Strict):
    """How each trial's starting error is drawn; the same draw is used for every strategy.

    `position_at` says which point of the peg the position error is drawn for: its tip (the end that meets the
    hole) or its top (the robot side, a peg length up its axis). They differ once the peg is tilted: paper 001
    draws and bins the error "based on the top position of the peg" (III-D).
    """

    position: PositionError
    position_at: Literal["tip", "top"] = "tip"
    orientation: OrientationError | None = None
    deflection: UniformDeflection | None = None  # a sixth joint's turn off registration (keyed square stage)
    light: LightChoice | None = None  # the cameras' light condition
