"""The factors file of `pih sensitivity`: every mistake is located by file, line and key."""

from __future__ import annotations

from pathlib import Path

import pytest

from pih.config.sensitivity import FactorSpec, load_sensitivity
from pih.errors import InputError
from tests.conftest import REPO

FACTOR = "  - {key: scenario.geometry.friction, low: 0.2, high: 0.5, reason: dry to oiled}\n"


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "factors.yaml"
    path.write_text(text)
    return path


def test_a_factors_file_loads_with_its_defaults(tmp_path: Path) -> None:
    spec = load_sensitivity(write(tmp_path, "trials: 3\nfactors:\n" + FACTOR))
    assert (spec.trials, spec.trajectories, spec.levels, spec.seed, spec.arms) == (3, 6, 4, 0, [])
    assert spec.factors[0].label == "friction" and spec.factors[0].bounds() == (0.2, 0.5)


@pytest.mark.parametrize(
    ("factor", "says"),
    [
        ("{key: scenario.geometry.friction, low: 0.5, high: 0.2, reason: r}", "low 0.5 must be below high 0.2"),
        ("{key: params.press_n, low: 0, high: 5, scale: log, reason: r}", "log-scale range must be positive"),
        ("{key: geometry.friction, low: 0.1, high: 0.2, reason: r}", "factors[0].key"),
        ("{key: params.press_n, low: 1, high: 2}", "reason"),
        ("{key: params.press_n, low: .nan, high: 2, reason: r}", "factors[0].low"),
    ],
)
def test_a_bad_factor_names_the_file_line_and_key(tmp_path: Path, factor: str, says: str) -> None:
    path = write(tmp_path, f"trials: 3\nfactors:\n  - {factor}\n")
    with pytest.raises(InputError) as caught:
        load_sensitivity(path)
    assert str(path) in str(caught.value) and says in str(caught.value), caught.value


def test_a_factor_given_twice_and_a_half_metric_are_refused(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="given more than once"):
        load_sensitivity(write(tmp_path, "trials: 3\nfactors:\n" + FACTOR + FACTOR))
    metric = "metrics:\n  - {name: change, field: power_w, a: uni}\n"
    with pytest.raises(InputError, match="either arm, or both a and b"):
        load_sensitivity(write(tmp_path, "trials: 3\nfactors:\n" + FACTOR + metric))


def test_a_missing_factors_file_says_so(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such factors file"):
        load_sensitivity(tmp_path / "none.yaml")


def test_a_log_factor_samples_its_logarithm_and_writes_round_values() -> None:
    factor = FactorSpec(key="params.press_n", low=2.0, high=8.0, scale="log", reason="r")
    low, high = factor.bounds()
    assert factor.value(low) == 2.0 and factor.value(high) == 8.0  # 10**log10(8) is 7.999999999999999


@pytest.mark.parametrize("name", ["layered_p_phase", "car_vertical", "huang_square"])
def test_the_shipped_factors_files_load(name: str) -> None:
    spec = load_sensitivity(REPO / "configs" / "sensitivity" / f"{name}.yaml")
    assert all(f.reason.strip() for f in spec.factors)


def test_the_readmes_factors_example_is_a_valid_factors_file(tmp_path: Path) -> None:
    readme = (REPO / "README.md").read_text()
    section = readme[readme.index("## What a result hinges on") :]
    example = section[section.index("```yaml\n") + 8 : section.index("```\n", section.index("```yaml\n") + 8)]
    spec = load_sensitivity(write(tmp_path, example))
    assert spec.factors[0].scale == "log" and spec.metrics[0].paper == -0.368 and spec.variant == "error at top"
