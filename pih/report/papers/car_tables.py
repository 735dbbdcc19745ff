"""The CaR paper's tables rebuilt from trial rows (paper 001): Table II with its by-attempt figures, Table I.

Table II groups trials by the start position of the top of the peg (the robot side), as the paper does
(III-D: "the position error at the top of the peg"): the tip's offset plus the peg length times the tilt,
whether the campaign drew its error at the top (as the paper does) or at the tip.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from pih.report.cells import num, pct, rate_cell
from pih.report.frames import column, ok_rows
from pih.report.stats import mean_interval, wilson_interval
from pih.report.table import Block, Table, markdown_lines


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


def released_attempt(group: pd.DataFrame) -> pd.Series:
    """The CaR attempt (1, 2, 3) that met the paper's success criterion (001, III-C: the axial reading back within
    1 N of f_free while turning, the gripper's height confirming the drop), NaN where none did."""
    return column(group, "released_attempt")


def table_ii(group: pd.DataFrame) -> list[dict[str, Any]]:
    """Table II's rows and III-D's by-attempt figures for one CaR arm's status-ok rows (with top_distance_mm).

    `success_rate` is the paper's criterion; `inserted_rate` the ground truth (at depth within the clearance);
    `false_releases` the trials the paper's criterion counts whose peg was not inserted.
    """
    released = released_attempt(group)
    inserted = group["success"].astype(bool)
    n = len(group)

    def rate(name: str, mask: pd.Series, ok: pd.Series) -> dict[str, Any]:
        count, hits = int(mask.sum()), int((ok & mask).sum())
        truth = int((ok & mask & inserted).sum())
        times = group.loc[ok & mask, "time_s"]
        low, high = wilson_interval(hits, count)
        true_low, true_high = wilson_interval(truth, count)
        return {
            "row": name, "trials": count, "successes": hits, "success_rate": hits / count if count else math.nan,
            "ci_low": low, "ci_high": high, "inserted": truth, "inserted_rate": truth / count if count else math.nan,
            "inserted_ci_low": true_low, "inserted_ci_high": true_high, "false_releases": hits - truth,
            "mean_time_s": float(times.mean()) if len(times) else math.nan,
        }  # fmt: skip

    everyone = pd.Series(True, index=group.index)
    rows = [
        rate("within 2 mm", group["top_distance_mm"] <= 2.0, released.notna()),
        rate("within 4 mm", group["top_distance_mm"] <= 4.0, released.notna()),
        rate("all", everyone, released.notna()),
        rate("without correction", everyone, released <= 1),
        rate("after first correction", everyone, released <= 2),
        rate("after second correction", everyone, released <= 3),
    ]
    for k, word in ((1, "first"), (2, "second"), (3, "third")):
        times = group.loc[released == k, "time_s"]
        rows.append({"row": f"{word} attempt successes", "trials": n, "successes": len(times),
                     "success_rate": math.nan, "ci_low": math.nan, "ci_high": math.nan,
                     "inserted": int((inserted & (released == k)).sum()), "inserted_rate": math.nan,
                     "inserted_ci_low": math.nan, "inserted_ci_high": math.nan,
                     "false_releases": int((~inserted & (released == k)).sum()),
                     "mean_time_s": float(times.mean()) if len(times) else math.nan})  # fmt: skip
    return rows


TABLE_II_HEADER = ["row", "trials", "success (95 % CI)", "paper success", "inserted (95 % CI)",
                   "released, not inserted", "mean time s", "paper mean s"]  # fmt: skip


