"""Deviation domains of the keyed-peg paper (000, III-A.2, figure 4) and their feed steps.

The position vector runs from the peg centre to the hole centre: ρ is its length, θ its azimuth. Along ρ
the domains are coincidence (ρ ≤ 0.05 mm), small (0.05 < ρ ≤ 0.3) and large (ρ > 0.3; starts are within
0.6). Along θ there are four linear domains of half-width w around 0°, 90°, 180°, 270° and eight 45°
sector domains between. Classes: 'coincidence' (θ is undefined once the peg can drop in, and the wrench
then carries none of it) plus every (ρ, θ) pair of the small and large domains: 1 + 2 × 12 = 25.
"""

from __future__ import annotations

import math
from typing import Annotated

import numpy as np
from pydantic import Field, PositiveFloat, model_validator

from pih.config import Strict

COINCIDENCE = "coincidence"
SECTORS = 8
LINES = 4


class DomainSpec(Strict):
    coincidence_mm: PositiveFloat = 0.05
    small_mm: PositiveFloat = 0.3
    large_mm: PositiveFloat = 0.6
    linear_half_width_deg: Annotated[float, Field(gt=0, lt=22.5)] = 5.0
    step_large_mm: PositiveFloat = 0.4
    step_small_mm: PositiveFloat = 0.08
    step_coincidence_mm: Annotated[float, Field(ge=0)] = 0.0

    @model_validator(mode="after")
    def _ordered(self) -> DomainSpec:
        if not self.coincidence_mm < self.small_mm < self.large_mm:
            raise ValueError("need coincidence_mm < small_mm < large_mm")
        return self


def theta_domain(theta_deg: float, spec: DomainSpec) -> str:
    """'L0'..'L3' within w of 0/90/180/270 degrees, else the 45° sector 'S0'..'S7' holding θ."""
    theta = theta_deg % 360.0
    nearest_line = round(theta / 90.0) % LINES
    if abs((theta - 90.0 * nearest_line + 180.0) % 360.0 - 180.0) <= spec.linear_half_width_deg:
        return f"L{nearest_line}"
    return f"S{int(theta // 45.0) % SECTORS}"


def rho_domain(rho_mm: float, spec: DomainSpec) -> str:
    if rho_mm <= spec.coincidence_mm:
        return COINCIDENCE
    return "small" if rho_mm <= spec.small_mm else "large"


def domain_of(peg_x_mm: float, peg_y_mm: float, spec: DomainSpec) -> str:
    """Class of a peg whose axis is offset (x, y) from the hole axis (the vector to the hole is −(x, y))."""
    rho = math.hypot(peg_x_mm, peg_y_mm)
    radial = rho_domain(rho, spec)
    if radial == COINCIDENCE:
        return COINCIDENCE
    return f"{radial}-{theta_domain(math.degrees(math.atan2(-peg_y_mm, -peg_x_mm)), spec)}"


def classes() -> list[str]:
    thetas = [f"S{i}" for i in range(SECTORS)] + [f"L{j}" for j in range(LINES)]
    return [COINCIDENCE] + [f"{r}-{t}" for r in ("small", "large") for t in thetas]


def feed(label: str, spec: DomainSpec) -> tuple[float, float]:
    """Step (mm) and azimuth (deg) to move the peg for a class: δi = 22.5° + 45°·i, δj = 90°·j."""
    if label == COINCIDENCE:
        return spec.step_coincidence_mm, 0.0
    radial, angular = label.split("-")
    step = spec.step_small_mm if radial == "small" else spec.step_large_mm
    index = int(angular[1:])
    return step, (22.5 + 45.0 * index) if angular[0] == "S" else 90.0 * index


def sample_offset(label: str, spec: DomainSpec, rng: np.random.Generator) -> tuple[float, float]:
    """A peg offset (x, y) in mm drawn area-uniformly from the domain of `label`."""
    if label == COINCIDENCE:
        low, high, angles = 0.0, spec.coincidence_mm, (0.0, 360.0)
    else:
        radial, angular = label.split("-")
        low, high = (spec.coincidence_mm, spec.small_mm) if radial == "small" else (spec.small_mm, spec.large_mm)
        angles = _theta_range(angular, spec)
    while True:
        rho = math.sqrt(rng.uniform(low**2, high**2))
        theta = rng.uniform(*angles)
        x, y = -rho * math.cos(math.radians(theta)), -rho * math.sin(math.radians(theta))
        if domain_of(x, y, spec) == label and rho > 0.0:  # open lower bounds: redraw the rare exact edge
            return x, y


def _theta_range(angular: str, spec: DomainSpec) -> tuple[float, float]:
    w, index = spec.linear_half_width_deg, int(angular[1:])
    if angular[0] == "L":
        return 90.0 * index - w, 90.0 * index + w
    start, end = 45.0 * index, 45.0 * (index + 1)
    if index % 2 == 0:
        start += w  # a sector starting on 0/90/180/270 gives up w to the linear domain there
    else:
        end -= w
    return start, end
