"""What a sensitivity run varies and measures (`pih sensitivity`): factors with a range and a reason, the Morris
design's size, the headline metrics beyond each arm's success rate and mean time.

A factor names any key a campaign variant can override, as a dotted path: `scenario.geometry.friction`,
`scenario.robot.damping_ratio`, `params.press_force_n` (every strategy's), `initial_error.orientation.max_deg`;
a digit indexes a list (`scenario.physics.solref.0`). Its range and reason are written before the run, from a
datasheet, physics or a stated judgement, never from the paper's outcome. A project keeps them in
configs/sensitivity/<campaign>.yaml, which `pih sensitivity CAMPAIGN` reads when `--factors` is not given.
`morris_design` turns the spec into SALib's Morris trajectories (`Design`), pure data the runner and the report
both read.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, NonNegativeInt, PositiveInt, model_validator

from pih.config.base import Strict
from pih.config.loading import load_document, validate
from pih.config.project import find_project
from pih.errors import InputError

SECTIONS = ("scenario", "params", "initial_error")  # what a variant overrides (pih.config.campaign.VariantSpec)
KEY_PATTERN = r"^(scenario|params|initial_error)(\.[A-Za-z0-9_]+)+$"


class FactorSpec(Strict):
    """One input varied over [low, high] (`scale: log`: evenly in its logarithm, for a stiffness or a gain)."""

    key: str = Field(pattern=KEY_PATTERN, max_length=200)
    low: float
    high: float
    scale: Literal["linear", "log"] = "linear"
    name: str = Field(default="", max_length=40)  # what figures and tables call it (default: the key's last part)
    reason: str = Field(min_length=1, max_length=600)  # where the range comes from

    @model_validator(mode="after")
    def _ordered(self) -> FactorSpec:
        if not self.low < self.high:
            raise ValueError(f"low {self.low:g} must be below high {self.high:g}")
        if self.scale == "log" and self.low <= 0:
            raise ValueError(f"a log-scale range must be positive (low {self.low:g})")
        return self

    @property
    def label(self) -> str:
        return self.name or self.key.rsplit(".", 1)[-1]

    @property
    def path(self) -> tuple[str, ...]:
        return tuple(self.key.split("."))

    def bounds(self) -> tuple[float, float]:
        """The range the design samples: the values, or their base-10 logarithms."""
        if self.scale == "log":
            return math.log10(self.low), math.log10(self.high)
        return self.low, self.high

    def coordinate(self, value: float) -> float:
        """A value in `bounds` units (its logarithm on a log scale)."""
        return math.log10(value) if self.scale == "log" else value

    def value(self, design: float) -> float:
        """The factor's value at a design coordinate (`bounds` units), to 12 significant digits (so 10**log10(8)
        is written 8, not 7.999999999999999)."""
        return float(f"{(10**design if self.scale == 'log' else design):.12g}")


class MetricSpec(Strict):
    """A headline beyond each arm's success rate and mean time: a row field's mean in one arm (`arm`), or the
    paired change of its mean from arm `a` to arm `b` (`relative`: as a fraction of a's mean)."""

    name: str = Field(min_length=1, max_length=60)
    field: str = Field(min_length=1, max_length=80)
    arm: str | None = None
    a: str | None = None
    b: str | None = None
    relative: bool = False
    paper: float | None = None  # the paper's figure for it: printed beside pih's, it feeds nothing

    @model_validator(mode="after")
    def _one_kind(self) -> MetricSpec:
        if (self.arm is None) == (self.a is None or self.b is None) or (self.a is None) != (self.b is None):
            raise ValueError("give either arm, or both a and b")
        if self.relative and self.arm is not None:
            raise ValueError("relative is for a change from arm a to arm b")
        return self

    @property
    def arms(self) -> tuple[str, ...]:
        return (self.arm,) if self.arm is not None else (str(self.a), str(self.b))


class SensitivitySpec(Strict):
    """A Morris elementary-effects screening of one campaign: `trajectories` one-at-a-time paths through `levels`
    levels of every factor, each point run on the campaign's first `trials` starts (the same starts at every
    point: the effects are paired)."""

    trials: PositiveInt
    trajectories: Annotated[int, Field(ge=2, le=100)] = 6
    levels: Annotated[int, Field(ge=2, le=20)] = 4
    seed: NonNegativeInt = 0  # the design's (SALib's generator) and the bootstrap's
    variant: str | None = None  # which of the campaign's variants to screen, when it has several
    arms: list[str] = []  # the strategies to run, by label (default: every one)
    factors: Annotated[list[FactorSpec], Field(min_length=1, max_length=30)]
    metrics: list[MetricSpec] = []

    @model_validator(mode="after")
    def _distinct(self) -> SensitivitySpec:
        for what, names in (("factors[].key", [f.key for f in self.factors]),
                            ("factors[].name", [f.label for f in self.factors]),
                            ("metrics[].name", [m.name for m in self.metrics])):  # fmt: skip
            repeated = sorted({n for n in names if names.count(n) > 1})
            if repeated:
                raise ValueError(f"{what}: {', '.join(map(repr, repeated))} given more than once")
        return self


def default_factors_file(campaign: Path, campaign_name: str, *, configs: Path | None = None) -> Path:
    """configs/sensitivity/<campaign name>.yaml of the campaign's project."""
    project = find_project(campaign.resolve().parent, configs=configs)
    return project.configs / "sensitivity" / f"{campaign_name}.yaml"


def load_sensitivity(path: Path) -> SensitivitySpec:
    """The factors file, every problem located by file, line and key (exit 2)."""
    if not path.is_file():
        raise InputError(f"{path}: no such factors file (write one: README, 'What a result hinges on')")
    return validate(load_document(path, find_project(path.resolve().parent)), SensitivitySpec)


POINT_PREFIX = "p"
DEFAULT_POINT = "default"  # every factor at the campaign's own value: pih's result beside the design's


@dataclass(frozen=True)
class Design:
    """SALib's Morris sample: `coordinates[j, i]` is factor i at point j in its `bounds` units (a log factor's
    logarithm); the points come in trajectories of factors + 1, one factor moving at each step."""

    spec: SensitivitySpec
    coordinates: np.ndarray

    @property
    def factors(self) -> list[FactorSpec]:
        return self.spec.factors

    @property
    def points(self) -> int:
        return int(self.coordinates.shape[0])

    def problem(self) -> dict[str, Any]:
        """SALib's problem dictionary."""
        return {"num_vars": len(self.factors), "names": [f.label for f in self.factors],
                "bounds": [list(f.bounds()) for f in self.factors]}  # fmt: skip

    def values(self, point: int) -> list[float]:
        """Every factor's value at a point."""
        return [f.value(x) for f, x in zip(self.factors, self.coordinates[point], strict=True)]

    def trajectory(self, point: int) -> int:
        return point // (len(self.factors) + 1)


def point_name(point: int) -> str:
    return f"{POINT_PREFIX}{point:03d}"


def morris_design(spec: SensitivitySpec) -> Design:
    """The Morris trajectories for the factors (SALib, seeded: no global random state)."""
    from SALib.sample import morris

    bare = Design(spec, np.zeros((0, len(spec.factors))))
    coordinates = morris.sample(bare.problem(), spec.trajectories, num_levels=spec.levels, seed=spec.seed)
    return Design(spec, np.asarray(coordinates, dtype=float))
