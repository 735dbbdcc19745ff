"""The training set-up (`configs/training/*.yaml`): scenario, domains, dataset, features and the searches."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, NonNegativeInt, PositiveFloat, PositiveInt, model_validator

from pih.config import ScenarioSpec, Strict
from pih.learn.domains import DomainSpec

Feature = Literal["fx", "fy", "fz", "mx", "my", "mz", "mx_tip", "my_tip"]
WRENCH_COMPONENTS = ("fx", "fy", "fz", "mx", "my", "mz")
HyperValue = Annotated[float, Field(gt=0, le=100)]


class DatasetSpec(Strict):
    """F/T samples per class: the first `train_per_class` train, the rest test (paper 000: 180 = 150 + 30),
    each read under `press_n`; the settle-and-measure dwell is the scenario's robot's (`robot.settle_s`,
    `robot.measure_window_s`), the one every strategy on it uses."""

    samples_per_class: PositiveInt = 180
    train_per_class: PositiveInt = 150
    press_n: PositiveFloat = 10.0

    @model_validator(mode="after")
    def _split(self) -> DatasetSpec:
        if self.train_per_class >= self.samples_per_class:
            raise ValueError(
                f"train_per_class ({self.train_per_class}) must leave test samples out of "
                f"samples_per_class ({self.samples_per_class})"
            )
        return self


class GASearch(Strict):
    """Binary-coded genetic algorithm (paper 000, III-A.3): population, generations, bits per variable."""

    population: PositiveInt = 20
    generations: PositiveInt = 100
    bits: Annotated[int, Field(ge=4, le=20)] = 10
    patience: PositiveInt = 10


class PSOSearch(Strict):
    population: PositiveInt = 20
    iterations: PositiveInt = 100
    patience: PositiveInt = 10


class GridSearch(Strict):
    C: Annotated[list[HyperValue], Field(min_length=1)]
    gamma: Annotated[list[HyperValue], Field(min_length=1)]


class Searches(Strict):
    ga: GASearch | None = None
    pso: PSOSearch | None = None
    grid: GridSearch | None = None


class SurfaceSpec(Strict):
    """A `points` x `points` log grid over [low, high]^2 of (C, gamma) whose CV accuracy `pih train` draws with
    each search's optimum marked: a figure only, which no search reads."""

    points: Annotated[int, Field(ge=2, le=50)] = 13
    low: HyperValue = 0.1
    high: HyperValue = 100.0

    @model_validator(mode="after")
    def _ordered(self) -> SurfaceSpec:
        if not self.low < self.high:
            raise ValueError(f"need low < high (got low {self.low}, high {self.high})")
        return self


class ReferenceModel(Strict):
    """The paper's reported search result for one method, printed beside ours."""

    C: float
    gamma: float
    cv_accuracy: float | None = None
    test_accuracy: float | None = None


class TrainingSpec(Strict):
    """Everything `pih train` needs to build the dataset and the models, deterministically from `seed`."""

    name: Annotated[str, Field(pattern=r"^[A-Za-z0-9_.-]+$")]
    description: str = ""
    seed: NonNegativeInt
    scenario: ScenarioSpec
    domains: DomainSpec = DomainSpec()
    dataset: DatasetSpec = DatasetSpec()
    features: Annotated[list[Feature], Field(min_length=1)] = ["mx_tip", "my_tip"]
    cv_folds: Annotated[int, Field(ge=2)] = 5
    searches: Searches
    cv_surface: SurfaceSpec | None = None
    out: str
    reference: dict[Literal["ga", "pso", "grid"], ReferenceModel] = {}
