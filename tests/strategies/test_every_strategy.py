"""Every registered strategy, one fixed-seed trial: finite physics and bit-identical reruns."""

from __future__ import annotations

import pytest

from pih.campaign import plan, rows_equal_except_wall
from pih.spec import load_campaign
from pih.strategies import STRATEGIES
from pih.trial import run_trial
from tests.conftest import small_campaign


def strategy_setup(name: str, tiny_models) -> dict:
    """Campaign overrides a strategy needs to run at all (its scene, its trained model)."""
    if name == "position_vector":
        _, _, models = tiny_models
        params = {"classifier": str(models["ga"].path)}
        return {"scenario": "keyed_60mm", "strategies": [{"name": name, "params": params}]}
    if name in ("car", "contact_estimate"):
        return {"scenario": "car_16mm", "strategies": [{"name": name}]}
    return {"strategies": [{"name": name}]}


@pytest.mark.parametrize("name", STRATEGIES.names())
def test_strategy_runs_finite_and_reruns_identically(name: str, write_campaign, tiny_models) -> None:
    data = small_campaign(trials=1, reference=None, **strategy_setup(name, tiny_models))
    task = plan(load_campaign(write_campaign(data)))[0]
    first, second = run_trial(task), run_trial(task)
    assert first["status"] in ("ok", "invalid"), first["reason"]
    assert first["finite"]
    assert rows_equal_except_wall(first, second) == []
