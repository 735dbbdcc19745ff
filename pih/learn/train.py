"""`pih train`: dataset, three searches, three fitted models with their cards, and a comparison table."""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from pih.learn.artifact import SUFFIX, save_model
from pih.learn.config import TrainingSpec
from pih.learn.dataset import collect_dataset, split
from pih.learn.search import Fitness, SearchResult, ga_search, grid_search, pso_search, svm_pipeline
from pih.learn.surface import cv_surface, write_surface
from pih.run.provenance import code_version
from pih.sim.conditions import trained_hash
from pih.sim.robots.carriage import CarriageParams

METHOD_NAMES = {"ga": "GA-SVM", "pso": "PSO-SVM", "grid": "GS-SVM"}
TrainingProgress = Callable[[str, int, int], None]


@dataclass
class TrainedModel:
    result: SearchResult
    test_accuracy: float
    path: Path


def train_models(
    spec: TrainingSpec, *, out: Path, jobs: int, source: str, progress: TrainingProgress | None = None
) -> tuple[pd.DataFrame, list[TrainedModel]]:
    """Build the dataset and every configured search's model into `out`; return the dataset and models.

    `progress(stage, done, total)` hears each collected sample ("samples"), each generation, iteration or
    grid point of the searches ("ga", "pso", "grid"), and each point of the CV surface ("surface"), which the
    training file may ask for (`cv_surface:`; written as cv_surface.csv and cv_surface.png in `out`).
    """

    def reporter(stage: str) -> Callable[[int, int], None] | None:
        return None if progress is None else lambda done, total: progress(stage, done, total)

    dataset = collect_dataset(spec, jobs=jobs, on_sample=reporter("samples"))
    out.mkdir(parents=True, exist_ok=True)
    tmp = out / "dataset.csv.tmp"
    dataset.to_csv(tmp, index=False)
    os.replace(tmp, out / "dataset.csv")
    train, test = split(dataset, spec.dataset)
    X, y = train[spec.features].to_numpy(), train["label"].astype(str).to_numpy()
    fitness = Fitness(X, y, folds=spec.cv_folds, seed=spec.seed, jobs=jobs)
    results = []
    if spec.searches.ga:
        results.append(ga_search(fitness, spec.searches.ga, seed=spec.seed, on_step=reporter("ga")))
    if spec.searches.pso:
        results.append(pso_search(fitness, spec.searches.pso, seed=spec.seed, on_step=reporter("pso")))
    if spec.searches.grid:
        results.append(grid_search(fitness, spec.searches.grid, on_step=reporter("grid")))
    models = []
    for result in results:
        model = svm_pipeline(result.C, result.gamma).fit(X, y)
        accuracy = float((model.predict(test[spec.features].to_numpy()) == test["label"].astype(str)).mean())
        path = out / f"{result.method}_svm{SUFFIX}"
        save_model(path, model, _card(spec, result, accuracy, dataset, source))
        models.append(TrainedModel(result, accuracy, path))
    if spec.cv_surface is not None:  # after the searches, so their evaluation counts are their own
        write_surface(spec, cv_surface(fitness, spec.cv_surface, on_step=reporter("surface")), results, out)
    return dataset, models


def _card(spec: TrainingSpec, result: SearchResult, test_accuracy: float, data: pd.DataFrame, source: str) -> dict:
    return {
        "method": result.method,
        "training_config": source,
        "training": spec.model_dump(mode="json"),
        "scenario_hash": trained_hash(spec.scenario),
        "domains": spec.domains.model_dump(mode="json"),
        "measurement": measurement(spec),
        "features": list(spec.features),
        "dataset": {
            "seed": spec.seed,
            "classes": int(data["label"].nunique()),
            "samples_per_class": spec.dataset.samples_per_class,
            "train_per_class": spec.dataset.train_per_class,
            "test_per_class": spec.dataset.samples_per_class - spec.dataset.train_per_class,
            "dropped_in": int((~data["touched"]).sum()),
        },
        "hyperparameters": {"C": result.C, "gamma": result.gamma},
        "cv_folds": spec.cv_folds,
        "cv_accuracy": result.cv_accuracy,
        "test_accuracy": test_accuracy,
        "evaluations": result.evaluations,
        "code": code_version(),
    }


def measurement(spec: TrainingSpec) -> dict[str, float]:
    """How each sample was read: the press, and the robot's settle-and-measure dwell from the training scenario
    (the dwell is in the scenario's hash, so a strategy querying the model dwells the same)."""
    robot = CarriageParams.model_validate(spec.scenario.robot.params)
    return {"press_n": spec.dataset.press_n, "settle_s": robot.settle_s, "measure_window_s": robot.measure_window_s}


def comparison(spec: TrainingSpec, models: list[TrainedModel]) -> list[dict[str, Any]]:
    """One row per method: ours beside the paper's (C, g, training accuracy, prediction accuracy)."""
    rows = []
    for m in models:
        paper = spec.reference.get(m.result.method)
        rows.append(
            {
                "method": METHOD_NAMES[m.result.method],
                "C": m.result.C,
                "gamma": m.result.gamma,
                "cv_accuracy": m.result.cv_accuracy,
                "test_accuracy": m.test_accuracy,
                "evaluations": m.result.evaluations,
                "paper_C": paper.C if paper else None,
                "paper_gamma": paper.gamma if paper else None,
                "paper_cv_accuracy": paper.cv_accuracy if paper else None,
                "paper_test_accuracy": paper.test_accuracy if paper else None,
                "model": str(m.path),
            }
        )
    return rows
