"""Model files cannot run code: skops with pih's trusted types, pickles only under --trust-pickles."""

from __future__ import annotations

import json
from pathlib import Path

import joblib
import numpy as np
import pytest
import skops.io
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.linear_model import LogisticRegression
from sklearn.pipeline import make_pipeline
from typer.testing import CliRunner

from pih.cards import file_hash
from pih.cli import app
from pih.errors import ModelFileError
from pih.learn.artifact import TRUST_PICKLES_ENV, TRUSTED_TYPES, load_model, read_card
from tests.conftest import small_campaign


def _loaded_with_marker(marker: str, model):
    """What the booby-trapped pickle calls when loaded: code of the file's choosing (here, a marker)."""
    Path(marker).write_text("the model file ran code")
    return model


class BoobyTrap:
    """Pickles as a call of `_loaded_with_marker`: loading the pickle writes the marker, then yields the model."""

    def __init__(self, marker: Path, model) -> None:
        self.marker, self.model = marker, model

    def __reduce__(self):
        return _loaded_with_marker, (str(self.marker), self.model)


class Marker(TransformerMixin, BaseEstimator):
    """A pipeline step whose restoring writes a marker: what skops must refuse to build."""

    def __init__(self, marker: str = "") -> None:
        self.marker = marker

    def fit(self, X, y=None):
        return self

    def transform(self, X):
        return X

    def __setstate__(self, state) -> None:
        Path(state["marker"]).write_text("the model file ran code")
        self.__dict__.update(state)


def _with_card(path: Path, tiny_card: Path) -> Path:
    """`path` given the tiny model's card, its SHA-256 recomputed: file and card agree, as an attacker can make."""
    card = json.loads(tiny_card.read_text())
    path.with_suffix(".json").write_text(json.dumps({**card, "sha256": file_hash(path)}))
    return path


def _campaign(classifier: str) -> dict:
    strategy = {"from": "pv_ga_svm", "params": {"classifier": classifier}}
    return small_campaign(trials=1, reference=None, scenario="keyed_60mm", strategies=[strategy],
                          limits={"time_budget_s": 2.0})  # fmt: skip


@pytest.fixture
def untrusting(monkeypatch: pytest.MonkeyPatch) -> None:
    """No trust in pickles from the environment; whatever --trust-pickles sets is undone after the test."""
    monkeypatch.setenv(TRUST_PICKLES_ENV, "0")


def test_a_pickle_a_campaign_names_runs_no_code_unless_trusted(tiny_models, write_campaign, tmp_path, untrusting):
    _, _, models = tiny_models
    folder, marker = tmp_path / "models", tmp_path / "marker"
    (folder / "old").mkdir(parents=True)
    pickle = folder / "old" / "ga_svm.joblib"
    joblib.dump(BoobyTrap(marker, load_model(str(models["ga"].path), file_hash(models["ga"].path))), pickle)
    _with_card(pickle, models["ga"].path.with_suffix(".json"))
    campaign = write_campaign(_campaign("old/ga_svm.joblib"))
    args = ["run", "campaign", str(campaign), "--models", str(folder), "--jobs", "1"]

    refused = CliRunner().invoke(app, [*args, "--out", str(tmp_path / "refused")])
    assert refused.exit_code == 2, refused.output
    assert "is a joblib pickle, which runs whatever code it holds" in refused.stderr
    assert "--trust-pickles" in refused.stderr and "pih train" in refused.stderr
    assert not marker.exists() and not (tmp_path / "refused").exists()

    trusted = CliRunner().invoke(app, [*args, "--out", str(tmp_path / "trusted"), "--trust-pickles"])
    assert trusted.exit_code == 0, trusted.output
    assert "warning: --trust-pickles" in trusted.stderr and marker.exists()  # the user's choice, warned about
    rows = [json.loads(line) for line in (tmp_path / "trusted" / "trials.jsonl").read_text().splitlines()]
    assert [r["status"] for r in rows] == ["ok"]


def test_a_skops_file_holding_an_untrusted_type_is_refused_by_name(tiny_models, write_campaign, tmp_path) -> None:
    _, _, models = tiny_models
    folder, marker = tmp_path / "models", tmp_path / "marker"
    (folder / "evil").mkdir(parents=True)
    X, y = np.random.default_rng(0).normal(size=(30, 2)), np.array(["a", "b", "c"] * 10)
    evil = folder / "evil" / "ga_svm.skops"
    skops.io.dump(make_pipeline(Marker(str(marker)), LogisticRegression()).fit(X, y), evil)
    _with_card(evil, models["ga"].path.with_suffix(".json"))
    campaign = write_campaign(_campaign("evil/ga_svm.skops"))

    result = CliRunner().invoke(app, ["run", "campaign", str(campaign), "--models", str(folder), "--jobs", "1",
                                      "--out", str(tmp_path / "r")])  # fmt: skip
    assert result.exit_code == 2, result.output
    assert f"holds types pih does not trust: {Marker.__module__}.Marker" in result.stderr
    assert not marker.exists() and not (tmp_path / "r").exists()


def test_a_skops_file_of_another_estimator_is_refused_by_name(tiny_models, tmp_path: Path) -> None:
    """skops trusts every scikit-learn estimator; pih accepts only the pipeline it trains."""
    _, _, models = tiny_models
    X, y = np.random.default_rng(0).normal(size=(30, 2)), np.array(["a", "b", "c"] * 10)
    other = tmp_path / "other.skops"
    skops.io.dump(LogisticRegression().fit(X, y), other)
    with pytest.raises(ModelFileError, match=r"holds sklearn\.linear_model\._logistic\.LogisticRegression, not a pih"):
        load_model(str(other), file_hash(other))
    corrupt = tmp_path / "corrupt.skops"
    corrupt.write_bytes(b"not a zip")
    _with_card(corrupt, models["ga"].path.with_suffix(".json"))
    with pytest.raises(ModelFileError, match="not a readable skops file"):
        read_card(corrupt)


def test_trained_models_are_skops_files_of_exactly_the_trusted_types(tiny_models) -> None:
    _, _, models = tiny_models
    for model in models.values():
        assert model.path.suffix == ".skops"
        assert skops.io.get_untrusted_types(file=model.path) == []  # nothing beyond skops's own safe defaults
        pipeline = load_model(str(model.path), file_hash(model.path))
        found = [type(pipeline), *(type(step) for _, step in pipeline.steps)]
        assert [f"{t.__module__}.{t.__qualname__}" for t in found] == TRUSTED_TYPES


def test_the_same_model_is_written_as_the_same_bytes_and_loads_to_the_same_predictions(tiny_models, tmp_path) -> None:
    """skops names arrays and objects by their memory addresses and stamps the time: pih's file does neither, so a
    retrained model keeps its SHA-256 (and a blessed regression campaign its exact mode)."""
    from pih.learn.artifact import save_model

    _, _, models = tiny_models
    model = load_model(str(models["ga"].path), file_hash(models["ga"].path))
    first, second = tmp_path / "a" / "m.skops", tmp_path / "b" / "m.skops"
    save_model(first, model, {})
    save_model(second, skops.io.loads(skops.io.dumps(model), trusted=TRUSTED_TYPES), {})  # other objects, same model
    assert first.read_bytes() == second.read_bytes()
    again = skops.io.load(first, trusted=TRUSTED_TYPES)
    points = np.random.default_rng(0).uniform(-1, 1, (50, model.n_features_in_))
    assert (again.predict(points) == model.predict(points)).all()
