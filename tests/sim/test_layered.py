"""The layered scene (`pih.sim.scenes.layered`): peg, ring and coil facts computable by hand, the hole detection
the strategy relies on, and the goal's ground truth.

Geometry (configs/scenarios/layered_coil.yaml): peg 200 mm, ring and coil bores 202 mm (radial clearance
c = 1 mm), bores as box polygons within 0.1 mm of the circle (success radius c + polygon error = 1.096 mm). In
the p_phase stage the ring (3 mm thick) is held 5 mm above the coil face, 3 mm off the coil's axis, and the peg
starts 2 mm above the ring; the sampled error moves the peg off the ring's axis. Measured values quoted in
comments are from seed 0 when the tests were written.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest
from pydantic import ValidationError

from pih.load import load_campaign
from pih.sim.robots.dual_arm import ASSIST, TASK
from pih.sim.scenes.layered import LayeredGoal, LayeredParams
from pih.strategies.layered import paper_spiral
from pih.trial import open_rig, scene_for
from tests.conftest import REPO

MM = 1e-3
PRESS_N = 5.0  # the strategy's press force (configs/strategies/layered.yaml)
DETECT_N = 8.0  # and its detection threshold


@cache
def layered_campaign(stage: str = "p_phase"):
    return load_campaign(REPO / "campaigns" / f"layered_{stage}.yaml")


def layered_scenario(stage: str = "p_phase"):
    return layered_campaign(stage).scenario


def placed(stage: str = "p_phase", x_mm: float = 0.0, y_mm: float = 0.0, *, seed: int = 0):
    """A fresh rig and robot at the given error, under the campaign's own limits (100 N, 30 N·m safety stop)."""
    campaign = layered_campaign(stage)
    rig, robot = open_rig(campaign.scenario, limits=campaign.limits, seed=seed, label="test")
    robot.place({"x_mm": x_mm, "y_mm": y_mm})
    return rig, robot


def ring_top_z(rig) -> float:
    """Height of the ring's top face (its held site is the centre of its underside)."""
    goal = rig.goal
    return float(rig.data.site_xpos[rig.model.site("ring_bottom").id, 2]) + goal.g.ring_thickness_mm * MM


def ring_bottom_z(rig) -> float:
    return float(rig.data.site_xpos[rig.model.site("ring_bottom").id, 2])


def straight(direction: np.ndarray, *, speed_m_s: float, duration_s: float, dt_s: float) -> np.ndarray:
    """A plane path (N, 2) along the unit `direction` at constant speed, one point per step."""
    s = np.arange(1, math.ceil(duration_s / dt_s) + 1) * dt_s * speed_m_s
    return np.outer(s, direction)


# ------------------------------------------------------------------------------------------------------------ the ring


def test_aligned_peg_passes_the_ring() -> None:
    rig, robot = placed()  # zero error: the peg's axis on the ring's, well within c = 1 mm
    goal = rig.goal
    assert math.hypot(*goal.ring_offset()) < 1e-6
    assert rig.tip_z() - ring_top_z(rig) == pytest.approx(2 * MM, abs=1e-6)  # the 2 mm approach gap
    # 5 mm of travel (2 mm gap + the ring's 3 mm) without a touch: it fell through the ring
    assert robot.touch_down(PRESS_N, max_travel_m=0.005) is False
    assert not goal.through_ring()  # only just past the ring's underside, not yet 2 mm below it
    robot.press(PRESS_N)
    rig.run(500)  # at the press's free speed (5 N / 1000 N·s/m = 5 mm/s) the tip passes 2 mm below the underside
    assert goal.through_ring()
    rig.run(1000)  # on down to the coil's face (5 mm below the ring), which stops it 3 mm off the coil's axis
    assert goal.through_ring() and goal.is_inserted()
    assert ring_bottom_z(rig) - rig.tip_z() == pytest.approx(5 * MM, abs=0.1 * MM)  # resting on the coil face
    assert math.hypot(*goal.ring_offset()) < rig.facts.radial_clearance_m
    assert rig.max_penetration_m < 0.01 * MM  # measured 0: the peg never touched the ring


def test_offset_beyond_clearance_rests_on_the_ring() -> None:
    rig, robot = placed(x_mm=2.5)  # 1.5 mm more than c: the peg's edge overlaps the ring's face
    goal = rig.goal
    assert robot.touch_down(PRESS_N, max_travel_m=0.005) is True
    deviation = 0.0
    for _ in range(1000):  # 1 s pressing at 5 N
        rig.step()
        deviation = max(deviation, abs(rig.tip_z() - ring_top_z(rig)))
    # measured 0.026 mm: contact penetration (µm), and the one-sided load tips peg and ring together by 1.7 mrad
    # (the assist arm's rotational stiffness yields), which the centre heights barely see; 0.2 mm is the
    # penetration validity limit (0.2 c) and far below the 3 mm the peg would drop into the ring
    assert deviation < 0.2 * MM
    assert not goal.through_ring() and not goal.is_inserted()
    assert math.hypot(*goal.ring_offset()) > rig.facts.radial_clearance_m
    # the ring carries the press: E_z is force-controlled, so the reading is the commanded 5 N (measured 4.88 N:
    # the filtered noise and the 1.7 mrad tilt of the sensor's frame)
    assert robot.axial_force() == pytest.approx(PRESS_N, abs=0.5)


