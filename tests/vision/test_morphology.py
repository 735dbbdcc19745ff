"""The morphology detector on synthetic frames of an evenly lit key, drawn at 8x and area-averaged down so edges are
anti-aliased as a camera sees them: every true corner within one pixel, with and without seeded sensor noise."""

from __future__ import annotations

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")

from pih.vision.corners import ShapeFilter, best_region  # noqa: E402
from pih.vision.morphology import brightest_class_mask, detect, threshold_mask  # noqa: E402
from tests.vision.test_corners import nearest_errors, rectangle  # noqa: E402

H, W = 150, 200
SUPERSAMPLE = 8
SHIFT = 8  # fillPoly's fractional bits
KEY = ShapeFilter(min_area_px=300, max_area_px=6000, min_rectangularity=0.85, min_aspect=1.5, max_aspect=6.0)


def frame(corners: np.ndarray, *, key: float = 200.0, ground: float = 30.0) -> np.ndarray:
    """An RGB uint8 frame of a flat key with these (u, v) corners, each pixel the mean of its 8x8 subpixels."""
    fine = np.full((H * SUPERSAMPLE, W * SUPERSAMPLE), ground, dtype=np.float64)
    # fillPoly puts integer point (x, y) at the centre of fine pixel (x, y), i.e. at continuous (x + 0.5, y + 0.5).
    # It also fills the fine pixels its edges pass through, so the key comes out 1/16 px larger on each side.
    points = np.round((corners * SUPERSAMPLE - 0.5) * (1 << SHIFT)).astype(np.int32)
    cv2.fillPoly(fine, [points], key, lineType=cv2.LINE_8, shift=SHIFT)
    grey = fine.reshape(H, SUPERSAMPLE, W, SUPERSAMPLE).mean(axis=(1, 3))
    return to_rgb(grey)


def to_rgb(grey: np.ndarray) -> np.ndarray:
    return np.repeat(np.clip(np.round(grey), 0, 255).astype(np.uint8)[:, :, None], 3, axis=2)


KEY_17 = rectangle((98.4, 76.3), 62.5, 21.7, 17.0)


@pytest.mark.parametrize("threshold", [None, 115])
def test_tilted_key_corners_within_one_pixel(threshold: int | None) -> None:
    region = detect(frame(KEY_17), shape=KEY, threshold=threshold)
    assert region is not None
    assert nearest_errors(region.corners_px, KEY_17).max() < 1.0


def test_tilted_key_corners_within_one_pixel_under_sensor_noise() -> None:
    rng = np.random.default_rng(0)
    clean = frame(KEY_17)[:, :, 0].astype(float)
    noisy = to_rgb(clean + rng.normal(0.0, 8.0, clean.shape))
    region = detect(noisy, shape=KEY)
    assert region is not None
    assert nearest_errors(region.corners_px, KEY_17).max() < 1.0


def test_axis_aligned_key_on_the_pixel_grid_gets_its_corners_exactly() -> None:
    true = np.array([[40.0, 50.0], [120.0, 50.0], [120.0, 80.0], [40.0, 80.0]])
    region = detect(frame(true), shape=KEY)
    assert region is not None
    np.testing.assert_allclose(region.corners_px, true, atol=1e-4)


def test_dark_key_on_bright_ground_with_invert() -> None:
    image = frame(KEY_17, key=40.0, ground=220.0)
    assert detect(image, shape=KEY) is None  # the ground is one big region touching every border: not a key
    region = detect(image, shape=KEY, invert=True)
    assert region is not None
    assert nearest_errors(region.corners_px, KEY_17).max() < 1.0


def test_frame_with_nothing_bright_has_no_key() -> None:
    image = to_rgb(np.full((H, W), 30.0))
    assert not threshold_mask(image, threshold=115).any()
    assert detect(image, shape=KEY, threshold=115) is None
    # Otsu's threshold of a one-level frame is 0, so the whole frame is foreground: the shape filter rejects it.
    assert threshold_mask(image).all()
    assert detect(image, shape=KEY) is None


@pytest.mark.parametrize("threshold", [None, 115])
def test_noisy_dark_frame_has_no_key(threshold: int | None) -> None:
    rng = np.random.default_rng(0)
    image = to_rgb(30.0 + rng.normal(0.0, 8.0, (H, W)))
    assert detect(image, shape=KEY, threshold=threshold) is None


def test_opening_drops_salt_noise() -> None:
    grey = np.full((H, W), 30.0)
    grey[[10, 40, 90], [20, 150, 60]] = 255.0
    grey[60:64, 100:104] = 255.0  # 4x4: survives a 3x3 opening
    mask = threshold_mask(to_rgb(grey), threshold=115)
    assert mask.dtype == bool and mask.shape == (H, W)
    assert mask.sum() == 16 and mask[60:64, 100:104].all()


def test_image_must_be_uint8_rgb() -> None:
    with pytest.raises(ValueError):
        threshold_mask(np.zeros((H, W), dtype=np.uint8))
    with pytest.raises(ValueError):
        threshold_mask(np.zeros((H, W, 3), dtype=np.float32))


def test_the_brightest_of_three_classes_parts_a_key_from_its_lit_ground_beside_a_shadow() -> None:
    """A key at 150 on a gear face at 90 beside a shadow at 25 (the end camera's levels in normal light): one Otsu
    threshold falls between shadow and the rest, so it takes the gear face with the key; the second, among the
    pixels above the first, parts the key from the face."""
    corners = rectangle((120.0, 80.0), 60.0, 14.0, 17.0)
    image = frame(corners, key=150.0, ground=90.0).astype(float)
    image[:, :60] = 25.0  # the shaft's shaded side
    image = image.astype(np.uint8)
    one = threshold_mask(image)
    assert one[:, 60:].mean() > 0.95  # the whole lit face, key and gear alike
    key = brightest_class_mask(image)
    found = best_region(key, KEY)
    assert found is not None
    assert nearest_errors(found.corners_px, corners).max() < 1.0
    assert not key[:, :60].any()
    assert np.array_equal(brightest_class_mask(np.zeros((H, W, 3), np.uint8)), np.zeros((H, W), bool))
