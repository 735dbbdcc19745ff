"""Dataset, searches and model artifacts, on the tiny training set shared by the test session."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from pih.errors import MissingModel, ModelFileError
from pih.learn.artifact import read_card
from pih.learn.dataset import SampleTask, collect_sample
from pih.learn.domains import classes, domain_of
from pih.learn.search import decode_bits


def test_dataset_is_labelled_by_its_offsets(tiny_models) -> None:
    spec, dataset, _ = tiny_models
    assert len(dataset) == len(classes()) * spec.dataset.samples_per_class
    for row in dataset.itertuples():
        assert domain_of(row.x_mm, row.y_mm, spec.domains) == row.label
    # beyond the clearance plus the polygon's 9 µm corner error, every peg rests on the face
    pressed = dataset[np.hypot(dataset["x_mm"], dataset["y_mm"]) > 0.06]
    assert pressed["fz"].between(9.5, 10.5).all(), "a settled press reads the commanded 10 N"
    dropped = dataset[dataset["label"] == "coincidence"]
    assert (~dropped["touched"]).all() and (dropped["fz"].abs() < 1.0).all(), "coincident pegs drop in"


def test_a_sample_is_reproducible(tiny_models) -> None:
    spec, dataset, _ = tiny_models
    row = dataset.iloc[40]
    task = SampleTask(str(row["label"]), int(row["index"]), int(row["seed"]), spec.scenario, spec.domains, spec.dataset)
    again = collect_sample(task)
    assert again["mx"] == row["mx"] and again["x_mm"] == row["x_mm"]


def test_classifiers_beat_chance_by_far(tiny_models) -> None:
    _, _, models = tiny_models
    chance = 1 / len(classes())
    for method, model in models.items():
        card = json.loads(model.path.with_suffix(".json").read_text())
        assert model.test_accuracy > 10 * chance, method  # 40 % against 4 %, with only 9 samples per class
        assert 0 < card["hyperparameters"]["C"] <= 100 and 0 < card["hyperparameters"]["gamma"] <= 100
        assert card["test_accuracy"] == model.test_accuracy
        assert card["features"] == ["mx_tip", "my_tip"] and card["dataset"]["test_per_class"] == 3


def test_binary_decoding_covers_the_papers_range() -> None:
    assert decode_bits(np.zeros(20, bool)) == (100 / 1024, 100 / 1024)
    assert decode_bits(np.ones(20, bool)) == (100.0, 100.0)


def test_model_card_checks(tiny_models, tmp_path: Path) -> None:
    _, _, models = tiny_models
    model = tmp_path / "m.skops"
    shutil.copy(models["ga"].path, model)
    with pytest.raises(MissingModel, match="has no card"):
        read_card(model)
    shutil.copy(models["ga"].path.with_suffix(".json"), model.with_suffix(".json"))
    assert read_card(model)["method"] == "ga"
    model.write_bytes(model.read_bytes() + b"\0")
    with pytest.raises(ModelFileError, match=r"does not match its card") as altered:
        read_card(model)
    assert not isinstance(altered.value, MissingModel) and altered.value.path == model
    with pytest.raises(MissingModel, match=r"missing\.skops not found"):
        read_card(tmp_path / "missing.skops")


def test_searches_are_deterministic(tiny_models) -> None:
    from pih.learn.config import GASearch, PSOSearch
    from pih.learn.dataset import split
    from pih.learn.search import Fitness, ga_search, pso_search

    spec, dataset, _ = tiny_models
    train, _ = split(dataset, spec.dataset)
    X, y = train[spec.features].to_numpy(), train["label"].astype(str).to_numpy()
    runs = []
    for _ in range(2):
        fitness = Fitness(X, y, folds=3, seed=1, jobs=1)
        ga = ga_search(fitness, GASearch(population=6, generations=2, bits=6, patience=2), seed=4)
        pso = pso_search(fitness, PSOSearch(population=4, iterations=2, patience=2), seed=4)
        runs.append((ga.C, ga.gamma, ga.cv_accuracy, pso.C, pso.gamma, pso.cv_accuracy))
    assert runs[0] == runs[1]


def test_training_reports_its_progress(tiny_models) -> None:
    from tests.conftest import TRAINING_PROGRESS

    spec, dataset, _ = tiny_models
    samples = [(done, total) for stage, done, total in TRAINING_PROGRESS if stage == "samples"]
    assert samples[-1] == (len(dataset), len(dataset)) and len(samples) == len(dataset)
    assert {stage for stage, _, _ in TRAINING_PROGRESS} == {"samples", "ga", "pso", "grid"}
    ga = [done for stage, done, _ in TRAINING_PROGRESS if stage == "ga"]
    assert ga == sorted(ga) and 1 <= ga[-1] <= spec.searches.ga.generations


@pytest.mark.slow  # a whole (tiny) training through the CLI: ~3.5 s
def test_pih_train_through_the_cli(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The command end to end on a minute training set: models in the models folder, progress on stderr."""
    import yaml
    from typer.testing import CliRunner

    from pih.cli import app
    from tests.conftest import TINY_TRAINING

    config = {**TINY_TRAINING, "out": "minute", "dataset": {"samples_per_class": 4, "train_per_class": 3},
              "searches": {"ga": {"population": 4, "generations": 1, "bits": 4, "patience": 1},
                           "pso": {"population": 4, "iterations": 1, "patience": 1},
                           "grid": {"C": [10.0], "gamma": [10.0]}}}  # fmt: skip
    path = tmp_path / "minute.yaml"
    path.write_text(yaml.safe_dump(config))
    result = CliRunner().invoke(app, ["train", str(path), "--models", str(tmp_path / "models"), "--jobs", "2"])
    assert result.exit_code == 0, result.output
    assert result.stdout.strip().splitlines()[-1] == str(tmp_path / "models" / "minute")
    assert {p.name for p in (tmp_path / "models" / "minute").glob("*.skops")} == {
        "ga_svm.skops", "pso_svm.skops", "grid_svm.skops"
    }  # fmt: skip
    assert "F/T samples" in result.stderr and "100/100" in result.stderr and "GA generations" in result.stderr