# ----------------------------------------------------------------------------------------------------------- detection


def test_free_motion_spiral_is_not_a_detection() -> None:
    rig, robot = placed()
    robot._target_pos[0, 2] += 0.05  # the task part 50 mm up: nothing to touch
    rig.run(500)
    path = paper_spiral(pitch_m=1 * MM, speed_m_s=10 * MM, dt_s=rig.dt, duration_s=3.0)
    forces: list[float] = []
    detected = robot.search({TASK: path}, threshold_n=DETECT_N, hole="ring",
                            until=lambda: forces.append(robot.lateral_force()) or False)  # fmt: skip
    assert detected is False and robot._detected_at_s is None
    assert len(forces) == len(path)
    # only the sensor's filtered noise (0.3 N σ through 30 Hz: ~0.1 N) and the peg's inertia (1 kg x v²/ρ, under
    # 0.2 N) remain: measured at most 0.66 N; 2 N is also above the 0.3 x 5 N sliding friction of a real contact
    assert max(forces) < 2.0


def test_sliding_outward_on_the_ring_face_is_not_a_detection() -> None:
    rig, robot = placed(x_mm=3.0)
    goal = rig.goal
    assert robot.touch_down(PRESS_N, max_travel_m=0.005) is True
    outward = np.array(goal.ring_offset()) / math.hypot(*goal.ring_offset())
    forces: list[float] = []
    path = straight(outward, speed_m_s=10 * MM, duration_s=1.0, dt_s=rig.dt)
    detected = robot.search({TASK: path}, threshold_n=DETECT_N, hole="ring",
                            until=lambda: forces.append(robot.lateral_force()) or False)  # fmt: skip
    assert detected is False
    # sliding friction 0.3 x (the ~4-5 N normal load): measured mean 1.48 N, peak 2.3 N (the start of sliding)
    assert max(forces) < 0.5 * DETECT_N
    assert np.mean(forces[200:]) == pytest.approx(0.3 * PRESS_N, abs=0.6)
    # still on the face, now about 13 mm out (measured 12.1 mm: the friction lag ~1 mm at the end)
    assert abs(rig.tip_z() - ring_top_z(rig)) < 0.5 * MM
    assert math.hypot(*goal.ring_offset()) > 11 * MM


@pytest.mark.parametrize("azimuth_deg", [0.0, 90.0, 200.0])
def test_moving_across_the_bore_drops_through_and_detects_at_the_edge(azimuth_deg: float) -> None:
    a = math.radians(azimuth_deg)
    rig, robot = placed(x_mm=1.5 * math.cos(a), y_mm=1.5 * math.sin(a))
    goal = rig.goal
    assert robot.touch_down(PRESS_N, max_travel_m=0.005) is True  # 1.5 mm > c: it rests on the ring's edge
    start = robot.time
    inward = -np.array(goal.ring_offset()) / math.hypot(*goal.ring_offset())
    # toward the axis and 13.5 mm past it: the far wall stops the peg ~1 mm past the axis
    path = straight(inward, speed_m_s=10 * MM, duration_s=1.5, dt_s=rig.dt)
    dropped_at: list[float] = []

    def watch() -> bool:  # dropped: the tip half a millimetre into the ring's 3 mm
        if not dropped_at and ring_top_z(rig) - rig.tip_z() > 0.5 * MM:
            dropped_at.append(robot.time)
        return False

    assert robot.search({TASK: path}, threshold_n=DETECT_N, hole="ring", until=watch) is True
    assert dropped_at, "detected before the peg dropped into the ring"
    # the peg drops once its offset falls under c (measured 0.18 s in), and the detection follows when it is
    # pressed against the far wall (measured 0.41-0.84 s in)
    assert dropped_at[0] < robot._detected_at_s < start + 1.5
    # at the wall the peg is off the axis by c, less the ring's compliance and tilt, and at most c plus the
    # polygon error: measured 0.93-0.99 mm across azimuths against the 1.096 mm success radius
    assert 0.8 * MM < robot._detected_offset_m <= rig.facts.success_radius_m
    assert robot.measurements()["detected_offset_mm"] == pytest.approx(robot._detected_offset_m / MM)


# -------------------------------------------------------------------------------------------------------- ground truth


