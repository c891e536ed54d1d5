"""The package's import graph has no cycle: every module can be read, and loaded, after the ones it imports.

The graph is read from the code (ast): every ``import robocmd.x`` and ``from robocmd(.x) import y``, at module
level or inside a function (a lazy import is still a dependency), and ``from robocmd import X`` of a name that
robocmd/__init__.py's EXPORTS table loads from a module (PEP 562).
"""

from __future__ import annotations

import ast

from conftest import ROOT

PACKAGE = ROOT / "robocmd"


def module_name(path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph() -> dict[str, set[str]]:
    """module -> the project modules it imports (robocmd/__init__ left out: it imports nothing at load)."""
    modules = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    exports = next(ast.literal_eval(n.value) for n in ast.parse((PACKAGE / "__init__.py").read_text()).body
                   if isinstance(n, ast.Assign) and any(getattr(t, "id", "") == "EXPORTS" for t in n.targets))
    graph = {}
    for name, path in modules.items():
        found = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                found |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                for alias in node.names:
                    full = f"{node.module}.{alias.name}"
                    found.add(full if full in modules else exports.get(alias.name, node.module)
                              if node.module == "robocmd" else node.module)
        graph[name] = {m for m in found if m in modules and m not in (name, "robocmd")}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_cycle_finder_finds_a_known_cycle():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_the_package_has_no_import_cycle():
    graph = import_graph()
    assert "robocmd.constrained" in graph["robocmd.guided"]  # the walk sees lazy imports: the check is not vacuous
    assert cycles(graph) == []
