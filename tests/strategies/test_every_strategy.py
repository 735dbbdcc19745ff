"""Every registered strategy, one fixed-seed trial: status ok, finite physics and bit-identical reruns."""

from __future__ import annotations

import pytest

from pih.load import load_campaign
from pih.rows import differing_fields
from pih.run.plan import plan
from pih.sim.scenes import SCENES
from pih.strategies import STRATEGIES
from pih.trial import run_trial
from tests.conftest import SQUARE_BOARDS, SQUARE_START, small_campaign


def strategy_setup(name: str, tiny_models) -> dict:
    """Campaign overrides a strategy needs to run at all (its scene, its trained model, its start)."""
    if name in ("keyway_vision", "blind_circumferential"):
        pytest.importorskip("cv2")
        start = {**SQUARE_START, "deflection": {"kind": "uniform_deflection", "min_deg": 2.0, "max_deg": 3.0}}
        params = {"detector": "morphology", **SQUARE_BOARDS} if name == "keyway_vision" else {}
        return {"scenario": "keyed_60mm_square", "initial_error": start,
                "strategies": [{"name": name, "params": params}]}  # fmt: skip
    if name == "position_vector":
        _, _, models = tiny_models
        params = {"classifier": str(models["ga"].path)}
        return {"scenario": "keyed_60mm", "strategies": [{"name": name, "params": params}]}
    if name in ("car", "contact_estimate"):
        return {"scenario": "car_16mm", "strategies": [{"name": name}]}
    if name == "layered_search":
        return {"scenario": "layered_coil", "strategies": [{"name": name}]}
    return {"strategies": [{"name": name}]}


@pytest.mark.parametrize("name", STRATEGIES.names())
def test_strategy_runs_valid_and_reruns_identically(name: str, write_campaign, tiny_models) -> None:
    # a 3 s budget bounds the slow ones (CaR at 0.1 ms steps); a budget stop is an ordinary `ok` row
    data = small_campaign(trials=1, reference=None, limits={"time_budget_s": 3.0}, **strategy_setup(name, tiny_models))
    task = plan(load_campaign(write_campaign(data), models=tiny_models[2]["ga"].path.parent))[0]
    first, second = run_trial(task).row, run_trial(task).row
    assert first["status"] == "ok", first["reason"]  # an invalid or error row fails the strategy
    clearance_mm = SCENES.get(task.scenario.scene).facts(task.scenario).radial_clearance_m / 1e-3
    assert first["finite"] and first["max_penetration_mm"] < 0.2 * clearance_mm
    assert differing_fields(first, second) == []
