"""Draw a trial's starting errors from its InitialErrorSpec."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from pih.config import AzimuthSweep, Fixed, InitialErrorSpec, Normal, UniformDisc, UniformDistance, UniformSquare


def sample_initial_error(
    spec: InitialErrorSpec, rng: np.random.Generator, trial: int = 0, *, peg_length_mm: float = 0.0
) -> dict[str, float | str]:
    """Peg-axis offset from the hole axis (mm) and, if asked, the tilt of the peg axis (degrees), the key's
    deflection off its keyway (degrees) and the cameras' light condition (a name). Drawn in that order, so
    a campaign without the later ones keeps the starts it always had.

    `x_mm`, `y_mm` are always the tip's offset (where the robot places the peg). With `position_at: top` the
    position is drawn for the top, `peg_length_mm` up the axis, and the tip is where the tilt puts it:
    the same random numbers as a tip-drawn campaign, so the two differ only in which point they fix.
    `trial` only matters to a sweep, which is not random: trial i takes the sweep's i-th setting.
    """
    x, y = _sample_position(spec.position, rng)
    tilt: dict[str, float] = {}
    orientation = spec.orientation
    if isinstance(orientation, AzimuthSweep):
        steps = max(1, round(360.0 / orientation.azimuth_step_deg))
        tilt["tilt_azimuth_deg"] = (trial % steps) * orientation.azimuth_step_deg
        tilt["tilt_deg"] = orientation.inclination_deg
    elif orientation is not None:
        tilt["tilt_azimuth_deg"] = float(rng.uniform(0.0, 360.0))
        tilt["tilt_deg"] = float(rng.uniform(0.0, orientation.max_deg))
    top: dict[str, float] = {}
    if spec.position_at == "top":
        lean_x, lean_y = top_lean_mm(tilt, peg_length_mm)
        top = {"top_x_mm": x, "top_y_mm": y}
        x, y = x - lean_x, y - lean_y
    error: dict[str, float | str] = {
        "x_mm": x,
        "y_mm": y,
        "distance_mm": math.hypot(x, y),
        "azimuth_deg": math.degrees(math.atan2(y, x)),
        **top,
        **tilt,
    }
    if spec.deflection is not None:
        error["deflection_deg"] = float(rng.uniform(spec.deflection.min_deg, spec.deflection.max_deg))
    if spec.light is not None:
        error["light"] = spec.light.conditions[int(rng.integers(len(spec.light.conditions)))]
    return error


def top_lean_mm(error: Mapping[str, float | str], peg_length_mm: float) -> tuple[float, float]:
    """How far (x, y in mm) the tilt puts the peg's top from its tip: the peg length times the sine of the
    inclination, toward the tilt azimuth (the top leans toward it)."""
    lean = peg_length_mm * math.sin(math.radians(float(error.get("tilt_deg", 0.0))))
    azimuth = math.radians(float(error.get("tilt_azimuth_deg", 0.0)))
    return lean * math.cos(azimuth), lean * math.sin(azimuth)


def _sample_position(
    spec: UniformDisc | UniformDistance | UniformSquare | Normal | Fixed, rng: np.random.Generator
) -> tuple[float, float]:
    if isinstance(spec, Fixed):
        return spec.x_mm, spec.y_mm
    if isinstance(spec, UniformDisc):
        radius = spec.radius_mm * math.sqrt(rng.uniform())
        angle = rng.uniform(0.0, 2.0 * math.pi)
        return radius * math.cos(angle), radius * math.sin(angle)
    if isinstance(spec, UniformDistance):
        radius = spec.max_mm * rng.uniform()
        angle = rng.uniform(0.0, 2.0 * math.pi)
        return radius * math.cos(angle), radius * math.sin(angle)
    if isinstance(spec, UniformSquare):
        x, y = rng.uniform(-spec.half_width_mm, spec.half_width_mm, size=2)
        return float(x), float(y)
    while True:
        x, y = rng.normal(0.0, spec.sigma_mm, size=2)
        if spec.max_mm is None or math.hypot(x, y) <= spec.max_mm:
            return float(x), float(y)
