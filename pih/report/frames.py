"""Row-frame helpers every paper table shares: a numeric column however sparse, and the rows a rate counts."""

from __future__ import annotations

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
