"""The square stage's strategies end to end, on fixed seeds: vision with each detector, and the blind search,
whose time is a fact computable by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pih.errors import InputError, ModelFileError
from pih.load import load_campaign
from pih.run.plan import plan
from pih.trial import run_trial
from tests.conftest import SQUARE_START, open_carriage, small_campaign

pytest.importorskip("cv2")


def square_campaign(strategy: dict, *, deflection: tuple[float, float], light: str = "normal", trials: int = 1) -> dict:
    start = {**SQUARE_START, "deflection": {"kind": "uniform_deflection", "min_deg": deflection[0],
                                            "max_deg": deflection[1]},
             "light": {"kind": "choice", "conditions": [light]}}  # fmt: skip
    return small_campaign(scenario="keyed_60mm_square", initial_error=start, trials=trials, reference=None,
                          limits={"time_budget_s": 60.0}, strategies=[strategy])  # fmt: skip


def test_morphology_in_normal_light_finds_both_corners_and_inserts(write_campaign) -> None:
    data = square_campaign({"from": "square_vision_morphology"}, deflection=(40.0, 50.0))
    row = run_trial(plan(load_campaign(write_campaign(data)))[0]).row
    assert row["status"] == "ok", row["reason"]
    assert row["identified_q"] and row["identified_p"]
    assert row["q_corner_error_mm"] < 1.0 and row["p_corner_error_mm"] < 0.5  # a few pixels at 0.37, 0.16 mm/px
    assert abs(row["alpha_deg"] + row["initial_error"]["deflection_deg"]) < 1.0  # α turns the key back
    assert row["success"], row["reason"]


def test_blind_search_time_is_the_arc_over_the_step_times_the_step_period(write_campaign) -> None:
    data = square_campaign({"from": "square_blind"}, deflection=(3.0, 3.0))
    row = run_trial(plan(load_campaign(write_campaign(data)))[0]).row
    assert row["success"], row["reason"]
    arc_mm = math.radians(3.0) * 35.2  # the params' arc radius, where the 0.04 mm step is measured
    steps = arc_mm / 0.04
    assert row["steps"] == pytest.approx(steps, abs=2)
    touch_s = 0.5 / (2.0 / 1000) / 1000 + 0.1  # 0.5 mm at the 2 N touch speed (2 mm/s), then the 0.1 s ramp
    assert row["found_at_s"] == pytest.approx(touch_s + steps * (0.01 + 0.04), rel=0.1)


def test_the_learned_detector_runs_end_to_end_and_its_card_validates(write_campaign, tiny_segnet) -> None:
    if tiny_segnet is None:
        pytest.skip("the vision extra is not installed")
    _, net = tiny_segnet
    assert net.card["kind"] == "pih.segmentation_model" and net.card["dataset"]["train_images"] == 6
    strategy = {"from": "square_vision_learned", "params": {"segmentation": str(net.path)}}
    data = square_campaign(strategy, deflection=(20.0, 30.0))
    row = run_trial(plan(load_campaign(write_campaign(data), models=net.path.parent))[0]).row
    assert row["status"] == "ok", row["reason"]  # a barely trained net may miss the key: an ordinary failure
    assert row["detector"] == "learned"


def test_a_learned_net_trained_on_another_scenario_is_refused(write_campaign, tiny_segnet) -> None:
    if tiny_segnet is None:
        pytest.skip("the vision extra is not installed")
    _, net = tiny_segnet
    strategy = {"from": "square_vision_learned", "params": {"segmentation": str(net.path)}}
    data = square_campaign(strategy, deflection=(20.0, 30.0))
    data["scenario"] = {"from": "keyed_60mm_square", "geometry": {"friction": 0.25}}
    with pytest.raises(ModelFileError, match="trained on another scenario"):
        load_campaign(write_campaign(data), models=net.path.parent)


def test_a_camera_on_the_turning_flange_is_refused(write_campaign) -> None:
    data = square_campaign({"from": "square_vision_morphology"}, deflection=(40.0, 50.0))
    flange = {"mount": "flange", "pos_mm": [45.0, 0.0, 0.0], "look_at_mm": [32.0, 0.0, -45.0], "up": [1.0, 0.0, 0.0],
              "fovy_deg": 28.0}  # fmt: skip
    data["scenario"] = {"from": "keyed_60mm_square", "sensors": {"end_camera": flange}}
    with pytest.raises(InputError, match=r"params\.end_camera: camera 'end_camera' is on mount 'flange'"):
        load_campaign(write_campaign(data))


def test_an_end_camera_fixed_over_the_gear_maps_its_corners_without_the_robots_position(write_campaign) -> None:
    """The same camera on the table (whose frame's origin is 20 mm under the gear face): 20 mm higher in that frame,
    and its board in the plane where the key's top rests, 50 mm above the gear face (70 mm in the table's frame)."""
    fixed = {"mount": "table", "pos_mm": [70.7, 70.7, 270.0], "look_at_mm": [18.4, 18.4, 70.0]}
    board = {"centre_mm": [18.4, 18.4, 70.0], "square_mm": 4.0}
    data = square_campaign(
        {"from": "square_vision_morphology", "params": {"end_board": board}}, deflection=(60.0, 60.0)
    )
    data["scenario"] = {"from": "keyed_60mm_square", "sensors": {"end_camera": fixed}}
    row = run_trial(plan(load_campaign(write_campaign(data)))[0]).row
    assert row["identified_q"] and row["q_corner_error_mm"] < 1.0
    assert abs(row["alpha_deg"] + row["initial_error"]["deflection_deg"]) < 1.5
    assert row["success"], row["reason"]


def test_a_detector_that_ignores_the_image_cannot_match_the_real_one(write_campaign) -> None:
    """The key moves across the end camera's image as the shaft turns (the camera is on the robot before its sixth
    joint), so a detector must read each frame. Q is found as the strategy finds it (morphology's mask, the key's
    shape filter, the end camera's calibration from its board picture) at four starts, the campaigns' extremes
    among them (the field of view covers 1-90 degrees); a detector that answers every frame with the mask of its
    first frame is right there only. Between 1 and 90 degrees Q moves 2 x 35.2 mm x sin(44.5 deg) = 49 mm."""
    from pih.strategies.keyway_vision import KeywayVisionParams, _calibrate, _on_table
    from pih.vision.corners import ShapeFilter, best_region
    from pih.vision.keyway import outer_clockwise_corner
    from pih.vision.segmenters import ThresholdSegmenter

    campaign = load_campaign(write_campaign(square_campaign({"from": "square_vision_morphology"},
                                                            deflection=(10.0, 10.0))))  # fmt: skip
    p = KeywayVisionParams.model_validate(campaign.strategies[0].params)
    shape = ShapeFilter(min_area_px=p.key_min_area_px, min_rectangularity=p.min_rectangularity,
                        min_aspect=p.key_min_aspect, max_aspect=p.key_max_aspect, whole=True)  # fmt: skip
    real = ThresholdSegmenter()
    first_mask = None
    errors: dict[str, list[float]] = {"real": [], "blind": []}
    pixels = []
    for deflection in (1.0, 30.0, 60.0, 90.0):
        rig, robot = open_carriage(campaign.scenario)
        rig.set_light("normal")
        robot.place({"x_mm": 0.0, "y_mm": 0.0, "deflection_deg": deflection})
        assert robot.touch_down(p.press_n)
        calibration = _calibrate(robot, p.end_camera, p.end_board)
        image = robot.capture(p.end_camera).image
        truth = rig.goal.landmarks()["Q"][:2]
        mask = real.mask(image, "key")
        first_mask = mask if first_mask is None else first_mask
        for name, used in (("real", mask), ("blind", first_mask)):
            region = best_region(used, shape)
            assert region is not None
            xy = _on_table(robot, p.end_camera, calibration, region.corners_px)
            q = outer_clockwise_corner(xy, robot.commanded_xy())
            errors[name].append(float(np.hypot(*(q - truth))) / 1e-3)
            if name == "real":
                pixels.append(region.centre_px)
    assert max(errors["real"]) < 1.0  # under three pixels at 0.37 mm per pixel
    assert np.hypot(*(pixels[-1] - pixels[0])) > 80  # the key crossed the image
    assert errors["blind"][0] == errors["real"][0]
    assert min(errors["blind"][1:]) > 10.0 and errors["blind"][-1] > 40.0
