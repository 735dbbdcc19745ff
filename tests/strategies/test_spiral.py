"""Spiral geometry and the hand-computable search time π·d²/(p·v)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pih.load import load_campaign
from pih.strategies import STRATEGIES
from pih.strategies.spiral import archimedes_spiral
from tests.conftest import REPO, open_carriage

MM = 1e-3


def test_spiral_speed_is_constant_and_pitch_is_per_turn() -> None:
    pitch, speed, dt = 0.08 * MM, 2 * MM, 1e-3
    path, velocity = archimedes_spiral(pitch_m=pitch, speed_m_s=speed, dt_s=dt, max_radius_m=1 * MM)
    np.testing.assert_allclose(np.hypot(*velocity.T), speed, rtol=1e-3)
    steps = np.hypot(*np.diff(path, axis=0).T)
    np.testing.assert_allclose(steps, speed * dt, rtol=5e-3)  # chords are shorter than arcs near the tight centre
    midpoint_velocity = (velocity[1:] + velocity[:-1]) / 2
    np.testing.assert_allclose(np.diff(path, axis=0), midpoint_velocity * dt, atol=0.01 * speed * dt)
    radius = np.hypot(*path.T)
    angle = np.unwrap(np.arctan2(path[:, 1], path[:, 0]))
    np.testing.assert_allclose(radius, pitch * angle / (2 * math.pi), atol=1e-8)
    assert radius[-1] == pytest.approx(1 * MM, abs=speed * dt)
    expected_length = math.pi * (1 * MM) ** 2 / pitch  # area swept per unit length is the pitch
    assert len(path) * speed * dt == pytest.approx(expected_length, rel=0.01)


@pytest.mark.parametrize("distance_mm, azimuth_deg", [(0.3, 30.0), (0.5, 200.0)])
def test_time_to_find_the_hole_matches_pi_d2_over_pv(distance_mm: float, azimuth_deg: float) -> None:
    spec = load_campaign(REPO / "campaigns" / "spiral_60mm.yaml")
    params = spec.strategies[0].params
    strategy = STRATEGIES.get("spiral").from_dict(params)
    rig, carriage = open_carriage(spec.scenario, budget_s=20, seed=1)
    a = math.radians(azimuth_deg)
    carriage.start(x_m=distance_mm * MM * math.cos(a), y_m=distance_mm * MM * math.sin(a))
    outcome = strategy.run(carriage, np.random.default_rng(2))
    assert outcome.finished and rig.is_inserted()
    pitch, speed = params["pitch_mm"], carriage.params.move_speed_mm_s  # the spiral moves at its robot's speed
    assert params["speed_mm_s"] is None and speed == 2.0
    expected = math.pi * distance_mm**2 / (pitch * speed)
    one_turn = 2 * math.pi * distance_mm / speed  # the path passes the hole's azimuth once per turn
    touch = 0.5 / 2.0 + 0.1  # approach gap at touch speed, then the press ramp
    assert abs(outcome.info["found_at_s"] - touch - expected) < one_turn
