"""Validation errors as users read them: 'file:line: key.path: message (got value)', with close key names."""

from __future__ import annotations

from typing import Annotated, Any, Union, get_args, get_origin

from pydantic import BaseModel, ValidationError

from pih.config.samplers import UNION_TAGS
from pih.config.source import Document
from pih.registry import close_matches


def key_path(path: tuple[Any, ...]) -> str:
    """('strategies', 0, 'params') -> 'strategies[0].params'."""
    return ".".join(f"[{k}]" if isinstance(k, int) else str(k) for k in path).replace(".[", "[")


def describe_validation_error(
    err: ValidationError, doc: Document, model: type[BaseModel], prefix: tuple[Any, ...] = ()
) -> str:
    """One line per problem: 'file:line: key.path: message (got value)', with close matches for keys."""
    lines = []
    for item in err.errors():
        loc = prefix + tuple(item["loc"])
        path = _data_path(doc.data, loc)
        dotted = key_path(path)
        message = item["msg"].removeprefix("Value error, ")
        if item["type"] == "extra_forbidden":
            owner = _model_at(model, loc[len(prefix) : -1]) if len(loc) > len(prefix) else model
            fields = list(owner.model_fields) if owner else []
            message = f"unknown key {path[-1]!r}{close_matches(str(path[-1]), fields)}"
            if fields:
                message += f"; allowed: {', '.join(fields)}"
        elif item["type"] == "missing":
            message = "required key is missing"
        elif not isinstance(item["input"], dict | list):
            message += f" (got {item['input']!r})"
        lines.append(f"{doc.locate(path)}: {dotted or '<top>'}: {message}")
    return "\n".join(lines)


def _data_path(data: Any, loc: tuple[Any, ...]) -> tuple[Any, ...]:
    """Pydantic's error location without union tags: the key path as it stands in the YAML."""
    path: list[Any] = []
    for key in loc:
        present = (isinstance(data, dict) and key in data) or (
            isinstance(data, list) and isinstance(key, int) and key < len(data)
        )
        if present:
            data = data[key]
        elif key in UNION_TAGS:
            continue
        else:
            data = None
        path.append(key)
    return tuple(path)


def _model_at(model: Any, loc: tuple[Any, ...]) -> type[BaseModel] | None:
    """The pydantic model class that owns the last key of `loc`, for suggesting close key names."""
    current: Any = model
    for key in loc:
        current = _unwrap(current, key)
        if current is None:
            return None
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def _unwrap(annotation: Any, key: Any) -> Any:
    while get_origin(annotation) is Annotated:
        annotation = get_args(annotation)[0]
    origin = get_origin(annotation)
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        if key in annotation.model_fields:
            return annotation.model_fields[key].annotation
        return None
    if origin in (list, tuple) and isinstance(key, int):
        return get_args(annotation)[0]
    if origin is dict:
        return get_args(annotation)[1]
    if origin is Union or str(origin) == "<class 'types.UnionType'>":
        for arg in get_args(annotation):
            while get_origin(arg) is Annotated:
                arg = get_args(arg)[0]
            if isinstance(arg, type) and issubclass(arg, BaseModel):
                kind = arg.model_fields.get("kind")
                if kind is not None and key in get_args(kind.annotation):
                    return arg
        models = [a for a in get_args(annotation) if isinstance(a, type) and issubclass(a, BaseModel)]
        return _unwrap(models[0], key) if len(models) == 1 else None
    return None
