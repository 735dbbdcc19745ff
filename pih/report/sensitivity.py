"""What a result hinges on: the Morris measures of each headline metric of a screening run (SALib's estimator),
with bootstrap intervals over the design's trajectories, written as sensitivity.json, sensitivity.md and one
figure per metric (μ* against σ, and the effects as a tornado).

An elementary effect is the metric's change when one factor moves one step of the design, per the factor's whole
range (SALib's convention: moving a factor over [low, high] would change the metric by about μ if the effect were
linear). μ* (the mean of the effects' absolute values) ranks the factors; σ (their spread) is large where the
effect depends on the other factors or is non-linear, and it also holds the metric's own trial-to-trial noise.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pih.config.sensitivity import Design, SensitivitySpec, point_name
from pih.report.figure_file import COLOURS, DOUBLE_COLUMN, FigureFile, new_figure, save_figure
from pih.report.sensitivity_metrics import CONFIDENCE, RESAMPLES, default_value, metrics_of, point_values
from pih.report.view import RunView
from pih.rows import finite_or_null, strict_json


@dataclass(frozen=True)
class Effect:
    """One factor's Morris measures for one metric, each with its bootstrap interval."""

    factor: str
    mu: float
    mu_ci: tuple[float, float]
    mu_star: float
    mu_star_ci: tuple[float, float]
    sigma: float
    sigma_ci: tuple[float, float]

    @property
    def direction(self) -> str:
        """`raises` or `lowers` where μ's interval excludes zero, else `either way`."""
        low, high = self.mu_ci
        return "raises" if low > 0 else "lowers" if high < 0 else "either way"


@dataclass(frozen=True)
class Reach:
    """Where the paper's figure would be reached: the most influential factor's value, from a linear fit of the
    metric over the design's points with the other factors at pih's values."""

    factor: str
    value: float
    inside: bool  # within the factor's range, judged plausible before the run


@dataclass(frozen=True)
class Screening:
    """One metric over the design's points and, where it is defined at every point, its factors' effects (most
    influential first); pih's value at its own settings with its interval; the paper's figure, printed beside."""

    metric: str
    values: list[float | None]
    effects: list[Effect]
    default: float | None = None
    default_ci: tuple[float, float] | None = None
    paper: float | None = None
    reach: Reach | None = None

    @property
    def undefined(self) -> int:
        return sum(v is None for v in self.values)

    @property
    def constant(self) -> bool:
        """The same value at every point: no factor moved it (a success rate of 1 everywhere)."""
        return not self.undefined and len(set(self.values)) == 1


def screen(design: Design, values: list[float | None], *, seed: int, resamples: int = RESAMPLES) -> list[Effect]:
    """μ, μ* and σ of every factor (SALib), each with a percentile interval from resampling whole trajectories;
    most influential (largest μ*) first. Empty when the metric is undefined at some point."""
    from SALib.analyze import morris

    if any(v is None for v in values):
        return []
    y = np.asarray(values, dtype=float)
    x = design.coordinates
    problem, levels = design.problem(), design.spec.levels

    def measures(rows: np.ndarray) -> np.ndarray:
        found = morris.analyze(problem, x[rows], y[rows], num_resamples=2, num_levels=levels, seed=seed)
        return np.vstack([np.asarray(found[k], dtype=float) for k in ("mu", "mu_star", "sigma")])

    size = len(design.factors) + 1
    trajectories = design.points // size
    estimate = measures(np.arange(design.points))
    rng = np.random.default_rng(seed)
    draws = np.empty((resamples, *estimate.shape))
    for b in range(resamples):
        picked = rng.integers(0, trajectories, trajectories)
        draws[b] = measures((picked[:, None] * size + np.arange(size)).ravel())
    tail = (1 - CONFIDENCE) / 2 * 100
    low, high = np.nanpercentile(draws, tail, axis=0), np.nanpercentile(draws, 100 - tail, axis=0)
    effects = [
        Effect(f.label, *[v for k in range(3) for v in (float(estimate[k, i]), (float(low[k, i]), float(high[k, i])))])
        for i, f in enumerate(design.factors)
    ]
    return sorted(effects, key=lambda e: -e.mu_star)


