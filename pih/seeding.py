"""Seeds per DESIGN.md section 6: every trial's seed comes from the campaign seed and its index alone.

The starting-error generator depends only on the trial seed, so every strategy sees the same start at
trial i; the strategy-and-sensor generator also depends on the strategy label. No global random state.
"""

from __future__ import annotations

import zlib

import numpy as np

_ERRORS, _STRATEGY = 0, 1


def trial_seed(campaign_seed: int, trial: int) -> int:
    """The 63-bit seed written in trial `trial`'s row; replaying needs only this and the label."""
    state = np.random.SeedSequence(campaign_seed, spawn_key=(trial,)).generate_state(1, np.uint64)[0]
    return int(state >> np.uint64(1))


def error_rng(seed: int) -> np.random.Generator:
    """Generator for the sampled starting errors (shared by every strategy at this trial)."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(_ERRORS,)))


def strategy_rng(seed: int, label: str) -> np.random.Generator:
    """Generator for the strategy's own choices and the sensor noise of one strategy's trial."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(_STRATEGY, zlib.crc32(label.encode()))))
