"""The two segmentations the square stage compares (paper 000, III-B.1): a binary threshold (the morphology
method) and the learned net. Both answer the same question, which pixels belong to a target (the key's top
face in the end camera, the light through the keyway in the bottom camera), so corners come from the same
rectangle fit and the detectors differ only here.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal, Protocol

import numpy as np

from pih.vision.morphology import brightest_class_mask, threshold_mask

Target = Literal["key", "aperture"]
CLASSES: dict[str, int] = {"background": 0, "key": 1, "aperture": 2}  # the learned net's output classes


class Segmenter(Protocol):
    def mask(self, image: np.ndarray, target: Target) -> np.ndarray:
        """Boolean mask of the target's pixels in an RGB frame."""
        ...


class ThresholdSegmenter:
    """Binary threshold segmentation: bright pixels are the target, above a given threshold, or else Otsu's: one
    Otsu threshold for the light through the keyway (bright on the dark underside), the brightest of three
    classes for the key's face (bright on the lit gear face, beside the shaft's shaded side)."""

    def __init__(self, threshold: int | None = None) -> None:
        self.threshold = threshold

    def mask(self, image: np.ndarray, target: Target) -> np.ndarray:
        if self.threshold is None and target == "key":
            return brightest_class_mask(image)
        return threshold_mask(image, threshold=self.threshold)


class LearnedSegmenter:
    """The trained encoder-decoder: the target's pixels are those it labels with the target's class."""

    def __init__(self, path: Path) -> None:
        from pih.vision import segnet  # jax: the vision extra, only when a learned detector is used

        self._segnet = segnet
        self.model, self.card = segnet.load(path)

    def mask(self, image: np.ndarray, target: Target) -> np.ndarray:
        return self._segnet.predict(self.model, image) == CLASSES[target]