def test_goal_fields_and_types() -> None:
    rig, _ = placed()
    fields = rig.goal.extra_fields()
    assert set(fields) == {"through_ring", "ring_on_peg", "ring_offset_mm", "coil_offset_mm", "coil_depth_mm"}
    for key in ("through_ring", "ring_on_peg"):
        assert type(fields[key]) is bool, key  # Python bools (not numpy's), for the row
    for key in ("ring_offset_mm", "coil_offset_mm", "coil_depth_mm"):
        assert type(fields[key]) is float, key
    assert type(rig.goal.is_inserted()) is bool
    # at the p_phase start: the peg on the ring's axis, the ring 3 mm off the coil's, the tip 10 mm above the coil
    # (5 mm ring gap + 3 mm ring + 2 mm approach)
    assert fields["ring_offset_mm"] == pytest.approx(0.0, abs=1e-3)
    assert fields["coil_offset_mm"] == pytest.approx(math.hypot(2.12, 2.12), abs=1e-3)
    assert fields["coil_depth_mm"] == pytest.approx(-10.0, abs=1e-3)
    assert not fields["through_ring"]


def test_p_phase_success_is_through_the_ring() -> None:
    rig, robot = placed()
    goal = rig.goal
    states = []
    robot.touch_down(PRESS_N, max_travel_m=0.005)
    for _ in range(300):  # through the ring and onto the coil's face, at 2-5 mm/s
        rig.run(10)
        states.append((goal.is_inserted(), goal.through_ring()))
    assert all(inserted == through for inserted, through in states)
    assert {through for _, through in states} == {False, True}  # both were seen


def test_d_phase_success_is_in_the_coil_with_the_ring_on_the_peg() -> None:
    rig, robot = placed("d_phase")  # peg through the ring, both on the coil's axis, tip 2 mm above its face
    goal = rig.goal
    assert isinstance(goal, LayeredGoal) and goal.g.stage == "d_phase"
    states = []

    def sample() -> None:
        states.append((goal.is_inserted(), goal.in_coil(), goal.ring_on_peg()))
        assert goal.is_inserted() == (goal.in_coil() and goal.ring_on_peg())

    sample()  # the tip is above the ring's underside at the start: not "on the peg" yet
    assert robot.touch_down(PRESS_N, max_travel_m=0.005) is False  # into the coil, no touch
    robot.press(PRESS_N)
    while goal.depth() < 12 * MM and robot.time < 10.0:  # pressing at 5 N: 5 mm/s, about 2 s
        rig.run(20)
        sample()
    assert goal.is_inserted()
    # pushed on to the coil's floor (30 mm), the peg's top (tip + 30 mm) passes below the ring's underside (1 mm
    # above the face): in the coil, but the ring no longer on the peg
    robot.press(10.0)
    while goal.depth() < 29.5 * MM and robot.time < 15.0:  # 10 N: 10 mm/s
        rig.run(20)
        sample()
    rig.run(300)  # settled on the floor
    assert goal.depth() == pytest.approx(30 * MM, abs=0.1 * MM)
    assert goal.in_coil() and not goal.ring_on_peg() and not goal.is_inserted()
    seen = {(in_coil, on_peg) for _, in_coil, on_peg in states}
    assert {(False, True), (True, True), (True, False)} <= seen


def test_scene_facts_and_refusals() -> None:
    scenario = layered_scenario()
    facts = scene_for(scenario).facts
    assert facts.radial_clearance_m == pytest.approx(1 * MM, rel=1e-12)  # (202 - 200) / 2 mm
    assert 0 < facts.polygon_error_m < 0.1 * MM  # measured 0.096 mm
    assert facts.success_radius_m == pytest.approx(facts.radial_clearance_m + facts.polygon_error_m)
    assert facts.hole_radius_m == pytest.approx(0.101)
    geometry = {**scenario.geometry}
    for hole_mm in (200.0, 199.0):  # a hole not wider than the peg has no clearance
        with pytest.raises(ValidationError, match="must exceed peg_diameter_mm"):
            LayeredParams.model_validate({**geometry, "hole_diameter_mm": hole_mm})
    with pytest.raises(ValidationError, match="stage"):
        LayeredParams.model_validate({**geometry, "stage": "q_phase"})
    assert LayeredParams.model_validate(geometry).radial_clearance_m == pytest.approx(1 * MM)


def test_d_phase_start_moves_peg_and_ring_together() -> None:
    rig, robot = placed("d_phase", x_mm=2.0, y_mm=-1.0)
    goal = rig.goal
    # the sampled error offsets peg and ring together from the coil's axis; the peg stays on the ring's axis
    assert goal.coil_offset() == pytest.approx((2 * MM, -1 * MM), abs=1e-6)
    assert math.hypot(*goal.ring_offset()) < 1e-6
    assert robot.held_xy(ASSIST) == pytest.approx(np.array([2 * MM, -1 * MM]), abs=1e-6)
