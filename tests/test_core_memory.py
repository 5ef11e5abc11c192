"""The solvers' memory budget (``swimrs.memory_budget``, the core's ``memory`` room): solves
above it are refused with ``MemoryLimitError`` naming ``N``, the bytes and the budget; under
an address-space limit every default-parameter solver path either succeeds or raises a swimrs
error — never an abort (exit 134), never a ``PanicException``."""

from __future__ import annotations

import subprocess
import textwrap

import numpy as np
import pytest

import swimrs
from conftest import run_child
from swimrs import spatial

MB = swimrs.RadialShape.mason_burdick(0.1)


def run_limited(body: str, gib: int, timeout: float = 300.0) -> subprocess.CompletedProcess[str]:
    """``body`` in a child under a ``gib`` GiB address-space limit (conftest's child): exit 0
    when it returns or raises a swimrs error."""
    setup = "from swimrs import fluid\nMB = swimrs.RadialShape.mason_burdick(0.1)\n"
    return run_child(setup + textwrap.dedent(body), gib << 30, returned=0, timeout=timeout)


#: The documented default-parameter calls of every solver path, and the ones that died.
CALLS = {
    "curvature near the edge": "swimrs.Swimmer(MB).curvature([0, -9.0, 0])",
    "flow near the edge": (
        "fluid.Flow(swimrs.Swimmer(MB), [0, -9.0, 0], xi=(1, 0, 0), s_dot=[0, 1, 0])"
    ),
    "largest n_boundary": "swimrs.Swimmer(MB, n_boundary=8192).mass_matrices([0, 0, 0])",
    "n_boundary 4096": "swimrs.Swimmer(MB, n_boundary=4096).mass_matrices([0, -9.0, 0])",
    "polygon added mass": (
        "swimrs.added_mass(swimrs.CurveShape.polygon([1-1j, 1+1j, -1+1j, -1+0.99j, -1-1j]),"
        " max_boundary=8192)"
    ),
    "connection derivatives": ("swimrs.Swimmer(MB).connection_derivatives([0, -9.0, 0], order=2)"),
    "mass matrices near the edge": "swimrs.Swimmer(MB).mass_matrices([0, -9.5, 0])",
}


@pytest.mark.slow
@pytest.mark.subprocess
@pytest.mark.parametrize("gib", [2, 4])
@pytest.mark.parametrize("name", sorted(CALLS))
def test_solver_paths_survive_an_address_space_limit(name: str, gib: int) -> None:
    res = run_limited(CALLS[name], gib)
    tail = (res.stdout + res.stderr)[-1500:]
    assert res.returncode >= 0, (
        f"{name} under {gib} GiB died with signal {-res.returncode}:\n{tail}"
    )
    assert res.returncode == 0, f"{name} under {gib} GiB: exit {res.returncode}:\n{tail}"
    assert "PanicException" not in tail, tail
    if "refused" in res.stdout:
        assert "SolverError" in res.stdout or "MemoryLimitError" in res.stdout, tail


def test_a_solve_above_the_budget_is_refused_naming_n_bytes_and_budget():
    old = swimrs.memory_budget()
    try:
        swimrs.set_memory_budget(1 << 20)
        sw = swimrs.Swimmer(MB, n_boundary=1024)
        with pytest.raises(swimrs.MemoryLimitError) as e:
            sw.mass_matrices([0.0, 0.0, 0.0])
        msg = str(e.value)
        assert "N=1024" in msg and "memory budget of 1.0 MiB" in msg, msg
        assert "bytes" in msg and "set_memory_budget" in msg
        assert isinstance(e.value, swimrs.SolverError)
        # the same solve within the budget
        swimrs.set_memory_budget(None)
        assert np.isfinite(sw.mass_matrices([0.0, 0.0, 0.0])[0]).all()
    finally:
        swimrs.set_memory_budget(None)
    assert swimrs.memory_budget() == old


def test_the_estimate_bounds_the_solve_it_guards():
    """The budget a solve needs is its estimate: just above it the solve runs, just below it is
    refused (the estimate is what is counted, for every path)."""
    sw = swimrs.Swimmer(MB, n_boundary=512)
    need = 512 * 512 * (4 * 8 + 16) + 512 * 6 * 32  # memory::nystrom_bytes(512, 8, 6)
    try:
        swimrs.set_memory_budget(need)
        sw.mass_matrices([0.0, 0.0, 0.0])
        swimrs.set_memory_budget(need - 1)
        with pytest.raises(swimrs.MemoryLimitError, match="N=512"):
            sw.mass_matrices([0.0, 0.0, 0.0])
    finally:
        swimrs.set_memory_budget(None)


def test_the_report_and_the_setter():
    r = swimrs.memory_report()
    assert r["in_use"] == 0 and r["effective"] <= r["budget"]
    assert r["default"] == swimrs.memory_budget()
    for bad in (0, 2**20 - 1, -1, 2**63):
        with pytest.raises(swimrs.InputError, match="nbytes"):
            swimrs.set_memory_budget(bad)
    with pytest.raises(swimrs.InputError):
        swimrs.set_memory_budget(1.5)


@pytest.mark.subprocess
def test_the_budget_follows_an_address_space_limit():
    res = run_limited(
        """
        r = swimrs.memory_report()
        assert r["effective"] < 1 << 30, r
        assert "address-space limit" in r["reason"], r
        """,
        2,
    )
    assert res.returncode == 0 and "returned" in res.stdout, res.stdout + res.stderr


def test_a_3d_solve_above_the_budget_is_refused_with_3d_advice():
    try:
        swimrs.set_memory_budget(1 << 20)
        with pytest.raises(swimrs.MemoryLimitError) as e:
            spatial.added_mass(spatial.SphericalShape([(2, 0)], 0.1), [1.0])
        msg = str(e.value)
        assert "at degree L=" in msg and "max_degree" in msg, msg
        assert "n_boundary" not in msg, msg
    finally:
        swimrs.set_memory_budget(None)
    assert np.isfinite(spatial.added_mass(spatial.SphericalShape([(2, 0)], 0.1), [1.0])).all()
