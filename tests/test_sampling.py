"""Starting errors: the square stage's deflection and light draws, and that old campaigns keep their starts."""

from __future__ import annotations

import numpy as np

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
