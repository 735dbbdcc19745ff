"""The layered peg-in-hole search of paper 002 (Lee et al., IV and Algorithm 1) on the two-arm robot.

P-phase (align the peg with the through-hole ring): the uni-spiral (the task arm spirals, the assist arm holds
still) or the bi-spiral (both arms spiral, opposite in phase, splitting the pitch and speed between them by
the kinetic-energy QP of eqs. 5-7, solved with OSQP at the start posture). D-phase (guide the peg, through the
ring, into the coil): sync (both arms command the identical spiral) or async (only the task arm spirals; the
assist arm is compliant in E_x-E_y and follows through the contact). In either phase the hole is detected
when the task arm's external force in E_x-E_y crosses a threshold; the peg is then pushed along E_z for a set
duration.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import PositiveFloat, model_validator

from pih.sim.robots.dual_arm import ASSIST, TASK, DualArm
from pih.strategies import Outcome, Strategy, StrategyParams
from pih.strategies.spiral_split import split_spiral

MM = 1e-3
IN_BORE_M = 2e-3  # a tip this far below the coil's face is in its bore: it can stand nowhere else there


class LayeredSearchParams(StrategyParams):
    """Paper 002's spiral parameters as stated (V-C, V-D); detection and insertion values commented in YAML."""

    p_motion: Literal["uni", "bi", "none"] = "bi"
    d_mode: Literal["sync", "async", "none"] = "async"
    p_pitch_mm: PositiveFloat = 1.0
    p_speed_mm_s: PositiveFloat = 10.0
    d_pitch_mm: PositiveFloat = 1.0
    d_speed_mm_s: PositiveFloat = 8.0
    max_radius_mm: PositiveFloat = 7.0
    press_n: PositiveFloat = 5.0
    fall_through_mm: PositiveFloat = 5.0
    detect_force_n: PositiveFloat = 8.0
    insert_force_n: PositiveFloat = 10.0
    insert_duration_s: PositiveFloat = 1.5
    insert_depth_mm: PositiveFloat = 15.0
    split_weight_j_m: float = 1e-9

    @model_validator(mode="after")
    def _some_phase(self) -> LayeredSearchParams:
        if self.p_motion == "none" and self.d_mode == "none":
            raise ValueError("p_motion and d_mode are both 'none': there is nothing to search")
        if self.split_weight_j_m < 0:
            raise ValueError(f"split_weight_j_m must be >= 0, got {self.split_weight_j_m}")
        return self


def paper_spiral(*, pitch_m: float, speed_m_s: float, dt_s: float, duration_s: float, phase_rad: float = 0.0
                 ) -> np.ndarray:  # fmt: skip
    """Points (N, 2), one per `dt_s`, of paper 002's eq. (1): ρ = p/(2π)·θ, θ(t) = sqrt(4πvt/p).

    Two spirals with the same v/p have the same θ(t): that is what lets the bi-spiral's two halves add up to
    the uni-spiral. `phase_rad` turns the spiral about its centre (the bi-spiral's Δθ).
    """
    t = np.arange(1, math.ceil(duration_s / dt_s) + 1) * dt_s
    theta = np.sqrt(4 * math.pi * speed_m_s * t / pitch_m)
    rho = pitch_m / (2 * math.pi) * theta
    return np.column_stack((rho * np.cos(theta + phase_rad), rho * np.sin(theta + phase_rad)))


def spiral_duration(*, pitch_m: float, speed_m_s: float, radius_m: float) -> float:
    """Time for eq. (1) to reach `radius_m`: ρ² = p v t / π."""
    return math.pi * radius_m**2 / (pitch_m * speed_m_s)


