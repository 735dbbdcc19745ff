"""Row-frame helpers every paper table shares: a numeric column however sparse, the rows a rate counts, and
the mean time of the successful ones."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd


def column(group: pd.DataFrame, name: str) -> pd.Series:
    """A numeric column of the frame (NaN where a row lacks it or holds null); all NaN if no row has it."""
    if name not in group:
        return pd.Series(np.nan, index=group.index, dtype=float)
    return pd.to_numeric(group[name], errors="coerce").astype(float)


def ok_rows(group: pd.DataFrame) -> pd.DataFrame:
    """The status-ok rows: the trials a rate counts (invalid and error rows say nothing about the strategy)."""
    return group[group["status"] == "ok"] if "status" in group else group.iloc[0:0]


def success_times(group: pd.DataFrame) -> pd.Series:
    """Simulated times of the frame's successful rows (filter it with `ok_rows` first where that matters)."""
    return column(group, "time_s")[group["success"].astype(bool)].dropna() if len(group) else pd.Series(dtype=float)


def mean_success_time_s(group: pd.DataFrame) -> float:
    """Mean simulated time of the successful status-ok trials (NaN when none)."""
    times = success_times(ok_rows(group))
    return float(times.mean()) if len(times) else math.nan
