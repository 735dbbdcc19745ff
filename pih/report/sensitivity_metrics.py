"""The headline metrics a screening measures, at every design point and at pih's own values (the `default` point,
with a bootstrap interval over its trials): per arm its success rate by its paper's criterion (ground truth beside
it where the two differ) and the mean time of its successes, then the factors file's row-field metrics."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from pih.config.sensitivity import DEFAULT_POINT, Design, MetricSpec, SensitivitySpec, point_name
from pih.report.stats import wilson_interval
from pih.report.summary import GROUND_TRUTH, criterion_hits
from pih.report.view import ArmInfo, RunView

Rows = Callable[[str], pd.DataFrame]  # an arm's rows at one point, by the arm's label
RESAMPLES = 1000  # bootstrap resamples: of the trajectories (the effects) and of the default point's trials
CONFIDENCE = 0.95


@dataclass(frozen=True)
class Metric:
    """One headline: its name, how it is computed from a point's rows, and the paper's figure for it (printed
    beside pih's; it feeds nothing)."""

    name: str
    compute: Callable[[Rows], float | None]
    paper: float | None = None
    counts: Callable[[Rows], tuple[int, int]] | None = None  # a rate's (hits, trials): its interval is Wilson's


def metrics_of(view: RunView, spec: SensitivitySpec, paper: dict[str, dict[str, float]]) -> list[Metric]:
    """The run's headline metrics; `paper` holds the base campaign's reference figures by arm label."""
    found: list[Metric] = []
    for arm in _base_arms(view):
        label, figures = arm.base_label, paper.get(arm.base_label, {})
        if arm.inserts:
            criterion = arm.criterion
            name = criterion["name"] if criterion else GROUND_TRUTH
            field = criterion["field"] if criterion else None
            found.append(Metric(f"{label}: success ({name})", _rate(label, field), figures.get("success_rate"),
                                _counts(label, field)))  # fmt: skip
            if criterion:
                found.append(Metric(f"{label}: success ({GROUND_TRUTH})", _rate(label, None), None,
                                    _counts(label, None)))  # fmt: skip
        found.append(Metric(f"{label}: mean time of successes (s)", _time(label), figures.get("mean_time_s")))
    found += [Metric(m.name, _custom(m), m.paper) for m in spec.metrics]
    return found


def _base_arms(view: RunView) -> list[ArmInfo]:
    """One arm per strategy of the screening (its points share the strategy's label)."""
    seen: dict[str, ArmInfo] = {}
    for arm in view.arms:
        seen.setdefault(arm.base_label, arm)
    return list(seen.values())


def _counts(label: str, field: str | None) -> Callable[[Rows], tuple[int, int]]:
    def counts(rows: Rows) -> tuple[int, int]:
        group = rows(label)
        hits = criterion_hits(group, field) if field else int(group["success"].astype(bool).sum()) if len(group) else 0
        return hits, len(group)

    return counts


def _rate(label: str, field: str | None) -> Callable[[Rows], float | None]:
    count = _counts(label, field)

    def rate(rows: Rows) -> float | None:
        hits, n = count(rows)
        return hits / n if n else None

    return rate


def _time(label: str) -> Callable[[Rows], float | None]:
    def time(rows: Rows) -> float | None:
        group = rows(label)
        times = group.loc[group["success"].astype(bool), "time_s"].to_numpy(dtype=float) if len(group) else []
        return float(np.mean(times)) if len(times) else None

    return time


def _custom(metric: MetricSpec) -> Callable[[Rows], float | None]:
    """A row field's mean in one arm, or its paired change from arm a to arm b (over the trials both have)."""

    def value(rows: Rows) -> float | None:
        series = []
        for arm in metric.arms:
            group = rows(arm)
            if metric.field not in group:
                return None
            series.append(pd.to_numeric(group.set_index("trial")[metric.field], errors="coerce").dropna())
        if metric.arm is not None:
            return float(series[0].mean()) if len(series[0]) else None
        a, b = series
        paired = a.index.intersection(b.index)
        if not len(paired):
            return None
        change = float(b[paired].mean() - a[paired].mean())
        if metric.relative:
            base = float(a[paired].mean())
            return change / base if base else None
        return change

    return value


def at_point(view: RunView, point: str) -> Rows:
    """The rows of each arm at one design point (or the default point)."""
    return lambda label: view.group(f"{label} [{point}]")


def point_values(view: RunView, metric: Metric, design: Design) -> list[float | None]:
    """The metric at every design point, None where it has no value (no successes to time, no rows)."""
    return [_finite(metric.compute(at_point(view, point_name(j)))) for j in range(design.points)]


def default_value(view: RunView, metric: Metric, *, seed: int) -> tuple[float | None, tuple[float, float] | None]:
    """The metric at pih's own values with its 95 % interval: Wilson's for a rate, else a percentile bootstrap over
    the default point's trials (each draw renumbers its trials, so a paired metric stays paired)."""
    rows = at_point(view, DEFAULT_POINT)
    value = _finite(metric.compute(rows))
    if metric.counts is not None:
        hits, n = metric.counts(rows)
        return value, (wilson_interval(hits, n) if n else None)
    frame = view.frame[view.frame["strategy"].str.endswith(f" [{DEFAULT_POINT}]")]
    trials = np.unique(frame["trial"].to_numpy(dtype=int)) if len(frame) else np.array([], dtype=int)
    if value is None or len(trials) < 2:
        return value, None
    by_trial = {t: frame[frame["trial"] == t] for t in trials}
    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(RESAMPLES):
        picked = rng.choice(trials, size=len(trials))
        resampled = pd.concat([by_trial[t].assign(trial=k) for k, t in enumerate(picked)], ignore_index=True)
        drawn = _finite(metric.compute(lambda label, f=resampled: f[f["strategy"] == f"{label} [{DEFAULT_POINT}]"]))
        if drawn is not None:
            draws.append(drawn)
    if not draws:
        return value, None
    tail = (1 - CONFIDENCE) / 2 * 100
    return value, (float(np.percentile(draws, tail)), float(np.percentile(draws, 100 - tail)))


def _finite(value: float | None) -> float | None:
    return value if value is not None and math.isfinite(value) else None
