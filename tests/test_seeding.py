"""Seeds: a trial's start depends on the campaign seed and index only, and is shared by strategies."""

from __future__ import annotations

import zlib

import numpy as np

from pih.load import load_campaign
from pih.run.plan import plan
from pih.seeding import error_rng, sensor_rng, strategy_rng, trial_seed
from tests.conftest import REPO


def test_trial_seed_is_a_pure_function() -> None:
    assert trial_seed(5, 3) == trial_seed(5, 3)
    assert len({trial_seed(5, i) for i in range(100)}) == 100
    assert trial_seed(5, 0) != trial_seed(6, 0)
    assert 0 <= trial_seed(5, 0) < 2**63


def test_generators_differ_by_role_and_label() -> None:
    seed = trial_seed(1, 0)
    assert error_rng(seed).random() == error_rng(seed).random()
    assert strategy_rng(seed, "a").random() != strategy_rng(seed, "b").random()
    assert error_rng(seed).random() != strategy_rng(seed, "a").random()


def test_every_sensor_has_its_own_stream_and_the_wrist_keeps_its_old_one() -> None:
    seed = trial_seed(1, 0)
    wrist, camera = sensor_rng(seed, "a", "wrist").random(), sensor_rng(seed, "a", "camera").random()
    assert wrist != camera != sensor_rng(seed, "a", "camera_2").random()
    assert sensor_rng(seed, "a", "camera").random() == camera  # adding or removing another sensor changes nothing
    assert strategy_rng(seed, "a").random() not in (wrist, camera)
    # the wrist F/T sensor draws what it drew when it shared one stream with its strategy (golden rows replay)
    old = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(1, zlib.crc32(b"a")))).random()
    assert wrist == old


def test_every_strategy_gets_the_same_start_and_selection_does_not_shift_seeds() -> None:
    spec = load_campaign(REPO / "campaigns" / "quickstart.yaml")
    tasks = plan(spec)
    by_trial: dict[int, list] = {}
    for task in tasks:
        by_trial.setdefault(task.trial, []).append(task)
    for group in by_trial.values():
        assert len({t.seed for t in group}) == 1
        assert all(t.initial_error == group[0].initial_error for t in group)
    only_second = plan(spec, strategies=[spec.strategies[1].label])
    assert [(t.trial, t.seed, t.initial_error) for t in only_second] == [
        (t.trial, t.seed, t.initial_error) for t in tasks if t.strategy.label == spec.strategies[1].label
    ]
