"""The square stage's strategies end to end, on fixed seeds: vision with each detector, and the blind search,
whose time is a fact computable by hand."""

from __future__ import annotations

import math

import pytest

from pih.errors import ModelFileError
from pih.load import load_campaign
from pih.run.plan import plan
from pih.trial import run_trial
from tests.conftest import SQUARE_START, small_campaign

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
    assert row["q_corner_error_mm"] < 0.5 and row["p_corner_error_mm"] < 0.5  # a few pixels at 0.15 mm/px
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
