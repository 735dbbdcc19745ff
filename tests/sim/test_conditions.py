"""What a trained model's scenario must match: the move speed and the sensor's zero error are the test's, the rest
(the dwell, the noise, the geometry) the training's; a scenario that states none of them hashes as before."""

from __future__ import annotations

import pytest

from pih.config import spec_hash
from pih.load import load_campaign
from pih.sim.conditions import trained_hash
from tests.conftest import small_campaign


def scenario(write_campaign, **overrides):
    override = {"from": "keyed_60mm", **overrides}
    return load_campaign(write_campaign(small_campaign(scenario=override, reference=None))).scenario


def test_test_conditions_are_left_out_and_everything_else_kept(write_campaign) -> None:
    base = trained_hash(scenario(write_campaign))
    assert trained_hash(scenario(write_campaign, robot={"move_speed_mm_s": 0.03125})) == base
    wrist = {"tare_bias_force_n": 0.0, "tare_bias_moment_nm": 0.0152}
    assert trained_hash(scenario(write_campaign, sensors={"wrist": wrist})) == base
    for changed in ({"robot": {"settle_s": 0.2}}, {"robot": {"measure_window_s": 0.1}},
                    {"sensors": {"wrist": {"noise_moment_nm": 0.01}}}, {"geometry": {"friction": 0.5}}):  # fmt: skip
        assert trained_hash(scenario(write_campaign, **changed)) != base, changed


@pytest.mark.parametrize("name", ["keyed_60mm_square", "car_16mm"])
def test_a_scenario_without_test_conditions_hashes_as_spec_hash(write_campaign, name: str) -> None:
    """Keys added at their default stay out of the dump: the models and runs recorded before keep their hash."""
    data = small_campaign(scenario=name, reference=None, strategies=["spiral_16mm"],
                          initial_error={"position": {"kind": "fixed"}})  # fmt: skip
    spec = load_campaign(write_campaign(data)).scenario
    assert "move_speed_mm_s" not in spec.robot.params and "tare_bias_force_n" not in spec.sensors["wrist"].params
    assert trained_hash(spec) == spec_hash(spec)
