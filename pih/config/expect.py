"""A campaign's `expect:` block: what `pih check` holds a run to.

Per arm, bands a rerun should fall in (written by `pih check --bless RUN_DIR` from a reference run, so they
come from statistics, not from taste); between arms, the paper's headline claims as paired comparisons on
the same starts, each decided by a test at a stated α. `blessed` records where the bands came from, and the
reference rows that exact mode compares with when code, seed and libraries are the reference's own.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, Field, NonNegativeInt, PositiveInt, model_validator

from pih.config.base import AsTuple, Strict

Probability = Annotated[float, Field(ge=0, le=1)]


def _ordered(band: tuple[float, float]) -> tuple[float, float]:
    if not all(math.isfinite(x) for x in band):
        raise ValueError(f"band [{band[0]}, {band[1]}]: both ends must be finite numbers")
    if band[0] > band[1]:
        raise ValueError(f"band [{band[0]}, {band[1]}]: low is above high")
    return band


def _rate(band: tuple[float, float]) -> tuple[float, float]:
    if band[0] < 0 or band[1] > 1:
        raise ValueError(f"band [{band[0]}, {band[1]}]: a rate lies in [0, 1]")
    return band


def _non_negative(band: tuple[float, float]) -> tuple[float, float]:
    if band[0] < 0:
        raise ValueError(f"band [{band[0]}, {band[1]}]: a time is not negative")
    return band


Band = Annotated[tuple[float, float], AsTuple, AfterValidator(_ordered)]
"""A closed interval [low, high] a figure must fall in (a two-element list in YAML): finite and ordered, so a
band can always fail."""
RateBand = Annotated[Band, AfterValidator(_rate)]
"""A band of a rate: inside [0, 1]."""
TimeBand = Annotated[Band, AfterValidator(_non_negative)]
"""A band of a time in seconds: not below 0."""


def in_band(band: tuple[float, float], value: float) -> bool:
    return band[0] <= value <= band[1]


class ArmExpectation(Strict):
    """Bands for one arm: success rate and mean time of successful trials (two-sided), classification
    accuracy (a floor), invalid and error rows (ceilings). A figure left out is not checked."""

    success_rate: RateBand | None = None
    mean_time_s: TimeBand | None = None
    accuracy_min: Probability | None = None
    invalid_max: NonNegativeInt | None = None
    errors_max: NonNegativeInt | None = None


Relation = Literal["<", "<=", ">", ">="]


class Within(Strict):
    """The trials whose row field (dotted for a nested one: `initial_error.distance_mm`) lies in [min, max]."""

    field: Annotated[str, Field(min_length=1)]
    min: float | None = None
    max: float | None = None

    @model_validator(mode="after")
    def _bounded(self) -> Within:
        if self.min is None and self.max is None:
            raise ValueError("within needs min, max or both")
        if self.min is not None and self.max is not None and self.min > self.max:
            raise ValueError(f"within: min {self.min} is above max {self.max}")
        return self

    def __str__(self) -> str:
        low = "" if self.min is None else f"{self.min:g} ≤ "
        high = "" if self.max is None else f" ≤ {self.max:g}"
        return f"{low}{self.field}{high}"


class Comparison(Strict):
    """A claim about two arms on the same starts: `metric(a) relation factor × metric(b)`.

    `metric: success` is decided by McNemar's exact test on the trials where one arm succeeded and the other
    did not; any other metric (`time_s`, or a numeric row field such as a joint power) by a one-sided paired
    t-test on the trials both arms finished with a value (for `time_s`: both succeeded). `within` keeps only
    the trials it selects. A claim about one arm's trials inside `within` against its others (`a` = `b`:
    "success within 2 mm ≥ success overall") has no pairs: it is decided by Fisher's exact test, or Welch's
    t-test for a numeric metric. A strict claim (`<`, `>`) passes when the test shows it at level `alpha`; a
    weak one (`<=`, `>=`) fails only when the test shows the opposite at that level.
    """

    name: Annotated[str, Field(min_length=1)]
    metric: Annotated[str, Field(min_length=1)]
    a: Annotated[str, Field(min_length=1)]
    relation: Relation
    b: Annotated[str, Field(min_length=1)]
    factor: Annotated[float, Field(gt=0)] = 1.0
    alpha: Annotated[float, Field(gt=0, lt=1)] = 0.05
    within: Within | None = None

    @model_validator(mode="after")
    def _factor_for_rates(self) -> Comparison:
        if self.metric == "success" and self.factor != 1.0:
            raise ValueError("metric 'success' compares outcomes trial by trial; factor must be 1")
        if self.a == self.b and self.within is None:
            raise ValueError(
                f"a and b are the same arm ({self.a!r}): give `within` to compare the trials it selects with the rest"
            )
        return self

    @property
    def one_arm(self) -> bool:
        """Whether the claim sets one arm's trials inside `within` against its trials outside it."""
        return self.a == self.b

    def claim(self) -> str:
        scale = "" if self.factor == 1.0 else f"{self.factor:g} × "
        if self.one_arm:
            return f"{self.metric}({self.a}, {self.within}) {self.relation} {scale}{self.metric}({self.b}, the rest)"
        where = f" on trials with {self.within}" if self.within else ""
        return f"{self.metric}({self.a}) {self.relation} {scale}{self.metric}({self.b}){where}"


class Blessed(Strict):
    """Where the bands came from: the reference run, its code, libraries and machine's floating point, and its
    rows' file (beside the campaign) with that file's SHA-256, which exact mode and the paired checks compare a
    run with. A file whose bytes are not `rows_sha256` is not the reference this block was blessed with."""

    run: str
    date: str
    trials: PositiveInt
    seed: NonNegativeInt
    campaign_hash: str
    code: dict[str, Any]
    versions: dict[str, str | None] = {}
    models: dict[str, str] = {}  # SHA-256 of each model file, named relative to the models folder
    rows: str
    rows_sha256: str | None = None  # None: blessed before the hash was recorded (pih check asks to bless again)
    float_identity: dict[str, Any] | None = None  # the reference machine's (pih.run.provenance.float_identity)
    confidence: Annotated[float, Field(gt=0, lt=1)] = 0.99


class ExpectSpec(Strict):
    """What `pih check` holds a run of this campaign to."""

    blessed: Blessed | None = None
    arms: dict[str, ArmExpectation] = {}
    comparisons: list[Comparison] = []

    def labels(self) -> list[str]:
        """Every arm label the block names."""
        return [*self.arms, *(x for c in self.comparisons for x in (c.a, c.b))]

    def count(self) -> int:
        """How many checks the block holds (exact mode adds one)."""
        fields = ("success_rate", "mean_time_s", "accuracy_min", "invalid_max", "errors_max")
        per_arm = sum(getattr(e, f) is not None for e in self.arms.values() for f in fields)
        return per_arm + len(self.comparisons)