def reach(design: Design, values: list[float | None], target: float, defaults: list[float],
          factor: str) -> Reach | None:  # fmt: skip
    """The value of `factor` at which a linear fit of the metric over the design's points (in each factor's
    `bounds` units) passes `target` with every other factor at pih's value; None where the fit is flat in it."""
    if any(v is None for v in values):
        return None
    index = [f.label for f in design.factors].index(factor)
    x = np.column_stack([np.ones(design.points), design.coordinates])
    coef, *_ = np.linalg.lstsq(x, np.asarray(values, dtype=float), rcond=None)
    slope = float(coef[1 + index])
    low, high = design.factors[index].bounds()
    if abs(slope * (high - low)) < 1e-9 * max(1.0, float(np.ptp(values))):  # flat in it, up to rounding
        return None
    at = [f.coordinate(d) for f, d in zip(design.factors, defaults, strict=True)]
    rest = float(coef[0]) + sum(float(coef[1 + i]) * at[i] for i in range(len(at)) if i != index)
    spec = design.factors[index]
    coordinate = (target - rest) / slope
    if spec.scale == "log" and abs(coordinate) > 300:  # a power of ten no float holds: far outside any range
        return Reach(factor, math.inf if coordinate > 0 else 0.0, False)
    return Reach(factor, spec.value(coordinate), low <= coordinate <= high)


def hinge_sentence(screening: Screening) -> str:
    """One line a reader takes away: the factor it hinges on most, by how much and which way, and the next."""
    if screening.undefined:
        return (f"is not screened: undefined at {screening.undefined} of {len(screening.values)} points "
                "(no successes to time, or no rows)")  # fmt: skip
    if screening.constant:
        return f"does not move over the screened ranges: {_number(float(screening.values[0] or 0))} at every point"
    top = screening.effects[0]
    way = {"raises": "raising it raises the metric", "lowers": "raising it lowers the metric",
           "either way": "its sign not settled"}[top.direction]  # fmt: skip
    line = (f"hinges most on **{top.factor}** (μ* {_number(top.mu_star)} {_interval(top.mu_star_ci)} over its "
            f"range; {way})")  # fmt: skip
    if len(screening.effects) > 1:
        second = screening.effects[1]
        line += f", then {second.factor} (μ* {_number(second.mu_star)})"
    return line


def standing_sentence(screening: Screening, trials: int) -> str:
    """pih's value at its own settings, the paper's figure, and where the paper's would be reached."""
    if screening.default is None:
        line = "At pih's own values it has no value (no successes to time, or no rows)."
    else:
        interval = f" {_interval(screening.default_ci)}" if screening.default_ci else ""
        line = f"At pih's own values: {_number(screening.default)}{interval} on the first {trials} starts."
    if screening.paper is None:
        return line
    line += f" The paper's: {_number(screening.paper)}."
    if screening.undefined:
        return line
    if screening.default_ci and screening.default_ci[0] <= screening.paper <= screening.default_ci[1]:
        return line + " It lies inside pih's interval: nothing to reach."
    if screening.reach is None:
        return line + " No screened factor moves a linear fit of it to the paper's figure."
    r = screening.reach
    where = "inside the range judged plausible" if r.inside else "outside the range judged plausible"
    return (
        line + f" A linear fit over the screening's points, the other factors at pih's values, reaches it at "
        f"{r.factor} ≈ {_number(r.value)}: {where} (a hypothesis until a campaign at that value tests it)."
    )


def _number(value: float) -> str:
    return "–" if not math.isfinite(value) else f"{value:.3g}"


def _interval(pair: tuple[float, float]) -> str:
    return f"[{_number(pair[0])}, {_number(pair[1])}]"


