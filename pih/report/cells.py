"""Table cells shared by every report table: a rate as a percentage, a number of seconds or degrees."""

from __future__ import annotations

import math


def _missing(value: float | None) -> bool:
    return value is None or (isinstance(value, float) and math.isnan(value))


def pct(value: float | None) -> str:
    """0.805 → "80.5 %"; missing (None or NaN) → "–"."""
    return "–" if _missing(value) else f"{100 * value:.1f} %"


def rate_cell(rate: float | None, low: float | None, high: float | None) -> str:
    """A rate with its interval: "80.5 % [73.1 %, 86.3 %]"; a missing rate → "–"."""
    return "–" if _missing(rate) else f"{pct(rate)} [{pct(low)}, {pct(high)}]"


def num(value: float | None) -> str:
    """Two decimals; missing (None or NaN) → "–"."""
    return "–" if _missing(value) else f"{value:.2f}"
