"""Fragments: a campaign names reusable pieces from its project's `configs/` instead of copying them.

`scenario: round_60mm` loads `configs/scenarios/round_60mm.yaml`; `scenario: {from: round_60mm, geometry:
{friction: 0.5}}` loads it and overrides a key. The same holds for `physics:` inside a scenario and for each
entry of `strategies:`. A name ending in `.yaml` is a path relative to the file that names it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pih.config.base import deep_merge
from pih.config.messages import key_path
from pih.config.project import FRAGMENT_KINDS, Project
from pih.config.source import Document, Source, read_yaml, subnode
from pih.errors import InputError
from pih.registry import close_matches


class Resolver:
    """Expands fragment references in a spec file into one document, remembering where each part came from."""

    def __init__(self, project: Project) -> None:
        self.project = project
        self.doc = Document(data=None)

    def load(self, path: Path) -> Document:
        data, node = read_yaml(path)
        if not isinstance(data, dict):
            raise InputError(f"{path}: expected a mapping of keys, got {type(data).__name__}")
        self.doc.sources[()] = [Source(path, node)]
        if "scenario" in data:
            data["scenario"] = self._expand("scenario", data["scenario"], ("scenario",), path)
            scenario = data["scenario"]
            if isinstance(scenario, dict) and "physics" in scenario:
                scenario["physics"] = self._expand(
                    "physics", scenario["physics"], ("scenario", "physics"), self._origin(("scenario",))
                )
        if isinstance(data.get("strategies"), list):
            data["strategies"] = [
                self._expand("strategy", item, ("strategies", i), path) for i, item in enumerate(data["strategies"])
            ]
        self.doc.data = data
        return self.doc

    def _origin(self, prefix: tuple[Any, ...]) -> Path:
        return self.doc.sources.get(prefix, self.doc.sources[()])[-1].path

    def _expand(self, kind: str, value: Any, prefix: tuple[Any, ...], referrer: Path) -> Any:
        """A fragment name or {from: name, ...overrides} becomes the merged mapping; other values pass."""
        if isinstance(value, str):
            base, overrides = value, {}
        elif isinstance(value, dict) and "from" in value:
            base, overrides = value["from"], {k: v for k, v in value.items() if k != "from"}
            if not isinstance(base, str):
                where = self.doc.locate((*prefix, "from"))
                raise InputError(f"{where}: {key_path(prefix)}.from: expected a fragment name (got {base!r})")
        else:
            return value
        path = self._fragment_path(kind, base, prefix, referrer)
        data, node = read_yaml(path)
        if not isinstance(data, dict):
            raise InputError(f"{path}: a {kind} fragment must be a mapping of keys")
        root = self.doc.sources[()][0]
        referrer_node = subnode(root.node, prefix) if referrer == root.path else None
        self.doc.sources[prefix] = [Source(referrer, referrer_node), Source(path, node)]
        return deep_merge(data, overrides)

    def _fragment_path(self, kind: str, name: str, prefix: tuple[Any, ...], referrer: Path) -> Path:
        if name.endswith((".yaml", ".yml")):
            path = (referrer.parent / name).resolve()
            if path.is_file():
                return path
        else:
            path = self.project.fragments(kind) / f"{name}.yaml"
            if path.is_file():
                return path
        known = self.project.fragment_names(kind)
        where = self.doc.locate(prefix)
        raise InputError(
            f"{where}: {key_path(prefix)}: unknown {kind} {name!r}{close_matches(name, known)}; "
            f"known in {self.project.configs / FRAGMENT_KINDS[kind]}: {', '.join(known) or 'none'}"
        )
