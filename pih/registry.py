"""Named plugin registries fed by entry points, so built-ins and third-party plugins register the same way.

A plugin is loaded (its module imported) only when its name is asked for. Two installed distributions that
offer the same name make that one name ambiguous: asking for it is an InputError naming both, while every
other name stays usable, and `pih list` still shows the rest.
"""

from __future__ import annotations

import difflib
from importlib.metadata import EntryPoint, entry_points
from typing import Generic, TypeVar

from pih.errors import InputError

T = TypeVar("T")


def close_matches(word: str, choices: list[str]) -> str:
    """A ' (did you mean ...?)' hint for a misspelt name, or '' when nothing is close."""
    found = difflib.get_close_matches(word, list(dict.fromkeys(choices)), n=3, cutoff=0.6)
    return f" (did you mean {', '.join(repr(f) for f in found)}?)" if found else ""


class Registry(Generic[T]):
    """Classes by name: the entry points of `group`, plus any registered in-process."""

    def __init__(self, kind: str, group: str) -> None:
        self.kind = kind
        self.group = group
        self._entries: dict[str, list[EntryPoint]] | None = None
        self._classes: dict[str, type[T]] = {}

    def register(self, cls: type[T]) -> type[T]:
        """Add `cls` under its `name` attribute; a name taken by another class is an error."""
        name = cls.name  # type: ignore[attr-defined]
        known = self._classes.get(name)
        offered = self._offers().get(name, [])
        if (known is not None and known is not cls) or (known is None and offered and offered[0].value != _path(cls)):
            other = _where(known) if known is not None else _describe(offered[0])
            raise InputError(f"{self.kind} {name!r} is registered twice: by {other} and by {_where(cls)}")
        self._classes[name] = cls
        return cls

    def get(self, name: str) -> type[T]:
        """The class registered as `name`; an unknown name lists the known ones, an ambiguous one its sources."""
        if name in self._classes:
            return self._classes[name]
        offered = self._offers().get(name)
        if not offered:
            known = ", ".join(self.names()) or "none"
            raise InputError(f"unknown {self.kind} {name!r}{close_matches(name, self.names())}; known: {known}")
        if len(offered) > 1:
            raise InputError(
                f"{self.kind} {name!r} is offered by {len(offered)} installed distributions: "
                f"{' and '.join(_describe(ep) for ep in offered)}; uninstall one of them, or rename its entry point"
            )
        entry = offered[0]
        try:
            cls = entry.load()
        except Exception as exc:  # a broken plugin must not take the others down
            raise InputError(
                f"{self.kind} {name!r} ({_describe(entry)}) failed to load: {type(exc).__name__}: {exc}"
            ) from None
        if getattr(cls, "name", None) != name:
            raise InputError(
                f"entry point {name!r} in group {self.group!r} loads {_where(cls)}, whose name is "
                f"{getattr(cls, 'name', None)!r}"
            )
        self._classes[name] = cls
        return cls

    def names(self) -> list[str]:
        """Every name offered or registered (ambiguous ones included), sorted."""
        return sorted(set(self._offers()) | set(self._classes))

    def ambiguous(self) -> dict[str, str]:
        """Names offered by more than one distribution, each with who offers it."""
        return {
            name: " and ".join(_describe(ep) for ep in offered)
            for name, offered in self._offers().items()
            if len(offered) > 1 and name not in self._classes
        }

    def reload(self) -> None:
        """Forget what was loaded and registered, so newly installed entry points are seen (used by tests)."""
        self._entries = None
        self._classes = {}

    def _offers(self) -> dict[str, list[EntryPoint]]:
        if self._entries is None:
            entries: dict[str, list[EntryPoint]] = {}
            for ep in entry_points(group=self.group):
                same = entries.setdefault(ep.name, [])
                if all(e.value != ep.value for e in same):  # one distribution seen twice on the path is one
                    same.append(ep)
            self._entries = entries
        return self._entries


def _path(cls: type) -> str:
    return f"{cls.__module__}:{cls.__qualname__}"


def _where(cls: type) -> str:
    return f"{cls.__module__}.{cls.__qualname__}"


def _describe(ep: EntryPoint) -> str:
    dist = getattr(ep, "dist", None)
    owner = f"{dist.name} {dist.version}" if dist is not None else "an unnamed distribution"
    return f"{owner} ({ep.value})"
