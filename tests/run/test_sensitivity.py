"""A Morris screening as a campaign: SALib's design, one variant per point, on the same starts."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pih.config.sensitivity import DEFAULT_POINT, SensitivitySpec, morris_design, point_name
from pih.errors import InputError
from pih.run.plan import plan
from pih.run.sensitivity import default_values, screening_campaign
from tests.conftest import REPO, small_campaign

FACTORS = [
    {"key": "scenario.geometry.friction", "low": 0.2, "high": 0.5, "reason": "r"},
    {"key": "params.press_n", "low": 5.0, "high": 20.0, "scale": "log", "reason": "r"},
    {"key": "scenario.physics.solref.0", "low": 0.001, "high": 0.004, "reason": "r"},
]


def spec(**overrides) -> SensitivitySpec:
    return SensitivitySpec.model_validate({"trials": 2, "trajectories": 3, "factors": FACTORS, **overrides})


def test_the_design_is_salibs_morris_sample_seeded() -> None:
    first, again, other = morris_design(spec()), morris_design(spec()), morris_design(spec(seed=1))
    assert np.array_equal(first.coordinates, again.coordinates)
    assert not np.array_equal(first.coordinates, other.coordinates)
    assert first.points == 3 * (len(FACTORS) + 1)
    for t in range(3):  # each step of a trajectory moves exactly one factor, by the design's one step
        block = first.coordinates[t * 4 : (t + 1) * 4]
        moved = np.abs(np.diff(block, axis=0)) > 1e-12
        assert (moved.sum(axis=1) == 1).all() and (moved.sum(axis=0) == 1).all()


def test_each_point_is_a_variant_that_sets_every_factor_on_the_same_starts(write_campaign) -> None:
    path = write_campaign(small_campaign(trials=4))
    design = morris_design(spec())
    campaign = screening_campaign(path, spec(), design, factors_file=Path("f.yaml"))
    assert campaign.name == "small.sensitivity" and campaign.trials == 2 and campaign.reference is None
    default, *arms = campaign.arms()
    assert default.variant == DEFAULT_POINT and default.scenario.geometry["friction"] == 0.3  # the campaign's own
    assert [a.variant for a in arms] == [point_name(j) for j in range(design.points)]
    for j, arm in enumerate(arms):
        friction, press, solref0 = design.values(j)
        assert arm.scenario.geometry["friction"] == friction
        assert arm.strategy.params["press_n"] == press
        assert arm.scenario.physics.solref[0] == solref0 and arm.scenario.physics.solref[1] == 1.0  # kept
    tasks = plan(campaign)
    starts = {a.label: tasks.trial_tasks(1)[i].initial_error for i, a in enumerate(campaign.arms())}
    assert len({repr(s) for s in starts.values()}) == 1  # paired: every point runs trial 1 from the same start
    assert default_values(path, spec(), factors_file=Path("f.yaml")) == [0.3, 10.0, 0.002]


def test_a_key_the_campaign_lacks_names_the_factors_file_and_the_keys_there(write_campaign) -> None:
    path = write_campaign(small_campaign())
    bad = spec(factors=[{"key": "scenario.geometry.frction", "low": 0.1, "high": 0.2, "reason": "r"}])
    with pytest.raises(InputError) as caught:
        screening_campaign(path, bad, morris_design(bad), factors_file=Path("my_factors.yaml"))
    message = str(caught.value)
    assert "my_factors.yaml: factors[0].key 'scenario.geometry.frction'" in message and "friction" in message


def test_a_range_end_the_campaign_refuses_is_named_with_its_value(write_campaign) -> None:
    path = write_campaign(small_campaign())
    bad = spec(factors=[{"key": "scenario.geometry.friction", "low": -0.5, "high": 0.5, "reason": "r"}])
    with pytest.raises(InputError, match=r"my_factors.yaml: factors\[0\].key 'scenario.geometry.friction': -0.5"):
        screening_campaign(path, bad, morris_design(bad), factors_file=Path("my_factors.yaml"))


def test_a_campaign_with_variants_needs_the_one_to_screen(write_campaign) -> None:
    variants = [{"name": "soft", "scenario": {"geometry": {"friction": 0.3}}}, {"name": "hard"}]
    path = write_campaign(small_campaign(variants=variants))
    with pytest.raises(InputError, match="name the one to screen"):
        screening_campaign(path, spec(), morris_design(spec()), factors_file=Path("f.yaml"))
    with pytest.raises(InputError, match="'firm': not one of the campaign's variants"):
        screening_campaign(path, spec(variant="firm"), morris_design(spec()), factors_file=Path("f.yaml"))
    chosen = spec(variant="soft", factors=FACTORS[1:])
    campaign = screening_campaign(path, chosen, morris_design(chosen), factors_file=Path("f.yaml"))
    assert {a.scenario.geometry["friction"] for a in campaign.arms()} == {0.3}  # the variant's own override kept
    assert default_values(path, chosen, factors_file=Path("f.yaml"))[0] == 10.0


def test_arms_chooses_the_strategies_run(write_campaign) -> None:
    path = REPO / "campaigns" / "layered_p_phase.yaml"
    chosen = spec(arms=["bi"], factors=[{"key": "params.press_n", "low": 3.0, "high": 8.0, "reason": "r"}])
    campaign = screening_campaign(path, chosen, morris_design(chosen), factors_file=Path("f.yaml"))
    assert {a.strategy.label for a in campaign.arms()} == {"bi"}
    with pytest.raises(InputError, match="'tri' not among the campaign's strategies"):
        screening_campaign(path, spec(arms=["tri"]), morris_design(chosen), factors_file=Path("f.yaml"))
