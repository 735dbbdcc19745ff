"""Search strategies: a small base class, the `pih.strategies` registry, and what a trial returns.

A strategy is registered by name through the `pih.strategies` entry-point group (built-ins too), has a
pydantic `Params` model that the campaign's `params:` are validated against, and one `run` method that
drives its robot's typed primitives (`rig`: for `robot = "carriage"`, a `pih.sim.robots.carriage.Carriage`).
It names the robot kind it drives and the optional primitives it needs (`needs`, e.g. {"spin", "tilt"}):
a scenario whose robot lacks them is refused by `pih validate` and `pih run` before anything runs.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from pih.config import CampaignSpec, Strict
from pih.errors import ModelFileError
from pih.registry import Registry
from pih.sim.conditions import trained_hash
from pih.sim.robots import Robot


class StrategyParams(Strict):
    """Base of every strategy's parameters: unknown keys are errors."""


@dataclass
class Outcome:
    """What a strategy reports. Success itself is judged by the rig's ground truth, not by this; `info` adds
    the strategy's own row fields (a ground-truth or contract field there is refused)."""

    finished: bool
    reason: str = ""
    info: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class PaperCriterion:
    """How the strategy's paper counted a success, where it gives its own rule: a row field the strategy writes
    (a trial counts where the field is set and not false or zero), named and sourced. Reports make it the
    headline, labelled, with the ground truth beside it; it never sets `success`."""

    name: str  # "released within three attempts"
    field: str  # the row field, e.g. "released_attempt"
    source: str  # where the paper defines it, e.g. "paper 001, III-C"


class Strategy(ABC):
    name: ClassVar[str]
    Params: ClassVar[type[StrategyParams]] = StrategyParams
    inserts: ClassVar[bool] = True  # False for a measurement (no insertion): reports show no success rate
    criterion: ClassVar[PaperCriterion | None] = None  # the paper's own success rule, where it gives one
    robot: ClassVar[str] = "carriage"  # the robot kind whose primitives `run` drives
    needs: ClassVar[frozenset[str]] = frozenset()  # optional primitives beyond the robot's core

    def __init__(self, params: StrategyParams) -> None:
        self.params = params

    @classmethod
    def from_dict(cls, params: dict[str, Any]) -> Strategy:
        return cls(cls.Params.model_validate(params))

    @classmethod  # noqa: B027 - an optional hook; most strategies need no check
    def check_campaign(cls, params: StrategyParams, campaign: CampaignSpec) -> None:
        """Raise InputError if the strategy cannot run in `campaign` (say, a model file it needs is missing)."""

    @abstractmethod
    def run(self, rig: Robot, rng: np.random.Generator) -> Outcome:
        """Search for the hole and insert; raise nothing for an ordinary failure, return an Outcome."""


def require_trained_on(card: dict[str, Any], campaign: CampaignSpec, path: Path, what: str) -> None:
    """Refuse a model whose card says it was trained on another scenario than the campaign's (its hash).

    The hash leaves out the keys that describe the test's conditions (`pih.sim.conditions`: the robot's move
    speed, which no training sample moves at, and the wrench sensor's zero error on the day), so a sweep over them
    tests the models trained once; any other difference refuses the model.
    """
    now = trained_hash(campaign.scenario)
    if card["scenario_hash"] != now:
        raise ModelFileError(
            path,
            f"{what} {path} was trained on another scenario: {card['training']['scenario']['name']!r} with hash "
            f"{card['scenario_hash'][:12]}, while this campaign's {campaign.scenario.name!r} resolves to {now[:12]} "
            "(a geometry, physics, robot or sensor setting differs; the move speed and the sensor's zero error are "
            "not compared)",
        )


STRATEGIES: Registry[Strategy] = Registry("strategy", "pih.strategies")
