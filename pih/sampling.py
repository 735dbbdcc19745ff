"""Draw a trial's starting errors from its InitialErrorSpec."""

from __future__ import annotations

import math

import numpy as np

from pih.spec import InitialErrorSpec, Normal, UniformDisc, UniformSquare


def sample_initial_error(spec: InitialErrorSpec, rng: np.random.Generator) -> dict[str, float]:
    """Peg-axis offset from the hole axis (mm) and, if asked, the tilt of the peg axis (degrees)."""
    x, y = _sample_position(spec.position, rng)
    error = {
        "x_mm": x,
        "y_mm": y,
        "distance_mm": math.hypot(x, y),
        "azimuth_deg": math.degrees(math.atan2(y, x)),
    }
    if spec.orientation is not None:
        error["tilt_azimuth_deg"] = float(rng.uniform(0.0, 360.0))
        error["tilt_deg"] = float(rng.uniform(0.0, spec.orientation.max_deg))
    return error


def _sample_position(spec: UniformDisc | UniformSquare | Normal, rng: np.random.Generator) -> tuple[float, float]:
    if isinstance(spec, UniformDisc):
        radius = spec.radius_mm * math.sqrt(rng.uniform())
        angle = rng.uniform(0.0, 2.0 * math.pi)
        return radius * math.cos(angle), radius * math.sin(angle)
    if isinstance(spec, UniformSquare):
        x, y = rng.uniform(-spec.half_width_mm, spec.half_width_mm, size=2)
        return float(x), float(y)
    while True:
        x, y = rng.normal(0.0, spec.sigma_mm, size=2)
        if spec.max_mm is None or math.hypot(x, y) <= spec.max_mm:
            return float(x), float(y)
