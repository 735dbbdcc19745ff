"""Model artifacts: a joblib file and its JSON card (dataset, features, hyperparameters, accuracies, hash).

Campaigns name the joblib file relative to the models folder; loading checks the card is there and that the
file is the one the card describes (SHA-256), so a stale or swapped model is refused with a message that says
how to retrain.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
from pathlib import Path
from typing import Any

import joblib
from sklearn.pipeline import Pipeline

from pih.errors import MissingModel, ModelFileError

CARD_KIND = "pih.domain_classifier"


def card_path(model_path: Path) -> Path:
    return model_path.with_suffix(".json")


def file_hash(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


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
    """The card of the model at `path`, after checking both exist and agree.

    A missing file or card is `MissingModel` (train it); a card that does not describe the file is
    `ModelFileError`. `pih.load` adds the `pih train` command that makes the file to either message.
    """
    if not path.is_file():
        raise MissingModel(path, f"classifier {path} not found")
    card_file = card_path(path)
    try:
        card = json.loads(card_file.read_text())
    except FileNotFoundError:
        raise MissingModel(path, f"classifier {path} has no card {card_file.name}") from None
    except json.JSONDecodeError as exc:
        raise ModelFileError(path, f"{card_file}: corrupt model card ({exc.msg})") from None
    if card.get("kind") != CARD_KIND:
        raise ModelFileError(path, f"{card_file}: not a pih classifier card (kind {card.get('kind')!r})")
    if card.get("sha256") != file_hash(path):
        raise ModelFileError(path, f"classifier {path} does not match its card (file hash differs)")
    return card


@functools.lru_cache(maxsize=8)
def load_model(path: str, sha256: str) -> Pipeline:
    """The fitted pipeline, loaded once per process for a given file content."""
    return joblib.load(path)
