"""`pih check`'s judgement of a run against its campaign's `expect:` block: one result per expectation.

Per-arm bands read the figures `summary.csv` reports (the same definitions, so a band and the table cannot
disagree); comparisons pair the two arms' status-ok rows trial by trial (same starts) and decide by a test;
exact mode, where the run's code, campaign, seed and libraries are the blessed reference's own, asks for the
reference's rows field for field.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from pih.config.expect import Blessed, Comparison, ExpectSpec, in_band
from pih.report.cells import pct
from pih.report.frames import column, ok_rows, success_times
from pih.report.paired import mcnemar_exact, paired_t_p
from pih.report.stats import fisher_p, welch_p
from pih.report.summary import summarise
from pih.report.view import RunView
from pih.rows import Row, differing_fields, row_key

EXACT_LIBRARIES = ("mujoco", "numpy")  # the libraries whose floating point a row's every digit depends on


@dataclass(frozen=True)
class CheckResult:
    """One expectation's verdict, as `pih check` tabulates it and JUnit names it."""

    campaign: str
    name: str
    value: str
    expected: str
    passed: bool
    detail: str = ""


def check_run(view: RunView, expect: ExpectSpec) -> list[CheckResult]:
    """Every per-arm band and every comparison of `expect`, judged on the run's rows."""
    campaign = str(view.campaign.get("name", "?"))
    summary = summarise(view).set_index("strategy")
    results = []
    for label, bands in expect.arms.items():
        if label not in summary.index:
            results.append(CheckResult(campaign, f"{label}: rows", "none", "rows of this arm", False,
                                       "the run has no row of this arm"))  # fmt: skip
            continue
        figures = summary.loc[label]
        trials = int(figures["trials"])
        if bands.success_rate is not None:
            rate = float(figures["success_rate"])
            shown = f"{pct(rate)} ({int(figures['successes'])}/{trials})"
            results.append(CheckResult(campaign, f"{label}: success rate", shown,
                                       f"in [{pct(bands.success_rate[0])}, {pct(bands.success_rate[1])}]",
                                       not math.isnan(rate) and in_band(bands.success_rate, rate)))  # fmt: skip
        if bands.mean_time_s is not None:
            mean = float(figures["mean_time_s"])
            results.append(CheckResult(campaign, f"{label}: mean time of successes", _seconds(mean),
                                       f"in [{_seconds(bands.mean_time_s[0])}, {_seconds(bands.mean_time_s[1])}]",
                                       not math.isnan(mean) and in_band(bands.mean_time_s, mean)))  # fmt: skip
        if bands.accuracy_min is not None:
            accuracy = float(figures["accuracy"])
            results.append(CheckResult(campaign, f"{label}: classification accuracy", pct(accuracy),
                                       f"≥ {pct(bands.accuracy_min)}",
                                       not math.isnan(accuracy) and accuracy >= bands.accuracy_min))  # fmt: skip
        for field, ceiling, what in (("invalid", bands.invalid_max, "invalid rows"),
                                     ("errors", bands.errors_max, "error rows")):  # fmt: skip
            if ceiling is not None:
                count = int(figures[field])
                results.append(CheckResult(campaign, f"{label}: {what}", f"{count}/{trials}", f"≤ {ceiling}",
                                           count <= ceiling))  # fmt: skip
    results += [judge_comparison(view, c, campaign) for c in expect.comparisons]
    return results


def paired_values(view: RunView, comparison: Comparison) -> tuple[pd.Series, pd.Series]:
    """The comparison's metric for arms a and b on the trials both ran with status ok (and `within` selects),
    indexed by trial; for `time_s` only trials both succeeded, for another field only where both hold a value."""
    a, b = (ok_rows(view.group(label)).set_index("trial") for label in (comparison.a, comparison.b))
    trials = a.index.intersection(b.index)
    if comparison.within is not None:
        trials = trials[_inside(a.loc[trials], comparison)]
    return _metric(a.loc[trials], b.loc[trials], comparison)


def subset_values(view: RunView, comparison: Comparison) -> tuple[pd.Series, pd.Series]:
    """One arm's metric on its status-ok trials inside `within`, and on its others (a trial the field does not
    describe is in neither)."""
    rows = ok_rows(view.group(comparison.a)).set_index("trial")
    described = column(rows, comparison.within.field).notna().to_numpy()
    inside = _inside(rows, comparison)
    return _values(rows[inside], comparison), _values(rows[described & ~inside], comparison)


