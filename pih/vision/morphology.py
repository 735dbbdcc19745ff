"""The keyed-peg paper's morphology detector (paper 000): binary threshold segmentation, a 3x3 opening against salt
noise, then the shared shape filter and minimum-area rectangle (pih.vision.corners)."""

from __future__ import annotations

import cv2
import numpy as np

from pih.vision.corners import Region, ShapeFilter, best_region

_OPENING = np.ones((3, 3), dtype=np.uint8)


def threshold_mask(image: np.ndarray, *, threshold: int | None = None, invert: bool = False) -> np.ndarray:
    """Foreground of an RGB uint8 (H, W, 3) frame as a bool (H, W) mask.

    Grey levels above `threshold` (0-255) are foreground, or above Otsu's threshold when it is None; `invert` selects
    the levels at or below it instead, for dark objects on a bright ground.
    """
    image = _rgb(image)
    if threshold is not None and not 0 <= threshold <= 255:
        raise ValueError(f"threshold must be in [0, 255], got {threshold}")
    grey = cv2.cvtColor(np.ascontiguousarray(image), cv2.COLOR_RGB2GRAY)
    kind = cv2.THRESH_BINARY_INV if invert else cv2.THRESH_BINARY
    if threshold is None:
        kind |= cv2.THRESH_OTSU
    _, binary = cv2.threshold(grey, 0 if threshold is None else threshold, 255, kind)
    return cv2.morphologyEx(binary, cv2.MORPH_OPEN, _OPENING) != 0


def brightest_class_mask(image: np.ndarray) -> np.ndarray:
    """The brightest of three grey classes as a bool (H, W) mask: Otsu's threshold, then Otsu's threshold again
    among the pixels above it, each with no level given. For a bright object on a lit ground beside dark
    shadow (the key's face on the gear face beside the shaft's shaded side), one threshold parts shadow from
    the rest; the second parts the object from its ground."""
    grey = cv2.cvtColor(np.ascontiguousarray(_rgb(image)), cv2.COLOR_RGB2GRAY)
    first, _ = cv2.threshold(grey, 0, 255, cv2.THRESH_BINARY | cv2.THRESH_OTSU)
    lit = grey[grey > first]
    if lit.size == 0:
        return np.zeros(grey.shape, dtype=bool)
    second, _ = cv2.threshold(lit.reshape(1, -1), 0, 255, cv2.THRESH_BINARY | cv2.THRESH_OTSU)
    return threshold_mask(image, threshold=int(second))


def _rgb(image: np.ndarray) -> np.ndarray:
    image = np.asarray(image)
    if image.dtype != np.uint8 or image.ndim != 3 or image.shape[2] != 3:
        raise ValueError(f"image must be uint8 RGB (H, W, 3), got {image.dtype} {image.shape}")
    return image


def detect(
    image: np.ndarray, *, shape: ShapeFilter, threshold: int | None = None, invert: bool = False
) -> Region | None:
    """The largest region of the thresholded frame that passes `shape`; None when there is none."""
    return best_region(threshold_mask(image, threshold=threshold, invert=invert), shape)
