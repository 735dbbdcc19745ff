"""One page over several runs of one campaign family (`pih report RUN_DIR... --html FILE`): the variants of a sweep
in one run, or several campaigns of one paper. Per arm of every run, the headline numbers (success rate with its
Wilson interval, mean time of the successes with its t interval, trials, the paper's figures beside) in one table,
and one chart of the rate and the time against the variable swept.

The variable swept is read from the variants' own definitions (what each variant changes: a strategy parameter, a
scenario override, where the error is drawn), a value a variant leaves alone taken from the arm's recorded
parameters where the manifest has them; the numeric one with the most distinct values is the chart's axis, any
other one splits the series. Without one, each arm is a category. Reads rows and manifests only.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd
from markupsafe import Markup

from pih.report.cells import mean_cell, num, pct, rate_cell
from pih.report.html import href, render_page
from pih.report.interactive import sweep_plot
from pih.report.stats import mean_interval
from pih.report.summary import GROUND_TRUTH, summarise
from pih.report.view import ArmInfo, RunView


@dataclass(frozen=True)
class FamilyRun:
    """One run on the page: where it is, and its rows."""

    path: Path
    view: RunView


def flatten(value: Any, prefix: str = "") -> dict[str, Any]:
    """A nested mapping as {'a.b': leaf}."""
    if not isinstance(value, dict):
        return {prefix: value} if prefix else {}
    flat: dict[str, Any] = {}
    for key, item in value.items():
        flat.update(flatten(item, f"{prefix}.{key}" if prefix else str(key)))
    return flat


def variant_settings(view: RunView, arm: ArmInfo) -> dict[str, Any]:
    """What the arm's variant changes, flattened (`params.press_n`, `scenario.geometry.friction`); {} outside one."""
    for variant in view.campaign.get("variants") or []:
        if variant.get("name") == arm.variant:
            return {k: v for k, v in flatten({k: v for k, v in variant.items() if k != "name"}).items()
                    if not isinstance(v, dict | list)}  # fmt: skip
    return {}


def recorded_setting(arm: ArmInfo, key: str) -> Any:
    """A swept key's value for an arm whose variant leaves it alone, where the manifest records it in full."""
    parts = key.split(".")
    if parts[0] == "params" and len(parts) == 2:
        return arm.params.get(parts[1])
    if parts[:2] == ["scenario", "robot"] and len(parts) == 3:
        return arm.robot_params.get(parts[2])
    if parts[:2] == ["scenario", "sensors"] and len(parts) == 4:
        return (arm.sensor_params.get(parts[2]) or {}).get(parts[3])
    return None


def family_frame(runs: Sequence[FamilyRun]) -> tuple[pd.DataFrame, list[str]]:
    """One line per (run, arm) with its headline numbers and its settings; and the settings that vary."""
    records, settings = [], []
    for run in runs:
        summary = summarise(run.view).set_index("strategy")
        for label in run.view.labels():
            arm = run.view.arm(label)
            group = run.view.group(label)
            times = group.loc[group["success"].astype(bool), "time_s"].to_numpy(dtype=float)
            low, high = mean_interval(times)
            s = summary.loc[label]
            paper = run.view.reference.get("strategies", {}).get(arm.base_label, {})  # a variant's: its strategy's
            paper_rate, paper_time = (float(s[k]) if not math.isnan(float(s[k])) else float(paper.get(p, math.nan))
                                      for k, p in (("paper_success_rate", "success_rate"),
                                                   ("paper_mean_time_s", "mean_time_s")))  # fmt: skip
            records.append({
                "run": run.path.name, "path": run.path, "campaign": str(run.view.campaign.get("name", "?")),
                "label": label, "base": arm.base_label, "variant": arm.variant, "trials": int(s["trials"]),
                "successes": s["headline_successes"], "rate": float(s["headline_rate"]),
                "rate_low": float(s["headline_ci_low"]), "rate_high": float(s["headline_ci_high"]),
                "criterion": str(s["criterion"]), "time": float(s["mean_time_s"]), "time_low": low,
                "time_high": high, "timed": len(times), "paper_rate": paper_rate, "paper_time": paper_time,
            })  # fmt: skip
            settings.append((arm, variant_settings(run.view, arm)))
    keys = list(dict.fromkeys(k for _, found in settings for k in found))
    for record, (arm, found) in zip(records, settings, strict=True):
        for key in keys:
            record[key] = found[key] if key in found else recorded_setting(arm, key)
    frame = pd.DataFrame.from_records(records)
    swept = [k for k in keys if frame[k].astype(str).nunique() > 1]
    return frame, swept


