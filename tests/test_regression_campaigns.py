"""campaigns/regression/ (what CI's `pih check` runs): every shipped scene and strategy is covered, and every
campaign is blessed, with its reference rows beside it, one per trial and arm."""

from __future__ import annotations

import importlib.util
import json

import pytest

from pih.errors import InputError
from pih.load import load_campaign
from pih.sim.scenes import SCENES
from pih.strategies import STRATEGIES
from tests.conftest import REPO

FOLDER = REPO / "campaigns" / "regression"
CAMPAIGNS = sorted(FOLDER.glob("*.yaml"))
VISION = all(importlib.util.find_spec(m) is not None for m in ("cv2", "jax", "optax", "equinox"))


def load_or_skip(path):
    """The campaign (a missing model, trained by .ci/run, is only a warning here); without the vision extra, one
    of the square stage is refused naming the extra, and its test skips."""
    try:
        return load_campaign(path, warnings=[])
    except InputError as exc:
        if VISION or "from the vision extra" not in str(exc):
            raise
        pytest.skip(f"{path.name} needs the vision extra")


@pytest.mark.parametrize("path", CAMPAIGNS, ids=lambda p: p.stem)
def test_each_regression_campaign_is_blessed_with_its_reference_rows(path) -> None:
    spec = load_or_skip(path)
    assert spec.expect is not None and spec.expect.blessed is not None, "bless it: pih check --bless RUN_DIR"
    blessed = spec.expect.blessed
    assert (blessed.trials, blessed.seed) == (spec.trials, spec.seed)
    rows = [json.loads(line) for line in (path.parent / blessed.rows).read_text().splitlines()]
    labels = [arm.label for arm in spec.arms()]
    assert sorted((r["trial"], r["strategy"]) for r in rows) == sorted(
        (t, x) for t in range(spec.trials) for x in labels
    )
    assert set(spec.expect.arms) == set(labels)


def test_regression_campaigns_cover_every_shipped_scene_and_strategy() -> None:
    if not VISION:
        pytest.skip("the square stage's campaigns need the vision extra")
    specs = [load_campaign(path, warnings=[]) for path in CAMPAIGNS]
    scenes = {arm.scenario.scene for spec in specs for arm in spec.arms()}
    strategies = {arm.strategy.name for spec in specs for arm in spec.arms()}
    assert scenes == set(SCENES.names())
    assert strategies == set(STRATEGIES.names())
