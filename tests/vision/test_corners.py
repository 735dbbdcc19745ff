"""The shared rectangle fit on masks drawn exactly: true outline corners for axis-aligned and tilted rectangles, the
shape filter's choice among regions, and none when nothing passes."""

from __future__ import annotations

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")

from pih.vision.corners import Region, ShapeFilter, best_region, regions  # noqa: E402

H, W = 150, 200


def rectangle(centre: tuple[float, float], length: float, width: float, angle_deg: float) -> np.ndarray:
    """The (4, 2) corners (u, v) of a rectangle, clockwise on screen."""
    a = np.radians(angle_deg)
    along, across = np.array([np.cos(a), np.sin(a)]), np.array([-np.sin(a), np.cos(a)])
    c = np.asarray(centre, dtype=float)
    half_l, half_w = along * length / 2, across * width / 2
    return np.array([c - half_l - half_w, c + half_l - half_w, c + half_l + half_w, c - half_l + half_w])


def polygon_mask(corners: np.ndarray) -> np.ndarray:
    """Pixels whose centre lies inside the convex polygon: the ideal mask of an ideally lit, ideally segmented key."""
    v, u = np.mgrid[0:H, 0:W] + 0.5
    inside = np.ones((H, W), dtype=bool)
    for a, b in zip(corners, np.roll(corners, -1, axis=0), strict=True):
        inside &= (b[0] - a[0]) * (v - a[1]) - (b[1] - a[1]) * (u - a[0]) >= 0
    return inside


def nearest_errors(found: np.ndarray, true: np.ndarray) -> np.ndarray:
    """Distance from each true corner to the nearest found one."""
    return np.linalg.norm(true[:, None, :] - found[None, :, :], axis=2).min(axis=1)


def test_axis_aligned_rectangle_gets_its_outline_corners_exactly() -> None:
    mask = np.zeros((H, W), dtype=bool)
    mask[40:71, 30:111] = True  # rows i0..i1 = 40..70, columns j0..j1 = 30..110
    (region,) = regions(mask)
    np.testing.assert_allclose(region.corners_px, [[30, 40], [111, 40], [111, 71], [30, 71]], atol=1e-4)
    np.testing.assert_allclose(region.centre_px, [70.5, 55.5], atol=1e-4)
    assert region.area_px == 81 * 31
    assert region.rectangularity == pytest.approx(1.0)
    assert region.aspect == pytest.approx(81 / 31)


def test_single_pixel_is_its_own_square() -> None:
    mask = np.zeros((H, W), dtype=np.uint8)
    mask[10, 20] = 255
    (region,) = regions(mask)
    np.testing.assert_allclose(region.corners_px, [[20, 10], [21, 10], [21, 11], [20, 11]], atol=1e-5)


@pytest.mark.parametrize("angle_deg", [5.0, 17.0, 30.0, 45.0, 62.0])
def test_tilted_rectangle_corners_within_a_fraction_of_a_pixel(angle_deg: float) -> None:
    true = rectangle((101.3, 74.6), 63.7, 24.2, angle_deg)
    (region,) = regions(polygon_mask(true))
    # At 45 degrees the edge meets centres only every 1/sqrt(2) px, so the grid limits how close the fit can come.
    tolerance = 0.5 if angle_deg == 45.0 else 0.2
    assert nearest_errors(region.corners_px, true).max() < tolerance
    assert region.aspect == pytest.approx(63.7 / 24.2, rel=0.03)
    np.testing.assert_allclose(region.centre_px, [101.3, 74.6], atol=tolerance)


def test_corners_run_clockwise_from_the_top() -> None:
    true = rectangle((100.0, 75.0), 60.0, 20.0, 17.0)
    corners = regions(polygon_mask(true))[0].corners_px
    assert np.argmin(corners[:, 1]) == 0
    edges = np.roll(corners, -1, axis=0) - corners
    turns = edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1] - edges[:, 1] * np.roll(edges, -1, axis=0)[:, 0]
    assert np.all(turns > 0)  # with v pointing down, a positive cross product turns clockwise on screen


def test_regions_are_sorted_largest_first_and_8_connected() -> None:
    mask = np.zeros((H, W), dtype=bool)
    mask[10:20, 10:20] = True
    mask[50:90, 100:180] = True
    mask[5, 150], mask[6, 151] = True, True  # diagonal neighbours: one region under 8-connectivity
    assert [r.area_px for r in regions(mask)] == [3200, 100, 2]


def test_empty_mask_has_no_region() -> None:
    mask = np.zeros((H, W), dtype=bool)
    assert regions(mask) == []
    assert best_region(mask, ShapeFilter()) is None


def test_shape_filter_picks_the_key_over_a_larger_round_blob() -> None:
    v, u = np.mgrid[0:H, 0:W] + 0.5
    disc = (u - 150) ** 2 + (v - 75) ** 2 <= 35**2
    key = polygon_mask(rectangle((50.0, 75.0), 60.0, 18.0, 17.0))
    mask = disc | key
    assert regions(mask)[0].area_px == disc.sum()
    shape = ShapeFilter(min_area_px=200, min_rectangularity=0.9, min_aspect=2.0, max_aspect=5.0)
    region = best_region(mask, shape)
    assert isinstance(region, Region)
    assert region.area_px == key.sum()
    assert best_region(disc, shape) is None


def test_shape_filter_bounds() -> None:
    mask = np.zeros((H, W), dtype=bool)
    mask[40:60, 40:100] = True
    (region,) = regions(mask)
    assert ShapeFilter(min_area_px=1200, max_area_px=1200, min_aspect=3.0, max_aspect=3.0).accepts(region)
    assert not ShapeFilter(min_area_px=1201).accepts(region)
    assert not ShapeFilter(max_area_px=1199).accepts(region)
    assert not ShapeFilter(max_aspect=2.9).accepts(region)
    assert not ShapeFilter(min_aspect=3.1).accepts(region)
    with pytest.raises(ValueError):
        ShapeFilter(min_aspect=0.5)
    with pytest.raises(ValueError):
        ShapeFilter(min_area_px=10, max_area_px=5)


def test_mask_must_be_two_dimensional() -> None:
    with pytest.raises(ValueError):
        regions(np.zeros((H, W, 3), dtype=bool))


def test_a_region_on_the_image_border_is_marked_and_a_whole_filter_passes_it_over() -> None:
    mask = np.zeros((H, W), dtype=bool)
    mask[0:20, 60:140] = True  # cut by the top edge: a band of the shaft's top face, say
    mask[80:95, 40:100] = True  # clear of every edge
    cut, clear = regions(mask)
    assert cut.at_edge and not clear.at_edge
    assert best_region(mask, ShapeFilter(min_aspect=2.0)).area_px == cut.area_px  # the larger
    assert best_region(mask, ShapeFilter(min_aspect=2.0, whole=True)).area_px == clear.area_px
    sides = ((slice(130, 150), slice(10, 50)), (slice(10, 30), slice(0, 5)), (slice(10, 30), slice(195, 200)))
    for rows, columns in sides:
        edge = np.zeros((H, W), dtype=bool)
        edge[rows, columns] = True
        assert regions(edge)[0].at_edge  # bottom, left and right edges too
