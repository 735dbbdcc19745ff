"""Collect the F/T dataset in simulation: press at a seeded offset inside each domain, average the wrench.

Each sample is one task on the campaign executor (serial or process pool), so collection is parallel and
its rows do not depend on the number of workers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from pih.campaign import make_executor
from pih.learn.config import DatasetSpec, TrainingSpec
from pih.learn.domains import DomainSpec, classes, sample_offset
from pih.learn.protocol import press_and_measure, wrench_features
from pih.seeding import error_rng, strategy_rng
from pih.sim.rig import Rig
from pih.spec import LimitsSpec, ScenarioSpec
from pih.trial import scene_for

MM = 1e-3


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
    rig = Rig(
        scene_for(task.scenario),
        rig=task.scenario.rig,
        sensor=task.scenario.sensor,
        limits=LimitsSpec(time_budget_s=10.0),
        rng=strategy_rng(task.seed, "dataset"),
    )
    rig.start(x_m=x * MM, y_m=y * MM)
    touched = rig.touch_down(task.dataset.press_n)
    wrench = press_and_measure(rig, task.dataset)
    return {
        "label": task.label, "index": task.index, "seed": task.seed, "x_mm": x, "y_mm": y, "touched": touched,
        **wrench_features(wrench, lever_m=rig.facts.sensor_height_m),
    }  # fmt: skip


def sample_seed(seed: int, label_index: int, index: int) -> int:
    return int(np.random.SeedSequence(seed, spawn_key=(label_index, index)).generate_state(1, np.uint64)[0] >> 1)


def collect_dataset(spec: TrainingSpec, *, jobs: int = 1) -> pd.DataFrame:
    """All samples of every class, ordered by class then index, the same for any `jobs`."""
    labels = classes()
    tasks = [
        SampleTask(label, i, sample_seed(spec.seed, k, i), spec.scenario, spec.domains, spec.dataset)
        for k, label in enumerate(labels)
        for i in range(spec.dataset.samples_per_class)
    ]
    rows = list(make_executor(jobs).map_unordered(collect_sample, tasks))
    frame = pd.DataFrame(rows)
    frame["label"] = pd.Categorical(frame["label"], categories=labels, ordered=True)
    return frame.sort_values(["label", "index"]).reset_index(drop=True)


def split(frame: pd.DataFrame, dataset: DatasetSpec) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The paper's split: per class the first `train_per_class` samples train, the rest test."""
    is_train = frame["index"] < dataset.train_per_class
    return frame[is_train], frame[~is_train]
