"""The measurement protocol shared by dataset collection and the position-vector strategy.

A classifier is only as good as the match between how its samples were taken and how it is queried, so
both go through this one function: hold the press for the settle time, then average a sensor window.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from pih.learn.config import WRENCH_COMPONENTS, DatasetSpec
from pih.sim.robots.carriage import Carriage
from pih.sim.sensors.wrench import moments_at_tip


def press_and_measure(
    rig: Carriage, protocol: DatasetSpec, until: Callable[[], bool] | None = None
) -> np.ndarray | None:
    """Mean wrench after complying in the plane and settling under the press; None if `until` fired.

    Complying first lets go of the lateral force a move leaves locked in by friction, so what is read is
    the normal contact load.
    """
    rig.comply()
    if rig.press(protocol.press_n, protocol.settle_s, until=until):
        return None
    wrench = rig.measure(protocol.window_s)
    return None if until is not None and until() else wrench


def wrench_features(wrench: np.ndarray, *, lever_m: float) -> dict[str, float]:
    """Every feature a classifier may use: the six sensor components and the moments about the tip."""
    features = dict(zip(WRENCH_COMPONENTS, map(float, wrench), strict=True))
    features["mx_tip"], features["my_tip"] = map(float, moments_at_tip(wrench, lever_m=lever_m))
    return features


def feature_vector(wrench: np.ndarray, features: Sequence[str], *, lever_m: float) -> np.ndarray:
    """The named features, in order, as one row for the classifier."""
    values = wrench_features(wrench, lever_m=lever_m)
    return np.array([[values[name] for name in features]])
