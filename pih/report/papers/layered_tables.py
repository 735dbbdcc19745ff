"""The layered peg-in-hole paper's tables rebuilt from trial rows (paper 002, Lee et al., two 7-DOF arms).

Table I compares the P-phase motions (the task arm searching alone, or the search split between both arms) by
success, time and joint power; the paired change in total joint power between them is the paper's headline
figure (−36.8 %). Table II compares the D-phase modes (synchronous and asynchronous) by success, with the
failures grouped by what went wrong. Every rate is over the status-ok trials (invalid and error rows are
counted apart); the paper's figures are only printed beside the simulated ones.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from pih.report.cells import interval_text, num, pct
from pih.report.frames import column, mean_success_time_s, ok_rows
from pih.report.stats import wilson_interval
from pih.report.table import Block, Table, markdown_lines

NONE_MODE = "none"  # the mode value of a phase an arm does not run
ARMS = ("task", "assist")  # the robot's two arms, in the row fields' order
POWER_COLUMNS = {"task": "joint_power_task_w", "assist": "joint_power_assist_w", "total": "joint_power_total_w"}
POWER_DEFINITION = (
    "Joint power: per robot arm, the mean over the search (the spiral, until its detection) of Σ_i |τ_i·q̇_i| over"
    " joints 1..7 (τ the applied joint torque, gravity's included; q̇ the joint velocity), in J/s; total = task arm +"
    " assist arm. The mean over the whole trial, approach and push included, is in the rows as"
    " `trial_joint_power_*_w`."
)
RELATIVE_CHANGE_ROW = "relative change in total joint power"  # the campaign's reference.table row
BOOTSTRAP_RESAMPLES = 10_000
BOOTSTRAP_SEED = 20_002  # fixed, so the interval is the same on every rebuild of the report
FAILURE_KINDS = ("false detection", "jam in insertion", "ring left the peg", "budget", "no detection", "other")
SPLIT_FIELDS = (  # row field, symbol, unit
    ("split_pitch_task_mm", "p_p", "mm"),
    ("split_pitch_assist_mm", "p_h", "mm"),
    ("split_speed_task_mm_s", "v_p", "mm/s"),
    ("split_speed_assist_mm_s", "v_h", "mm/s"),
    ("split_delta_theta_rad", "Δθ", "rad"),
    ("effective_mass_task_kg", "m_p", "kg"),
    ("effective_mass_assist_kg", "m_h", "kg"),
)
PAPER_SPLIT_EXAMPLE = (
    "p_p 0.521 mm, p_h 0.479 mm, v_p 5.21 mm/s, v_h 4.79 mm/s, Δθ = π (V-E lists {p_p, p_h, v_h, v_p, Δθ} = {0.521 mm,"
    " 0.479 mm, 5.21 mm/s, 4.79 mm/s, π}; with v = k·p the 5.21 mm/s goes with the 0.521 mm pitch, so it is v_p)"
)


def signed_pct(value: float | None) -> str:
    """-0.368 → "-36.8 %", 0.152 → "+15.2 %"; missing → "–"."""
    return "–" if value is None or math.isnan(value) else f"{100 * value:+.1f} %"


def arm_mode(group: pd.DataFrame, field: str) -> str | None:
    """The arm's `p_motion` or `d_mode` (the most common value its rows wrote), None if no row wrote one."""
    if field not in group:
        return None
    values = group[field].dropna()
    return str(values.mode().iloc[0]) if len(values) else None


def not_ok_note(group: pd.DataFrame) -> str:
    """The rows a rate leaves out, as "1 invalid, 2 error"; "" when every row is status ok."""
    counts = group["status"].value_counts() if "status" in group else pd.Series(dtype=int)
    return ", ".join(f"{int(counts[s])} {s}" for s in ("invalid", "error") if counts.get(s, 0))


def rate_cell(group: pd.DataFrame, paper_rate: float | None) -> str:
    """Successes of the status-ok rows with a Wilson 95 % interval: "23/25 = 92.0 % [75.0 %, 97.8 %] (paper 92.0 %)"."""
    ok = ok_rows(group)
    n, hits = len(ok), int(ok["success"].astype(bool).sum()) if len(ok) else 0
    if not n:
        cell = "0 ok trials"
    else:
        low, high = wilson_interval(hits, n)
        cell = f"{hits}/{n} = {pct(hits / n)} {interval_text(low, high, n, pct)}"
    return cell + (f" (paper {pct(paper_rate)})" if paper_rate is not None else "")


def beside(value: float, paper: float | None) -> str:
    """A value with the paper's beside it, "10.20 (paper 10.97)"; the value alone when the paper gives none."""
    return num(value) + (f" (paper {num(paper)})" if paper is not None else "")


