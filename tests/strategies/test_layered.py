"""The layered search (`pih.strategies.layered`): eq. 1's spiral exactly, the bi-spiral's sum, the parameters'
refusals, and one trial of each shipped layered campaign's strategies end to end."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from pydantic import ValidationError

from pih.load import load_campaign
from pih.run.plan import plan
from pih.sim.robots.dual_arm import ASSIST, TASK
from pih.strategies import STRATEGIES
from pih.strategies.layered import LayeredSearchParams, paper_spiral, spiral_duration
from pih.trial import open_rig, run_trial
from tests.conftest import REPO

MM = 1e-3
DT = 1e-3


# --------------------------------------------------------------------------------------------------------------- eq. 1


@pytest.mark.parametrize("pitch_mm, speed_mm_s", [(1.0, 10.0), (1.0, 8.0), (0.52, 5.2)])
def test_paper_spiral_is_eq1(pitch_mm: float, speed_mm_s: float) -> None:
    pitch, speed = pitch_mm * MM, speed_mm_s * MM
    path = paper_spiral(pitch_m=pitch, speed_m_s=speed, dt_s=DT, duration_s=4.0)
    assert path.shape == (4000, 2)
    for t in (DT, 0.25, 1.0, 2.5, 4.0):  # point k is at t = (k + 1) dt
        x, y = path[round(t / DT) - 1]
        theta = math.sqrt(4 * math.pi * speed * t / pitch)  # θ(t) = sqrt(4π v t / p)
        rho = pitch * theta / (2 * math.pi)  # ρ = p θ / (2π)
        assert math.hypot(x, y) == pytest.approx(rho, rel=1e-12)
        assert math.hypot(x, y) == pytest.approx(math.sqrt(pitch * speed * t / math.pi), rel=1e-12)  # ρ² = p v t/π
        assert (x, y) == pytest.approx((rho * math.cos(theta), rho * math.sin(theta)), rel=1e-12, abs=1e-18)
    # along the whole path, ρ = p θ / (2π) with θ the unwrapped polar angle: one turn adds one pitch
    rho = np.hypot(*path.T)
    theta = np.unwrap(np.arctan2(path[:, 1], path[:, 0]))  # θ(dt) = 0.35 rad (first case): no turn to add
    np.testing.assert_allclose(rho, pitch * theta / (2 * math.pi), rtol=1e-9)


def test_phase_turns_the_spiral_about_its_centre() -> None:
    base = paper_spiral(pitch_m=1 * MM, speed_m_s=10 * MM, dt_s=DT, duration_s=1.0)
    turned = paper_spiral(pitch_m=1 * MM, speed_m_s=10 * MM, dt_s=DT, duration_s=1.0, phase_rad=math.pi)
    np.testing.assert_allclose(turned, -base, rtol=1e-12, atol=1e-18)


@pytest.mark.parametrize("pitch_task_mm", [0.52, 0.515, 0.3])
def test_bi_spiral_halves_add_up_to_the_uni_spiral(pitch_task_mm: float) -> None:
    pitch, speed, duration = 1 * MM, 10 * MM, 5.0
    k = speed / pitch  # the same v/p for both halves: the same θ(t)
    p_task, p_assist = pitch_task_mm * MM, pitch - pitch_task_mm * MM
    task = paper_spiral(pitch_m=p_task, speed_m_s=k * p_task, dt_s=DT, duration_s=duration)
    assist = paper_spiral(pitch_m=p_assist, speed_m_s=k * p_assist, dt_s=DT, duration_s=duration, phase_rad=math.pi)
    uni = paper_spiral(pitch_m=pitch, speed_m_s=speed, dt_s=DT, duration_s=duration)
    np.testing.assert_allclose(task - assist, uni, rtol=1e-12, atol=1e-12)  # measured 2e-17 m


@pytest.mark.parametrize("radius_mm", [1.0, 5.0, 7.0])
def test_spiral_duration_inverts_rho_of_t(radius_mm: float) -> None:
    pitch, speed, radius = 1 * MM, 8 * MM, radius_mm * MM
    duration = spiral_duration(pitch_m=pitch, speed_m_s=speed, radius_m=radius)
    assert duration == pytest.approx(math.pi * radius**2 / (pitch * speed), rel=1e-15)
    assert math.sqrt(pitch * speed * duration / math.pi) == pytest.approx(radius, rel=1e-12)
    path = paper_spiral(pitch_m=pitch, speed_m_s=speed, dt_s=DT, duration_s=duration)
    assert len(path) == math.ceil(duration / DT)
    # the path ends at the radius, to within one step's growth of ρ (dρ/dt = p v / (2π ρ))
    growth = pitch * speed / (2 * math.pi * radius) * DT
    assert radius - 1e-15 <= np.hypot(*path[-1]) <= radius + growth + 1e-15


def test_spiral_durations_quoted_in_the_campaigns() -> None:
    # to the 7 mm max radius: 15.4 s at the P-phase's 1 mm, 10 mm/s and 19.2 s at the D-phase's 1 mm, 8 mm/s
    assert spiral_duration(pitch_m=1 * MM, speed_m_s=10 * MM, radius_m=7 * MM) == pytest.approx(15.394, abs=1e-3)
    assert spiral_duration(pitch_m=1 * MM, speed_m_s=8 * MM, radius_m=7 * MM) == pytest.approx(19.242, abs=1e-3)


# -------------------------------------------------------------------------------------------------------------- params


def test_params_refuse_nothing_to_search_and_a_negative_split_weight() -> None:
    with pytest.raises(ValidationError, match="both 'none'"):
        LayeredSearchParams(p_motion="none", d_mode="none")
    with pytest.raises(ValidationError, match="split_weight_j_m must be >= 0"):
        LayeredSearchParams(split_weight_j_m=-1e-9)
    with pytest.raises(ValidationError):
        LayeredSearchParams(p_motion="tri")
    assert LayeredSearchParams(split_weight_j_m=0.0).split_weight_j_m == 0.0  # λ = 0 is the closed form's case
    assert LayeredSearchParams(p_motion="none", d_mode="sync").d_mode == "sync"
    assert LayeredSearchParams(p_motion="uni", d_mode="none").p_motion == "uni"


def test_bi_paths_from_the_strategy_add_up_to_the_uni_spiral() -> None:
    spec = load_campaign(REPO / "campaigns" / "layered_p_phase.yaml")
    rig, robot = open_rig(spec.scenario, limits=spec.limits, seed=0, label="test")
    robot.place({"x_mm": 0.0, "y_mm": 0.0})
    strategy = STRATEGIES.get("layered_search").from_dict({"p_motion": "bi", "d_mode": "none"})
    paths = strategy._p_paths(robot)
    p = strategy.params
    uni = paper_spiral(pitch_m=p.p_pitch_mm * MM, speed_m_s=p.p_speed_mm_s * MM, dt_s=rig.dt,
                       duration_s=spiral_duration(pitch_m=p.p_pitch_mm * MM, speed_m_s=p.p_speed_mm_s * MM,
                                                  radius_m=p.max_radius_mm * MM))  # fmt: skip
    assert paths[TASK].shape == paths[ASSIST].shape == uni.shape
    # the split's own rounding (p_h = p - p_p through OSQP) is far below a micron
    np.testing.assert_allclose(paths[TASK] - paths[ASSIST], uni, rtol=1e-9, atol=1e-12)
    notes = robot.notes
    assert notes["split_pitch_task_mm"] + notes["split_pitch_assist_mm"] == pytest.approx(1.0, abs=1e-9)
    assert notes["split_delta_theta_rad"] == pytest.approx(math.pi)


# ---------------------------------------------------------------------------------------------------------- end to end

MEASURED = ("joint_power_task_w", "joint_power_assist_w", "joint_power_total_w", "rms_torque_task_nm",
            "rms_torque_assist_nm", "rms_velocity_task_rad_s", "rms_velocity_assist_rad_s", "torque_saturated_s",
            "detected_at_s", "detected_offset_mm")  # fmt: skip
START = {"x_mm": 1.5, "y_mm": 0.0, "distance_mm": 1.5, "azimuth_deg": 0.0}  # beyond c = 1 mm: a search is needed


@pytest.mark.parametrize(
    "campaign, label",
    [pytest.param("layered_p_phase", "uni", marks=pytest.mark.slow),
     pytest.param("layered_p_phase", "bi", marks=pytest.mark.slow),
     pytest.param("layered_d_phase", "sync", marks=pytest.mark.slow),
     pytest.param("layered_d_phase", "async", marks=pytest.mark.slow),
     ("layered_full", "layered")],  # bi then async: the slow ones' fields, in the edit-test loop too
)  # fmt: skip
def test_one_trial_of_each_stage_succeeds_with_its_fields(campaign: str, label: str) -> None:
    tasks = [t for t in plan(load_campaign(REPO / "campaigns" / f"{campaign}.yaml")) if t.strategy.label == label]
    task = dataclasses.replace(tasks[0], initial_error=START, trace=False)
    row = run_trial(task).row
    assert row["status"] == "ok", row["reason"]
    assert row["success"] is True, row["reason"]
    params = task.strategy.params
    assert (row["p_motion"], row["d_mode"]) == (params["p_motion"], params["d_mode"])
    for key in MEASURED:
        assert key in row, key
    assert row["joint_power_total_w"] == pytest.approx(row["joint_power_task_w"] + row["joint_power_assist_w"])
    assert row["joint_power_total_w"] > 0 and row["torque_saturated_s"] == 0.0
    definitions = row["joint_power_by_definition_w"]
    for arm in ("task", "assist", "total"):  # the definitions' inequalities, each exact
        assert definitions["abs_sum"][arm] == pytest.approx(row[f"joint_power_{arm}_w"], rel=1e-12)
        for removed in ("", "_bias_removed"):
            abs_sum = definitions[f"abs_sum{removed}"][arm]
            assert definitions[f"net{removed}"][arm] <= abs_sum * (1 + 1e-12)  # |Σ p_i| ≤ Σ |p_i|
            assert definitions[f"positive{removed}"][arm] <= abs_sum * (1 + 1e-12)  # max(p, 0) ≤ |p|
            assert abs_sum <= definitions[f"rms_product{removed}"][arm] * (1 + 1e-12)  # Cauchy-Schwarz, per joint
    assert row["fell_in_at_start"] is False  # 1.5 mm off: it touched down and searched
    # the last detection was at a bore's edge (the ring's, or the coil's when there is a D-phase)
    assert 0.5 < row["detected_offset_mm"] <= 1.1
    assert row["finite"] and row["max_penetration_mm"] < 0.2
    if row["p_motion"] == "bi":
        assert row["split_pitch_task_mm"] + row["split_pitch_assist_mm"] == pytest.approx(1.0, abs=1e-9)
        assert row["split_speed_task_mm_s"] + row["split_speed_assist_mm_s"] == pytest.approx(10.0, abs=1e-8)
        assert row["split_delta_theta_rad"] == pytest.approx(math.pi)
        for arm in ("task", "assist"):
            assert 1.0 < row[f"effective_mass_{arm}_kg"] < 20.0
        # with λ small the split is near equal momenta, p_p / p_h = M_h / M_p (eq. 5 at λ = 0, Δθ = π): measured
        # 0.5154 mm against 0.5157 mm; the λ term (~2 % of the cost) pulls toward an even split by less than 0.005 mm
        m_task, m_assist = row["effective_mass_task_kg"], row["effective_mass_assist_kg"]
        assert row["split_pitch_task_mm"] == pytest.approx(m_assist / (m_task + m_assist), abs=0.005)
    else:
        assert "split_pitch_task_mm" not in row and "effective_mass_task_kg" not in row
    if row["d_mode"] == "none":
        assert row["through_ring"] and row["d_found_s"] is None and row["p_found_s"] is not None
    else:
        assert row["ring_on_peg"] and row["coil_depth_mm"] >= 10.0 and row["d_found_s"] is not None
