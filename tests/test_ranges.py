"""The one table of argument ranges (``swimrs._ranges``): fed by the core's limits, used by
every range check of the package, printed by the docs, and enforced at its edges."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import swimrs
from swimrs import _core, _ranges
from swimrs._ranges import RANGES

PACKAGE = Path(swimrs.__file__).parent
DOCS = Path(__file__).parents[1] / "docs"
LIM = _core.LIMITS


def test_the_entries_the_core_knows_are_the_cores():
    assert RANGES["n_boundary"].low == LIM["min_boundary_nodes"]
    assert RANGES["n_boundary"].high == LIM["max_boundary_nodes"]
    assert RANGES["max_boundary"] == RANGES["n_boundary"].__class__(
        LIM["min_boundary_nodes"],
        LIM["max_boundary_nodes"],
        RANGES["max_boundary"].what,
        integer=True,
    )
    assert RANGES["m"].high == LIM["max_coefficients"]
    assert RANGES["k"].high == LIM["max_wavenumber"]
    assert RANGES["n.curve"].high == LIM["max_samples"]
    assert RANGES["solver_tol"].low == LIM["min_solver_tol"]
    assert (RANGES["tol.flow"].low, RANGES["tol.flow"].high) == (
        LIM["min_flow_tol"],
        LIM["max_flow_tol"],
    )
    for key in ("mass", "fluid_density", "eps", "period"):
        assert (RANGES[key].low, RANGES[key].high) == (LIM["min_scale"], LIM["max_scale"])


def test_the_docs_page_prints_the_table():
    page = (DOCS / "limits.md").read_text()
    assert _ranges.markdown() in page
    assert page.count("\n| `") == len(RANGES)


def _literal(node: ast.AST) -> bool:
    if isinstance(node, ast.UnaryOp):
        node = node.operand
    return isinstance(node, ast.Constant) and isinstance(node.value, (int, float))


def range_checks_outside_the_table() -> list[str]:
    """``_arrays.real`` / ``integer`` calls with a numeric-literal bound (other than the 0 of an
    index), and any ``_arrays.scale`` call, outside ``_arrays`` and ``_ranges``."""
    bad = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if path.name in ("_arrays.py", "_ranges.py"):
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if not (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Attribute)
                and isinstance(node.func.value, ast.Name)
                and node.func.value.id == "_arrays"
                and node.func.attr in ("real", "integer", "scale")
            ):
                continue
            where = f"{path.relative_to(PACKAGE)}:{node.lineno}"
            if node.func.attr == "scale":
                bad.append(where)
                continue
            bounds = node.args[2:] + [k.value for k in node.keywords if k.arg in ("low", "high")]
            index = len(bounds) >= 1 and _literal(bounds[0]) and bounds[0].value == 0  # type: ignore[attr-defined]
            if any(_literal(b) for b in (bounds[1:] if index else bounds)):
                bad.append(where)
    return bad


def test_every_range_check_reads_the_table():
    assert range_checks_outside_the_table() == []


def test_the_scan_catches_a_literal_range(tmp_path, monkeypatch):
    fake = tmp_path / "swimrs"
    fake.mkdir()
    (fake / "m.py").write_text(
        "x = _arrays.real(v, 'v', 1e-3, 1.0)\ny = _arrays.integer(k, 'k', 0)\n"
    )
    monkeypatch.setattr(__import__(__name__), "PACKAGE", fake)
    assert range_checks_outside_the_table() == ["m.py:1"]


@pytest.mark.parametrize("key", sorted(RANGES))
def test_each_entry_accepts_its_edges_and_refuses_beyond(key):
    r = RANGES[key]
    check = _ranges.integer if r.integer else _ranges.real
    name = key.split(".")[0]
    for edge, is_open in ((r.low, r.open_low), (r.high, r.open_high)):
        if edge is None:
            continue
        if is_open:
            with pytest.raises(swimrs.InputError, match=name):
                check(edge, key)
        else:
            assert check(edge, key) == edge
    if r.low is not None:
        below = r.low - 1 if r.integer else (r.low - abs(r.low) * 0.5 if r.low else -1e-300)
        with pytest.raises(swimrs.InputError, match=rf"{name}=.*must be"):
            check(below, key)
    if r.high is not None:
        above = r.high + 1 if r.integer else r.high * 2 if r.high > 0 else r.high / 2 + 1
        with pytest.raises(swimrs.InputError, match=rf"{name}=.*must be"):
            check(above, key)


def test_the_core_never_contradicts_the_table():
    """The core's own checks accept the table's admissible edges and refuse what the table
    refuses, for the ranges it checks too."""
    shape = swimrs.ConformalShape(1)
    lo = RANGES["solver_tol"].low
    sw = swimrs.Swimmer(shape, solver_tol=lo)
    assert sw.solver_tol == lo
    for bad in (lo / 2, 1.0):
        with pytest.raises(swimrs.InputError, match="solver_tol"):
            swimrs.Swimmer(shape, solver_tol=bad)
    for n in (RANGES["n_boundary"].low, RANGES["n_boundary"].high):
        swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1), solver="star", n_boundary=n)
    lo, hi = RANGES["tol.flow"].low, RANGES["tol.flow"].high
    sw = swimrs.Swimmer(shape)
    for tol in (lo, hi):
        f = swimrs.fluid.Flow(sw, [0.0, 0.0], xi=(1, 0, 0), s_dot=[0.0, 0.0], tol=tol)
        assert f.error_estimate <= tol


def test_the_atol_message_says_why():
    with pytest.raises(swimrs.InputError, match="pure relative control"):
        _ranges.real(0.0, "atol")
