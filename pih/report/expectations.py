"""`pih check`'s judgement of a run against its campaign's `expect:` block: one result per expectation.

Per-arm bands read the figures `summary.csv` reports (the same definitions, so a band and the table cannot
disagree); comparisons pair the two arms' status-ok rows trial by trial (same starts) and decide by a test;
exact mode, where the run's code, campaign, seed, libraries and machine floating point are the blessed
reference's own, asks for the reference's rows field for field. Where exact mode does not apply, each arm is
also held to the reference rows trial by trial (same starts): McNemar's exact test on the trials whose outcome
differs, a paired t interval on the times of the trials both succeeded. Every band and paired check says the
smallest change it would detect at its size (`CheckResult.detects`).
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
from pih.report.paired import mcnemar_detectable_losses, mcnemar_exact, paired_t_interval, paired_t_p
from pih.report.stats import fisher_p, welch_p
from pih.report.summary import summarise
from pih.report.view import RunView
from pih.rows import Row, describe_key, differing_fields, row_key, same_start, strict_json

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
    detects: str = ""  # the smallest change this check would detect at the run's size ("" where not stated)


def check_run(view: RunView, expect: ExpectSpec, *, reference: RunView | None = None) -> list[CheckResult]:
    """Every per-arm band and every comparison of `expect`, judged on the run's rows; with the `reference` run
    (the blessed rows), each rate and time band also says how far from the reference's figure it lets a run go."""
    campaign = str(view.campaign.get("name", "?"))
    summary = summarise(view).set_index("strategy")
    ours = summarise(reference).set_index("strategy") if reference is not None else None
    results = []
    for label, bands in expect.arms.items():
        if label not in summary.index:
            results.append(CheckResult(campaign, f"{label}: rows", "none", "rows of this arm", False,
                                       "the run has no row of this arm"))  # fmt: skip
            continue
        figures = summary.loc[label]
        trials = int(figures["trials"])
        blessed = ours.loc[label] if ours is not None and label in ours.index else None
        if bands.success_rate is not None:
            rate = float(figures["success_rate"])
            shown = f"{pct(rate)} ({int(figures['successes'])}/{trials})"
            truth = " (ground truth)" if view.arm(label).criterion else ""  # not the paper's own count (CaR's)
            results.append(CheckResult(campaign, f"{label}: success rate{truth}", shown,
                                       f"in [{pct(bands.success_rate[0])}, {pct(bands.success_rate[1])}]",
                                       not math.isnan(rate) and in_band(bands.success_rate, rate),
                                       detects=_band_reach(bands.success_rate, blessed, "success_rate")))  # fmt: skip
        if bands.mean_time_s is not None:
            mean = float(figures["mean_time_s"])
            results.append(CheckResult(campaign, f"{label}: mean time of successes", _seconds(mean),
                                       f"in [{_seconds(bands.mean_time_s[0])}, {_seconds(bands.mean_time_s[1])}]",
                                       not math.isnan(mean) and in_band(bands.mean_time_s, mean),
                                       detects=_band_reach(bands.mean_time_s, blessed, "mean_time_s")))  # fmt: skip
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


def _band_reach(band: tuple[float, float], blessed: pd.Series | None, figure: str) -> str:
    """How far below and above the reference's own figure a run must move to leave `band` (unpaired)."""
    value = float(blessed[figure]) if blessed is not None else math.nan
    if math.isnan(value):
        return ""
    if figure == "success_rate":
        drop = "no drop" if band[0] <= 0 else f"a drop > {100 * (value - band[0]):.1f} points"
        rise = "no rise" if band[1] >= 1 else f"a rise > {100 * (band[1] - value):.1f} points"
        return f"{drop}, {rise}, from {pct(value)} (unpaired)"
    faster = "no speed-up" if band[0] <= 0 else f"a speed-up > {value - band[0]:.3g} s"
    return f"a slowdown > {band[1] - value:.3g} s, {faster}, from {value:.3g} s (unpaired)"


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
    included), model files, libraries or machine floating point (`float_identity`; unknown on either side
    blocks it) differ from the blessed reference's."""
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
    difference = float_identity_difference(manifest.get("float_identity"), blessed.float_identity)
    if difference:
        return f"this machine's floating point differs from the reference's ({difference})"
    return None


def float_identity_difference(ours: dict[str, Any] | None, theirs: dict[str, Any] | None) -> str:
    """What differs between two machines' floating-point identities, briefly ("" when they are one); a side that
    records none is unknown, which is a difference."""
    if not ours or not ours.get("hash"):
        return "the run's is unknown: its manifest predates the record"
    if not theirs or not theirs.get("hash"):
        return "the reference's is unknown: blessed before it was recorded"
    if ours["hash"] == theirs["hash"]:
        return ""
    parts = []
    for key in ("machine", "cpu", "blas", "libc", "environment"):
        if ours.get(key) != theirs.get(key):
            parts.append(f"{key} {ours.get(key)!s} here, {theirs.get(key)!s} there")
    here, there = set(ours.get("flags") or []), set(theirs.get("flags") or [])
    if here != there:
        changes = [f"+{f}" for f in sorted(here - there)] + [f"-{f}" for f in sorted(there - here)]
        parts.append(f"flags {' '.join(changes[:6])}{' …' if len(changes) > 6 else ''}")
    return "; ".join(parts) or f"identity {ours['hash']} here, {theirs['hash']} there"


