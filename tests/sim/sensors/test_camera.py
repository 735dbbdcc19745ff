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


# --------------------------------------------------------------------------- the lens and sensor model

SENSOR = {"full_well_e": 10_700.0}  # the imaging model with nothing but its well: MuJoCo's frame, as linear light


def varied(scenario, **changes):
    """The scenario with `changes` deep-merged in (sensors: {name: {key: value}}, geometry: {...})."""
    from pih.config import ScenarioSpec
    from pih.config.base import deep_merge

    return ScenarioSpec.model_validate(deep_merge(scenario.model_dump(), changes))


def both_cameras(scenario, imaging):
    return {"sensors": {name: {"imaging": imaging} for name in ("end_camera", "bottom_camera")}}


def test_an_imaging_model_that_only_integrates_gives_mujocos_frame(scenario) -> None:
    plain = varied(scenario, **both_cameras(scenario, SENSOR))
    for light in ("low", "intense"):  # intense clips: the merged light past full scale saturates at the well
        for camera in ("end_camera", "bottom_camera"):
            assert np.array_equal(frame(plain, light=light, camera=camera), frame(scenario, light=light, camera=camera))


def test_defocus_blurs_the_gear_face_below_the_key_in_focus(scenario) -> None:
    """The end camera is focused at its look-at point in the key's top plane, 213.2 mm off (52.3, 52.3 and 200 mm);
    its axis meets the gear face 50 mm lower, 266.5 mm off. f = 592.0 px x 42.2 um = 24.98 mm, at f/4 a 6.245 mm
    aperture: the gear face's circle there is 6.245 x 24.98 x 53.3 / (266.5 x 188.2) mm = 0.166 mm, 3.93 px (the
    visible face lies nearer and farther about it); the key face's, under a pixel. The gear face is given turning
    marks 2 mm apart (about 5 pixels): a Gaussian of sigma = b / 4 = 0.9 px keeps exp(-2 pi² sigma² / 5²) = 0.53 of
    such a wave, so the face's detail falls below 0.7 of the sharp frame's."""
    lens = {**SENSOR, "f_number": 4.0, "pixel_pitch_um": 42.2}
    turned = {"kind": "turned", "period_mm": 2.0, "contrast": 0.5, "scratches": 0}
    quiet = varied(scenario, geometry={"materials": {"machined_steel": {"texture": turned}}},
                   sensors={"end_camera": {"noise_sigma": 0.0}})  # fmt: skip
    with_lens = varied(quiet, sensors={"end_camera": {"imaging": lens}})
    rig, robot = open_carriage(with_lens)
    rig.set_light("normal")
    robot.place({"x_mm": 0.0, "y_mm": 0.0, "deflection_deg": 30.0})
    camera = rig.sensors["end_camera"]
    labels = camera.labels(rig.data)
    diameters = camera.blur_diameters(camera.renderer(), rig.data, camera.params.imaging)
    key = labels == rig.model.geom("key_face").id
    gear = np.isin(labels, [i for i in range(rig.model.ngeom) if rig.model.geom(i).name.startswith("gear_body")])
    assert key.sum() > 400 and gear.sum() > 1000
    assert np.median(diameters[key]) < 1.0
    assert 3.0 < np.median(diameters[gear]) < 4.8
    sharp = frame(quiet, light="normal").astype(float).mean(axis=2)
    blurred = frame(with_lens, light="normal").astype(float).mean(axis=2)
    inside = gear[1:-1, 1:-1] & gear[:-2, 1:-1] & gear[2:, 1:-1] & gear[1:-1, :-2] & gear[1:-1, 2:]

    def detail(image: np.ndarray) -> float:  # the Laplacian's energy over the gear face
        laplacian = 4 * image[1:-1, 1:-1] - image[:-2, 1:-1] - image[2:, 1:-1] - image[1:-1, :-2] - image[1:-1, 2:]
        return float(np.abs(laplacian[inside]).mean())

    assert detail(blurred) < 0.7 * detail(sharp)


def test_shot_noise_grows_with_the_light(scenario) -> None:
    noisy = varied(scenario, sensors={"end_camera": {"noise_sigma": 0.0, "imaging": {**SENSOR, "shot_noise": True}}})
    spread = {}
    for light in ("low", "intense"):
        a, b = (frame(noisy, light=light, seed=s).astype(float) for s in (1, 2))
        unsaturated = (a < 240) & (b < 240) & (a > 0)
        spread[light] = float((a - b)[unsaturated].std() / np.sqrt(2))
        mean = float(a[unsaturated].mean())
        # Poisson: sigma in levels is sqrt(level · 255 / full well) over the frame's pixels, roughly
        assert 0.5 < spread[light] / np.sqrt(mean * 255 / 10_700) < 1.5
    assert spread["intense"] > spread["low"]


def test_a_light_that_is_not_the_rooms_keeps_its_level_under_every_condition(scenario) -> None:
    ring = {"name": "ring_light", "type": "spot", "mount": "flange", "room": False, "pos_mm": [45, 0, 0],
            "dir": [-13, 0, -45], "cutoff_deg": 30, "diffuse": 0.3, "specular": 0.3, "ambient": 0.0}  # fmt: skip
    only_ring = varied(scenario, geometry={"lights": [ring]})
    assert np.array_equal(frame(only_ring, light="low"), frame(only_ring, light="intense"))
    lamp = {"name": "lamp", "pos_mm": [100, -150, 600], "dir": [-0.15, 0.25, -1.0], "level": 0.5}
    half_lamp = varied(scenario, geometry={"lights": [lamp]})
    assert frame(half_lamp, light="intense").mean() < frame(scenario, light="intense").mean()


def test_a_textured_part_keeps_its_mean_colour_and_gains_marks(scenario) -> None:
    turned = {"kind": "turned", "period_mm": 1.0, "contrast": 0.5, "scratches": 20}
    textured = varied(scenario, geometry={"materials": {"machined_steel": {"texture": turned}}},
                      sensors={"end_camera": {"noise_sigma": 0.0}})  # fmt: skip
    quiet = varied(scenario, sensors={"end_camera": {"noise_sigma": 0.0}})
    rig, robot = open_carriage(quiet)
    robot.place({"x_mm": 0.0, "y_mm": 0.0, "deflection_deg": 30.0})
    labels = rig.sensors["end_camera"].labels(rig.data)
    gear = np.isin(labels, [i for i in range(rig.model.ngeom) if rig.model.geom(i).name.startswith("gear_body")])
    plain, marked = (frame(s, light="normal").astype(float).mean(axis=2) for s in (quiet, textured))
    assert gear.sum() > 1000
    assert marked[gear].mean() == pytest.approx(plain[gear].mean(), rel=0.1)
    assert marked[gear].std() > plain[gear].std() + 2.0
