"""The measurement protocol shared by dataset collection and the position-vector strategy.

A classifier is only as good as the match between how its samples were taken and how it is queried, so
both go through this one function: comply, then the robot's own settle-and-measure dwell (the scenario's
`robot.settle_s` and `robot.measure_window_s`, the same for every strategy on that robot) under the press.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from pih.learn.config import WRENCH_COMPONENTS
from pih.sim.robots.carriage import Carriage
from pih.sim.sensors.wrench import moments_at_tip


def press_and_measure(rig: Carriage, press_n: float, until: Callable[[], bool] | None = None) -> np.ndarray | None:
    """Mean wrench after complying in the plane and the robot's dwell under `press_n`; None if `until` fired.

    Complying first lets go of the lateral force a move leaves locked in by friction, so what is read is
    the normal contact load.
    """
    rig.comply()
    return rig.settle_and_measure(press_n, until=until)


def wrench_features(wrench: np.ndarray, *, lever_m: float) -> dict[str, float]:
    """Every feature a classifier may use: the six sensor components and the moments about the tip."""
    features = dict(zip(WRENCH_COMPONENTS, map(float, wrench), strict=True))
    features["mx_tip"], features["my_tip"] = map(float, moments_at_tip(wrench, lever_m=lever_m))
    return features


def feature_vector(wrench: np.ndarray, features: Sequence[str], *, lever_m: float) -> np.ndarray:
    """The named features, in order, as one row for the classifier."""
    values = wrench_features(wrench, lever_m=lever_m)
    return np.array([[values[name] for name in features]])
