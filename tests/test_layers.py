"""Imports run one way (DESIGN.md section 1): no cycle, and no lower layer imports a higher one, counting every
import, lazy ones inside functions too."""

from __future__ import annotations

import ast

from tests.conftest import REPO

PACKAGE = REPO / "pih"
LOWER = ("pih.errors", "pih.registry", "pih.seeding", "pih.rows", "pih.config", "pih.store", "pih.sampling",
         "pih.report", "pih.vision", "pih.cards")  # fmt: skip
HIGHER = ("pih.sim", "pih.video", "pih.strategies", "pih.learn", "pih.load", "pih.trial", "pih.run", "pih.api",
          "pih.cli", "pih.bench")  # fmt: skip


def module_imports() -> dict[str, set[str]]:
    """Every pih module and the pih modules it imports."""
    names = {}
    for path in PACKAGE.rglob("*.py"):
        parts = list(path.relative_to(REPO).with_suffix("").parts)
        names[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    graph = {}
    for name, path in names.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        found = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    base = ".".join([*package.split(".")[: len(package.split(".")) - node.level + 1], base])
                targets = [base] + [f"{base}.{a.name}" for a in node.names]
            else:
                continue
            for target in targets:
                while target and target not in names:
                    target = target.rpartition(".")[0]
                if target and target != name and not target.startswith(name + "."):
                    found.add(target)
        graph[name] = found
    return graph


def in_layer(module: str, layer: tuple[str, ...]) -> bool:
    return any(module == p or module.startswith(p + ".") for p in layer)


def test_no_lower_layer_imports_a_higher_one() -> None:
    upward = sorted(
        f"{m} imports {t}"
        for m, ts in module_imports().items()
        if in_layer(m, LOWER)
        for t in ts
        if in_layer(t, HIGHER)
    )
    assert upward == []


def test_no_import_cycle() -> None:
    graph = module_imports()
    state: dict[str, int] = {}
    cycles: list[list[str]] = []

    def visit(node: str, path: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                cycles.append([*path[path.index(nxt) :], nxt])
            elif nxt not in state:
                visit(nxt, [*path, nxt])
        state[node] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module, [module])
    assert cycles == []
