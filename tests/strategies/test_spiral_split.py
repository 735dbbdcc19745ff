"""Bi-spiral split (paper 002, eq. 4-7): closed form at λ = 0, agreement with SciPy on the nonlinear problem."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.optimize import minimize

from pih.strategies.spiral_split import (
    spiral_split_cost,
    split_closed_form_unweighted,
    split_spiral,
)

MM = 1e-3
PITCH, SPEED = 1 * MM, 10 * MM  # the paper's example uni-spiral
MASS_PAIRS = [(4.0, 4.35), (1.0, 30.0), (30.0, 1.0), (2.5, 7.0)]


def _scipy_split(*, mass_task_kg: float, mass_assist_kg: float, weight: float, start_fraction: float) -> float:
    """p_p from SLSQP on eq. 5 in mm, subject to eq. 4 as written (quadratic, Δθ = π)."""

    def cost(pitches_mm: np.ndarray) -> float:
        return spiral_split_cost(
            pitch_task_m=pitches_mm[0] * MM,
            pitch_assist_m=pitches_mm[1] * MM,
            pitch_m=PITCH,
            speed_m_s=SPEED,
            mass_task_kg=mass_task_kg,
            mass_assist_kg=mass_assist_kg,
            weight=weight,
        )

    def gradient(pitches_mm: np.ndarray) -> np.ndarray:
        masses, k = np.array([mass_task_kg, mass_assist_kg]), SPEED / PITCH
        return masses * k**2 * pitches_mm * MM**2 - weight / (pitches_mm**2 * MM)

    scale = cost(np.array([0.5, 0.5]))
    p_mm = PITCH / MM

    def eq4(pitches_mm: np.ndarray) -> float:
        p_p, p_h = pitches_mm
        return p_mm**2 - (p_p**2 + p_h**2 - 2 * p_p * p_h * math.cos(math.pi))

    def eq4_gradient(pitches_mm: np.ndarray) -> np.ndarray:
        p_p, p_h = pitches_mm
        return -2 * np.array([p_p - p_h * math.cos(math.pi), p_h - p_p * math.cos(math.pi)])

    result = minimize(
        lambda x: cost(x) / scale,
        jac=lambda x: gradient(x) / scale,
        x0=np.array([start_fraction, 1 - start_fraction]) * p_mm,
        method="SLSQP",
        bounds=[(1e-3 * p_mm, p_mm)] * 2,
        constraints=[{"type": "eq", "fun": eq4, "jac": eq4_gradient}],
        options={"ftol": 1e-15, "maxiter": 500},
    )
    assert result.success, result.message
    return float(result.x[0]) * MM


@pytest.mark.parametrize("mass_task_kg, mass_assist_kg", MASS_PAIRS)
def test_unweighted_split_is_the_inverse_mass_ratio(mass_task_kg: float, mass_assist_kg: float) -> None:
    split = split_spiral(
        pitch_m=PITCH, speed_m_s=SPEED, mass_task_kg=mass_task_kg, mass_assist_kg=mass_assist_kg, weight=0.0
    )
    closed = split_closed_form_unweighted(
        pitch_m=PITCH, speed_m_s=SPEED, mass_task_kg=mass_task_kg, mass_assist_kg=mass_assist_kg
    )
    assert split.pitch_task_m / split.pitch_assist_m == pytest.approx(mass_assist_kg / mass_task_kg, rel=1e-6)
    assert split.pitch_task_m == pytest.approx(closed.pitch_task_m, rel=1e-6)
    assert split.cost == pytest.approx(closed.cost, rel=1e-9)
    assert closed.iterations == 0


def test_paper_example_masses_give_its_split() -> None:
    # By hand: 4.35/8.35 of 1 mm is 0.521 mm, the paper's {0.521, 0.479} mm and {5.21, 4.79} mm/s.
    closed = split_closed_form_unweighted(pitch_m=PITCH, speed_m_s=SPEED, mass_task_kg=4.0, mass_assist_kg=4.35)
    assert closed.pitch_task_m == pytest.approx(0.521 * MM, abs=0.001 * MM)
    assert closed.pitch_assist_m == pytest.approx(0.479 * MM, abs=0.001 * MM)
    assert closed.speed_task_m_s == pytest.approx(5.21 * MM, abs=0.01 * MM)
    assert closed.speed_assist_m_s == pytest.approx(4.79 * MM, abs=0.01 * MM)
    assert closed.delta_theta_rad == math.pi


@pytest.mark.parametrize("mass_task_kg, mass_assist_kg", MASS_PAIRS)
@pytest.mark.parametrize("weight", [1e-9, 1e-8, 1e-7, 1e-6])
def test_weighted_split_matches_scipy_on_the_nonlinear_problem(
    mass_task_kg: float, mass_assist_kg: float, weight: float
) -> None:
    split = split_spiral(
        pitch_m=PITCH, speed_m_s=SPEED, mass_task_kg=mass_task_kg, mass_assist_kg=mass_assist_kg, weight=weight
    )
    for start in (0.3, 0.7):
        reference = _scipy_split(
            mass_task_kg=mass_task_kg, mass_assist_kg=mass_assist_kg, weight=weight, start_fraction=start
        )
        assert split.pitch_task_m == pytest.approx(reference, rel=1e-6)
    assert split.cost == pytest.approx(
        spiral_split_cost(
            pitch_task_m=split.pitch_task_m,
            pitch_assist_m=split.pitch_assist_m,
            pitch_m=PITCH,
            speed_m_s=SPEED,
            mass_task_kg=mass_task_kg,
            mass_assist_kg=mass_assist_kg,
            weight=weight,
        ),
        rel=1e-12,
    )


@pytest.mark.parametrize("mass_task_kg, mass_assist_kg", MASS_PAIRS)
def test_larger_weight_pushes_the_split_toward_even(mass_task_kg: float, mass_assist_kg: float) -> None:
    weights = [0.0, 1e-9, 1e-8, 1e-7, 1e-6, 1e-4]
    offsets = [
        abs(
            split_spiral(
                pitch_m=PITCH, speed_m_s=SPEED, mass_task_kg=mass_task_kg, mass_assist_kg=mass_assist_kg, weight=w
            ).pitch_task_m
            - PITCH / 2
        )
        for w in weights
    ]
    assert all(later < earlier for earlier, later in itertools.pairwise(offsets))
    assert offsets[-1] < 1e-3 * PITCH


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_relative_motion_is_the_uni_spiral(seed: int) -> None:
    rng = np.random.default_rng(seed)
    pitch, speed = rng.uniform(0.1, 2.0) * MM, rng.uniform(1.0, 20.0) * MM
    masses = rng.uniform(0.5, 20.0, size=2)
    split = split_spiral(
        pitch_m=pitch,
        speed_m_s=speed,
        mass_task_kg=masses[0],
        mass_assist_kg=masses[1],
        weight=10 ** rng.uniform(-10, -6),
    )
    assert split.pitch_task_m + split.pitch_assist_m == pytest.approx(pitch, rel=1e-12)
    assert split.speed_task_m_s + split.speed_assist_m_s == pytest.approx(speed, rel=1e-12)
    assert split.speed_task_m_s / split.pitch_task_m == pytest.approx(speed / pitch, rel=1e-12)
    assert split.speed_assist_m_s / split.pitch_assist_m == pytest.approx(speed / pitch, rel=1e-12)
    assert min(split.pitch_task_m, split.pitch_assist_m) > 1e-3 * pitch


@pytest.mark.parametrize("weight", [0.0, 1e-8, 1e-6])
def test_symmetric_masses_split_evenly(weight: float) -> None:
    split = split_spiral(pitch_m=PITCH, speed_m_s=SPEED, mass_task_kg=3.0, mass_assist_kg=3.0, weight=weight)
    assert split.pitch_task_m == pytest.approx(PITCH / 2, rel=1e-12)
    assert split.speed_task_m_s == pytest.approx(SPEED / 2, rel=1e-12)


@pytest.mark.parametrize("delta_theta_rad", [0.0, math.pi / 2, 3.0])
def test_other_phase_offsets_are_refused(delta_theta_rad: float) -> None:
    with pytest.raises(ValueError, match="only Δθ = π"):
        split_spiral(
            pitch_m=PITCH,
            speed_m_s=SPEED,
            mass_task_kg=4.0,
            mass_assist_kg=4.35,
            weight=1e-8,
            delta_theta_rad=delta_theta_rad,
        )


def test_equivalent_phase_offset_is_kept_as_given() -> None:
    split = split_spiral(
        pitch_m=PITCH, speed_m_s=SPEED, mass_task_kg=4.0, mass_assist_kg=4.35, weight=1e-8, delta_theta_rad=-math.pi
    )
    assert split.delta_theta_rad == -math.pi


def test_too_few_iterations_is_an_error_not_a_silent_answer() -> None:
    with pytest.raises(RuntimeError, match="did not converge"):
        split_spiral(
            pitch_m=PITCH, speed_m_s=SPEED, mass_task_kg=1.0, mass_assist_kg=30.0, weight=1e-8, max_iterations=1
        )


@pytest.mark.parametrize(
    "bad",
    [{"pitch_m": 0.0}, {"speed_m_s": -1.0}, {"mass_task_kg": math.nan}, {"mass_assist_kg": 0.0}, {"weight": -1.0}],
)
def test_bad_inputs_are_refused(bad: dict[str, float]) -> None:
    inputs = {"pitch_m": PITCH, "speed_m_s": SPEED, "mass_task_kg": 4.0, "mass_assist_kg": 4.35, "weight": 1e-8}
    with pytest.raises(ValueError, match=next(iter(bad))):
        split_spiral(**(inputs | bad))
