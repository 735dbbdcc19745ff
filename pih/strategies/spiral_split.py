"""Bi-spiral: split a uni-spiral's pitch and speed between the task and assist arms (paper 002, IV-B/C).

The relative motion of peg (task arm, p) and hole (assist arm, h) is to be the uni-spiral of pitch p and speed
v. Both arms trace spirals at the same angular rate with phase offset Δθ, so p² = p_p² + p_h² − 2 p_p p_h cos Δθ
(eq. 4) and v_i = k·p_i with k = v/p. Each arm's share is chosen to minimise (eq. 5, 7)

    f = ½ M_p v_p² + ½ M_h v_h² + λ (1/p_p + 1/p_h)

the kinetic energy of the two effective masses (`pih.sim.effective_mass`) plus a penalty on fine pitches,
which an arm tracks less accurately. λ is in J·m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import osqp
import scipy.sparse as sp

MIN_PITCH_FRACTION = 1e-3  # p_min / p: keeps 1/p_i finite on the feasible set


@dataclass(frozen=True)
class SpiralSplit:
    """Each arm's pitch and speed, the phase offset they were split for, and how the split was found."""

    pitch_task_m: float
    pitch_assist_m: float
    speed_task_m_s: float
    speed_assist_m_s: float
    delta_theta_rad: float
    iterations: int  # sequential QPs solved (0 for a closed form)
    cost: float  # f of eq. 5, in J


def spiral_split_cost(
    *,
    pitch_task_m: float,
    pitch_assist_m: float,
    pitch_m: float,
    speed_m_s: float,
    mass_task_kg: float,
    mass_assist_kg: float,
    weight: float,
) -> float:
    """f = ½ M_p v_p² + ½ M_h v_h² + λ(1/p_p + 1/p_h) with v_i = (v/p)·p_i (eq. 5)."""
    k = speed_m_s / pitch_m
    kinetic = 0.5 * mass_task_kg * (k * pitch_task_m) ** 2 + 0.5 * mass_assist_kg * (k * pitch_assist_m) ** 2
    return kinetic + weight * (1.0 / pitch_task_m + 1.0 / pitch_assist_m)


def split_closed_form_unweighted(
    *, pitch_m: float, speed_m_s: float, mass_task_kg: float, mass_assist_kg: float
) -> SpiralSplit:
    """The λ = 0, Δθ = π split: equal momenta M_p v_p = M_h v_h, i.e. p_p / p_h = M_h / M_p."""
    _check_inputs(pitch_m=pitch_m, speed_m_s=speed_m_s, mass_task_kg=mass_task_kg, mass_assist_kg=mass_assist_kg)
    pitch_task = pitch_m * mass_assist_kg / (mass_task_kg + mass_assist_kg)
    return _split(
        pitch_task,
        pitch_m=pitch_m,
        speed_m_s=speed_m_s,
        mass_task_kg=mass_task_kg,
        mass_assist_kg=mass_assist_kg,
        weight=0.0,
        delta_theta_rad=math.pi,
        iterations=0,
    )


