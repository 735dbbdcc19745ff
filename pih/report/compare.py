"""`pih compare RUN_A RUN_B`: two runs of one campaign (two code versions, two parameter sets), trial by trial.

Rows pair by trial and arm label where both runs drew the same start (seed and initial error equal), so a
difference is the change's and not the luck of the draw: success rates with McNemar's exact p-value on the
pairs, the mean-time difference with a paired bootstrap interval, and every trial whose outcome flipped with
the seed and the command that replays it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import pandas as pd

from pih.config import changed_keys
from pih.report.cells import num, pct
from pih.report.paired import mcnemar_exact, paired_mean_difference_interval
from pih.report.view import RunView
from pih.rows import Row, same_start


@dataclass(frozen=True)
class Flip:
    """A paired trial whose outcome differs between the runs."""

    label: str
    trial: int
    seed: int
    a: str  # "success" / "failure: <reason>" / "invalid: <reason>"
    b: str


@dataclass(frozen=True)
class ArmDifference:
    """One arm's outcome in both runs over the trials they share."""

    label: str
    paired: int
    successes_a: int
    successes_b: int
    p_value: float
    time_pairs: int
    mean_time_a: float
    mean_time_b: float
    difference_low: float
    difference_high: float

    @property
    def rate_a(self) -> float:
        return self.successes_a / self.paired if self.paired else math.nan

    @property
    def rate_b(self) -> float:
        return self.successes_b / self.paired if self.paired else math.nan


@dataclass
class RunComparison:
    arms: list[ArmDifference]
    flips: list[Flip]
    other_starts: int = 0  # rows left unpaired because the two runs drew different starts for them
    only_one: list[str] = field(default_factory=list)  # labels one run lacks
    campaign_changes: list[str] = field(default_factory=list)  # 'key: A → B', the seed left out
    unfinished: dict[str, str] = field(default_factory=dict)  # "A"/"B" -> the status of a run that did not finish


def campaign_changes(a: RunView, b: RunView) -> list[str]:
    """Where the two runs' resolved campaigns differ, the seed aside ('key: A → B'): a comparison of two code versions
    has none, one of two parameter sets names exactly what was changed, anything else is worth a second look."""
    ours, theirs = ({k: v for k, v in view.campaign.items() if k != "seed"} for view in (a, b))
    return changed_keys(ours, theirs)


def compare_runs(a: RunView, b: RunView) -> RunComparison:
    """Pair the runs' rows on the same starts and compare each shared arm (status-ok pairs for the tests)."""
    labels_a, labels_b = a.labels(), b.labels()
    shared = [label for label in labels_a if label in labels_b]
    only = [label for label in labels_a + labels_b if label not in shared]
    arms, flips, other = [], [], 0
    for label in shared:
        rows_a = {int(r["trial"]): r for r in a.rows if r["strategy"] == label}
        rows_b = {int(r["trial"]): r for r in b.rows if r["strategy"] == label}
        pairs = []
        for trial in sorted(rows_a.keys() & rows_b.keys()):
            ra, rb = rows_a[trial], rows_b[trial]
            if not same_start(ra, rb):
                other += 1
                continue
            pairs.append((ra, rb))
            if (ra["status"], bool(ra["success"])) != (rb["status"], bool(rb["success"])):
                flips.append(Flip(label, trial, int(ra["seed"]), _outcome(ra), _outcome(rb)))
        arms.append(_arm_difference(label, [(x, y) for x, y in pairs if x["status"] == y["status"] == "ok"]))
    unfinished = {name: str(view.manifest.get("status")) for name, view in (("A", a), ("B", b))
                  if view.manifest.get("status") != "complete"}  # fmt: skip
    return RunComparison(arms, flips, other, only, campaign_changes(a, b), unfinished)