def markdown(campaign: str, spec: SensitivitySpec, design: Design, defaults: list[float],
             screenings: list[Screening], figures: dict[str, FigureFile], *, factors_file: str) -> str:  # fmt: skip
    """sensitivity.md: the factors with their ranges and reasons, then per metric what it hinges on."""
    lines = [
        f"# Sensitivity of {campaign}",
        "",
        f"Morris elementary effects (SALib) from `{factors_file}`: {spec.trajectories} trajectories through "
        f"{spec.levels} levels of {len(spec.factors)} factors, {design.points} points, each run on the campaign's "
        f"first {spec.trials} starts (the same starts at every point). μ is the mean change of the metric when a "
        "factor moves over its whole range, the others held; μ* the mean of its absolute value (the ranking); σ "
        "the effects' spread (interaction, non-linearity and the metric's own trial-to-trial noise). Intervals: "
        f"{CONFIDENCE:.0%} bootstrap over the trajectories.",
        "",
        "| factor | key | pih's value | range | why this range |",
        "|---|---|---|---|---|",
    ]
    for factor, default in zip(spec.factors, defaults, strict=True):
        scale = " (log)" if factor.scale == "log" else ""
        lines.append(f"| {factor.label} | `{factor.key}` | {default:g} | {factor.low:g} – {factor.high:g}{scale} | "
                     f"{' '.join(factor.reason.split())} |")  # fmt: skip
    lines += ["", "## What this result hinges on", ""]
    for screening in screenings:
        lines += [f"### {screening.metric}", "", f"The metric {hinge_sentence(screening)}.", ""]
        lines += [standing_sentence(screening, spec.trials), ""]
        defined = [v for v in screening.values if v is not None]
        if defined and not screening.constant:
            lines += [f"Over the points it runs from {_number(min(defined))} to {_number(max(defined))}.", ""]
        if screening.effects and not screening.constant:
            lines += ["| factor | μ* | μ | σ | direction |", "|---|---|---|---|---|"]
            for e in screening.effects:
                lines.append(
                    f"| {e.factor} | {_number(e.mu_star)} {_interval(e.mu_star_ci)} | {_number(e.mu)} "
                    f"{_interval(e.mu_ci)} | {_number(e.sigma)} {_interval(e.sigma_ci)} | {e.direction} |"
                )
            lines.append("")
        if screening.metric in figures:
            figure = figures[screening.metric]
            lines += [f"![{figure.caption}](figures/{figure.name})", "", f"*{figure.caption}*", ""]
    return "\n".join(lines).rstrip() + "\n"


def figure(screening: Screening, target: Path) -> FigureFile:
    """μ* against σ (each factor a labelled point, the 1:1 line for reference) beside the signed effects μ with
    their intervals, most influential at the top."""
    effects = screening.effects
    fig = new_figure(DOUBLE_COLUMN, 0.9 + 0.28 * max(4, len(effects)))
    scatter, tornado = fig.subplots(1, 2, width_ratios=[1, 1.3])
    colours = list(COLOURS.values())
    for i, e in enumerate(effects):
        scatter.errorbar(e.mu_star, e.sigma, xerr=_bar(e.mu_star, e.mu_star_ci), yerr=_bar(e.sigma, e.sigma_ci),
                         fmt="o", color=colours[i % len(colours)], label=e.factor, capsize=2)  # fmt: skip
    top = max([e.mu_star_ci[1] for e in effects] + [e.sigma_ci[1] for e in effects] + [1e-12])
    scatter.plot([0, top], [0, top], color=COLOURS["grey"], linewidth=0.6, linestyle="--")
    scatter.set_xlim(-0.06 * top, top * 1.08)  # below zero, so the axes' zero labels do not meet at the corner
    scatter.set_ylim(-0.06 * top, top * 1.08)
    scatter.set_xlabel("μ* (mean |effect| over its range)")
    scatter.set_ylabel("σ (spread of effects)")
    names = [e.factor for e in effects][::-1]
    mus = [e.mu for e in effects][::-1]
    errors = np.array([_bar(e.mu, e.mu_ci) for e in effects][::-1]).reshape(-1, 2).T
    bar_colours = [colours[i % len(colours)] for i in range(len(effects))][::-1]  # each factor's colour, as left
    tornado.barh(names, mus, xerr=errors, color=bar_colours, capsize=2)
    tornado.axvline(0, color=COLOURS["black"], linewidth=0.6)
    tornado.set_xlabel("μ (signed mean effect)")
    fig.legend(*scatter.get_legend_handles_labels(), loc="outside right upper", fontsize="small")
    caption = (f"What {screening.metric} hinges on (Morris screening). Left: μ* against σ per factor, "
               "95 % bootstrap intervals; a point far right matters most, one above the dashed line acts through "
               "interactions or noise. Right: the signed mean effect over each factor's range.")  # fmt: skip
    return save_figure(fig, target, caption)


def _bar(centre: float, interval: tuple[float, float]) -> list[list[float]]:
    return [[max(0.0, centre - interval[0])], [max(0.0, interval[1] - centre)]]


