"""The CaR paper's tables rebuilt from trial rows (paper 001): Table II with its by-attempt figures, Table I.

Table II groups trials by the start position of the top of the peg (the robot side), as the paper does
(III-D: "the position error at the top of the peg"); the campaign's error is drawn at the tip and the tilt
is about the tip, so the top is the tip plus the peg length times the tilt.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from pih.report.cells import num, pct
from pih.report.stats import wilson_interval


def top_of_peg_xy_mm(frame: pd.DataFrame, peg_length_mm: float) -> tuple[pd.Series, pd.Series]:
    """Start position of the peg's top: the sampled tip offset plus the lean of the peg (tilt about the tip)."""
    tilt = np.radians(frame.get("initial_error.tilt_deg", pd.Series(0.0, index=frame.index)).fillna(0.0))
    azimuth = np.radians(frame.get("initial_error.tilt_azimuth_deg", pd.Series(0.0, index=frame.index)).fillna(0.0))
    lean = peg_length_mm * np.sin(tilt)
    return frame["initial_error.x_mm"] + lean * np.cos(azimuth), frame["initial_error.y_mm"] + lean * np.sin(azimuth)


def with_top_distance(frame: pd.DataFrame, peg_length_mm: float) -> pd.DataFrame:
    """The frame with `top_x_mm`, `top_y_mm` and `top_distance_mm` added."""
    x, y = top_of_peg_xy_mm(frame, peg_length_mm)
    return frame.assign(top_x_mm=x, top_y_mm=y, top_distance_mm=np.hypot(x, y))


def success_attempt(group: pd.DataFrame) -> pd.Series:
    """The CaR attempt that succeeded (1, 2, 3), NaN for failures."""
    attempts = group.get("success_attempt", pd.Series(np.nan, index=group.index)).astype(float)
    return attempts.where(group["success"].astype(bool))


def table_ii(group: pd.DataFrame) -> list[dict[str, Any]]:
    """Table II's rows and III-D's by-attempt figures for one CaR arm (`group` has top_distance_mm)."""
    attempt = success_attempt(group)
    success = group["success"].astype(bool)
    n = len(group)

    def rate(name: str, mask: pd.Series, ok: pd.Series) -> dict[str, Any]:
        count, hits = int(mask.sum()), int((ok & mask).sum())
        times = group.loc[ok & mask, "time_s"]
        low, high = wilson_interval(hits, count) if count else (math.nan, math.nan)
        return {
            "row": name, "trials": count, "successes": hits, "success_rate": hits / count if count else math.nan,
            "ci_low": low, "ci_high": high, "mean_time_s": float(times.mean()) if len(times) else math.nan,
        }  # fmt: skip

    everyone = pd.Series(True, index=group.index)
    rows = [
        rate("within 2 mm", group["top_distance_mm"] <= 2.0, success),
        rate("within 4 mm", group["top_distance_mm"] <= 4.0, success),
        rate("all", everyone, success),
        rate("without correction", everyone, attempt <= 1),
        rate("after first correction", everyone, attempt <= 2),
        rate("after second correction", everyone, attempt <= 3),
    ]
    for k, word in ((1, "first"), (2, "second"), (3, "third")):
        times = group.loc[attempt == k, "time_s"]
        rows.append({"row": f"{word} attempt successes", "trials": n, "successes": len(times),
                     "success_rate": math.nan, "ci_low": math.nan, "ci_high": math.nan,
                     "mean_time_s": float(times.mean()) if len(times) else math.nan})  # fmt: skip
    return rows


def table_ii_markdown(label: str, group: pd.DataFrame, reference: dict[str, Any]) -> list[str]:
    """Markdown of Table II for one arm, each row beside the paper's figure where the paper gives one."""
    lines = [
        f"### Table II: {label}",
        "",
        "Distances are of the top of the peg at the start (paper 001, III-D). Success rates of the correction rows",
        "are over all trials; times are simulated seconds of the successful trials.",
        "",
        "| row | trials | success (95 % CI) | paper success | mean time s | paper mean s |",
        "|---|---|---|---|---|---|",
    ]
    rows = table_ii(group)
    for row in rows:
        paper = reference.get(row["row"], {})
        rate = row["success_rate"]
        cell = "–" if math.isnan(rate) else f"{pct(rate)} [{pct(row['ci_low'])}, {pct(row['ci_high'])}]"
        trials = f"{row['successes']} of {row['trials']}" if math.isnan(rate) else str(row["trials"])
        lines.append(
            f"| {row['row']} | {trials} | {cell} | {pct(paper.get('success_rate'))} | "
            f"{num(row['mean_time_s'])} | {num(paper.get('mean_time_s'))} |"
        )
    unmatched = sorted(set(reference) - {r["row"] for r in rows})
    lines += [f"| {name} (paper only) | – | – | {pct(reference[name].get('success_rate'))} | – | "
              f"{num(reference[name].get('mean_time_s'))} |" for name in unmatched]  # fmt: skip
    return lines


def estimate_errors_deg(group: pd.DataFrame) -> np.ndarray:
    """Signed error (degrees, in [-180, 180)) of each row's first contact estimate against its tilt azimuth."""
    estimates = group["estimates_deg"].map(lambda v: v[0] if isinstance(v, list) and v else math.nan)
    error = (estimates.astype(float) - group["initial_error.tilt_azimuth_deg"].astype(float) + 180.0) % 360.0 - 180.0
    return error.dropna().to_numpy()


def table_i_markdown(groups: list[tuple[str, pd.DataFrame]], reference: dict[str, Any]) -> list[str]:
    """Table I: mean absolute error of the contact-direction estimate per arm, beside the paper's."""
    lines = [
        "### Table I: contact-direction estimate",
        "",
        "Error of the estimated contact direction against the true one (the azimuth the peg leans toward).",
        "",
        "| set-up | estimates | mean abs error ° | std ° | max ° | paper mean abs error ° | paper std ° |",
        "|---|---|---|---|---|---|---|",
    ]
    for label, group in groups:
        errors = np.abs(estimate_errors_deg(group))
        paper = reference.get(label, {})
        std = float(errors.std(ddof=1)) if len(errors) > 1 else math.nan
        lines.append(
            f"| {label} | {len(errors)} of {len(group)} | {num(float(errors.mean()) if len(errors) else math.nan)}"
            f" | {num(std)} | {num(float(errors.max()) if len(errors) else math.nan)} | "
            f"{num(paper.get('mean_abs_error_deg'))} | {num(paper.get('std_error_deg'))} |"
        )
    return lines
