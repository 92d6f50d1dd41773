"""No import cycle in ``landsafe/`` (issue 23): every ``import`` statement, at module level and
inside functions alike, read from the source with ``ast``. A cycle hidden behind a late import
still ties the modules together; the layer rule of docs/architecture.md wants none.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from workflow_helpers import REPO

#: Cycles left on purpose, each with the date it was allowed and why (none since the
#: simulate.py kernel / driver split of issue 23 broke the last one, simulate <-> drake_engine).
ALLOWED: dict[frozenset[str], str] = {}


def module_names(root: Path, package: str) -> dict[str, Path]:
    """Dotted module name -> file of every module of ``package`` under ``root``."""
    out = {}
    for path in (root / package).rglob("*.py"):
        parts = list(path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def import_graph(root: Path, package: str) -> dict[str, set[str]]:
    """Module -> the package's modules it imports (``from p import name`` counts as an import of
    the submodule ``p.name`` when there is one, else of ``p``); relative imports resolved."""
    modules = module_names(root, package)

    def owner(name: str) -> str | None:
        while name and name not in modules:
            name = name.rpartition(".")[0]
        return name or None

    graph: dict[str, set[str]] = {m: set() for m in modules}
    for mod, path in modules.items():
        is_package = path.name == "__init__.py"
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    here = mod.split(".") if is_package else mod.split(".")[:-1]
                    here = here[:len(here) - (node.level - 1)]
                    base = ".".join(here + ([node.module] if node.module else []))
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names]
            for target in targets:
                dep = owner(target)
                if dep is not None and dep != mod:
                    graph[mod].add(dep)
    return graph


def cycles(graph: dict[str, set[str]]) -> list[frozenset[str]]:
    """The strongly connected components of more than one module (Tarjan), i.e. the cycles."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[frozenset[str]] = []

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
            component = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(frozenset(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_no_import_cycle_in_landsafe():
    found = cycles(import_graph(REPO, "landsafe"))
    unexpected = [sorted(c) for c in found if c not in ALLOWED]
    assert not unexpected, f"import cycles in landsafe/: {unexpected}"


def test_allowed_cycles_are_still_there():
    # an entry whose cycle is gone must go too, or it would silently allow the cycle again
    found = set(cycles(import_graph(REPO, "landsafe")))
    assert not [sorted(c) for c in ALLOWED if c not in found]


def _package(tmp_path: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        path = tmp_path / "pkg" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return tmp_path


@pytest.mark.parametrize("a_imports", [
    "from pkg.b import f\n",                          # module level
    "def g():\n    from pkg.b import f\n",            # inside a function
    "from . import b\n",                              # relative, the submodule
    "import pkg.b\n",
])
def test_the_detector_sees_a_two_module_cycle(tmp_path, a_imports):
    root = _package(tmp_path, {"__init__.py": "", "a.py": a_imports, "b.py": "from pkg.a import g\n",
                               "c.py": "from pkg.a import g\n"})
    assert cycles(import_graph(root, "pkg")) == [frozenset({"pkg.a", "pkg.b"})]


def test_the_detector_sees_a_cycle_through_a_subpackage(tmp_path):
    root = _package(tmp_path, {"__init__.py": "", "sub/__init__.py": "from .x import f\n",
                               "sub/x.py": "from ..y import h\n", "y.py": "from pkg.sub import f\n"})
    assert cycles(import_graph(root, "pkg")) == [frozenset({"pkg.sub", "pkg.sub.x", "pkg.y"})]


def test_a_chain_is_no_cycle(tmp_path):
    root = _package(tmp_path, {"__init__.py": "", "a.py": "from pkg.b import f\n", "b.py": "import numpy\n"})
    assert cycles(import_graph(root, "pkg")) == []


def test_touchdown_engine_layering():
    """The split of issue 23: the dispatch above both engines, the kernel below the driver, and no
    engine importing the dispatch back (which would bring the simulate <-> drake_engine cycle back)."""
    graph = import_graph(REPO, "landsafe")
    td = "landsafe.touchdown."
    assert {td + "drake_engine", td + "simulate"} <= graph[td + "engines"]
    assert td + "simulate" in graph[td + "drake_engine"]
    assert td + "kernel" in graph[td + "simulate"]
    for module in ("kernel", "simulate", "drake_engine"):
        assert td + "engines" not in graph[td + module], module
