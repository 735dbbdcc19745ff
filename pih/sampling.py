"""Draw a trial's starting errors from its InitialErrorSpec."""

from __future__ import annotations

import math

import numpy as np

from pih.config import AzimuthSweep, Fixed, InitialErrorSpec, Normal, UniformDisc, UniformDistance, UniformSquare


def sample_initial_error(spec: InitialErrorSpec, rng: np.random.Generator, trial: int = 0) -> dict[str, float | str]:
    """Peg-axis offset from the hole axis (mm) and, if asked, the tilt of the peg axis (degrees), the key's
    deflection off its keyway (degrees) and the cameras' light condition (a name). Drawn in that order, so
    a campaign without the later ones keeps the starts it always had.

    `trial` only matters to a sweep, which is not random: trial i takes the sweep's i-th setting.
    """
    x, y = _sample_position(spec.position, rng)
    error: dict[str, float | str] = {
        "x_mm": x,
        "y_mm": y,
        "distance_mm": math.hypot(x, y),
        "azimuth_deg": math.degrees(math.atan2(y, x)),
    }
    orientation = spec.orientation
    if isinstance(orientation, AzimuthSweep):
        steps = max(1, round(360.0 / orientation.azimuth_step_deg))
        error["tilt_azimuth_deg"] = (trial % steps) * orientation.azimuth_step_deg
        error["tilt_deg"] = orientation.inclination_deg
    elif orientation is not None:
        error["tilt_azimuth_deg"] = float(rng.uniform(0.0, 360.0))
        error["tilt_deg"] = float(rng.uniform(0.0, orientation.max_deg))
    if spec.deflection is not None:
        error["deflection_deg"] = float(rng.uniform(spec.deflection.min_deg, spec.deflection.max_deg))
    if spec.light is not None:
        error["light"] = spec.light.conditions[int(rng.integers(len(spec.light.conditions)))]
    return error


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