def _mean_cell(ok: pd.DataFrame, name: str, paper: float | None) -> str:
    values = column(ok, name).dropna()
    cell = beside(float(values.mean()) if len(values) else math.nan, paper)
    return cell + (f" ({len(values)} of {len(ok)} trials)" if 0 < len(values) < len(ok) else "")


def _footnote_not_ok(groups: list[tuple[str, pd.DataFrame]]) -> list[str]:
    notes = [f"{label}: {note}" for label, group in groups if (note := not_ok_note(group))]
    return [f"Left out of every rate and mean (not status ok): {'; '.join(notes)}."] if notes else []


TABLE_I_HEADER = ["arm", "motion", "success (95 % CI)", "time (s)", "search (s)", "task arm (J/s)",
                  "assist arm (J/s)", "total (J/s)"]  # fmt: skip


def table_i(groups: list[tuple[str, pd.DataFrame]], reference: Mapping[str, Any]) -> Table:
    """Table I: success, time and joint power of each P-phase motion, each beside the paper's figure."""
    rows = []
    for label, group in groups:
        paper = reference.get(label, {})
        values = paper.get("values") or {}
        ok = ok_rows(group)
        both = arm_mode(group, "d_mode") not in (None, NONE_MODE)  # Algorithm 1: the row covers both phases
        time = beside(mean_success_time_s(group), paper.get("mean_time_s"))
        searched = ok[column(ok, "search_s") > 0]
        cells = [f"{label} (both phases)" if both else label, arm_mode(group, "p_motion") or "–",
                 rate_cell(group, paper.get("success_rate")), time, _mean_cell(searched, "search_s", None)]  # fmt: skip
        cells += [_mean_cell(ok, POWER_COLUMNS[k], values.get(POWER_COLUMNS[k])) for k in (*ARMS, "total")]
        rows.append(cells)
    notes = [
        "Success is over the status-ok trials; time is the mean simulated seconds of the successful ones, from the"
        " start (2 mm above the part) to the end of the push; search is the mean time spent spiralling, over the"
        " trials that searched (a start within the clearance goes straight through, with no search).",
        "Joint power is the mean over the status-ok trials of an arm that searched, successes and failures alike.",
        "An arm marked (both phases) runs Algorithm 1 end to end: its figures cover the P- and the D-phase.",
        POWER_DEFINITION,
        *_footnote_not_ok(groups),
    ]
    title = "Table I (paper 002): P-phase motion and joint power"
    return Table("layered-table-i", TABLE_I_HEADER, rows, title=title, notes=notes)


def table_i_markdown(groups: list[tuple[str, pd.DataFrame]], reference: Mapping[str, Any]) -> list[str]:
    """Markdown of Table I (`table_i`)."""
    return table_i(groups, reference).markdown()


def paired_power(uni: pd.DataFrame, bi: pd.DataFrame) -> pd.DataFrame:
    """Per trial present and status ok in both arms (same trial = same start): each arm's task, assist, total power.

    Columns `<uni|bi>_<task|assist|total>`, one row per trial, sorted by trial; trials missing a total are dropped.
    """

    def powers(group: pd.DataFrame, prefix: str) -> pd.DataFrame:
        ok = ok_rows(group)
        frame = pd.DataFrame({f"{prefix}_{k}": column(ok, c).to_numpy() for k, c in POWER_COLUMNS.items()})
        return frame.set_axis(ok["trial"].astype(int).to_numpy()).loc[lambda f: ~f.index.duplicated()]

    both = powers(uni, "uni").join(powers(bi, "bi"), how="inner").sort_index()
    return both.dropna(subset=["uni_total", "bi_total"])


def power_change(paired: pd.DataFrame, *, resamples: int = BOOTSTRAP_RESAMPLES, seed: int = BOOTSTRAP_SEED) -> dict:
    """The relative change mean(bi total)/mean(uni total) − 1, its split by robot arm, and 95 % intervals.

    Each robot arm's part is (mean bi − mean uni of that arm) / mean uni total, so the parts add up to the
    change when total = task + assist; its own change is mean bi / mean uni of that arm − 1. Intervals are
    percentile bootstrap over trials: trial indices resampled with replacement, both arms together (the
    pairing kept), from `np.random.default_rng(seed)`.
    """
    n = len(paired)
    result: dict[str, Any] = {"trials": n, "resamples": resamples, "seed": seed}
    if not n:
        return result
    data = {name: paired[name].to_numpy(dtype=float) for name in paired.columns}
    picks = np.random.default_rng(seed).integers(0, n, size=(resamples, n))

    def statistics(means: Mapping[str, Any]) -> dict[str, Any]:
        out = {"change": means["bi_total"] / means["uni_total"] - 1}
        for arm in ARMS:
            out[f"{arm}_part"] = (means[f"bi_{arm}"] - means[f"uni_{arm}"]) / means["uni_total"]
            out[f"{arm}_own"] = means[f"bi_{arm}"] / means[f"uni_{arm}"] - 1
        return out

    with np.errstate(divide="ignore", invalid="ignore"):  # a zero or missing mean gives NaN or inf, not an error
        point = statistics({k: np.mean(v) for k, v in data.items()})
        boot = statistics({k: v[picks].mean(axis=1) for k, v in data.items()})
    for name, value in point.items():
        samples = np.asarray(boot[name], dtype=float)
        samples = samples[np.isfinite(samples)]
        low, high = np.percentile(samples, [2.5, 97.5]) if len(samples) else (math.nan, math.nan)
        result[name] = (float(value), float(low), float(high))
    return result