def report_data(campaign: str, spec: SensitivitySpec, design: Design, defaults: list[float],
                screenings: list[Screening], *, factors_file: str, run: str) -> dict[str, Any]:  # fmt: skip
    """sensitivity.json: the design, every metric's values per point and its effects."""
    method = {
        "name": "morris",
        "library": "SALib",
        "trajectories": spec.trajectories,
        "levels": spec.levels,
        "seed": spec.seed,
        "trials": spec.trials,
        "bootstrap_resamples": RESAMPLES,
        "confidence": CONFIDENCE,
    }
    labels = [f.label for f in spec.factors]
    factors = [{**f.model_dump(mode="json"), "label": f.label, "default": d}
               for f, d in zip(spec.factors, defaults, strict=True)]  # fmt: skip
    points = [{"name": point_name(j), "trajectory": design.trajectory(j),
               "values": dict(zip(labels, design.values(j), strict=True))} for j in range(design.points)]  # fmt: skip
    metrics = {s.metric: {"hinges": hinge_sentence(s), "standing": standing_sentence(s, spec.trials),
                          "values": s.values, "undefined": s.undefined, "default": s.default,
                          "default_ci": s.default_ci, "paper": s.paper, "reach": asdict(s.reach) if s.reach else None,
                          "effects": [asdict(e) for e in s.effects]} for s in screenings}  # fmt: skip
    return {
        "campaign": campaign,
        "run": run,
        "factors_file": factors_file,
        "method": method,
        "factors": factors,
        "points": points,
        "metrics": metrics,
    }


def screenings_of(view: RunView, spec: SensitivitySpec, design: Design, defaults: list[float],
                  paper: dict[str, dict[str, float]]) -> list[Screening]:  # fmt: skip
    """Every headline metric of the screening run, screened, with pih's value and the paper's figure beside."""
    found = []
    for metric in metrics_of(view, spec, paper):
        values = point_values(view, metric, design)
        effects = screen(design, values, seed=spec.seed)
        default, interval = default_value(view, metric, seed=spec.seed)
        toward = None
        if metric.paper is not None and effects and len(set(values)) > 1:
            toward = reach(design, values, metric.paper, defaults, effects[0].factor)
        found.append(Screening(metric.name, values, effects, default, interval, metric.paper, toward))
    return found


Figures = dict[str, dict[str, float]]  # the paper's figures per arm label (a campaign's reference.strategies)


def paper_figures(reference: dict[str, Any] | None, labels: list[str], variant: str | None) -> Figures:
    """The paper's success rate and mean time per strategy label, from a campaign's reference (keyed by the arm's
    label, `label [variant]` in a sweep): what the screening prints beside pih's values."""
    strategies = (reference or {}).get("strategies") or {}
    found: Figures = {}
    for label in labels:
        figures = strategies.get(f"{label} [{variant}]" if variant else label) or {}
        numbers = {k: float(v) for k, v in figures.items() if k in ("success_rate", "mean_time_s") and v is not None}
        if numbers:
            found[label] = numbers
    return found


def write_sensitivity(folder: Path, view: RunView, spec: SensitivitySpec, design: Design, defaults: list[float], *,
                      factors_file: str, run: str, paper: Figures | None = None) -> Path:  # fmt: skip
    """Screen every metric and write sensitivity.json, sensitivity.md and figures/ into `folder`; the .md path.
    `paper`: the campaign's reference figures by arm label, printed beside pih's."""
    from pih.config.editing import write_atomically
    from pih.rows import label_slug

    campaign = view.campaign["name"].removesuffix(".sensitivity")
    screenings = screenings_of(view, spec, design, defaults, paper or {})
    (folder / "figures").mkdir(parents=True, exist_ok=True)
    figures = {s.metric: figure(s, folder / "figures" / f"sensitivity-{label_slug(s.metric)}")
               for s in screenings if s.effects and not s.constant}  # fmt: skip
    data = report_data(campaign, spec, design, defaults, screenings, factors_file=factors_file, run=run)
    write_atomically(folder / "sensitivity.json", strict_json(finite_or_null(data), indent=1) + "\n")
    text = markdown(campaign, spec, design, defaults, screenings, figures, factors_file=factors_file)
    write_atomically(folder / "sensitivity.md", text)
    return folder / "sensitivity.md"
