"""The rectangle fit both detectors share: connected regions of a binary mask, each fitted with its minimum-area
rectangle, whose corners are the key's (or keyway's, or gap's) corners. Morphology and the learned net differ only in
how they make the mask.

Pixel coordinates follow pih.vision.camera_model: (u, v) = (column, row), pixel (i, j) centred at (j + 0.5, i + 0.5).

The minimum-area rectangle through the pixel centres lies inside the true outline: by exactly half a pixel on each
side for an outline on the pixel grid, by little for a tilted one (its edge crosses rows of centres at every offset,
so some centre sits almost on it). The fit therefore grows each side by the margin that makes the rectangle's area
equal the region's pixel count, kept within [0, 0.5] px. An axis-aligned rectangle spanning columns j0..j1 and rows
i0..i1 then gets its true corners (j0, i0) ... (j1 + 1, i1 + 1) exactly, and a tilted one is not pushed half a pixel
out; a fixed half pixel would put a key tilted by 17 degrees about 0.8 px outside its corners.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

_TOP_TIE_PX = 1e-6


@dataclass(frozen=True, eq=False)
class Region:
    """One connected region of a mask and its fitted rectangle.

    `corners_px` run clockwise as seen in the image, starting from the topmost corner (the leftmost of two tied).
    `rectangularity` is the region's pixel count over the area of the rectangle through its pixel centres grown by a
    fixed half pixel: 1 for an axis-aligned rectangle, a little less for a tilted one (about 0.94 for a 60 x 20 px key
    at 17 degrees), and it does not saturate for small ragged blobs as the area-matched corners would make it.
    """

    corners_px: np.ndarray
    area_px: int
    rectangularity: float
    aspect: float
    centre_px: np.ndarray
    at_edge: bool = False  # a pixel of it on the image's border: its outline may run on beyond the frame


@dataclass(frozen=True)
class ShapeFilter:
    """Which regions can be the object sought: size in pixels, how rectangular, and long side over short side."""

    min_area_px: int = 1
    max_area_px: int | None = None
    min_rectangularity: float = 0.0
    min_aspect: float = 1.0
    max_aspect: float = math.inf
    whole: bool = False  # only regions clear of the image's border: an object cut by the frame has no true corners

    def __post_init__(self) -> None:
        if self.min_area_px < 1 or (self.max_area_px is not None and self.max_area_px < self.min_area_px):
            raise ValueError(f"need 1 <= min_area_px <= max_area_px, got {self.min_area_px}, {self.max_area_px}")
        if not 0.0 <= self.min_rectangularity <= 1.0:
            raise ValueError(f"min_rectangularity must be in [0, 1], got {self.min_rectangularity}")
        if not 1.0 <= self.min_aspect <= self.max_aspect:
            raise ValueError(f"need 1 <= min_aspect <= max_aspect, got {self.min_aspect}, {self.max_aspect}")

    def accepts(self, region: Region) -> bool:
        return (
            self.min_area_px <= region.area_px
            and (self.max_area_px is None or region.area_px <= self.max_area_px)
            and region.rectangularity >= self.min_rectangularity
            and self.min_aspect <= region.aspect <= self.max_aspect
            and not (self.whole and region.at_edge)
        )


def regions(mask: np.ndarray) -> list[Region]:
    """The 8-connected regions of a (H, W) mask (nonzero is foreground), each fitted, largest first."""
    mask = np.asarray(mask)
    if mask.ndim != 2:
        raise ValueError(f"mask must be 2-D (H, W), got shape {mask.shape}")
    count, labels, stats, _ = cv2.connectedComponentsWithStats((mask != 0).astype(np.uint8), connectivity=8)
    flat = labels.ravel()
    pixels = np.flatnonzero(flat)
    pixels = pixels[np.argsort(flat[pixels], kind="stable")]
    sizes = stats[1:count, cv2.CC_STAT_AREA]
    rows, cols = np.divmod(pixels, mask.shape[1])
    centres = np.column_stack((cols + 0.5, rows + 0.5)).astype(np.float32)
    height, width = mask.shape
    left, top = stats[1:count, cv2.CC_STAT_LEFT], stats[1:count, cv2.CC_STAT_TOP]
    right, bottom = left + stats[1:count, cv2.CC_STAT_WIDTH], top + stats[1:count, cv2.CC_STAT_HEIGHT]
    at_edge = (left == 0) | (top == 0) | (right == width) | (bottom == height)
    groups = np.split(centres, np.cumsum(sizes)[:-1]) if count > 1 else []
    found = [_fit(points, at_edge=bool(edge)) for points, edge in zip(groups, at_edge, strict=True)]
    return sorted(found, key=lambda region: region.area_px, reverse=True)


def best_region(mask: np.ndarray, shape: ShapeFilter) -> Region | None:
    """The largest region that passes `shape`; None when none does (an identification failure for the caller)."""
    return next((region for region in regions(mask) if shape.accepts(region)), None)


def _fit(points: np.ndarray, *, at_edge: bool) -> Region:
    """The rectangle of one region's pixel centres, grown to the region's outline (see the module docstring)."""
    (cu, cv), (w, h), angle = cv2.minAreaRect(points)
    area = len(points)
    margin = (math.sqrt((w - h) ** 2 + 4.0 * area) - (w + h)) / 4.0  # root of (w + 2m)(h + 2m) = area
    margin = min(max(margin, 0.0), 0.5)
    long, short = max(w, h) + 2.0 * margin, min(w, h) + 2.0 * margin
    centre = np.array([cu, cv], dtype=float)
    corners = _clockwise_from_top(cv2.boxPoints(((cu, cv), (w + 2.0 * margin, h + 2.0 * margin), angle)), centre)
    corners.setflags(write=False)
    centre.setflags(write=False)
    return Region(
        corners_px=corners,
        area_px=area,
        rectangularity=min(area / ((w + 1.0) * (h + 1.0)), 1.0),
        aspect=long / short,
        centre_px=centre,
        at_edge=at_edge,
    )


def _clockwise_from_top(corners: np.ndarray, centre: np.ndarray) -> np.ndarray:
    # With v pointing down, increasing atan2(v, u) turns clockwise on screen.
    corners = np.asarray(corners, dtype=float)
    corners = corners[np.argsort(np.arctan2(corners[:, 1] - centre[1], corners[:, 0] - centre[0]))]
    top = np.flatnonzero(corners[:, 1] <= corners[:, 1].min() + _TOP_TIE_PX)
    first = top[np.argmin(corners[top, 0])]
    return np.roll(corners, -first, axis=0)