def paper_power_change(uni_paper: Mapping[str, Any], bi_paper: Mapping[str, Any], table: Mapping[str, Any]) -> dict:
    """The paper's change and its split, from its reported figures (printed beside, never used to compute ours)."""
    stated = (table.get(RELATIVE_CHANGE_ROW, {}).get("values") or {}).get("relative_change")
    uni, bi = uni_paper.get("values") or {}, bi_paper.get("values") or {}
    out: dict[str, float | None] = {"change": stated}
    for arm in ARMS:
        key = POWER_COLUMNS[arm]
        have = key in uni and key in bi
        total = uni.get(POWER_COLUMNS["total"])
        out[f"{arm}_part"] = (bi[key] - uni[key]) / total if have and total else None
        out[f"{arm}_own"] = bi[key] / uni[key] - 1 if have and uni[key] else None
    return out


def change_cell(change: Mapping[str, Any], name: str) -> str:
    """One of `power_change`'s statistics as a signed percentage with its interval: "-8.0 % [-10.2 %, -5.9 %]"."""
    value, low, high = change[name]
    return f"{signed_pct(value)} {interval_text(low, high, change['trials'], signed_pct)}"


def power_change_blocks(uni: tuple[str, pd.DataFrame], bi: tuple[str, pd.DataFrame], reference: Mapping) -> list[Block]:
    """The paired relative change in total joint power from the uni to the bi arm, and its split by robot arm."""
    (uni_label, uni_group), (bi_label, bi_group) = uni, bi
    change = power_change(paired_power(uni_group, bi_group))
    strategies = reference.get("strategies", {})
    paper = paper_power_change(strategies.get(uni_label, {}), strategies.get(bi_label, {}), reference.get("table", {}))
    title = f"Relative change in total joint power (paper 002): {bi_label} against {uni_label}"
    if not change["trials"]:
        return [f"### {title}", "", "No trial is status ok with its joint power recorded in both arms."]

    def cell(name: str) -> str:
        return change_cell(change, name)

    rows = [[f"total joint power, mean {bi_label} / mean {uni_label} − 1", cell("change"), signed_pct(paper["change"])]]
    rows += [[f"{arm} arm's part of the change", cell(f"{arm}_part"), signed_pct(paper[f"{arm}_part"])] for arm in ARMS]
    rows += [[f"{arm} arm's own change", cell(f"{arm}_own"), signed_pct(paper[f"{arm}_own"])] for arm in ARMS]
    notes = [
        f"Over the {change['trials']} trials status ok in both arms (the same trial index is the same start). A robot",
        f"arm's part is (mean {bi_label} − mean {uni_label} of that arm) / mean {uni_label} total, so the parts add up",
        "to the change. Intervals: 95 % percentile bootstrap over trials, trial indices resampled jointly for both",
        f"campaign arms ({change['resamples']:,} resamples, numpy default_rng(seed {change['seed']})). The paper's",
        "parts are computed from its Table I figures.",
    ]
    header = ["quantity", "simulated (95 % CI)", "paper"]
    return [Table(f"layered-power-change {bi_label} {uni_label}", header, rows, title=title, notes=notes)]


def power_change_markdown(uni: tuple[str, pd.DataFrame], bi: tuple[str, pd.DataFrame], reference: Mapping) -> list[str]:
    """Markdown of the paired change in joint power (`power_change_blocks`)."""
    return markdown_lines(power_change_blocks(uni, bi, reference))


