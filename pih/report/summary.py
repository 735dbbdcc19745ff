"""summary.csv: one row per strategy, in the campaign's order, with the paper's figures beside."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from pih.errors import InputError
from pih.report.stats import wilson_interval

SUMMARY_COLUMNS = [
    "strategy", "trials", "successes", "success_rate", "ci_low", "ci_high",
    "mean_time_s", "median_time_s", "std_time_s", "invalid", "errors",
    "paper_success_rate", "paper_mean_time_s", "accuracy", "paper_accuracy",
]  # fmt: skip


def rows_frame(rows: list[dict[str, Any]]) -> pd.DataFrame:
    """Trial rows as a frame sorted by trial then strategy (nested fields flattened with '.')."""
    frame = pd.json_normalize(rows) if rows else pd.DataFrame(columns=["trial", "strategy", "status", "success"])
    return frame.sort_values(["trial", "strategy"], kind="stable").reset_index(drop=True)


def classification_accuracy(group: pd.DataFrame) -> float:
    """Correct / all classifications over every trial of a strategy (how paper 000 counts its accuracy)."""
    if "classifications" not in group:
        return np.nan
    total = group["classifications"].fillna(0).sum()
    return float(group["correct"].fillna(0).sum() / total) if total else np.nan


def summarise(rows: list[dict[str, Any]], campaign: dict[str, Any]) -> pd.DataFrame:
    """Per strategy: trials, successes, Wilson 95 % interval, time of successful trials, paper values."""
    frame = rows_frame(rows)
    reference = (campaign.get("reference") or {}).get("strategies", {})
    order = arm_labels(campaign)
    records = []
    for label in [*order, *sorted(set(frame["strategy"]) - set(order))]:
        group = frame[frame["strategy"] == label]
        if group.empty:
            continue
        n = len(group)
        successes = int(group["success"].sum())
        times = group.loc[group["success"].astype(bool), "time_s"].to_numpy(dtype=float)
        low, high = wilson_interval(successes, n)
        paper = reference.get(label, {})
        inserts = _inserts(str(group["strategy_name"].iloc[0])) if "strategy_name" in group else True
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


def arm_labels(campaign: dict[str, Any]) -> list[str]:
    """The labels a (resolved, dumped) campaign's rows carry, in its order: strategy, or "strategy [variant]"."""
    labels = [s["label"] for s in campaign["strategies"]]
    variants = campaign.get("variants") or []
    return [f"{label} [{v['name']}]" for v in variants for label in labels] if variants else labels


def _inserts(strategy_name: str) -> bool:
    """False for a measurement strategy (no insertion attempted): its success rate means nothing."""
    from pih.strategies import STRATEGIES

    try:
        return bool(STRATEGIES.get(strategy_name).inserts)
    except InputError:
        return True
