"""The carriage's settle-and-measure dwell is the scenario's: the position vector and its training read through it."""

from __future__ import annotations

import pytest

from pih.learn.protocol import press_and_measure
from pih.load import load_campaign
from tests.conftest import open_carriage, small_campaign


def test_the_dwell_comes_from_the_scenarios_robot(write_campaign) -> None:
    robot = {"settle_s": 0.03, "measure_window_s": 0.02}
    spec = load_campaign(write_campaign(small_campaign(scenario={"from": "round_60mm", "robot": robot})))
    rig, carriage = open_carriage(spec.scenario)
    carriage.start(x_m=0.3e-3, y_m=0.0)
    assert carriage.touch_down(10.0)
    start = rig.time
    wrench = press_and_measure(carriage, 10.0)
    assert wrench is not None and wrench[2] == pytest.approx(10.0, abs=1.0)
    assert rig.time - start == pytest.approx(0.05, abs=1.5 * rig.dt)
