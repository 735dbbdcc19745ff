"""The segmentation net's card, read without the vision extra (jax), so `pih validate` can check it anywhere."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pih.cards import card_path, file_hash, read_checked_card

CARD_KIND = "pih.segmentation_model"
__all__ = ["CARD_KIND", "card_path", "file_hash", "read_card"]


def read_card(path: Path) -> dict[str, Any]:
    """The card of the net's weights at `path`, after checking both exist and agree (`pih.cards`)."""
    return read_checked_card(path, kind=CARD_KIND, what="segmentation model")