def _inside(rows: pd.DataFrame, comparison: Comparison) -> np.ndarray:
    within = comparison.within
    values = column(rows, within.field)
    keep = values.notna()
    if within.min is not None:
        keep &= values >= within.min
    if within.max is not None:
        keep &= values <= within.max
    return keep.to_numpy()


def _metric(a: pd.DataFrame, b: pd.DataFrame, comparison: Comparison) -> tuple[pd.Series, pd.Series]:
    if comparison.metric == "success":
        return a["success"].astype(bool), b["success"].astype(bool)
    va, vb = column(a, comparison.metric), column(b, comparison.metric)
    keep = va.notna() & vb.notna()
    if comparison.metric == "time_s":
        keep &= a["success"].astype(bool) & b["success"].astype(bool)
    return va[keep], vb[keep]


def _values(rows: pd.DataFrame, comparison: Comparison) -> pd.Series:
    if comparison.metric == "success":
        return rows["success"].astype(bool)
    return success_times(rows) if comparison.metric == "time_s" else column(rows, comparison.metric).dropna()


_STRICT = {"<": "less", ">": "greater"}
_WEAK_OPPOSITE = {"<=": "greater", ">=": "less"}


def judge_comparison(view: RunView, comparison: Comparison, campaign: str) -> CheckResult:
    """A strict claim passes when its one-sided test shows it at α; a weak one fails only when the test
    shows the opposite at α."""
    alternative = _STRICT.get(comparison.relation) or _WEAK_OPPOSITE[comparison.relation]
    strict = comparison.relation in _STRICT
    fields = [comparison.metric] + ([comparison.within.field] if comparison.within else [])
    missing = [f for f in fields if f not in view.frame]
    if missing:
        return CheckResult(campaign, comparison.name, "–", comparison.claim(), False,
                           f"no row of this run has the field {', '.join(map(repr, missing))}")  # fmt: skip
    if comparison.one_arm:
        p, value, pairs = _subset_test(view, comparison, alternative)
    else:
        p, value, pairs = _paired_test(view, comparison, alternative)
    if math.isnan(p):
        passed, detail = False, f"{pairs}: too few to test"
    elif strict:
        passed, detail = p < comparison.alpha, "" if p < comparison.alpha else "the test does not show the claim"
    else:
        passed, detail = p >= comparison.alpha, "" if p >= comparison.alpha else "the test shows the opposite"
    rule = "shown" if strict else "not contradicted"
    return CheckResult(campaign, comparison.name, value, f"{comparison.claim()} {rule} at α = {comparison.alpha:g}",
                       passed, detail)  # fmt: skip


def _paired_test(view: RunView, comparison: Comparison, alternative: str) -> tuple[float, str, str]:
    a, b = paired_values(view, comparison)
    if comparison.metric == "success":
        test = mcnemar_exact(a.to_numpy(), b.to_numpy(), alternative=alternative)
        value = (f"{int(a.sum())}/{len(a)} vs {int(b.sum())}/{len(b)} on the same trials; {test.only_a} won only "
                 f"by a, {test.only_b} only by b; McNemar exact p = {test.p_value:.3g}")  # fmt: skip
        return test.p_value, value, f"{len(a)} paired trials"
    p = paired_t_p(a.to_numpy() - comparison.factor * b.to_numpy(), alternative=alternative)
    scale = "" if comparison.factor == 1 else f" (× {comparison.factor:g} = {comparison.factor * b.mean():.4g})"
    value = f"mean {a.mean():.4g} vs {b.mean():.4g}{scale} over {len(a)} paired trials; paired t p = {p:.3g}"
    return p, value, f"{len(a)} paired trials"


