"""The package's layering: no import cycle, counting imports inside functions and package __init__s."""

from __future__ import annotations

import ast
from pathlib import Path

import shadekit

ROOT = Path(shadekit.__file__).parent


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _graph() -> dict[str, set[str]]:
    modules = {_module_name(p): p for p in ROOT.rglob("*.py")}
    graph = {name: set() for name in modules}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text())):
            targets = []
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                    base = ".".join(anchor + ([base] if base else []))
                targets = [base] + [f"{base}.{alias.name}" for alias in node.names]
            for target in targets:
                # Importing a.b.c runs a/__init__ and a/b/__init__ first: edges to every parent.
                pieces = target.split(".")
                for end in range(1, len(pieces) + 1):
                    candidate = ".".join(pieces[:end])
                    if candidate in modules and candidate != name and not name.startswith(candidate + "."):
                        graph[name].add(candidate)
    return graph


def _cycle(graph):
    state, stack = {}, []

    def visit(node):
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt)
                if found:
                    return found
        state[node] = 2
        stack.pop()
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def test_shadekit_has_no_import_cycle():
    graph = _graph()
    assert "shadekit.pipeline" in graph and "shadekit.plan" in graph["shadekit.pipeline"]
    assert _cycle(graph) is None, " -> ".join(_cycle(graph))


def test_the_cycle_finder_finds_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]


def test_passes_never_import_render_or_the_planner_above_them():
    graph = _graph()
    below = [name for name in graph if name.startswith(("shadekit.raster", "shadekit.shading", "shadekit.shadows",
                                                        "shadekit.transparency", "shadekit.lighting",
                                                        "shadekit.geometry"))]
    for name in below:
        assert "shadekit.pipeline" not in graph[name], name
        assert "shadekit.plan" not in graph[name], name
