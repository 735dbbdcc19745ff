"""A Morris screening as a campaign: SALib's design, each of its points one variant of the campaign, and one more
variant, `default`, with every factor at the campaign's own value.

Every point runs the campaign's first `trials` starts, the same at every point, so the elementary effects are
paired; the derived campaign is an ordinary one (executors, a Dask cluster, `--resume`, the manifest), named
`<campaign>.sensitivity`. Its hash is fixed by the campaign, the factors file and the code, so a stopped screening
resumes where it stopped.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from pathlib import Path
from typing import Any

from pih.config.base import deep_merge
from pih.config.campaign import CampaignSpec, VariantSpec
from pih.config.sensitivity import DEFAULT_POINT, Design, SensitivitySpec, point_name
from pih.errors import InputError


def screening_campaign(path: Path, spec: SensitivitySpec, design: Design, *, factors_file: Path,
                       configs: Path | None = None, models: Path | None = None) -> CampaignSpec:  # fmt: skip
    """The campaign at `path` with one variant per design point (every plugin check on each), on its first
    `spec.trials` starts; a factor whose key the campaign lacks, or whose range's ends it refuses, is an
    InputError naming the factors file, the factor and the value."""
    from pih.load import load_campaign, load_spec

    campaign = load_campaign(path, configs=configs, models=models)
    chosen = _chosen_variant(campaign, spec, factors_file)
    labels = _chosen_strategies(campaign, spec, factors_file)
    base = _base_values(campaign, chosen, labels)
    for index, factor in enumerate(spec.factors):
        located = f"{factors_file}: factors[{index}].key {factor.key!r}"
        default = _at(base, factor.path, located)
        if not isinstance(default, int | float) or isinstance(default, bool):
            raise InputError(f"{located}: the campaign's value {default!r} is not a number")
        for end in (factor.low, factor.high):
            variant = _variant("check", chosen, _overrides(base, [(factor.path, end)]))
            try:
                load_spec(
                    path,
                    CampaignSpec,
                    configs=configs,
                    models=models,
                    edit=_derived(campaign.name, labels, [variant], trials=1),
                )
            except InputError as exc:
                reason = str(exc).splitlines()[-1].strip()
                raise InputError(f"{located}: {end:g} is refused: {reason}") from None
    variants = [_variant(DEFAULT_POINT, chosen, {})] + [
        _variant(point_name(j), chosen,
                 _overrides(base, [(f.path, v) for f, v in zip(spec.factors, design.values(j), strict=True)]))
        for j in range(design.points)
    ]  # fmt: skip
    return load_spec(
        path,
        CampaignSpec,
        configs=configs,
        models=models,
        edit=_derived(campaign.name, labels, variants, trials=spec.trials),
    )


def _derived(name: str, labels: list[str], variants: list[dict[str, Any]], *,
             trials: int) -> Callable[[dict[str, Any]], None]:  # fmt: skip
    """How the campaign's document becomes the screening's: its chosen strategies, one variant per point, the
    first `trials` starts, no traces, films, paper figures or expectations (the screening is not the paper's
    campaign)."""

    def edit(data: dict[str, Any]) -> None:
        for key in ("reference", "expect", "trace_trials", "video"):
            data.pop(key, None)
        chosen = [s for s in data.get("strategies") or [] if isinstance(s, dict) and _label(s) in labels]
        data.update(name=f"{name}.sensitivity", trials=trials, variants=variants, strategies=chosen)

    return edit


def _label(strategy: dict[str, Any]) -> Any:
    return strategy.get("label") or strategy.get("name")


def default_values(path: Path, spec: SensitivitySpec, *, factors_file: Path, configs: Path | None = None,
                   models: Path | None = None) -> list[float]:  # fmt: skip
    """Each factor's value in the campaign as written (the chosen variant's): pih's default beside the range."""
    from pih.load import load_campaign

    campaign = load_campaign(path, configs=configs, models=models)
    chosen = _chosen_variant(campaign, spec, factors_file)
    base = _base_values(campaign, chosen, _chosen_strategies(campaign, spec, factors_file))
    return [float(_at(base, f.path, f"{factors_file}: factors[{i}].key")) for i, f in enumerate(spec.factors)]