def exact_result(campaign: str, rows: list[Row], reference: list[Row]) -> CheckResult:
    """Exact mode: the run's rows against the reference rows, listing trials that changed and their fields."""
    ours, theirs = ({row_key(r): r for r in rs} for rs in (rows, reference))
    changes = [f"{describe_key(k)}: missing" for k in sorted(theirs.keys() - ours.keys(), key=_order)]
    changes += [f"{describe_key(k)}: not in the reference" for k in sorted(ours.keys() - theirs.keys(), key=_order)]
    for key in sorted(ours.keys() & theirs.keys(), key=_order):
        fields = differing_fields(ours[key], theirs[key])
        if fields:
            changes.append(f"{describe_key(key)}: {', '.join(fields)}")
    value = f"{len(ours)} rows, {len(changes)} changed"
    return CheckResult(campaign, "rows identical to the blessed reference (exact mode)", value,
                       f"{len(theirs)} rows, field for field", not changes, "; ".join(changes))  # fmt: skip


def _order(key: tuple) -> tuple:
    return tuple("" if part is None else part for part in key)


def reference_rows_text(rows: list[Row]) -> str:
    """Rows as the reference file holds them: strict JSON lines sorted by trial, label and variant, every field
    kept (exact mode ignores `wall_s`, but a reference row is a trial row, contract fields and all)."""
    ordered = sorted(rows, key=lambda r: _order(row_key(r)))
    return "".join(strict_json(r, sort_keys=True) + "\n" for r in ordered)


def rows_sha256(data: bytes) -> str:
    """The SHA-256 a campaign's `blessed.rows_sha256` records of its reference rows file's bytes."""
    return hashlib.sha256(data).hexdigest()


def reference_paired_results(
    campaign: str, rows: list[Row], reference: list[Row], expect: ExpectSpec, *, confidence: float
) -> list[CheckResult]:
    """Each arm held to the blessed reference rows on the same starts (trial, arm and variant, seed and initial
    error equal; status ok in both), for the figures its bands cover:

    - success (an arm with a `success_rate` band): McNemar's exact test on the trials where run and reference
      differ, failing when the run is shown worse at α = 1 − `confidence` (one-sided);
    - time (an arm with a `mean_time_s` band): the mean paired difference of the trials both succeeded, failing
      when its two-sided t interval at `confidence` leaves out 0 (slower or faster).

    Each says the smallest change it would detect at this size: the lost trials McNemar needs, the interval's
    half-width."""
    alpha = 1 - confidence
    theirs = {row_key(r): r for r in reference}
    results = []
    for label, bands in expect.arms.items():
        pairs = [(r, theirs[row_key(r)]) for r in rows if r["strategy"] == label and row_key(r) in theirs]
        pairs = [(a, b) for a, b in pairs if same_start(a, b) and a["status"] == b["status"] == "ok"]
        if bands.success_rate is not None:
            results.append(_paired_success(campaign, label, pairs, alpha))
        if bands.mean_time_s is not None:
            results.append(_paired_time(campaign, label, pairs, confidence))
    return results


def _paired_success(campaign: str, label: str, pairs: list[tuple[Row, Row]], alpha: float) -> CheckResult:
    name = f"{label}: paired success (McNemar)"
    ours = np.array([bool(a["success"]) for a, _ in pairs], dtype=bool)
    theirs = np.array([bool(b["success"]) for _, b in pairs], dtype=bool)
    test = mcnemar_exact(ours, theirs, alternative="less")
    n, lost, gained = len(pairs), test.only_b, test.only_a
    value = (f"{int(ours.sum())}/{n} vs the reference's {int(theirs.sum())}/{n}: {lost} lost, {gained} gained, "
             f"p = {test.p_value:.3g}")  # fmt: skip
    needed = mcnemar_detectable_losses(alpha=alpha)
    if not n:
        detects = "nothing: no trial pairs with the reference"
    elif needed > int(theirs.sum()):
        detects = f"no loss: it takes {needed} lost, the reference has {int(theirs.sum())} successes"
    else:
        detects = f"{needed} lost of {n} ({pct(needed / n)}), none gained"
    passed = test.p_value >= alpha
    detail = "" if passed else f"the run is shown worse than the reference on the same starts ({lost} trials lost)"
    return CheckResult(campaign, name, value, f"not shown worse at α = {alpha:g} (one-sided)", passed, detail,
                       detects)  # fmt: skip


def _paired_time(campaign: str, label: str, pairs: list[tuple[Row, Row]], confidence: float) -> CheckResult:
    name = f"{label}: paired time (t)"
    both = [(float(a["time_s"]), float(b["time_s"])) for a, b in pairs if a["success"] and b["success"]]
    expected = f"its {pct(confidence)} interval holds 0 s"
    if len(both) < 2:
        return CheckResult(campaign, name, f"{len(both)} trials both succeeded", expected, True,
                           "too few to test; the mean-time band still applies", "nothing: too few pairs")  # fmt: skip
    d = np.array([x - y for x, y in both])
    mean, half = paired_t_interval(d, confidence=confidence)
    reference_mean = float(np.mean([y for _, y in both]))
    value = f"{mean:+.3g} s ± {half:.3g} s over {len(both)} trials both succeeded"
    passed = abs(mean) <= half
    detail = "" if passed else f"the run is {'slower' if mean > 0 else 'faster'} than the reference on the same starts"
    share = f" ({pct(half / reference_mean)})" if reference_mean > 0 else ""
    return CheckResult(campaign, name, value, expected, passed, detail, f"a shift of ±{half:.3g} s{share}")


def _seconds(value: float) -> str:
    return "–" if value is None or np.isnan(value) else f"{value:.2f} s"
