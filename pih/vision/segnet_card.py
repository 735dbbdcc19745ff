"""The segmentation net's card, read without the vision extra (jax), so `pih validate` can check it anywhere."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from pih.errors import MissingModel, ModelFileError

CARD_KIND = "pih.segmentation_model"


def card_path(model_path: Path) -> Path:
    return model_path.with_suffix(".json")


def file_hash(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def read_card(path: Path) -> dict[str, Any]:
    """The card of the weights at `path`, after checking both exist and agree.

    A missing file or card is `MissingModel`; a card that is corrupt, of another kind, or does not describe the
    file (SHA-256) is `ModelFileError`.
    """
    if not path.is_file():
        raise MissingModel(path, f"segmentation model {path} not found")
    card_file = card_path(path)
    try:
        card = json.loads(card_file.read_text())
    except FileNotFoundError:
        raise MissingModel(path, f"segmentation model {path} has no card {card_file.name}") from None
    except json.JSONDecodeError as exc:
        raise ModelFileError(path, f"{card_file}: corrupt model card ({exc.msg})") from None
    if not isinstance(card, dict) or card.get("kind") != CARD_KIND:
        kind = card.get("kind") if isinstance(card, dict) else None
        raise ModelFileError(path, f"{card_file}: not a pih segmentation model card (kind {kind!r})")
    if card.get("sha256") != file_hash(path):
        raise ModelFileError(path, f"segmentation model {path} does not match its card (file hash differs)")
    return card