def sweep_axis(frame: pd.DataFrame, swept: list[str]) -> str | None:
    """The numeric swept setting with the most distinct values (None when no swept setting is a number)."""
    numeric = [k for k in swept if pd.to_numeric(frame[k], errors="coerce").notna().sum() >= 2 and
               all(isinstance(v, int | float) and not isinstance(v, bool) for v in frame[k].dropna())]  # fmt: skip
    return max(numeric, key=lambda k: frame[k].nunique(), default=None)


def sweep_points(frame: pd.DataFrame, swept: list[str], axis: str | None) -> pd.DataFrame:
    """The chart's points: x the swept value (or the arm as a category), one series per strategy and other setting."""
    others = [k for k in swept if k != axis]
    points = frame.copy()
    several = points["run"].nunique() > 1
    points["name"] = [f"{r}: {label}" if several else label for r, label in zip(points["run"], points["label"],
                                                                              strict=True)]  # fmt: skip
    if axis is None:
        points["x"] = points["name"]
        points["series"] = "every arm"
    else:
        points = points[pd.to_numeric(points[axis], errors="coerce").notna()].copy()
        points["x"] = points[axis].astype(float)
        points["series"] = [
            base + "".join(f", {k.split('.')[-1]} {row[k]}" for k in others) for base, (_, row) in
            zip(points["base"], points.iterrows(), strict=True)
        ]  # fmt: skip
    return points


def headline_table(frame: pd.DataFrame, swept: list[str], out: Path) -> dict[str, Any]:
    """The table's header and rows (cells escaped by the template), each run linked to its own report.html."""
    header = ["run", "campaign", "arm", *swept, "trials", "success (95 % CI)", "paper success",
              "mean time s (95 % CI)", "paper mean s"]  # fmt: skip
    rows = []
    for r in frame.to_dict("records"):
        page = r["path"] / "report.html"
        link = href(os.path.relpath(page, out.parent)) if page.is_file() else None
        time = mean_cell(r["time"], r["time_low"], r["time_high"], r["timed"])
        rate = rate_cell(r["rate"], r["rate_low"], r["rate_high"], r["trials"])
        if r["criterion"] not in (GROUND_TRUTH, ""):  # the paper's own count (CaR's), named as report.md names it
            rate = f"{rate}: {r['criterion']}"
        cells = [r["campaign"], r["label"], *[_setting(r[k]) for k in swept], str(r["trials"]), rate,
                 pct(r["paper_rate"]), time, num(r["paper_time"])]  # fmt: skip
        rows.append({"run": r["run"], "link": link, "cells": cells})
    return {"header": header, "rows": rows, "numeric_from": 3 + len(swept)}


def _setting(value: Any) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    return f"{value:g}" if isinstance(value, float) else str(value)


def family_page(runs: Sequence[FamilyRun], out: Path) -> str:
    """The page's text (`out`: where it is written, for the links to each run's report.html)."""
    frame, swept = family_frame(runs)
    axis = sweep_axis(frame, swept)
    points = sweep_points(frame, swept, axis)
    plot = sweep_plot(points, x_title=axis or "arm") if len(points) else None
    left_out = len(frame) - len(points)
    campaigns = list(dict.fromkeys(str(run.view.campaign.get("name", "?")) for run in runs))
    title = campaigns[0] if len(campaigns) == 1 else f"{len(campaigns)} campaigns: {', '.join(campaigns)}"
    return render_page(
        "family.html.j2",
        title=title,
        runs=[(run.path.name, str(run.path), str(run.view.manifest.get("status", "?"))) for run in runs],
        swept=swept,
        axis=axis,
        left_out=left_out,
        table=headline_table(frame, swept, out),
        plot=Markup(plot) if plot else None,
        has_plots=plot is not None,
    )
