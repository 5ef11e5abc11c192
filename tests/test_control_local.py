"""Rank scans of the full radial swimmer served by the certified box model of the rigid rows
(``rank_scan(..., local=True)``): checked against the same scan with a differentiated
exterior solve per state (the independent source), at depth 1 and 2, with and without
impulse; deterministic across chunkings; used by default only for large scans; ignored where
it does not apply."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import control, paper


def box(dim: int) -> tuple[np.ndarray, np.ndarray]:
    lo, hi = -np.ones(dim), np.ones(dim)
    lo[2], hi[2] = -np.pi, np.pi
    return lo, hi


@pytest.fixture(scope="module")
def mb() -> swimrs.Swimmer:
    return swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))


@pytest.mark.parametrize(
    "depth, impulse, dim, rel", [(1, "zero", 6, 1e-9), (1, "free", 9, 1e-9), (2, "free", 9, 1e-7)]
)
def test_the_box_model_gives_the_ranks_and_singular_values_of_the_solve(
    mb: swimrs.Swimmer, depth: int, impulse: str, dim: int, rel: float
) -> None:
    lo, hi = box(dim)
    kw = dict(depth=depth, impulse=impulse, seed=5, progress=False)
    boxed = control.rank_scan(mb, 300, lo, hi, local=True, **kw)
    model = mb.local_model
    assert model is not None and model["method"] == "chebyshev"
    assert model["estimate"] <= model["tol"]
    solved = control.rank_scan(mb, 300, lo, hi, local=False, **kw)
    assert np.array_equal(boxed.states, solved.states)
    assert np.array_equal(boxed.ranks, solved.ranks)
    # first derivatives of the box within 100 solver_tol at its checks, second within 1e3
    big = np.abs(solved.singular_values).max()
    assert np.abs(boxed.singular_values - solved.singular_values).max() <= rel * big


def test_a_boxed_scan_is_the_same_in_any_chunking(mb: swimrs.Swimmer) -> None:
    lo, hi = box(9)
    whole = control.rank_scan(mb, 400, lo, hi, depth=1, impulse="free", seed=2, local=True)
    core = control.system(mb, "free").core
    parts = [
        core.scan(1, lo, hi, 2, s, c, 1e-8, None, True, True) for s, c in ((0, 150), (150, 250))
    ]
    joined = np.concatenate(parts)
    assert np.array_equal(whole.singular_values, joined[:, 10:])


def test_the_box_is_the_default_for_large_scans_only() -> None:
    lo, hi = box(6)
    small = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    control.rank_scan(small, 50, lo, hi, depth=1, progress=False)
    assert small.local_model is None
    large = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    res = control.rank_scan(large, 20_000, lo, hi, depth=1, progress=False, keep="summary")
    assert large.local_model is not None and large.local_model["method"] == "chebyshev"
    assert res.histogram == {6: 20_000}


def test_other_models_ignore_the_flag() -> None:
    lo, hi = box(6)
    cf = paper.ClosedFormModel()
    a = control.rank_scan(cf, 200, lo, hi, depth=1, local=True, progress=False)
    b = control.rank_scan(cf, 200, lo, hi, depth=1, local=False, progress=False)
    assert np.array_equal(a.singular_values, b.singular_values)
    conf = swimrs.Swimmer(swimrs.ConformalShape(2))
    lo7, hi7 = box(7)
    lo7[3:], hi7[3:] = -0.1, 0.1
    a = control.rank_scan(conf, 20, lo7, hi7, depth=1, local=True, progress=False)
    b = control.rank_scan(conf, 20, lo7, hi7, depth=1, local=False, progress=False)
    assert np.array_equal(a.singular_values, b.singular_values)
    assert conf.local_model is None or "method" not in conf.local_model


def test_local_must_be_a_bool_or_none(mb: swimrs.Swimmer) -> None:
    lo, hi = box(6)
    with pytest.raises(swimrs.InputError, match="local"):
        control.rank_scan(mb, 10, lo, hi, depth=1, local="yes", progress=False)  # type: ignore[arg-type]
