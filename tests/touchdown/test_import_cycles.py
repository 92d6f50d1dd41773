"""No import cycle among the touchdown modules (issue 23 section 2), read from the source with ``ast``.

Every import counts, at module level and inside functions (a deferred import only hides a cycle
from Python's loader, not from a reader). ``simulate`` (the compiled engine's driver) and
``drake_engine`` imported each other until the engine dispatch moved to ``engines``; the kernel
split out of ``simulate`` (``kernel``) must not bring the cycle back.
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "landsafe"


def module_name(path: Path, root: Path) -> str:
    """Dotted name of the module at ``path`` in the package tree rooted at ``root`` (``root.name``)."""
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph(root: Path) -> dict[str, set[str]]:
    """Module -> the modules of the same package tree it imports, anywhere in its body.

    ``from a.b import c`` is an edge to ``a.b.c`` when that is a module of the tree, else to ``a.b``;
    relative imports are resolved against the importing module."""
    files = {module_name(p, root): p for p in root.rglob("*.py")}
    graph: dict[str, set[str]] = {name: set() for name in files}
    for name, path in files.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    anchor = package.split(".")[:len(package.split(".")) - node.level + 1]
                    base = ".".join(anchor + ([base] if base else []))
                targets = [f"{base}.{alias.name}" if f"{base}.{alias.name}" in files else base
                           for alias in node.names]
            else:
                continue
            graph[name].update(t for t in targets if t in files and t != name)
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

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
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_the_finder_sees_a_cycle_through_a_deferred_import(tmp_path):
    """A two-module cycle closed by an import inside a function, and a relative import, are found."""
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "driver.py").write_text("from pkg.types import Result\n")
    (pkg / "types.py").write_text("def run():\n    from .driver import go\n")
    (pkg / "leaf.py").write_text("import pkg.types\n")
    graph = import_graph(pkg)
    assert graph["pkg.types"] == {"pkg.driver"} and graph["pkg.leaf"] == {"pkg.types"}
    assert cycles(graph) == [["pkg.driver", "pkg.types"]]


def test_touchdown_modules_import_no_cycle():
    """No cycle among landsafe.touchdown's modules; the engines, the driver and the kernel in particular."""
    graph = import_graph(PACKAGE)
    touchdown = {m: {t for t in deps if t.startswith("landsafe.touchdown")}
                 for m, deps in graph.items() if m.startswith("landsafe.touchdown")}
    assert cycles(touchdown) == []
    # the layering the split set up: dispatch above both engines, the kernel below the driver
    assert "landsafe.touchdown.drake_engine" in graph["landsafe.touchdown.engines"]
    assert "landsafe.touchdown.simulate" in graph["landsafe.touchdown.drake_engine"]
    assert "landsafe.touchdown.kernel" in graph["landsafe.touchdown.simulate"]
    for module in ("kernel", "simulate", "drake_engine"):
        assert "landsafe.touchdown.engines" not in graph[f"landsafe.touchdown.{module}"], module
