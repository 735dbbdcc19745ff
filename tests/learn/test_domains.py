"""Domain labels of (ρ, θ) at and around every boundary, feeds, and sampling inside a domain."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pih.learn.domains import COINCIDENCE, DomainSpec, classes, domain_of, feed, sample_offset, theta_domain

SPEC = DomainSpec()
EPS = 1e-6


def peg_offset(rho: float, theta_deg: float) -> tuple[float, float]:
    """Peg offset whose position vector (peg → hole) has length ρ and azimuth θ."""
    return -rho * math.cos(math.radians(theta_deg)), -rho * math.sin(math.radians(theta_deg))


@pytest.mark.parametrize(
    "rho, expected",
    [(0.0, COINCIDENCE), (0.05, COINCIDENCE), (0.05 + EPS, "small"), (0.3, "small"), (0.3 + EPS, "large"),
     (0.6, "large"), (0.9, "large")],
)  # fmt: skip
def test_rho_boundaries(rho: float, expected: str) -> None:
    label = domain_of(*peg_offset(rho, 30.0), SPEC)
    assert label == expected or label.startswith(expected + "-")


@pytest.mark.parametrize("line", range(4))
def test_linear_domain_edges(line: int) -> None:
    centre = 90.0 * line
    assert theta_domain(centre, SPEC) == f"L{line}"
    assert theta_domain(centre + 5.0, SPEC) == f"L{line}"
    assert theta_domain(centre - 5.0, SPEC) == f"L{line}"
    assert theta_domain(centre + 5.0 + EPS, SPEC) == f"S{(2 * line) % 8}"
    assert theta_domain(centre - 5.0 - EPS, SPEC) == f"S{(2 * line - 1) % 8}"


@pytest.mark.parametrize("sector", [1, 3, 5, 7])
def test_sector_edges_at_the_diagonals(sector: int) -> None:
    edge = 45.0 * sector
    assert theta_domain(edge - EPS, SPEC) == f"S{sector - 1}"
    assert theta_domain(edge, SPEC) == f"S{sector}"
    assert theta_domain(edge + EPS, SPEC) == f"S{sector}"


def test_theta_wraps_and_points_from_peg_to_hole() -> None:
    assert theta_domain(-1.0, SPEC) == "L0" and theta_domain(359.0, SPEC) == "L0" and theta_domain(-10, SPEC) == "S7"
    # peg sitting on the −x side of the hole: the hole is at θ = 0 from the peg
    assert domain_of(-0.4, 0.0, SPEC) == "large-L0"
    assert domain_of(-0.2, -0.2, SPEC) == "small-S1"  # θ = 45° exactly starts sector 1


def test_feeds_are_the_papers() -> None:
    assert feed("large-S1", SPEC) == (0.4, 67.5)
    assert feed("small-S0", SPEC) == (0.08, 22.5)
    assert feed("small-L0", SPEC) == (0.08, 0.0)
    assert feed("large-L3", SPEC) == (0.4, 270.0)
    assert feed(COINCIDENCE, SPEC) == (0.0, 0.0)
    assert len(classes()) == 25 and len(set(classes())) == 25


def test_feed_reduces_rho_from_every_domain() -> None:
    rng = np.random.default_rng(3)
    for label in classes()[1:]:
        for _ in range(20):
            x, y = sample_offset(label, SPEC, rng)
            step, azimuth = feed(label, SPEC)
            if math.hypot(x, y) < step:  # a large step may overshoot a point just past 0.3 mm
                continue
            nx, ny = x + step * math.cos(math.radians(azimuth)), y + step * math.sin(math.radians(azimuth))
            assert math.hypot(nx, ny) < math.hypot(x, y), (label, x, y)


def test_samples_fall_in_their_domain() -> None:
    rng = np.random.default_rng(0)
    for label in classes():
        for _ in range(50):
            assert domain_of(*sample_offset(label, SPEC, rng), SPEC) == label
