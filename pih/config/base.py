"""What every spec model shares: closed, frozen and strictly typed; and the helpers built on that.

Strict typing means a YAML `true` is not 1.0 and `"0.09"` is not 0.09: numbers must be numbers and booleans
booleans (an integer is still a valid float). YAML has no tuples, so tuple fields take lists (`AsTuple`).
"""

from __future__ import annotations

import hashlib
import json
from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field


class Strict(BaseModel):
    """Base of every spec: unknown keys are errors, types are not coerced, specs are immutable once loaded."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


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
