"""Every registered strategy, one fixed-seed trial: finite physics and bit-identical reruns."""

from __future__ import annotations

import pytest

from pih.campaign import plan, rows_equal_except_wall
from pih.spec import StrategySpec, load_campaign
from pih.strategies import STRATEGIES
from pih.trial import run_trial
from tests.conftest import small_campaign


@pytest.mark.parametrize("name", STRATEGIES.names())
def test_strategy_runs_finite_and_reruns_identically(name: str, write_campaign) -> None:
    spec = load_campaign(write_campaign(small_campaign(trials=1, reference=None, strategies=[{"name": name}])))
    assert spec.strategies[0] == StrategySpec(name=name, params=spec.strategies[0].params)
    task = plan(spec)[0]
    first, second = run_trial(task), run_trial(task)
    assert first["status"] in ("ok", "invalid"), first["reason"]
    assert first["finite"]
    assert rows_equal_except_wall(first, second) == []
