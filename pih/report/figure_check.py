"""What a reader would notice on a figure, found by laying it out: two texts overlapping, text off the canvas, an
axis without a label and unit, a legend over data, data cut off by the axis limits, and a tick label that is not a
plain number (`5×10⁰`, `1e-05`). The figure test runs it on every figure of the shipped campaigns
(tests/test_shipped_campaigns.py, inside `checking_figures(strict=True)`); tests/report/test_figure_check.py shows
each problem found on a figure built to have it.

Pixel geometry comes from laying the figure out (no pixels drawn) at the style's dpi; a pixel or two of slack
keeps antialiasing and font metrics from counting.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterator

import numpy as np
from matplotlib.axes import Axes
from matplotlib.axis import Axis
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PathCollection
from matplotlib.figure import Figure
from matplotlib.legend import Legend
from matplotlib.patches import Rectangle
from matplotlib.text import Text
from matplotlib.ticker import FixedFormatter
from matplotlib.transforms import Bbox

PLAIN_NUMBER = re.compile(r"^[−-]?\d+(\.\d+)?\s?%?$")
UNIT = re.compile(r"\(.+\)")  # "force (N)", "share of trials (%)", "x (mm)"
COUNTS = {"trial", "trials", "attempt", "attempts", "joint"}  # an axis of indices or counts needs no unit
PIXELS = 1.0  # slack for antialiasing and font metrics
MAX_PROBLEMS = 12  # a figure with more is shown as the first ones and a count


def figure_problems(fig: Figure) -> list[str]:
    """Every problem a reader would notice on `fig`, one short sentence each (empty when none)."""
    canvas = FigureCanvasAgg(fig)
    fig.draw_without_rendering()  # the layout, with no pixels drawn
    fig.draw_without_rendering()  # constrained layout settles on the second (an equal-aspect axes moves its labels)
    renderer = canvas.get_renderer()
    texts = list(_visible_texts(fig, renderer))
    problems = [*_off_canvas(fig, texts), *_overlaps(texts)]
    for ax in _data_axes(fig):
        problems += _axis_labels(ax)
        problems += _tick_labels(ax)
        problems += _clipped_data(ax)
    problems += _legends_over_data(fig, renderer)
    problems = list(dict.fromkeys(problems))
    if len(problems) > MAX_PROBLEMS:
        problems = [*problems[:MAX_PROBLEMS], f"and {len(problems) - MAX_PROBLEMS} more"]
    return problems


def _data_axes(fig: Figure) -> list[Axes]:
    """The axes that show data (a colorbar's axes are checked for text only)."""
    return [ax for ax in fig.axes if ax.get_visible() and not hasattr(ax, "_colorbar")]


def _visible_texts(fig: Figure, renderer: object) -> Iterator[tuple[str, Bbox]]:
    """(text, pixel box) of every drawn, non-empty text of the figure."""
    candidates: list[Text] = [*fig.texts]
    if fig._suptitle is not None:
        candidates.append(fig._suptitle)
    for legend in _legends(fig):
        candidates += [*legend.get_texts(), legend.get_title()]
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        candidates += [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label]
        candidates += [t for t in ax.texts if t.get_visible()]
        for axis in (ax.xaxis, ax.yaxis):
            candidates += [label for label, _ in _drawn_tick_labels(axis)]
    for text in candidates:
        if text is None or not text.get_visible() or not text.get_text().strip():
            continue
        box = text.get_window_extent(renderer)
        if box.width > 0 and box.height > 0:
            yield text.get_text(), box


def _drawn_tick_labels(axis: Axis) -> list[tuple[Text, float]]:
    """The tick labels drawn on `axis` (major and minor, inside the view), each with its location."""
    low, high = sorted(axis.get_view_interval())
    span = (high - low) or 1.0
    drawn = []
    for ticks in (axis.get_major_ticks(), axis.get_minor_ticks()):
        for tick in ticks:
            location = tick.get_loc()
            if location is None or not (low - 1e-9 * span <= location <= high + 1e-9 * span):
                continue
            for label in (tick.label1, tick.label2):
                if label.get_visible() and label.get_text().strip():
                    drawn.append((label, location))
    return drawn


def _off_canvas(fig: Figure, texts: list[tuple[str, Bbox]]) -> list[str]:
    width, height = fig.bbox.width, fig.bbox.height
    return [
        f"text {_quote(text)} leaves the canvas"
        for text, box in texts
        if box.x0 < -PIXELS or box.y0 < -PIXELS or box.x1 > width + PIXELS or box.y1 > height + PIXELS
    ]


def _overlaps(texts: list[tuple[str, Bbox]]) -> list[str]:
    """Texts closer than two pixels (1.4 pt at the style's 100 dpi) read as one: '0.220.24'."""
    problems = []
    for (a, box_a), (b, box_b) in itertools.combinations(texts, 2):
        if _shrunk(box_a, -PIXELS).overlaps(_shrunk(box_b, -PIXELS)):
            problems.append(f"texts {_quote(a)} and {_quote(b)} overlap")
    return problems


def tick_labels_touch(axis: Axis, renderer: object) -> bool:
    """Whether two of the axis's drawn tick labels overlap or come closer than the check allows."""
    boxes = [_shrunk(label.get_window_extent(renderer), -PIXELS) for label, _ in _drawn_tick_labels(axis)]
    return any(a.overlaps(b) for a, b in itertools.combinations(boxes, 2))


def _axis_labels(ax: Axes) -> list[str]:
    """An axis that shows tick labels needs a label, and the label a unit in parentheses unless it counts."""
    problems = []
    for axis, name in ((ax.xaxis, "x"), (ax.yaxis, "y")):
        if not _drawn_tick_labels(axis) or _categorical(axis):
            continue
        label = axis.label.get_text().strip()
        if not label:
            problems.append(f"{name} axis without a label")
        elif not UNIT.search(label) and label.lower() not in COUNTS:
            problems.append(f"{name} axis label {_quote(label)} has no unit in parentheses")
    return problems


def _tick_labels(ax: Axes) -> list[str]:
    problems = []
    for axis in (ax.xaxis, ax.yaxis):
        if _categorical(axis):
            continue
        for label, _ in _drawn_tick_labels(axis):
            text = label.get_text().strip()
            if not PLAIN_NUMBER.match(text):
                problems.append(f"tick label {_quote(text)} is not a plain number")
    return problems


def _categorical(axis: Axis) -> bool:
    """Ticks that name things (arms, categories) rather than numbers."""
    formatter = axis.get_major_formatter()
    return isinstance(formatter, FixedFormatter) or type(formatter).__name__ == "StrCategoryFormatter"


def _clipped_data(ax: Axes) -> list[str]:
    """Data points (markers, error-bar ends, bar tops) outside the axis limits: a reader cannot see them."""
    x0, x1 = sorted(ax.get_xlim())
    y0, y1 = sorted(ax.get_ylim())
    points = _data_points(ax, pixels=False)
    if not len(points):
        return []
    slack_x, slack_y = 1e-3 * (x1 - x0), 1e-3 * (y1 - y0)
    outside = (
        (points[:, 0] < x0 - slack_x)
        | (points[:, 0] > x1 + slack_x)
        | (points[:, 1] < y0 - slack_y)
        | (points[:, 1] > y1 + slack_y)
    )
    if outside.any():
        return [f"{int(outside.sum())} data points outside the axis limits of {_axes_name(ax)}"]
    return []


def _legends_over_data(fig: Figure, renderer: object) -> list[str]:
    problems = []
    for legend in _legends(fig):
        box = _shrunk(legend.get_window_extent(renderer), 2 * PIXELS)
        for ax in _data_axes(fig):
            points = _data_points(ax, pixels=True)
            inside = (
                (points[:, 0] > box.x0) & (points[:, 0] < box.x1) & (points[:, 1] > box.y0) & (points[:, 1] < box.y1)
                if len(points)
                else np.zeros(0, dtype=bool)
            )
            if inside.any():
                problems.append(f"the legend covers {int(inside.sum())} data points of {_axes_name(ax)}")
    return problems


def _data_points(ax: Axes, *, pixels: bool) -> np.ndarray:
    """The axes' data as (n, 2) points, in data or pixel coordinates: line vertices (densified, so a line that
    crosses a legend counts), marker and scatter positions, error-bar ends and bar corners. Reference lines
    (axhline/axvline, drawn in axes coordinates on one side) are not data."""
    chunks = []
    for line in ax.get_lines():
        if not line.get_visible() or line.get_transform() != ax.transData:
            continue
        xy = np.column_stack([np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)])
        xy = xy[np.isfinite(xy).all(axis=1)]
        if line.get_linestyle() not in ("None", "none", "", " ") and len(xy) > 1:
            xy = _densified(xy, ax)
        chunks.append(xy)
    for collection in ax.collections:
        if not collection.get_visible():
            continue
        if isinstance(collection, PathCollection):
            chunks.append(np.asarray(collection.get_offsets(), float).reshape(-1, 2))
        elif isinstance(collection, LineCollection) and collection.get_transform() == ax.transData:
            segments = [np.asarray(s, float) for s in collection.get_segments() if len(s)]
            if segments:
                chunks.append(np.vstack(segments))
    for patch in ax.patches:
        if isinstance(patch, Rectangle) and patch.get_visible() and patch.get_transform() == ax.transData:
            x, y, w, h = patch.get_x(), patch.get_y(), patch.get_width(), patch.get_height()
            chunks.append(np.array([[x, y], [x + w, y], [x, y + h], [x + w, y + h], [x + w / 2, y + h]]))
    if not chunks:
        return np.zeros((0, 2))
    points = np.vstack(chunks)
    points = points[np.isfinite(points).all(axis=1)]
    if not pixels:
        return points
    x0, x1 = sorted(ax.get_xlim())
    y0, y1 = sorted(ax.get_ylim())
    visible = (points[:, 0] >= x0) & (points[:, 0] <= x1) & (points[:, 1] >= y0) & (points[:, 1] <= y1)
    return ax.transData.transform(points[visible]) if visible.any() else np.zeros((0, 2))