class LayeredSearch(Strategy):
    """Algorithm 1 of paper 002, its phases chosen by `p_motion` and `d_mode` (either may be "none").

    Randomised: only the start (the peg's offset from the ring, or peg and ring from the coil; drawn by the
    campaign) and the force sensor's noise. Success (judged by the scene, never by this): after a P-phase
    alone, the peg through the ring; otherwise the peg in the coil at depth with the ring still on it.
    """

    name = "layered_search"
    Params = LayeredSearchParams
    params: LayeredSearchParams
    robot = "dual_arm"

    def run(self, rig: DualArm, rng: np.random.Generator) -> Outcome:
        p = self.params
        notes = rig.notes
        notes.update(
            p_motion=p.p_motion, d_mode=p.d_mode, p_found_s=None, d_found_s=None, in_coil_without_d_search=False
        )
        touched = rig.touch_down(p.press_n, max_travel_m=p.fall_through_mm * MM)
        notes["fell_in_at_start"] = not touched
        stroke = p.insert_depth_mm * MM
        if p.p_motion != "none":
            if touched:
                if not rig.search(self._p_paths(rig), threshold_n=p.detect_force_n, hole="ring"):
                    return Outcome(False, f"P-phase: the spiral reached {p.max_radius_mm:g} mm without a detection")
                notes["p_found_s"] = rig.time
            rig.push(p.insert_force_n, p.insert_duration_s, max_depth_m=stroke)
            rig.press(p.press_n)
            # the compliant push may already have carried the peg into the coil's bore (2 mm past its face)
            touched = rig.depth() < IN_BORE_M
        if p.d_mode != "none":
            if not touched:  # within the clearance at the start, or in the bore after the P-phase
                notes["in_coil_without_d_search"] = True
                rig.push(p.insert_force_n, p.insert_duration_s, max_depth_m=stroke)
                return Outcome(True)
            rig.set_compliant(ASSIST, p.d_mode == "async")
            pitch, speed = p.d_pitch_mm * MM, p.d_speed_mm_s * MM
            duration = spiral_duration(pitch_m=pitch, speed_m_s=speed, radius_m=p.max_radius_mm * MM)
            path = paper_spiral(pitch_m=pitch, speed_m_s=speed, dt_s=rig.dt, duration_s=duration)
            paths = {TASK: path, ASSIST: path} if p.d_mode == "sync" else {TASK: path}
            if not rig.search(paths, threshold_n=p.detect_force_n, hole="coil"):
                return Outcome(False, f"D-phase: the spiral reached {p.max_radius_mm:g} mm without a detection")
            notes["d_found_s"] = rig.time
            rig.push(p.insert_force_n, p.insert_duration_s, max_depth_m=stroke)
        return Outcome(True)

    def _p_paths(self, rig: DualArm) -> dict[str, np.ndarray]:
        """The P-phase's plane paths: the uni-spiral on the task arm, or its split between both arms."""
        p = self.params
        pitch, speed = p.p_pitch_mm * MM, p.p_speed_mm_s * MM
        duration = spiral_duration(pitch_m=pitch, speed_m_s=speed, radius_m=p.max_radius_mm * MM)
        if p.p_motion == "uni":
            return {TASK: paper_spiral(pitch_m=pitch, speed_m_s=speed, dt_s=rig.dt, duration_s=duration)}
        masses = {arm: rig.effective_mass(arm) for arm in (TASK, ASSIST)}
        split = split_spiral(pitch_m=pitch, speed_m_s=speed, mass_task_kg=masses[TASK], mass_assist_kg=masses[ASSIST],
                             weight=p.split_weight_j_m)  # fmt: skip
        rig.notes.update(
            split_pitch_task_mm=split.pitch_task_m / MM,
            split_pitch_assist_mm=split.pitch_assist_m / MM,
            split_speed_task_mm_s=split.speed_task_m_s / MM,
            split_speed_assist_mm_s=split.speed_assist_m_s / MM,
            split_delta_theta_rad=split.delta_theta_rad,
            effective_mass_task_kg=masses[TASK],
            effective_mass_assist_kg=masses[ASSIST],
        )
        return {
            TASK: paper_spiral(pitch_m=split.pitch_task_m, speed_m_s=split.speed_task_m_s, dt_s=rig.dt,
                               duration_s=duration),
            ASSIST: paper_spiral(pitch_m=split.pitch_assist_m, speed_m_s=split.speed_assist_m_s, dt_s=rig.dt,
                                 duration_s=duration, phase_rad=split.delta_theta_rad),
        }  # fmt: skip
