"""summary.csv: one row per arm, in the campaign's order, with the paper's figures beside."""

from __future__ import annotations

import numpy as np
import pandas as pd

from pih.report.stats import wilson_interval
from pih.report.view import RunView

SUMMARY_COLUMNS = [
    "strategy", "trials", "successes", "success_rate", "ci_low", "ci_high",
    "mean_time_s", "median_time_s", "std_time_s", "invalid", "errors",
    "paper_success_rate", "paper_mean_time_s", "accuracy", "paper_accuracy",
]  # fmt: skip


def classification_accuracy(group: pd.DataFrame) -> float:
    """Correct / all classifications over every trial of a strategy (how paper 000 counts its accuracy)."""
    if "classifications" not in group:
        return np.nan
    total = group["classifications"].fillna(0).sum()
    return float(group["correct"].fillna(0).sum() / total) if total else np.nan


def summarise(view: RunView) -> pd.DataFrame:
    """Per arm: trials, successes, Wilson 95 % interval, time of successful trials, paper values.

    A measurement (an arm whose strategy inserts nothing) has no success rate.
    """
    reference = view.reference.get("strategies", {})
    records = []
    for label in view.labels():
        group = view.group(label)
        n = len(group)
        successes = int(group["success"].sum())
        times = group.loc[group["success"].astype(bool), "time_s"].to_numpy(dtype=float)
        low, high = wilson_interval(successes, n)
        paper = reference.get(label, {})
        inserts = view.arm(label).inserts
        records.append(
            {
                "strategy": label,
                "trials": n,
                "successes": successes if inserts else np.nan,
                "success_rate": successes / n if inserts else np.nan,
                "ci_low": low if inserts else np.nan,
                "ci_high": high if inserts else np.nan,
                "mean_time_s": float(times.mean()) if len(times) else np.nan,
                "median_time_s": float(np.median(times)) if len(times) else np.nan,
                "std_time_s": float(times.std(ddof=1)) if len(times) > 1 else np.nan,
                "invalid": int((group["status"] == "invalid").sum()),
                "errors": int((group["status"] == "error").sum()),
                "paper_success_rate": paper.get("success_rate", np.nan),
                "paper_mean_time_s": paper.get("mean_time_s", np.nan),
                "accuracy": classification_accuracy(group),
                "paper_accuracy": paper.get("accuracy", np.nan),
            }
        )
    return pd.DataFrame.from_records(records, columns=SUMMARY_COLUMNS)