def _chosen_variant(campaign: CampaignSpec, spec: SensitivitySpec, factors_file: Path) -> VariantSpec | None:
    names = [v.name for v in campaign.variants]
    if spec.variant is None:
        if len(names) > 1:
            raise InputError(f"{factors_file}: variant: the campaign {campaign.name!r} has variants "
                             f"({', '.join(map(repr, names))}): name the one to screen")  # fmt: skip
        return campaign.variants[0] if names else None
    if spec.variant not in names:
        known = ", ".join(map(repr, names)) or "none"
        raise InputError(f"{factors_file}: variant {spec.variant!r}: not one of the campaign's variants ({known})")
    return campaign.variants[names.index(spec.variant)]


def _chosen_strategies(campaign: CampaignSpec, spec: SensitivitySpec, factors_file: Path) -> list[str]:
    labels = [s.label for s in campaign.strategies]
    unknown = [x for x in spec.arms if x not in labels]
    if unknown:
        raise InputError(f"{factors_file}: arms: {', '.join(map(repr, unknown))} not among the campaign's "
                         f"strategies ({', '.join(map(repr, labels))})")  # fmt: skip
    return list(spec.arms) or labels


def _base_values(campaign: CampaignSpec, chosen: VariantSpec | None, labels: list[str]) -> dict[str, Any]:
    """The values a factor's key is looked up in: the scenario (its robot's and sensors' params in full), the
    first chosen strategy's params and the initial error, with the chosen variant merged in."""
    from pih.load import arm_records

    single = campaign.model_copy(update={"variants": [chosen] if chosen else []})
    record = next(r for r, arm in zip(arm_records(single), single.arms(), strict=True) if arm.strategy.label in labels)
    arm = next(a for a in single.arms() if a.strategy.label in labels)
    scenario = arm.scenario.model_dump(mode="json")
    scenario["robot"] = {**record["robot_params"], **scenario["robot"]}
    for name, params in record["sensor_params"].items():
        scenario["sensors"][name] = {**params, **scenario["sensors"][name]}
    return {"scenario": scenario, "params": dict(record["params"]),
            "initial_error": arm.initial_error.model_dump(mode="json")}  # fmt: skip


def _at(tree: Any, path: tuple[str, ...], located: str) -> Any:
    node = tree
    for depth, part in enumerate(path):
        if isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        elif isinstance(node, dict) and part in node:
            node = node[part]
        else:
            where = ".".join(path[:depth]) or "the campaign"
            known = f" (keys there: {', '.join(sorted(node))})" if isinstance(node, dict) else ""
            raise InputError(f"{located}: {where} has no {part!r}{known}")
    return node


def _overrides(base: dict[str, Any], settings: list[tuple[tuple[str, ...], float]]) -> dict[str, Any]:
    """Variant overrides that set each path to its value: mappings down to the key, a list copied whole with one
    element replaced (so two factors on one list both hold)."""
    working = copy.deepcopy(base)
    for path, value in settings:
        node = working
        for part in path[:-1]:
            node = node[int(part)] if isinstance(node, list) else node[part]
        if isinstance(node, list):
            node[int(path[-1])] = value
        else:
            node[path[-1]] = value
    overrides: dict[str, Any] = {}
    for path, _ in settings:
        cut = next((i for i, part in enumerate(path) if part.isdigit()), len(path))
        node: Any = working
        for part in path[:cut]:
            node = node[part]
        subtree: Any = node
        for part in reversed(path[:cut]):
            subtree = {part: subtree}
        overrides = deep_merge(overrides, subtree)
    return overrides


def _variant(name: str, chosen: VariantSpec | None, overrides: dict[str, Any]) -> dict[str, Any]:
    """A variant dictionary: the chosen variant's overrides, then the point's."""
    start = chosen.model_dump(mode="json", exclude={"name", "trials"}) if chosen else {}
    merged = deep_merge(start, overrides)
    return {"name": name, **{k: merged[k] for k in ("scenario", "params", "initial_error") if merged.get(k)}}
