"""The package's import graph, read from the source with ``ast``: no cycle (imports inside
functions count), no private name taken from another swimrs module, imports deferred into a
function only for a heavy optional dependency (or a swimrs module that loads one at import
time), and no file over 600 lines."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

import swimrs

PACKAGE = Path(swimrs.__file__).resolve().parent
#: Third-party packages an import may be deferred for (slow to import, or optional).
HEAVY = ("matplotlib", "sympy", "mpmath", "dask", "distributed", "pandas", "hypothesis", "tqdm")
MAX_LINES = 600


@dataclass(frozen=True)
class Edge:
    """``source`` imports ``target`` (at ``line``; ``deferred`` inside a function; ``names``
    the names taken with ``from target import ...``)."""

    source: str
    target: str
    line: int
    deferred: bool
    names: tuple[str, ...] = ()


def module_names(root: Path, package: str = "swimrs") -> dict[str, Path]:
    """Every module of the package under ``root``: dotted name -> file."""
    out = {}
    for path in sorted(root.rglob("*.py")):
        parts = list(path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join([package, *parts])] = path
    return out


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports(tree: ast.AST) -> list[tuple[ast.Import | ast.ImportFrom, bool]]:
    """The import statements of a module and whether each is inside a function; the body of
    ``if TYPE_CHECKING:`` is skipped (its ``else`` is not)."""
    found: list[tuple[ast.Import | ast.ImportFrom, bool]] = []

    def visit(node: ast.AST, deferred: bool) -> None:
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            for child in node.orelse:
                visit(child, deferred)
            return
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            found.append((node, deferred))
        inner = deferred or isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
        for child in ast.iter_child_nodes(node):
            visit(child, inner)

    visit(tree, False)
    return found


def _ancestors(name: str) -> list[str]:
    parts = name.split(".")
    return [".".join(parts[:i]) for i in range(1, len(parts))]


def import_graph(root: Path, package: str = "swimrs") -> dict[str, list[Edge]]:
    """The package's import graph: for each module, the edges to the package's modules it
    imports. ``import a.b.c`` and ``from a.b import c`` also import the packages ``a`` and
    ``a.b`` (their ``__init__``) — except the importer's own ancestors, which are already
    loading; ``from a import c`` imports the module ``a.c`` when it exists."""
    modules = module_names(root, package)
    graph: dict[str, list[Edge]] = {m: [] for m in modules}
    for name, path in modules.items():
        tree = ast.parse(path.read_text(), str(path))
        is_pkg = path.name == "__init__.py"
        own = set(_ancestors(name)) | {name}
        for node, deferred in _imports(tree):
            targets: list[tuple[str, tuple[str, ...]]] = []
            if isinstance(node, ast.Import):
                targets = [(a.name, ()) for a in node.names]
            else:
                if node.level:
                    base = name.split(".")
                    base = base[: len(base) - node.level + (1 if is_pkg else 0)]
                    mod = ".".join(base + ([node.module] if node.module else []))
                else:
                    mod = node.module or ""
                names = tuple(a.name for a in node.names)
                targets = [(mod, names)]
                targets += [(f"{mod}.{n}", ()) for n in names if f"{mod}.{n}" in modules]
            for mod, names in targets:
                for t in [*_ancestors(mod), mod]:
                    if t in modules and t not in own:
                        graph[name].append(
                            Edge(name, t, node.lineno, deferred, names if t == mod else ())
                        )
    return graph


def cycles(graph: dict[str, list[Edge]]) -> list[list[str]]:
    """The strongly connected components with more than one module (or a self-import), each
    sorted (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []
    sys.setrecursionlimit(max(10_000, sys.getrecursionlimit()))

    def strong(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for e in graph.get(v, []):
            w = e.target
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1 or any(e.target == v for e in graph.get(v, [])):
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            strong(v)
    return out


def _heavy_at_import(root: Path, graph: dict[str, list[Edge]], package: str) -> set[str]:
    """The modules that load a heavy dependency at import time, themselves or through the
    modules they import at module level."""
    modules = module_names(root, package)
    heavy = set()
    for name, path in modules.items():
        for node, deferred in _imports(ast.parse(path.read_text())):
            if deferred:
                continue
            mods = (
                [a.name for a in node.names]
                if isinstance(node, ast.Import)
                else ([node.module] if node.module and not node.level else [])
            )
            if any(m.split(".")[0] in HEAVY for m in mods):
                heavy.add(name)
    changed = True
    while changed:
        changed = False
        for name, edges in graph.items():
            if name not in heavy and any(e.target in heavy and not e.deferred for e in edges):
                heavy.add(name)
                changed = True
    return heavy


def problems(root: Path, package: str = "swimrs") -> dict[str, list[str]]:
    """What the house rules find in the package under ``root``, by rule."""
    graph = import_graph(root, package)
    heavy = _heavy_at_import(root, graph, package)
    out: dict[str, list[str]] = {"cycle": [], "private": [], "deferred": [], "long": []}
    for comp in cycles(graph):
        inside = [
            f"{e.source} -> {e.target} (line {e.line}{', in a function' if e.deferred else ''})"
            for v in comp
            for e in graph[v]
            if e.target in comp
        ]
        out["cycle"].append(f"{len(comp)} modules: {', '.join(comp)}\n    " + "\n    ".join(inside))
    for edges in graph.values():
        for e in edges:
            for n in e.names:
                module = f"{e.target}.{n}" in graph or (root / f"{n}.pyi").exists()
                if n.startswith("_") and not n.startswith("__") and not module:
                    out["private"].append(f"{e.source} line {e.line}: {n} from {e.target}")
            if e.deferred and e.target not in heavy:
                out["deferred"].append(
                    f"{e.source} line {e.line}: {e.target} imported in a function (it loads no "
                    "heavy dependency: import it at the top)"
                )
    for path in sorted(root.rglob("*.py")):
        n = len(path.read_text().splitlines())
        if n > MAX_LINES:
            out["long"].append(f"{path.relative_to(root)}: {n} lines")
    return out


# -- the rules on the package ---------------------------------------------------------------

PROBLEMS = problems(PACKAGE)

#: What the restructuring has not reached yet (a ratchet: a new problem fails, and so does an
#: entry here once it is fixed, so that the list only shrinks). Line numbers are left out.
KNOWN = {
    "cycle": [],
    "private": [],
    "deferred": [],
    "long": [],
}


def _key(rule: str, text: str) -> str:
    first = text.split("\n")[0]
    if rule == "long":
        return first.split(":")[0]
    return re.sub(r" line \d+", "", first)


@pytest.mark.parametrize("rule", sorted(PROBLEMS))
def test_the_package_keeps_the_house_rules(rule):
    found = sorted(_key(rule, p) for p in PROBLEMS[rule])
    new = [p for p in PROBLEMS[rule] if _key(rule, p) not in KNOWN[rule]]
    assert not new, f"{len(new)} new {rule} problem(s):\n" + "\n".join(new)
    assert found == sorted(KNOWN[rule]), f"fixed: take them off KNOWN[{rule!r}]"


def test_the_graph_sees_every_kind_of_import():
    graph = import_graph(PACKAGE)
    assert "swimrs" in graph and "swimrs.model" in graph
    assert any(e.target == "swimrs.model" for e in graph["swimrs"])
    assert len(graph) > 20


# -- the checker can fail ---------------------------------------------------------------------


def _package(tmp_path: Path, files: dict[str, str]) -> Path:
    root = tmp_path / "pkg"
    for rel, text in files.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    return root


def test_a_cycle_through_a_function_level_import_is_found(tmp_path):
    root = _package(
        tmp_path,
        {
            "__init__.py": "",
            "a.py": "from . import b\n",
            "b.py": "def f():\n    from .sub import c\n",
            "sub/__init__.py": "from .c import x\n",
            "sub/c.py": "import pkg.a\nx = 1\n",
        },
    )
    found = cycles(import_graph(root, "pkg"))
    assert found == [["pkg.a", "pkg.b", "pkg.sub", "pkg.sub.c"]]
    assert problems(root, "pkg")["cycle"]


def test_type_checking_imports_and_ancestors_do_not_count(tmp_path):
    root = _package(
        tmp_path,
        {
            "__init__.py": "from . import a\n",
            "a.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from . import b\n",
            "b.py": "from . import a\n",
            "sub/__init__.py": "from . import c\n",
            "sub/c.py": "from . import d\nfrom .. import a\n",
            "sub/d.py": "from pkg.sub import c as _c\n",
        },
    )
    graph = import_graph(root, "pkg")
    assert cycles(graph) == [["pkg.sub.c", "pkg.sub.d"]]
    assert [e.target for e in graph["pkg.sub.c"]] == ["pkg.sub.d", "pkg.a"]
    assert not [e for e in graph["pkg.a"]]


def test_private_names_deferred_imports_and_long_files_are_found(tmp_path):
    root = _package(
        tmp_path,
        {
            "__init__.py": "",
            "_low.py": "def helper(): ...\n",
            "a.py": "from ._low import helper\n",
            "d.py": "from .b import _secret, __version__\n",
            "b.py": "import sympy\n_secret = 1\n__version__ = '1'\n",
            "c.py": "def f():\n    from . import b\n    from . import a\n" + "#\n" * MAX_LINES,
        },
    )
    found = problems(root, "pkg")
    assert found["private"] == ["pkg.d line 1: _secret from pkg.b"]
    assert found["deferred"] == [
        "pkg.c line 3: pkg.a imported in a function (it loads no heavy dependency: import it at "
        "the top)"
    ]
    assert found["long"] == [f"c.py: {MAX_LINES + 3} lines"]
    assert found["cycle"] == []


SUBPACKAGES = ("control", "design", "fluid", "geometry", "plotting", "paper", "gaits")


def test_subpackages_are_attributes_after_import_swimrs():
    code = (
        "import sys, swimrs\n"
        "assert 'swimrs.control' not in sys.modules and 'sympy' not in sys.modules\n"
        f"for name in {SUBPACKAGES!r}:\n"
        "    mod = getattr(swimrs, name)\n"
        "    assert mod is sys.modules['swimrs.' + name], name\n"
        "assert callable(swimrs.design.plan) and callable(swimrs.control.rank_scan)\n"
        "try:\n"
        "    swimrs.nothing\n"
        "except AttributeError as e:\n"
        "    assert 'nothing' in str(e)\n"
        "else:\n"
        "    raise SystemExit('no AttributeError')\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


def test_dir_lists_the_lazy_subpackages():
    names = dir(swimrs)
    for name in SUBPACKAGES + ("Swimmer", "Trajectory"):
        assert name in names
    assert names == sorted(names) and "_sys" not in names
