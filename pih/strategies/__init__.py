"""Search strategies: a small base class, the `pih.strategies` registry, and what a trial returns.

A strategy is registered by name through the `pih.strategies` entry-point group (built-ins too), has a
pydantic `Params` model that the campaign's `params:` are validated against, and one `run` method.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from pih.registry import Registry
from pih.sim.rig import Rig
from pih.spec import CampaignSpec, Strict


class StrategyParams(Strict):
    """Base of every strategy's parameters: unknown keys are errors."""


@dataclass
class Outcome:
    """What a strategy reports. Success itself is judged by the rig's ground truth, not by this."""

    finished: bool
    reason: str = ""
    info: dict[str, Any] = field(default_factory=dict)


class Strategy(ABC):
    name: ClassVar[str]
    Params: ClassVar[type[StrategyParams]] = StrategyParams
    inserts: ClassVar[bool] = True  # False for a measurement (no insertion): reports show no success rate

    def __init__(self, params: StrategyParams) -> None:
        self.params = params

    @classmethod
    def from_dict(cls, params: dict[str, Any]) -> Strategy:
        return cls(cls.Params.model_validate(params))

    @classmethod  # noqa: B027 - an optional hook; most strategies need no check
    def check_campaign(cls, params: StrategyParams, campaign: CampaignSpec) -> None:
        """Raise InputError if the strategy cannot run in `campaign` (say, a model file it needs is missing)."""

    @abstractmethod
    def run(self, rig: Rig, rng: np.random.Generator) -> Outcome:
        """Search for the hole and insert; raise nothing for an ordinary failure, return an Outcome."""


STRATEGIES: Registry[Strategy] = Registry("strategy", "pih.strategies")
