"""What every spec model shares: closed, frozen and strictly typed; and the helpers built on that.

Strict typing means a YAML `true` is not 1.0 and `"0.09"` is not 0.09: numbers must be numbers and booleans
booleans (an integer is still a valid float). Every float is finite: YAML's `.nan` and `.inf` are refused with
their line, since no campaign, scenario, strategy or robot quantity is meaningfully infinite (a key that ever
needs one says so with `Field(allow_inf_nan=True)`). YAML has no tuples, so tuple fields take lists
(`AsTuple`).
"""

from __future__ import annotations

import hashlib
import json
from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field


class Strict(BaseModel):
    """Base of every spec: unknown keys are errors, types are not coerced, floats are finite, specs are immutable
    once loaded."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


def _list_to_tuple(value: Any) -> Any:
    return tuple(value) if isinstance(value, list) else value


AsTuple = BeforeValidator(_list_to_tuple)
"""Put on a tuple field (`Annotated[tuple[float, float], AsTuple]`) so a YAML or JSON list fills it."""

Pair = Annotated[tuple[float, float], AsTuple]
Vector3 = Annotated[tuple[float, float, float], AsTuple]


class ModelFile:
    """Marks a `str` field as a file in the project's models folder: `Annotated[str, ModelFile()]`.

    `pih.load` resolves a relative value against the models folder (`--models`, `$PIH_MODELS`, else the
    project's `models/`), so the resolved spec, the manifest and a replay all name the same file.
    """

    def __repr__(self) -> str:
        return "ModelFile()"


def added_key(default: Any) -> Any:
    """The field default of a key added to a spec after specs were first hashed: left out of the dump while it holds
    `default`, so a spec that does not state it keeps the hash its model cards and run directories recorded."""
    return Field(default=default, exclude_if=lambda value: value == default)


def deep_merge(base: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    """`base` with `overrides` merged in, mapping by mapping; any other value replaces."""
    merged = dict(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = deep_merge(merged[key], value)
        else:
            merged[key] = value
    return merged


def spec_hash(spec: BaseModel) -> str:
    """SHA-256 of a spec's JSON form: what resume and model cards compare."""
    text = json.dumps(spec.model_dump(mode="json"), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def changed_keys(before: Any, after: Any, path: str = "") -> list[str]:
    """'key.path: old → new' for every leaf that differs between two JSON-like trees (two campaigns' dumps: what
    `--resume`, `pih check` and `pih compare` say when a run is not of the campaign at hand)."""
    if isinstance(before, dict) and isinstance(after, dict):
        out = []
        for key in sorted(before.keys() | after.keys(), key=str):
            out += changed_keys(before.get(key), after.get(key), f"{path}.{key}" if path else str(key))
        return out
    if isinstance(before, list) and isinstance(after, list) and len(before) == len(after):
        return [
            c for i, (b, a) in enumerate(zip(before, after, strict=True)) for c in changed_keys(b, a, f"{path}[{i}]")
        ]
    return [] if before == after else [f"{path}: {_short(before)} → {_short(after)}"]


def _short(value: Any) -> str:
    text = "(none)" if value is None else repr(value)
    return text if len(text) <= 40 else text[:37] + "..."
