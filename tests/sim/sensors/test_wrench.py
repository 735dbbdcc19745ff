"""The wrist sensor's zero error: drawn within its half-widths at each tare, from a stream of the sensor's own that
leaves its white noise as it was."""

from __future__ import annotations

import mujoco
import numpy as np

from pih.seeding import sensor_rng
from pih.sim.sensors.wrench import WrenchParams, WrenchSensor

WIDTHS = np.array([0.0682] * 3 + [0.0076] * 3)


def sensor(*, scale: float = 1.0, noise: bool = False, seed: int = 3) -> WrenchSensor:
    spec = mujoco.MjSpec()
    body = spec.worldbody.add_body(name="tool")
    body.add_geom(size=[0.01, 0, 0], mass=0.1)
    params = WrenchParams(tare_bias_force_n=0.0682 * scale, tare_bias_moment_nm=0.0076 * scale,
                          noise_force_n=0.0682 if noise else 0.0, noise_moment_nm=0.0076 if noise else 0.0)  # fmt: skip
    WrenchSensor.attach(spec, body, [0.0, 0.0, 0.0], name="wrist", params=params)
    return WrenchSensor(spec.compile(), name="wrist", params=params, rng=sensor_rng(seed, "arm", "wrist"))


def readings(s: WrenchSensor, n: int = 5) -> np.ndarray:
    return np.array([s.update(np.zeros(6)) for _ in range(n)])


def test_each_tare_leaves_a_zero_error_within_the_half_widths() -> None:
    s = sensor()
    readings(s)
    s.tare()
    first = readings(s)
    assert np.allclose(first, s.tare_bias) and np.all(np.abs(s.tare_bias) <= WIDTHS) and np.any(s.tare_bias)
    drawn = s.tare_bias.copy()
    s.tare()
    assert not np.allclose(s.tare_bias, drawn) and np.all(np.abs(s.tare_bias) <= WIDTHS)
    again = sensor()
    again.tare()
    assert np.array_equal(again.tare_bias, drawn)  # the same seed and label: the same draw


def test_the_zero_error_scales_with_its_size_and_leaves_the_noise_alone() -> None:
    sizes = [sensor(scale=k, noise=True) for k in (0.0, 0.5, 2.0)]
    for s in sizes:
        readings(s)
        s.tare()
    none, half, double = (readings(s, 50) for s in sizes)
    assert not sizes[0].tare_bias.any()  # no zero error: nothing drawn
    np.testing.assert_allclose(half - none, np.broadcast_to(sizes[1].tare_bias, none.shape), atol=1e-12)
    np.testing.assert_allclose(sizes[2].tare_bias, 4 * sizes[1].tare_bias)  # the same unit draw at every size
    np.testing.assert_allclose(double - none, np.broadcast_to(sizes[2].tare_bias, none.shape), atol=1e-12)