def failure_kind(row: Mapping[str, Any], success_radius_mm: float | None) -> str | None:
    """What made a status-ok trial fail (None for a success), by its last detection first, then its reason.

    A detection farther from the searched hole's axis than the success radius is a false detection; one
    within it that still did not insert jammed, unless the peg went in so far that its top passed below the
    ring (`ring_on_peg` and `through_ring` both false: "ring left the peg"); without a detection, a reason
    naming the time budget is the budget, anything else no detection. A detection whose offset (or radius)
    is unknown is "other".
    """
    if bool(row.get("success")):
        return None
    detected_at, offset = _number(row.get("detected_at_s")), _number(row.get("detected_offset_mm"))
    if not math.isnan(detected_at):
        if math.isnan(offset) or success_radius_mm is None:
            return "other"
        if offset > success_radius_mm:
            return "false detection"
        # in the coil past the insertion depth, but pushed on until the peg's top passed below the ring
        return (
            "ring left the peg"
            if row.get("ring_on_peg") is False and row.get("through_ring") is False
            else ("jam in insertion")
        )
    return "budget" if "time budget" in str(row.get("reason") or "") else "no detection"


def _number(value: Any) -> float:
    try:
        return math.nan if value is None else float(value)
    except (TypeError, ValueError):
        return math.nan


def failure_counts(group: pd.DataFrame, success_radius_mm: float | None) -> dict[str, int]:
    """Failures of the status-ok rows by kind (FAILURE_KINDS), and the invalid and error rows apart."""
    counts = dict.fromkeys(FAILURE_KINDS, 0)
    for row in ok_rows(group).to_dict("records"):
        if (kind := failure_kind(row, success_radius_mm)) is not None:
            counts[kind] += 1
    statuses = group["status"].value_counts() if "status" in group else pd.Series(dtype=int)
    counts["invalid"], counts["error"] = int(statuses.get("invalid", 0)), int(statuses.get("error", 0))
    return counts


def table_ii(
    groups: list[tuple[str, pd.DataFrame]], radii_mm: Mapping[str, float | None], reference: Mapping[str, Any]
) -> Table:
    """Table II: success of each D-phase mode beside the paper's, and its failures grouped by what went wrong."""
    header = ["arm", "mode", "success (95 % CI)", "time (s)", *FAILURE_KINDS, "invalid", "error"]
    rows = []
    for label, group in groups:
        paper = reference.get(label, {})
        counts = failure_counts(group, radii_mm.get(label))
        cells = [label, arm_mode(group, "d_mode") or "–", rate_cell(group, paper.get("success_rate")),
                 beside(mean_success_time_s(group), paper.get("mean_time_s"))]  # fmt: skip
        rows.append(cells + [str(counts[k]) for k in (*FAILURE_KINDS, "invalid", "error")])
    radii = ", ".join(f"{label} {r:.3g} mm" for label, _ in groups if (r := radii_mm.get(label)) is not None)
    notes = [
        "Success is over the status-ok trials; time is the mean simulated seconds of the successful ones. A failure",
        "is classed by its last detection: farther from the searched hole's axis than the success radius (radial",
        "clearance + polygon error" + (f": {radii}" if radii else ", not recorded for this run") + ") is a false",
        "detection, within it a jam in insertion, or the ring left the peg when the peg went on past it; without",
        "a detection, a reason naming the time budget is the",
        "budget, anything else no detection; other: a detection whose offset was not recorded. Invalid and error",
        "rows are not failures of the strategy and are counted apart.",
    ]
    return Table("layered-table-ii", header, rows, title="Table II (paper 002): D-phase mode", notes=notes)


def table_ii_markdown(
    groups: list[tuple[str, pd.DataFrame]], radii_mm: Mapping[str, float | None], reference: Mapping[str, Any]
) -> list[str]:
    """Markdown of Table II (`table_ii`)."""
    return table_ii(groups, radii_mm, reference).markdown()


def split_summary(group: pd.DataFrame) -> dict[str, tuple[float, float, float, int]]:
    """Mean, min, max and count over the status-ok trials of each bi split field the rows hold."""
    ok = ok_rows(group)
    out = {}
    for field, _, _ in SPLIT_FIELDS:
        values = column(ok, field).dropna()
        if len(values):
            out[field] = (float(values.mean()), float(values.min()), float(values.max()), len(values))
    return out


def split_markdown(label: str, group: pd.DataFrame) -> list[str]:
    """One line: the bi split of the search (pitches, speeds, phase, effective masses), mean and range over trials."""
    summary = split_summary(group)
    if not summary:
        return []
    parts = [
        f"{symbol} {value:.3g} {unit} ({low:.3g}–{high:.3g})"
        for field, symbol, unit in SPLIT_FIELDS
        if field in summary
        for value, low, high, _ in [summary[field]]
    ]
    n = max(count for *_, count in summary.values())
    return [
        f"Split of the search between the arms, {label} (mean and range over {n} status-ok trials): "
        f"{', '.join(parts)}. The paper's worked example, for comparison only: {PAPER_SPLIT_EXAMPLE}."
    ]