def _densified(xy: np.ndarray, ax: Axes, step_pixels: float = 3.0, limit: int = 4000) -> np.ndarray:
    """A polyline's vertices with points added every few pixels along each segment (a cap keeps dense traces cheap)."""
    if len(xy) >= limit:
        return xy
    pixels = ax.transData.transform(xy)
    lengths = np.hypot(*np.diff(pixels, axis=0).T)
    counts = np.clip(np.ceil(lengths / step_pixels).astype(int), 1, limit)
    if counts.sum() > limit:
        return xy
    pieces = [xy[i] + np.outer(np.arange(n) / n, xy[i + 1] - xy[i]) for i, n in enumerate(counts)]
    return np.vstack([*pieces, xy[-1:]])


def _legends(fig: Figure) -> list[Legend]:
    legends = [legend for legend in fig.legends if legend.get_visible()]
    legends += [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None and ax.get_legend().get_visible()]
    return legends


def _shrunk(box: Bbox, by: float = PIXELS) -> Bbox:
    return Bbox.from_extents(box.x0 + by, box.y0 + by, box.x1 - by, box.y1 - by)


def _axes_name(ax: Axes) -> str:
    title = ax.get_title() or ax.get_ylabel() or "an axes"
    return _quote(title)


def _quote(text: str, limit: int = 40) -> str:
    flat = " ".join(text.split())
    return f"'{flat[:limit]}…'" if len(flat) > limit else f"'{flat}'"
