"""One figure of a report, written the way a paper takes it: PDF and SVG (vector) beside a 300 dpi PNG, drawn in
pih's one style (pih.mplstyle), with the caption report.md and report.html print under it.

Every figure of pih goes through `new_figure` and `save_figure`: the style is applied while the figure is built
and drawn (matplotlib reads rcParams at both); inside `checking_figures`, `save_figure` also checks what a reader
would notice (pih.report.figure_check) and keeps the problems it finds, so the figure test can fail on them.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import matplotlib
from matplotlib.figure import Figure

from pih.errors import InputError
from pih.report.figure_check import figure_problems, tick_labels_touch

STYLE = Path(__file__).with_name("pih.mplstyle")
FORMATS = ("png", "pdf", "svg")
# Okabe & Ito's colour-blind-safe palette, by name, so a figure gives each colour one meaning
COLOURS = {"blue": "#0072B2", "orange": "#E69F00", "green": "#009E73", "purple": "#CC79A7", "sky": "#56B4E9",
           "vermillion": "#D55E00", "yellow": "#F0E442", "black": "#000000", "grey": "#7F7F7F"}  # fmt: skip
# one width per paper layout (inches): a single column and the full text width of a two-column paper
SINGLE_COLUMN, DOUBLE_COLUMN = 3.5, 7.16


@dataclass(frozen=True)
class FigureFile:
    """A written figure: its PNG (what Markdown shows), the PDF and SVG beside it, and its caption."""

    png: Path
    caption: str
    problems: tuple[str, ...] = field(default=(), compare=False)  # what figure_check found (empty when clean)

    @property
    def stem(self) -> str:
        return self.png.stem

    @property
    def name(self) -> str:
        return self.png.name

    @property
    def files(self) -> dict[str, Path]:
        """Every format written, by suffix."""
        return {s: path for s in FORMATS if (path := self.png.with_suffix(f".{s}")).is_file() or s == "png"}


@contextmanager
def pih_style() -> Iterator[None]:
    """pih's figure style for the figures built and saved inside."""
    with matplotlib.rc_context(fname=str(STYLE)):
        yield


def new_figure(width: float = DOUBLE_COLUMN, height: float = 3.0, **kwargs: Any) -> Figure:
    """A figure in pih's style, `width` × `height` inches (constrained layout). Build and save it inside
    `pih_style()` (save_figure does the saving inside it), or call this inside a function wrapped by `styled`."""
    with pih_style():
        return Figure(figsize=(width, height), layout="constrained", **kwargs)


_CHECKING: ContextVar[str] = ContextVar("pih_checking_figures", default="")


class FigureProblems(Exception):
    """A figure a reader would stumble on, inside `checking_figures(strict=True)`."""


@contextmanager
def checking_figures(*, strict: bool = False) -> Iterator[None]:
    """Inside, `save_figure` also runs figure_check on every figure (one more layout each: about a tenth of a
    second) and keeps what it finds in `FigureFile.problems`; with `strict`, a figure with a problem raises
    FigureProblems instead (the figure test runs every shipped campaign so)."""
    token = _CHECKING.set("strict" if strict else "keep")
    try:
        yield
    finally:
        _CHECKING.reset(token)


def figure_formats() -> tuple[str, ...]:
    """The formats written: PNG, PDF and SVG, or those `PIH_FIGURE_FORMATS` names (comma-separated, PNG always
    among them: report.md shows it). PDF and SVG take about twice the PNG's time, so a loop that only looks at
    the PNGs (a notebook, a test) may skip them."""
    asked = os.environ.get("PIH_FIGURE_FORMATS", "")
    if not asked.strip():
        return FORMATS
    chosen = {f.strip().lower().lstrip(".") for f in asked.split(",") if f.strip()}
    unknown = chosen - set(FORMATS)
    if unknown:
        raise InputError(f"PIH_FIGURE_FORMATS: unknown format {', '.join(sorted(unknown))} (known: png, pdf, svg)")
    return tuple(f for f in FORMATS if f in chosen | {"png"})


def save_figure(fig: Figure, target: Path, caption: str) -> FigureFile:
    """Write `fig` as target's PNG (300 dpi), PDF and SVG in pih's style and return it with its caption (and,
    inside `checking_figures`, the problems figure_check finds on it)."""
    png = target.with_suffix(".png")
    with pih_style():
        _thin_crowded_ticks(fig)
        problems = tuple(figure_problems(fig)) if _CHECKING.get() else ()
        if problems and _CHECKING.get() == "strict":
            raise FigureProblems(f"{png.name}: " + "; ".join(problems))
        for suffix in figure_formats():
            fig.savefig(png.with_suffix(f".{suffix}"), metadata=_metadata(suffix))
    return FigureFile(png=png, caption=" ".join(caption.split()), problems=problems)


def _thin_crowded_ticks(fig: Figure) -> None:
    """Fewer ticks on a linear x axis whose labels would run together (an equal-aspect panel made narrow by its
    data): matplotlib's automatic locator picks ticks for the axis's length, not for its labels' width. One layout
    per round; most figures need only the first."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.ticker import AutoLocator, MaxNLocator

    axes = [ax for ax in fig.axes if ax.xaxis.get_scale() == "linear"
            and type(ax.xaxis.get_major_locator()) in (AutoLocator, MaxNLocator)]  # fmt: skip
    if not axes:
        return
    renderer = FigureCanvasAgg(fig).get_renderer()
    for bins in (5, 4, 3, 2):
        fig.draw_without_rendering()
        crowded = [ax for ax in axes if tick_labels_touch(ax.xaxis, renderer)]
        if not crowded:
            return
        for ax in crowded:
            ax.xaxis.set_major_locator(MaxNLocator(nbins=bins, steps=[1, 2, 2.5, 5, 10]))


def _metadata(suffix: str) -> dict[str, Any] | None:
    """No creation date in the vector files, so the same rows give the same bytes."""
    if suffix == "pdf":
        return {"CreationDate": None}
    if suffix == "svg":
        return {"Date": None}
    return None


def plain_log_ticks(axis: Any) -> None:
    """Label a log axis with plain numbers (0.01, 0.1, 1, 10 and, inside one decade, 2 and 5 between) instead of
    matplotlib's `10⁻²` and `5×10⁰`; an axis spanning less than a decade gets a few evenly spaced ticks. Call it
    after the axis's limits are set."""
    from matplotlib.ticker import FuncFormatter, LogLocator, MaxNLocator, NullFormatter

    low, high = sorted(axis.get_view_interval())
    narrow = low > 0 and high / low < 10
    locator = MaxNLocator(nbins=4, steps=[1, 2, 2.5, 5, 10]) if narrow else LogLocator(base=10, subs=(1.0, 2.0, 5.0))
    axis.set_major_locator(locator)
    axis.set_major_formatter(FuncFormatter(lambda value, _: plain_number(value)))
    axis.set_minor_formatter(NullFormatter())


def plain_number(value: float) -> str:
    """`value` written without an exponent (0.0001, 250, 1.5), trimmed of trailing zeros."""
    import numpy as np

    return np.format_float_positional(float(value), precision=6, unique=True, trim="-").replace("-", "−")