def _subset_test(view: RunView, comparison: Comparison, alternative: str) -> tuple[float, str, str]:
    inside, outside = subset_values(view, comparison)
    groups = f"{len(inside)} trials inside, {len(outside)} outside"
    if comparison.metric == "success":
        p = fisher_p(int(inside.sum()), len(inside), int(outside.sum()), len(outside), alternative=alternative)
        value = (f"{int(inside.sum())}/{len(inside)} inside vs {int(outside.sum())}/{len(outside)} outside; "
                 f"Fisher exact p = {p:.3g}")  # fmt: skip
        return p, value, groups
    p = welch_p(inside.to_numpy(), comparison.factor * outside.to_numpy(), alternative=alternative)
    value = f"mean {inside.mean():.4g} inside vs {outside.mean():.4g} outside; Welch t p = {p:.3g}"
    return p, value, groups


def portable_campaign(campaign: Any, models: str | None) -> Any:
    """A resolved campaign (JSON form) with model files named relative to the `models` folder, so two checkouts
    of one project in different places agree (resolved specs hold absolute paths)."""
    if isinstance(campaign, dict):
        return {k: portable_campaign(v, models) for k, v in campaign.items()}
    if isinstance(campaign, list):
        return [portable_campaign(v, models) for v in campaign]
    return portable_path(campaign, models) if isinstance(campaign, str) else campaign


def portable_path(value: str, models: str | None) -> str:
    """A path inside the `models` folder as `models:<relative path>`; any other string as it is."""
    folder = (models or "").rstrip("/")
    return "models:" + value[len(folder) + 1 :] if folder and value.startswith(folder + "/") else value


def portable_campaign_hash(manifest: dict[str, Any]) -> str:
    """SHA-256 of the run's `portable_campaign`: equal for one campaign and seed wherever the project lives."""
    campaign = portable_campaign(manifest.get("campaign", {}), (manifest.get("paths") or {}).get("models"))
    return hashlib.sha256(json.dumps(campaign, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def portable_model_files(manifest: dict[str, Any]) -> dict[str, str]:
    """The run's model files' SHA-256, named as `portable_campaign` names them."""
    models = (manifest.get("paths") or {}).get("models")
    files = manifest.get("model_files") or {}
    return {portable_path(path, models): digest for path, digest in files.items()}


def exact_mode_blocker(manifest: dict[str, Any], blessed: Blessed) -> str | None:
    """Why exact mode does not apply to this run (None when it does): its code, campaign (seed and trials
    included), model files or libraries differ from the blessed reference's."""
    source = (manifest.get("code") or {}).get("source_sha256")
    if not source or source != blessed.code.get("source_sha256"):
        return "the code differs from the reference's"
    if portable_campaign_hash(manifest) != blessed.campaign_hash:
        return "the campaign (or its seed) differs from the reference's"
    if portable_model_files(manifest) != blessed.models:
        return "its model files differ from the reference's"
    versions = manifest.get("versions") or {}
    changed = [name for name in EXACT_LIBRARIES if versions.get(name) != blessed.versions.get(name)]
    if changed:
        return f"{', '.join(changed)} differ from the reference's"
    return None


def exact_result(campaign: str, rows: list[Row], reference: list[Row]) -> CheckResult:
    """Exact mode: the run's rows against the reference rows, listing trials that changed and their fields."""
    ours, theirs = ({row_key(r): r for r in rs} for rs in (rows, reference))
    changes = [f"trial {k[0]} {k[1]!r}: missing" for k in sorted(theirs.keys() - ours.keys())]
    changes += [f"trial {k[0]} {k[1]!r}: not in the reference" for k in sorted(ours.keys() - theirs.keys())]
    for key in sorted(ours.keys() & theirs.keys()):
        fields = differing_fields(ours[key], theirs[key])
        if fields:
            changes.append(f"trial {key[0]} {key[1]!r}: {', '.join(fields)}")
    value = f"{len(ours)} rows, {len(changes)} changed"
    return CheckResult(campaign, "rows identical to the blessed reference (exact mode)", value,
                       f"{len(theirs)} rows, field for field", not changes, "; ".join(changes))  # fmt: skip


def reference_rows_text(rows: list[Row]) -> str:
    """Rows as the reference file holds them: sorted by trial and label, wall time left out."""
    ordered = sorted(rows, key=row_key)
    return "".join(json.dumps({k: v for k, v in r.items() if k != "wall_s"}, sort_keys=True) + "\n" for r in ordered)


def _seconds(value: float) -> str:
    return "–" if value is None or np.isnan(value) else f"{value:.2f} s"
