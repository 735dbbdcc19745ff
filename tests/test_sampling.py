"""Starting errors: the square stage's deflection and light draws, that old campaigns keep their starts, and an
error drawn at the top of a tilted peg."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pih.config import InitialErrorSpec
from pih.sampling import sample_initial_error


def test_deflection_and_light_are_drawn_after_the_position() -> None:
    plain = InitialErrorSpec.model_validate({"position": {"kind": "uniform_disc", "radius_mm": 0.6}})
    square = InitialErrorSpec.model_validate({
        "position": {"kind": "uniform_disc", "radius_mm": 0.6},
        "deflection": {"kind": "uniform_deflection", "min_deg": 1.0, "max_deg": 90.0},
        "light": {"kind": "choice", "conditions": ["normal", "low"]},
    })  # fmt: skip
    a = sample_initial_error(plain, np.random.default_rng(4))
    b = sample_initial_error(square, np.random.default_rng(4))
    assert a["x_mm"] == b["x_mm"] and a["y_mm"] == b["y_mm"]  # adding draws moves no earlier one
    assert 1.0 <= b["deflection_deg"] <= 90.0 and b["light"] in ("normal", "low")


def test_every_light_condition_comes_up() -> None:
    spec = InitialErrorSpec.model_validate({"position": {"kind": "fixed"},
                                           "light": {"kind": "choice", "conditions": ["a", "b", "c"]}})  # fmt: skip
    seen = {sample_initial_error(spec, np.random.default_rng(seed))["light"] for seed in range(40)}
    assert seen == {"a", "b", "c"}


def test_an_error_drawn_at_the_top_puts_the_tip_where_the_tilt_takes_it() -> None:
    """Top on the hole axis, leaning 5° toward +x, peg 50 mm: the tip is 50·sin 5° = 4.358 mm toward -x."""
    sweep = {"kind": "azimuth_sweep", "inclination_deg": 5.0}
    spec = InitialErrorSpec.model_validate({"position": {"kind": "fixed"}, "position_at": "top", "orientation": sweep})
    error = sample_initial_error(spec, np.random.default_rng(0), 0, peg_length_mm=50.0)
    assert (error["top_x_mm"], error["top_y_mm"]) == (0.0, 0.0)
    assert error["x_mm"] == pytest.approx(-50.0 * math.sin(math.radians(5.0)))
    assert error["y_mm"] == pytest.approx(0.0)
    assert error["distance_mm"] == pytest.approx(4.358, abs=1e-3)


def test_top_and_tip_drawn_errors_share_their_random_numbers() -> None:
    """The two differ only in which point of the peg the drawn position fixes."""
    base = {
        "position": {"kind": "uniform_square", "half_width_mm": 4.0},
        "orientation": {"kind": "cone", "max_deg": 5.0},
    }
    tip = sample_initial_error(InitialErrorSpec.model_validate(base), np.random.default_rng(7), peg_length_mm=50.0)
    top = sample_initial_error(InitialErrorSpec.model_validate({**base, "position_at": "top"}),
                               np.random.default_rng(7), peg_length_mm=50.0)  # fmt: skip
    assert (top["top_x_mm"], top["top_y_mm"]) == (tip["x_mm"], tip["y_mm"])
    assert top["tilt_deg"] == tip["tilt_deg"] and top["tilt_azimuth_deg"] == tip["tilt_azimuth_deg"]
