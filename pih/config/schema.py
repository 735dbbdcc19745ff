"""The JSON Schema of a campaign file as users write it, for editors (`pih schema`).

It is `CampaignSpec`'s own schema (so a key added to a model appears here by itself), widened where a campaign
file may name a fragment instead of writing it out (`pih.config.fragments`): `scenario:`, each entry of
`strategies:` and `physics:` inside a scenario take a fragment name (or a `.yaml` path), `{from: name,
...overrides}` (any of the model's keys, none required: they are deep-merged into the fragment), or the
mapping written out. Plugin keys (a strategy's `params`, a scene's `geometry`, a robot's or sensor's keys beside
`kind`) stay free-form: each plugin's `Params` checks them when the campaign loads (`pih validate`).
"""

from __future__ import annotations

import copy
from typing import Any

from pih.config.campaign import CampaignSpec

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"
DEFS = "#/$defs/"
FRAGMENT_NAME = "FragmentName"
# def of the model → the folder of its fragments (what a name or `from:` means there)
REFERABLE = {"ScenarioSpec": "scenarios", "PhysicsSpec": "physics", "StrategySpec": "strategies"}


def campaign_schema() -> dict[str, Any]:
    """The Draft 2020-12 JSON Schema of a campaign file, fragment references included."""
    schema = CampaignSpec.model_json_schema()  # validation mode: what a file may hold, `expect:` included
    defs: dict[str, Any] = schema["$defs"]
    defs[FRAGMENT_NAME] = {
        "type": "string",
        "minLength": 1,
        "description": "A fragment of the project's configs/ by name (`round_60mm`), or a .yaml path relative "
        "to the file that names it.",
    }
    physics = _reference(defs, "PhysicsSpec")
    defs["ScenarioSpec"]["properties"]["physics"] = {"$ref": DEFS + physics}
    schema["properties"]["scenario"] = {"$ref": DEFS + _reference(defs, "ScenarioSpec")}
    schema["properties"]["strategies"]["items"] = {"$ref": DEFS + _reference(defs, "StrategySpec")}
    return {"$schema": SCHEMA_DIALECT, "title": "pih campaign", **{k: v for k, v in schema.items() if k != "title"}}


def _reference(defs: dict[str, Any], name: str) -> str:
    """Add `<Model>Reference`: a fragment name, `{from: name, ...overrides}` or the model written out."""
    folder = REFERABLE[name]
    overrides = copy.deepcopy(defs[_partial(defs, name)])
    overrides["properties"] = {"from": {"$ref": DEFS + FRAGMENT_NAME}, **overrides["properties"]}
    overrides["required"] = ["from"]
    overrides["title"] = f"{name} from a fragment"
    overrides["description"] = (
        f"configs/{folder}/<from>.yaml with these keys deep-merged over it (a mapping merges key by key; any other "
        "value replaces)."
    )
    defs[f"{name}From"] = overrides
    reference = f"{name}Reference"
    defs[reference] = {
        "anyOf": [{"$ref": DEFS + FRAGMENT_NAME}, {"$ref": f"{DEFS}{name}From"}, {"$ref": DEFS + name}],
        "description": f"A fragment name (configs/{folder}/<name>.yaml), {{from: name, ...overrides}}, or the "
        "mapping written out.",
    }
    return reference


def _partial(defs: dict[str, Any], name: str) -> str:
    """The def of `name` with no key required, down through every def it refers to (an override's keys)."""
    if not _requires(defs, name, set()):
        return name
    partial = f"{name}Partial"
    if partial not in defs:
        schema = copy.deepcopy(defs[name])
        schema.pop("required", None)
        defs[partial] = schema  # first, so a def that refers back to it finds it
        defs[partial] = _retarget(defs, schema)
    return partial


def _generated(name: str) -> bool:
    """Whether `name` is a def added here (a reference takes overrides already; it has nothing to make partial)."""
    return name == FRAGMENT_NAME or name.endswith(("Reference", "From"))


def _retarget(defs: dict[str, Any], node: Any) -> Any:
    """`node` with each `$ref` to a def turned into a `$ref` to its partial."""
    if isinstance(node, dict):
        out = {k: _retarget(defs, v) for k, v in node.items() if k != "$ref"}
        if "$ref" in node:
            target = node["$ref"].removeprefix(DEFS)
            out["$ref"] = DEFS + (target if _generated(target) or target not in defs else _partial(defs, target))
        return out
    if isinstance(node, list):
        return [_retarget(defs, v) for v in node]
    return node


def _requires(defs: dict[str, Any], name: str, seen: set[str]) -> bool:
    """Whether the def `name`, or any def it refers to, requires a key."""
    if name in seen or name not in defs or _generated(name):
        return False
    seen.add(name)
    stack: list[Any] = [defs[name]]
    while stack:
        node = stack.pop()
        if isinstance(node, dict):
            if node.get("required"):
                return True
            ref = node.get("$ref")
            if isinstance(ref, str) and _requires(defs, ref.removeprefix(DEFS), seen):
                return True
            stack += list(node.values())
        elif isinstance(node, list):
            stack += node
    return False
