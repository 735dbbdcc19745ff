"""Model cards: the JSON beside a trained model's file, naming what it is and the file's SHA-256.

One reader for every kind of model (the SVM classifiers, the segmentation net), so a missing, corrupt, swapped
or stale model is refused the same way: `MissingModel` for a missing file or card (train it), `ModelFileError`
for a card that is corrupt, of another kind, or describes another file.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from pih.errors import MissingModel, ModelFileError


def card_path(model_path: Path) -> Path:
    return model_path.with_suffix(".json")


def file_hash(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def read_checked_card(path: Path, *, kind: str, what: str) -> dict[str, Any]:
    """The card of the model file at `path` (`what` names it in messages), after checking both exist, the card
    is of `kind`, and it describes this very file."""
    if not path.is_file():
        raise MissingModel(path, f"{what} {path} not found")
    card_file = card_path(path)
    try:
        card = json.loads(card_file.read_text())
    except FileNotFoundError:
        raise MissingModel(path, f"{what} {path} has no card {card_file.name}") from None
    except json.JSONDecodeError as exc:
        raise ModelFileError(path, f"{card_file}: corrupt model card ({exc.msg})") from None
    if not isinstance(card, dict) or card.get("kind") != kind:
        found = card.get("kind") if isinstance(card, dict) else None
        raise ModelFileError(path, f"{card_file}: not a pih {what} card (kind {found!r})")
    if card.get("sha256") != file_hash(path):
        raise ModelFileError(path, f"{what} {path} does not match its card (file hash differs)")
    return card
