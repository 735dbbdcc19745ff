"""Named plugin registries fed by entry points, so built-ins and third-party plugins register the same way."""

from __future__ import annotations

import difflib
from importlib.metadata import entry_points
from typing import Generic, TypeVar

from pih.errors import InputError

T = TypeVar("T")


def close_matches(word: str, choices: list[str]) -> str:
    """A ' (did you mean ...?)' hint for a misspelt name, or '' when nothing is close."""
    found = difflib.get_close_matches(word, choices, n=3, cutoff=0.6)
    return f" (did you mean {', '.join(repr(f) for f in found)}?)" if found else ""


class Registry(Generic[T]):
    """Classes by name: loaded once from the entry-point `group`, plus any registered in-process."""

    def __init__(self, kind: str, group: str) -> None:
        self.kind = kind
        self.group = group
        self._items: dict[str, type[T]] | None = None

    def register(self, cls: type[T]) -> type[T]:
        """Add `cls` under its `name` attribute; a name taken by another class is an error."""
        items = self._loaded()
        name = cls.name  # type: ignore[attr-defined]
        if name in items and items[name] is not cls:
            raise InputError(f"{self.kind} {name!r} is registered twice: by {_where(items[name])} and by {_where(cls)}")
        items[name] = cls
        return cls

    def get(self, name: str) -> type[T]:
        """The class registered as `name`; an unknown name lists the known ones."""
        items = self._loaded()
        if name not in items:
            known = ", ".join(sorted(items)) or "none"
            raise InputError(f"unknown {self.kind} {name!r}{close_matches(name, list(items))}; known: {known}")
        return items[name]

    def names(self) -> list[str]:
        return sorted(self._loaded())

    def reload(self) -> None:
        """Forget what was loaded, so newly installed entry points are seen (used by tests)."""
        self._items = None

    def _loaded(self) -> dict[str, type[T]]:
        if self._items is None:
            self._items = {}
            for ep in entry_points(group=self.group):
                cls = ep.load()
                if getattr(cls, "name", None) != ep.name:
                    raise InputError(
                        f"entry point {ep.name!r} in group {self.group!r} loads {_where(cls)}, "
                        f"whose name is {getattr(cls, 'name', None)!r}"
                    )
                self.register(cls)
        return self._items


def _where(cls: type) -> str:
    return f"{cls.__module__}.{cls.__qualname__}"
