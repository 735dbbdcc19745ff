"""Collect the F/T dataset in simulation: press at a seeded offset inside each domain, average the wrench.

Each sample is one task on an executor (serial or process pool), so collection is parallel and its rows do not
depend on the number of workers. The rig comes from `pih.trial.open_rig`, the path every trial takes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from pih.config import LimitsSpec, ScenarioSpec
from pih.learn.config import DatasetSpec, TrainingSpec
from pih.learn.domains import DomainSpec, classes, sample_offset
from pih.learn.protocol import press_and_measure, wrench_features
from pih.run.executors import make_executor
from pih.seeding import error_rng
from pih.sim.robots.carriage import Carriage
from pih.trial import open_rig

SAMPLE_LABEL = "dataset"  # the label that keys the sensor noise of every sample


@dataclass(frozen=True)
class SampleTask:
    label: str
    index: int
    seed: int
    scenario: ScenarioSpec
    domains: DomainSpec
    dataset: DatasetSpec


def collect_sample(task: SampleTask) -> dict:
    """One labelled sample: the peg offset drawn in the task's domain, pressed and measured."""
    x, y = sample_offset(task.label, task.domains, error_rng(task.seed))
    _, carriage = open_rig(task.scenario, limits=LimitsSpec(time_budget_s=10.0), seed=task.seed, label=SAMPLE_LABEL)
    if not isinstance(carriage, Carriage):
        raise TypeError(f"dataset collection presses with a carriage; this scenario has a {carriage.name}")
    carriage.place({"x_mm": x, "y_mm": y})
    touched = carriage.touch_down(task.dataset.press_n)
    wrench = press_and_measure(carriage, task.dataset.press_n)
    return {
        "label": task.label, "index": task.index, "seed": task.seed, "x_mm": x, "y_mm": y, "touched": touched,
        **wrench_features(wrench, lever_m=carriage.facts.sensor_height_m),
    }  # fmt: skip


def sample_seed(seed: int, label_index: int, index: int) -> int:
    return int(np.random.SeedSequence(seed, spawn_key=(label_index, index)).generate_state(1, np.uint64)[0] >> 1)


def collect_dataset(
    spec: TrainingSpec, *, jobs: int = 1, on_sample: Callable[[int, int], None] | None = None
) -> pd.DataFrame:
    """All samples of every class, ordered by class then index, the same for any `jobs`.

    `on_sample(done, total)` hears each sample as it is collected.
    """
    labels = classes()
    tasks = [
        SampleTask(label, i, sample_seed(spec.seed, k, i), spec.scenario, spec.domains, spec.dataset)
        for k, label in enumerate(labels)
        for i in range(spec.dataset.samples_per_class)
    ]
    rows = []
    for row in make_executor(jobs).map_unordered(collect_sample, tasks):
        rows.append(row)
        if on_sample is not None:
            on_sample(len(rows), len(tasks))
    frame = pd.DataFrame(rows)
    frame["label"] = pd.Categorical(frame["label"], categories=labels, ordered=True)
    return frame.sort_values(["label", "index"]).reset_index(drop=True)


def split(frame: pd.DataFrame, dataset: DatasetSpec) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The paper's split: per class the first `train_per_class` samples train, the rest test."""
    is_train = frame["index"] < dataset.train_per_class
    return frame[is_train], frame[~is_train]
