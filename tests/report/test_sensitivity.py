"""The Morris measures of a screening: SALib's estimator on known responses, the intervals, the report and figure."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from pih.config.sensitivity import Design, SensitivitySpec, morris_design
from pih.report.figure_file import checking_figures
from pih.report.sensitivity import Reach, Screening, figure, hinge_sentence, markdown, reach, screen, standing_sentence

FACTORS = [
    {"key": "scenario.geometry.friction", "name": "friction", "low": 0.2, "high": 0.6, "reason": "r"},
    {"key": "params.press_n", "name": "press", "low": 2.0, "high": 8.0, "scale": "log", "reason": "r"},
    {"key": "params.pitch_mm", "name": "pitch", "low": 0.05, "high": 0.1, "reason": "r"},
]


def design(trajectories: int = 8) -> Design:
    spec = {"trials": 2, "trajectories": trajectories, "factors": FACTORS, "seed": 3}
    return morris_design(SensitivitySpec.model_validate(spec))


def values(d: Design, response) -> list[float | None]:
    return [float(response(*d.values(j))) for j in range(d.points)]


def test_a_linear_response_gives_its_slope_times_the_range_and_nothing_to_the_others() -> None:
    d = design()
    effects = {e.factor: e for e in screen(d, values(d, lambda f, p, q: 5.0 * f + 1.0), seed=0, resamples=200)}
    assert effects["friction"].mu == pytest.approx(5.0 * 0.4) and effects["friction"].mu_star == pytest.approx(2.0)
    assert effects["friction"].sigma == pytest.approx(0.0, abs=1e-9) and effects["friction"].direction == "raises"
    assert effects["press"].mu_star == pytest.approx(0.0) and effects["pitch"].mu_star == pytest.approx(0.0)
    assert screen(d, values(d, lambda f, p, q: -3.0 * q), seed=0, resamples=50)[0].factor == "pitch"


def test_a_log_factor_is_linear_in_its_logarithm() -> None:
    d = design()
    effect = next(e for e in screen(d, values(d, lambda f, p, q: math.log10(p)), seed=0, resamples=50)
                  if e.factor == "press")  # fmt: skip
    assert effect.mu == pytest.approx(math.log10(8.0) - math.log10(2.0))


def test_an_interaction_shows_as_spread_and_the_intervals_hold_the_estimate() -> None:
    d = design(12)
    effects = {e.factor: e for e in screen(d, values(d, lambda f, p, q: 40.0 * f * (q - 0.075)), seed=1)}
    friction = effects["friction"]
    assert friction.sigma > friction.mu_star / 2  # its effect changes sign with pitch
    assert friction.mu_star_ci[0] <= friction.mu_star <= friction.mu_star_ci[1]
    assert friction.sigma_ci[0] <= friction.sigma <= friction.sigma_ci[1]
    assert friction.direction == "either way"


def test_a_metric_undefined_somewhere_or_constant_everywhere_says_so() -> None:
    d = design(2)
    undefined = Screening("time", [None] + [1.0] * (d.points - 1), screen(d, [None] + [1.0] * (d.points - 1), seed=0))
    assert undefined.effects == [] and "undefined at 1 of" in hinge_sentence(undefined)
    constant = Screening("rate", [1.0] * d.points, screen(d, [1.0] * d.points, seed=0, resamples=20))
    assert constant.constant and "does not move over the screened ranges: 1 at every point" in hinge_sentence(constant)


def test_the_report_names_what_the_result_hinges_on_and_the_figure_is_clean(tmp_path: Path) -> None:
    d = design()
    rng = np.random.default_rng(0)
    ys = [v + float(rng.normal(0, 0.05)) for v in values(d, lambda f, p, q: 5.0 * f - 2.0 * math.log10(p))]
    screening = Screening("spiral: mean time of successes (s)", ys, screen(d, ys, seed=0, resamples=200))
    assert screening.effects[0].factor == "friction"
    with checking_figures(strict=True):  # the figure test: overlapping or clipped text fails here
        drawn = figure(screening, tmp_path / "sensitivity-spiral")
    assert drawn.png.is_file() and not drawn.problems
    text = markdown(
        "small", d.spec, d, [0.3, 10.0, 0.08], [screening], {screening.metric: drawn}, factors_file="f.yaml"
    )
    assert "## What this result hinges on" in text and "hinges most on **friction**" in text
    assert (
        "raising it raises the metric" in text
        and "| friction | `scenario.geometry.friction` | 0.3 | 0.2 – 0.6 |" in text
    )
    assert "(figures/sensitivity-spiral.png)" in text


def test_the_papers_figure_is_reached_where_a_linear_fit_says_and_only_printed() -> None:
    d = design()
    ys = values(d, lambda f, p, q: 5.0 * f + 1.0)
    inside = reach(d, ys, 3.5, [0.3, 4.0, 0.08], "friction")  # 5 f + 1 = 3.5 at f = 0.5
    assert inside == Reach("friction", pytest.approx(0.5), True)
    assert reach(d, ys, 6.0, [0.3, 4.0, 0.08], "friction") == Reach("friction", pytest.approx(1.0), False)
    assert reach(d, ys, 3.5, [0.3, 4.0, 0.08], "pitch") is None  # flat in pitch
    screening = Screening("m", ys, screen(d, ys, seed=0, resamples=20), default=2.5, default_ci=(2.4, 2.6),
                          paper=3.5, reach=inside)  # fmt: skip
    line = standing_sentence(screening, 5)
    assert "At pih's own values: 2.5 [2.4, 2.6] on the first 5 starts. The paper's: 3.5." in line
    assert "friction ≈ 0.5: inside the range judged plausible" in line
