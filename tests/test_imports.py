"""No import circles between parafsi's modules.

Every ``import`` of every module (top-level and inside functions) is an edge to the module
that defines the imported name (a name taken from a package's ``__init__`` counts as an
edge to the submodule that defines it). The graph must have no cycle: a module that needs
another's name at call time is as entangled as one that needs it at import time.
"""

from __future__ import annotations

import ast
import importlib
import importlib.util
import inspect
import pkgutil
from pathlib import Path

import parafsi

ROOT = Path(parafsi.__file__).parent


def _modules() -> dict[str, Path]:
    mods = {"parafsi": ROOT / "__init__.py"}
    for m in pkgutil.walk_packages(parafsi.__path__, "parafsi."):
        mods[m.name] = Path(importlib.util.find_spec(m.name).origin)   # never runs __main__
    return mods


def _defining_module(package: str, name: str, mods: dict[str, Path]) -> str:
    if f"{package}.{name}" in mods:
        return f"{package}.{name}"
    obj = getattr(importlib.import_module(package), name, None)
    owner = getattr(obj, "__module__", None) if (inspect.isclass(obj)
                                                 or inspect.isfunction(obj)) else None
    return owner if owner in mods else package


def _edges(name: str, path: Path, mods: dict[str, Path]) -> set[str]:
    is_pkg = path.name == "__init__.py"
    package = name if is_pkg else name.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target not in mods:
                continue
            for alias in node.names:
                out.add(_defining_module(target, alias.name, mods)
                        if mods[target].name == "__init__.py" else target)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name in mods)
    out.discard(name)
    return out


def test_no_import_cycles():
    mods = _modules()
    graph = {n: _edges(n, p, mods) for n, p in mods.items()}
    # A package's __init__ re-exporting its children is not a dependency of the children.
    for n, p in mods.items():
        if p.name == "__init__.py":
            graph[n] = {t for t in graph[n] if not t.startswith(n + ".")}
    state: dict[str, int] = {}
    cycles: list[list[str]] = []

    def visit(n: str, stack: list[str]) -> None:
        state[n] = 1
        stack.append(n)
        for t in sorted(graph.get(n, ())):
            if state.get(t) == 1:
                cycles.append([*stack[stack.index(t):], t])
            elif t not in state:
                visit(t, stack)
        stack.pop()
        state[n] = 2

    for n in sorted(graph):
        if n not in state:
            visit(n, [])
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c) for c in cycles)


def test_the_two_former_circles_are_gone():
    mods = _modules()
    assert "parafsi.dynamics._table_adapter" not in mods
    assert "parafsi.surrogate.report" not in _edges("parafsi.surrogate.plots",
                                                    mods["parafsi.surrogate.plots"], mods)
