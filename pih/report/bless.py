"""`pih check --bless RUN_DIR`: a campaign's `expect:` block from a reference run (see `bands`).

The bands are 99 % prediction intervals for a rerun of the same size; the comparisons the campaign already
states (the paper's claims, written by hand) are kept as they are; `blessed` records the reference's code,
libraries, machine floating point, campaign hash and date, and names the file its rows are kept in (with the
file's SHA-256) for exact mode and the paired checks.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pih.config.expect import Comparison
from pih.report.bands import count_ceiling, mean_band, rate_band, ratio_floor
from pih.report.expectations import EXACT_LIBRARIES, portable_campaign_hash, portable_model_files
from pih.report.frames import column, success_times
from pih.report.summary import summarise
from pih.report.view import RunView

CONFIDENCE = 0.99


def blessed_expect(
    view: RunView,
    *,
    run: str,
    rows_file: str,
    rows_sha256: str | None = None,
    comparisons: list[Comparison],
    confidence: float = CONFIDENCE,
) -> dict[str, Any]:
    """The `expect:` block (as YAML-ready data) that a rerun of this run passes with probability ≈ `confidence`
    per band. Error rows get a ceiling of the reference's own count: an error is a crash, not a chance event."""
    manifest = view.manifest
    rng = np.random.default_rng(int(manifest.get("seed", 0)))
    arms: dict[str, dict[str, Any]] = {}
    for figures in summarise(view).to_dict("records"):
        label, trials = figures["strategy"], int(figures["trials"])
        group = view.group(label)
        bands: dict[str, Any] = {}
        if not math.isnan(figures["success_rate"]):
            low, high = rate_band(int(figures["successes"]), trials, confidence=confidence)
            bands["success_rate"] = [_down(low), _up(high)]
        times = success_times(group).to_numpy()
        if len(times) >= 2:
            low, high = mean_band(times, confidence=confidence, rng=rng)
            bands["mean_time_s"] = [_down(max(low, 0.0)), _up(high)]
        if not math.isnan(figures["accuracy"]):
            floor = ratio_floor(column(group, "correct").fillna(0).to_numpy(),
                                column(group, "classifications").fillna(0).to_numpy(),
                                confidence=confidence, rng=rng)  # fmt: skip
            if not math.isnan(floor):
                bands["accuracy_min"] = _down(max(floor, 0.0))
        bands["invalid_max"] = count_ceiling(int(figures["invalid"]), trials, confidence=confidence)
        bands["errors_max"] = int(figures["errors"])
        arms[label] = bands
    code = manifest.get("code") or {}
    versions = manifest.get("versions") or {}
    return {
        "blessed": {
            "run": run,
            "date": str(manifest.get("finished") or manifest.get("started") or ""),
            "trials": int(manifest["campaign"]["trials"]),
            "seed": int(manifest.get("seed", 0)),
            "campaign_hash": portable_campaign_hash(manifest),
            "code": {k: code.get(k) for k in ("version", "commit", "dirty", "source_sha256")},
            "versions": {name: versions.get(name) for name in EXACT_LIBRARIES},
            "models": portable_model_files(manifest),
            "rows": rows_file,
            "rows_sha256": rows_sha256,
            "float_identity": manifest.get("float_identity"),
            "confidence": confidence,
        },
        "arms": arms,
        "comparisons": [c.model_dump(mode="json", exclude_defaults=True) for c in comparisons],
    }


def _down(value: float) -> float:
    return math.floor(value * 1e4) / 1e4


def _up(value: float) -> float:
    return math.ceil(value * 1e4) / 1e4
