"""The camera sensor: seeded noise, light conditions through MuJoCo's lights, and its place in the trial."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from pih.load import load_campaign
from pih.sim.sensors.camera import camera_axes
from tests.conftest import open_carriage, small_campaign

START = {"position": {"kind": "fixed"}, "deflection": {"kind": "uniform_deflection", "min_deg": 10.0, "max_deg": 20.0}}


@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    path = tmp_path_factory.mktemp("camera") / "camera.yaml"
    path.write_text(yaml.safe_dump(small_campaign(scenario="keyed_60mm_square", strategies=["square_blind"],
                                                  initial_error=START, reference=None)))  # fmt: skip
    return load_campaign(path).scenario


def frame(scenario, *, light: str, seed: int = 0, camera: str = "end_camera") -> np.ndarray:
    rig, robot = open_carriage(scenario, seed=seed)
    rig.set_light(light)
    robot.place({"x_mm": 0.0, "y_mm": 0.0, "deflection_deg": 30.0})
    return robot.capture(camera).image


def test_camera_axes_look_at_the_target() -> None:
    axes = camera_axes(np.array([0.0, 0.0, 1.0]), np.zeros(3), np.array([0.0, 1.0, 0.0]))
    assert np.allclose(axes, [1, 0, 0, 0, 1, 0])  # looking down -z with image up = +y
    with pytest.raises(ValueError, match="parallel"):
        camera_axes(np.array([0.0, 0.0, 1.0]), np.zeros(3), np.array([0.0, 0.0, 1.0]))


def test_frames_are_seeded_and_noisy(scenario) -> None:
    first, again, other = (frame(scenario, light="normal", seed=s) for s in (1, 1, 2))
    assert first.shape == (150, 200, 3) and first.dtype == np.uint8
    assert np.array_equal(first, again)
    assert not np.array_equal(first, other)
    assert 1.0 < np.abs(first.astype(int) - other.astype(int)).mean() < 6.0  # 3-level noise on both


def test_light_conditions_change_the_exposure_not_the_physics(scenario) -> None:
    means = {light: frame(scenario, light=light).mean() for light in ("low", "normal", "intense")}
    assert means["low"] < means["normal"] < means["intense"]
    saturated = (frame(scenario, light="intense") >= 250).mean()
    assert saturated > (frame(scenario, light="normal") >= 250).mean()


def test_an_unknown_light_condition_is_refused(scenario) -> None:
    rig, _ = open_carriage(scenario)
    with pytest.raises(ValueError, match="not one of the scene's"):
        rig.set_light("dusk")