def split_spiral(
    *,
    pitch_m: float,
    speed_m_s: float,
    mass_task_kg: float,
    mass_assist_kg: float,
    weight: float,
    delta_theta_rad: float = math.pi,
    tolerance: float = 1e-12,
    max_iterations: int = 50,
) -> SpiralSplit:
    """Minimise eq. 5 subject to eq. 4 by a short sequence of OSQP quadratic programs.

    Only Δθ = π (modulo 2π) is supported: eq. 4 then reads p_p + p_h = p, a linear constraint, and it is the
    paper's own choice (its example splits 1 mm into 0.521 + 0.479 mm); the value is kept in the result.

    Reformulation: in x_i = p_i / p (dimensionless, so OSQP's absolute tolerances mean the same at any pitch;
    the cost is divided by its value at the even split for the same reason) the problem is
    min a_p x_p² + a_h x_h² + b (1/x_p + 1/x_h) with a_i = ½ M_i v², b = λ/p, subject to x_p + x_h = 1.
    Each iteration replaces 1/x by its second-order Taylor expansion at the iterate (convex for x > 0), solves
    that QP for the step, and backtracks along it until the true cost decreases; it stops when the step is
    below `tolerance` (a fraction of p).

    Why it converges: the objective is strictly convex on the feasible segment, and the minimiser lies between
    the λ = 0 split (minimiser of the kinetic term) and the even split (minimiser of the penalty), so those
    bound the variables, well away from p_min = 10⁻³·p. On the segment this is damped Newton on a 1-D strictly
    convex function: monotone descent, quadratic convergence near the solution (typically 3 to 8 QPs).
    """
    _check_inputs(pitch_m=pitch_m, speed_m_s=speed_m_s, mass_task_kg=mass_task_kg, mass_assist_kg=mass_assist_kg)
    if not (math.isfinite(weight) and weight >= 0):
        raise ValueError(f"weight must be finite and non-negative, got {weight}")
    if abs(math.remainder(delta_theta_rad - math.pi, 2 * math.pi)) > 1e-9:
        raise ValueError(
            f"only Δθ = π is supported (got {delta_theta_rad} rad): eq. 4 is then the linear p_p + p_h = p,"
            " which is the paper's own choice"
        )
    if max_iterations < 1:
        raise ValueError(f"max_iterations must be at least 1, got {max_iterations}")

    kinetic = 0.5 * speed_m_s**2 * np.array([mass_task_kg, mass_assist_kg])
    barrier = weight / pitch_m
    scale = kinetic.sum() / 4 + 4 * barrier
    kinetic, barrier = kinetic / scale, barrier / scale
    unweighted = mass_assist_kg / (mass_task_kg + mass_assist_kg)
    lower = max(min(unweighted, 0.5), MIN_PITCH_FRACTION)
    upper = min(max(unweighted, 0.5), 1 - MIN_PITCH_FRACTION)
    low_bounds, high_bounds = np.array([lower, 1 - upper]), np.array([upper, 1 - lower])

    def cost(x: np.ndarray) -> float:
        return float(kinetic @ x**2 + barrier * np.sum(1 / x))

    x = np.array([(lower + upper) / 2, 1 - (lower + upper) / 2])
    # Rows: x_p + x_h = 1 (as a step from the iterate), then the bounds on each variable.
    constraints = sp.csc_matrix(([1.0, 1.0, 1.0, 1.0], [0, 1, 0, 2], [0, 2, 4]), shape=(3, 2))
    solver = osqp.OSQP(algebra="builtin")  # naming it skips probing for the CUDA/MKL builds on every call
    for iteration in range(1, max_iterations + 1):
        gradient = 2 * kinetic * x - barrier / x**2
        hessian = 2 * kinetic + 2 * barrier / x**3
        residual = 1.0 - x.sum()
        lo = np.concatenate(([residual], low_bounds - x))
        hi = np.concatenate(([residual], high_bounds - x))
        if iteration == 1:
            solver.setup(
                P=sp.csc_matrix((hessian, [0, 1], [0, 1, 2]), shape=(2, 2)),
                q=gradient,
                A=constraints,
                l=lo,
                u=hi,
                verbose=False,
                eps_abs=1e-10,
                eps_rel=1e-10,
                polishing=True,
            )
        else:
            solver.update(Px=hessian, q=gradient, l=lo, u=hi)
        result = solver.solve(raise_error=False)
        if result.info.status_val != osqp.SolverStatus.OSQP_SOLVED:
            raise RuntimeError(f"OSQP did not solve the spiral-split QP at iteration {iteration}: {result.info.status}")
        step = np.asarray(result.x, dtype=float)
        step[1] = -step[0] + residual  # the equality row exactly, not to OSQP's tolerance
        # Backtrack until the true cost does not rise; the convex model's minimiser is a descent direction.
        current, length = cost(x), 1.0
        while cost(x + length * step) > current and length > 1e-6:
            length /= 2
        x = np.clip(x + length * step, low_bounds, high_bounds)
        if np.max(np.abs(length * step)) < tolerance:
            break
    else:
        raise RuntimeError(f"spiral split did not converge to {tolerance} in {max_iterations} iterations")
    return _split(
        float(x[0]) * pitch_m,
        pitch_m=pitch_m,
        speed_m_s=speed_m_s,
        mass_task_kg=mass_task_kg,
        mass_assist_kg=mass_assist_kg,
        weight=weight,
        delta_theta_rad=delta_theta_rad,
        iterations=iteration,
    )


def _check_inputs(*, pitch_m: float, speed_m_s: float, mass_task_kg: float, mass_assist_kg: float) -> None:
    for name, value in (
        ("pitch_m", pitch_m),
        ("speed_m_s", speed_m_s),
        ("mass_task_kg", mass_task_kg),
        ("mass_assist_kg", mass_assist_kg),
    ):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be finite and positive, got {value}")


def _split(
    pitch_task_m: float,
    *,
    pitch_m: float,
    speed_m_s: float,
    mass_task_kg: float,
    mass_assist_kg: float,
    weight: float,
    delta_theta_rad: float,
    iterations: int,
) -> SpiralSplit:
    """The split with p_h = p − p_p and v_h = v − v_p, so the relative spiral is exactly (p, v)."""
    pitch_assist_m = pitch_m - pitch_task_m
    speed_task_m_s = speed_m_s / pitch_m * pitch_task_m
    return SpiralSplit(
        pitch_task_m=pitch_task_m,
        pitch_assist_m=pitch_assist_m,
        speed_task_m_s=speed_task_m_s,
        speed_assist_m_s=speed_m_s - speed_task_m_s,
        delta_theta_rad=delta_theta_rad,
        iterations=iterations,
        cost=spiral_split_cost(
            pitch_task_m=pitch_task_m,
            pitch_assist_m=pitch_assist_m,
            pitch_m=pitch_m,
            speed_m_s=speed_m_s,
            mass_task_kg=mass_task_kg,
            mass_assist_kg=mass_assist_kg,
            weight=weight,
        ),
    )