def _arm_difference(label: str, pairs: list[tuple[Row, Row]]) -> ArmDifference:
    success_a = [bool(x["success"]) for x, _ in pairs]
    success_b = [bool(y["success"]) for _, y in pairs]
    test = mcnemar_exact(success_a, success_b) if pairs else None
    timed = [(float(x["time_s"]), float(y["time_s"])) for x, y in pairs if x["success"] and y["success"]]
    times_a, times_b = [t for t, _ in timed], [t for _, t in timed]
    low, high = paired_mean_difference_interval(times_a, times_b) if timed else (math.nan, math.nan)
    return ArmDifference(
        label,
        len(pairs),
        sum(success_a),
        sum(success_b),
        test.p_value if test else math.nan,
        len(timed),
        sum(times_a) / len(timed) if timed else math.nan,
        sum(times_b) / len(timed) if timed else math.nan,
        low,
        high,
    )


def _outcome(row: Row) -> str:
    if row["status"] != "ok":
        return f"{row['status']}: {row.get('reason') or '?'}"
    return "success" if row["success"] else f"failure: {row.get('reason') or '?'}"


def comparison_frame(result: RunComparison) -> pd.DataFrame:
    """One row per shared arm, for `--csv`."""
    return pd.DataFrame.from_records(
        [
            {
                "strategy": d.label,
                "paired_trials": d.paired,
                "successes_a": d.successes_a,
                "successes_b": d.successes_b,
                "success_rate_a": d.rate_a,
                "success_rate_b": d.rate_b,
                "mcnemar_p": d.p_value,
                "time_pairs": d.time_pairs,
                "mean_time_a_s": d.mean_time_a,
                "mean_time_b_s": d.mean_time_b,
                "mean_time_difference_s": d.mean_time_b - d.mean_time_a,
                "difference_ci_low_s": 0.0 - d.difference_high,
                "difference_ci_high_s": 0.0 - d.difference_low,
                "flipped_trials": " ".join(str(f.trial) for f in result.flips if f.label == d.label),
            }
            for d in result.arms
        ]
    )


def comparison_markdown(result: RunComparison, *, run_a: str, run_b: str) -> str:
    """The comparison as Markdown: per-arm table (B against A), then the flipped trials with replay commands."""
    lines = [
        f"# {run_b} against {run_a}",
        "",
        "Paired on the trials both runs drew the same start for (status ok in both). Rates: McNemar's exact test on",
        "the trials only one run succeeded. Times: mean of trials both succeeded; difference B − A with a 95 %",
        "paired bootstrap interval.",
        "",
    ]
    if result.campaign_changes:
        lines += [f"The two runs' campaigns differ in {len(result.campaign_changes)} key(s) besides the seed:", ""]
        lines += [f"- {change}" for change in result.campaign_changes[:20]]
        more = len(result.campaign_changes) - 20
        lines += ([f"- and {more} more"] if more > 0 else []) + [""]
    if result.unfinished:
        said = ", ".join(f"{name} (status {status})" for name, status in result.unfinished.items())
        lines += [f"Not finished: {said}; compared on the trials recorded so far.", ""]
    lines += [
        "| strategy | paired | success A | success B | McNemar p | mean time A s | mean time B s | B − A s [95 %] |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for d in result.arms:
        difference = d.mean_time_b - d.mean_time_a
        lines.append(
            f"| {d.label} | {d.paired} | {pct(d.rate_a)} ({d.successes_a}) | {pct(d.rate_b)} ({d.successes_b}) | "
            f"{_p(d.p_value)} | {num(d.mean_time_a)} | {num(d.mean_time_b)} | "
            f"{num(difference)} [{num(0.0 - d.difference_high)}, {num(0.0 - d.difference_low)}] |"
        )
    lines += ["", f"## Flipped trials ({len(result.flips)})", ""]
    if result.flips:
        lines += ["| strategy | trial | seed | A | B | replay |", "|---|---:|---:|---|---|---|"]
        for f in result.flips:
            replay = f"`pih run trial {run_b} --trial {f.trial} --strategy '{f.label}'`"
            lines.append(f"| {f.label} | {f.trial} | {f.seed} | {f.a} | {f.b} | {replay} |")
    else:
        lines.append("No paired trial changed its outcome.")
    if result.other_starts:
        lines += ["", f"{result.other_starts} rows were left unpaired: the runs drew different starts for them."]
    if result.only_one:
        lines += ["", f"Arms in one run only (not compared): {', '.join(result.only_one)}."]
    return "\n".join(lines) + "\n"


def _p(value: float) -> str:
    return "–" if math.isnan(value) else f"{value:.3g}"
