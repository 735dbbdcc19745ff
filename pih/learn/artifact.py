"""Model artifacts: a joblib file and its JSON card (dataset, features, hyperparameters, accuracies, hash).

Campaigns name the joblib file relative to the models folder; loading checks the card is there and that the
file is the one the card describes (SHA-256), so a stale or swapped model is refused with a message that says
how to retrain.
"""

from __future__ import annotations

import functools
import json
import os
from pathlib import Path
from typing import Any

import joblib
from sklearn.pipeline import Pipeline

from pih.cards import card_path, file_hash, read_checked_card

CARD_KIND = "pih.domain_classifier"


def save_model(path: Path, model: Pipeline, card: dict[str, Any]) -> None:
    """Write model and card atomically (temporary files renamed), the card carrying the model's hash."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    joblib.dump(model, tmp)
    card = {"kind": CARD_KIND, **card, "sha256": file_hash(tmp)}
    tmp_card = card_path(path).with_name(card_path(path).name + ".tmp")
    tmp_card.write_text(json.dumps(card, indent=2, sort_keys=True) + "\n")
    os.replace(tmp, path)
    os.replace(tmp_card, card_path(path))


def read_card(path: Path) -> dict[str, Any]:
    """The card of the classifier at `path`, after checking both exist and agree (`pih.cards`); `pih.load` adds
    the `pih train` command that makes the file to either error's message."""
    return read_checked_card(path, kind=CARD_KIND, what="classifier")


@functools.lru_cache(maxsize=8)
def load_model(path: str, sha256: str) -> Pipeline:
    """The fitted pipeline, loaded once per process for a given file content."""
    return joblib.load(path)
