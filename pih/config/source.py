"""YAML read with its source lines: one file's data and node tree, and a resolved document's origins.

Every message about bad input names the file and line that wrote the bad key, so the node tree is kept
beside the data. Reading refuses, before anything else looks at the data, a duplicate key, and a document
that aliases expand beyond `MAX_NODES` (nine levels of nine aliases would otherwise expand to 387 million
nodes in whatever walks the data next).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from pih.errors import InputError

MAX_NODES = 100_000  # a shipped campaign with all its fragments is about 300


@dataclass
class Source:
    """Where a subtree of the resolved document was written: its file and its YAML node."""

    path: Path
    node: yaml.Node | None


@dataclass
class Document:
    """A resolved document and, for each key path, the sources that wrote it (longest prefix wins)."""

    data: Any
    sources: dict[tuple[Any, ...], list[Source]] = field(default_factory=dict)

    def locate(self, path: tuple[Any, ...]) -> str:
        """'file:line' of the deepest source that holds `path` (overrides come before fragments)."""
        for cut in range(len(path), -1, -1):
            for src in self.sources.get(path[:cut], []):
                line = line_of(src.node, path[cut:])
                if line is not None:
                    return f"{src.path}:{line}"
        return str(self.sources[()][0].path)

    @property
    def root(self) -> Path:
        """The file the document was read from."""
        return self.sources[()][0].path


def read_yaml(path: Path) -> tuple[Any, yaml.Node | None]:
    """The data and node tree of one YAML file; a missing file, bad syntax, a duplicate key or an alias bomb
    is an InputError."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise InputError(f"{path}: file not found") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a folder, not a YAML file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read ({getattr(exc, 'strerror', None) or exc})") from None
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        _check_tree(path, node)
        data = loader.construct_document(node) if node is not None else None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark else str(path)
        raise InputError(f"{where}: YAML syntax error: {exc.problem or exc}") from None
    except yaml.YAMLError as exc:
        raise InputError(f"{path}: YAML error: {exc}") from None
    finally:
        loader.dispose()
    return data, node


def _check_tree(path: Path, root: yaml.Node | None) -> None:
    """Refuse duplicate keys, recursive aliases and an expansion past MAX_NODES; each node is visited once."""
    sizes: dict[int, int] = {}
    open_nodes: set[int] = set()

    def size(node: yaml.Node) -> int:
        key = id(node)
        if key in sizes:
            return sizes[key]
        if key in open_nodes:
            raise InputError(f"{path}:{node.start_mark.line + 1}: an alias refers to the node that contains it")
        open_nodes.add(key)
        total = 1
        if isinstance(node, yaml.MappingNode):
            seen: set[Any] = set()
            for k, v in node.value:
                name = k.value if isinstance(k, yaml.ScalarNode) else id(k)
                if name in seen:
                    raise InputError(f"{path}:{k.start_mark.line + 1}: key {k.value!r} appears twice")
                seen.add(name)
                total += size(k) + size(v)
        elif isinstance(node, yaml.SequenceNode):
            total += sum(size(item) for item in node.value)
        open_nodes.discard(key)
        sizes[key] = total
        if total > MAX_NODES:
            raise InputError(
                f"{path}: the document expands to more than {MAX_NODES:,} nodes through its aliases "
                "(an alias bomb?); write the values out or use fragments from configs/"
            )
        return total

    if root is not None:
        try:
            size(root)
        except RecursionError:
            raise InputError(f"{path}: the document is nested too deeply") from None


def line_of(node: yaml.Node | None, path: tuple[Any, ...]) -> int | None:
    """1-based line of the node at `path` below `node`, or None if the file does not hold that path."""
    found = subnode(node, path)
    return found.start_mark.line + 1 if found is not None else None


def subnode(node: yaml.Node | None, path: tuple[Any, ...]) -> yaml.Node | None:
    """The YAML node at key path `path` below `node` (None where the path leaves the tree)."""
    for key in path:
        if isinstance(node, yaml.MappingNode):
            node = next((v for k, v in node.value if k.value == str(key)), None)
        elif isinstance(node, yaml.SequenceNode) and isinstance(key, int) and key < len(node.value):
            node = node.value[key]
        else:
            return None
    return node