def table_ii_blocks(label: str, group: pd.DataFrame, reference: dict[str, Any]) -> list[Block]:
    """Table II for one arm, each row beside the paper's figure where the paper gives one (a note asking for a
    rerun instead, for rows from before the release record)."""
    if len(group) and "released_attempt" not in group:
        return [f"### Table II: {label}", "", "These rows predate the release record (`released_attempt`) that the "
                "paper's criterion needs: run the campaign again to rebuild the table."]  # fmt: skip
    ok = ok_rows(group)
    left_out = len(group) - len(ok)
    intro = [
        "Distances are of the top of the peg at the start (paper 001, III-D). *Success* is the paper's criterion",
        "(III-C: while turning, the axial reading came back within 1 N of f_free, and the gripper's height confirmed",
        "the drop); *inserted* is the ground truth beside it (tip at depth within the clearance); *released, not",
        "inserted* counts the trials the first calls a success and the second does not. Correction rows are over",
        "all trials; times are simulated seconds of the successes (paper's criterion).",
        *([f"{left_out} invalid or error trial(s) are left out of every rate."] if left_out else []),
    ]
    cells = []
    rows = table_ii(ok)
    for row in rows:
        paper = reference.get(row["row"], {})
        by_attempt = math.isnan(row["success_rate"])
        trials = f"{row['successes']} of {row['trials']}" if by_attempt else str(row["trials"])
        n = row["trials"]
        truth = rate_cell(row["inserted_rate"], row["inserted_ci_low"], row["inserted_ci_high"], n)
        inserted = f"{row['inserted']} of {row['successes']}" if by_attempt else truth
        cells.append([row["row"], trials, rate_cell(row["success_rate"], row["ci_low"], row["ci_high"], n),
                      pct(paper.get("success_rate")), inserted, str(row["false_releases"]), num(row["mean_time_s"]),
                      num(paper.get("mean_time_s"))])  # fmt: skip
    unmatched = sorted(set(reference) - {r["row"] for r in rows})
    cells += [[f"{name} (paper only)", "–", "–", pct(reference[name].get("success_rate")), "–", "–", "–",
               num(reference[name].get("mean_time_s"))] for name in unmatched]  # fmt: skip
    return [Table(f"car-table-ii {label}", TABLE_II_HEADER, cells, title=f"Table II: {label}", intro=intro)]


def table_ii_markdown(label: str, group: pd.DataFrame, reference: dict[str, Any]) -> list[str]:
    """Markdown of Table II for one arm (`table_ii_blocks`)."""
    return markdown_lines(table_ii_blocks(label, group, reference))


ESTIMATE_METHODS = (  # row field, the method's name in Table I
    ("estimate_deg", "II-C (ccw and cw averaged)"),
    ("estimate_ccw_deg", "simplified (III-C: ccw only)"),
)


def estimate_errors_deg(group: pd.DataFrame, field: str = "estimate_deg") -> np.ndarray:
    """Signed error (degrees, in [-180, 180)) of each row's contact estimate `field` against its tilt azimuth."""
    return _signed_errors(group, field).dropna().to_numpy()


def _signed_errors(group: pd.DataFrame, field: str) -> pd.Series:
    return (column(group, field) - column(group, "initial_error.tilt_azimuth_deg") + 180.0) % 360.0 - 180.0


def mean_abs_error_interval(group: pd.DataFrame, field: str) -> tuple[float, float]:
    """95 % interval of the mean absolute error, over directions: repetitions at one tilt azimuth share its
    systematic error, so each direction's mean is one independent value."""
    errors = _signed_errors(group, field).abs()
    by_direction = errors.groupby(column(group, "initial_error.tilt_azimuth_deg")).mean().dropna()
    return mean_interval(by_direction.to_numpy())


TABLE_I_HEADER = ["set-up", "method", "estimates", "mean abs error ° (95 % CI)", "std °", "max °",
                  "paper mean abs error °", "paper std °"]  # fmt: skip


def table_i_table(groups: list[tuple[str, pd.DataFrame]], reference: dict[str, Any]) -> Table:
    """Table I: mean absolute error of the contact-direction estimate per arm and method, beside the paper's
    (III-B tests the II-C method: the paper's figures sit on its rows)."""
    intro = [
        "Error of the estimated contact direction against the true one (the azimuth the peg leans toward). III-B",
        "tests the method of II-C; the simplified method of III-C (the one CaR corrects with) is shown below it.",
        "The interval is over directions (each direction's repetitions averaged first).",
    ]
    rows = []
    for label, group in groups:
        paper = reference.get(label, {})
        for field, method in ESTIMATE_METHODS:
            errors = np.abs(estimate_errors_deg(group, field))
            std = float(errors.std(ddof=1)) if len(errors) > 1 else math.nan
            mean = float(errors.mean()) if len(errors) else math.nan
            worst = float(errors.max()) if len(errors) else math.nan
            low, high = mean_abs_error_interval(group, field)
            interval = "" if math.isnan(low) else f" [{num(low)}, {num(high)}]"
            theirs = field == "estimate_deg"
            rows.append([label, method, f"{len(errors)} of {len(group)}", f"{num(mean)}{interval}", num(std),
                         num(worst), num(paper.get("mean_abs_error_deg")) if theirs else "–",
                         num(paper.get("std_error_deg")) if theirs else "–"])  # fmt: skip
    return Table("car-table-i", TABLE_I_HEADER, rows, title="Table I: contact-direction estimate", intro=intro)


def table_i_markdown(groups: list[tuple[str, pd.DataFrame]], reference: dict[str, Any]) -> list[str]:
    """Markdown of Table I (`table_i_table`)."""
    return table_i_table(groups, reference).markdown()
