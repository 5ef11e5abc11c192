"""Exact shape derivatives of the connection, its curvature, and the small-loop law."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import swimrs
from swimrs import gaits, paper
from swimrs.geometry_conventions import se2_bracket

T = 2 * np.pi


@pytest.mark.parametrize(
    "m,normalize,body",
    [(2, False, "paper"), (2, True, "transported"), (3, False, "transported"), (1, True, "paper")],
)
def test_exact_derivatives_match_central_differences(rng, m, normalize, body):
    from conftest import random_conformal

    sw = swimrs.Swimmer(swimrs.ConformalShape(m, normalize_area=normalize), body=body)
    for _ in range(3):
        s0 = random_conformal(rng, m, t_max=0.5)
        n = len(s0)
        da = sw.connection_derivatives(s0)
        d2a = sw.connection_derivatives(s0, order=2)
        for k in range(n):
            h = 1e-6
            e = np.zeros(n)
            e[k] = h
            fd = (sw.connection(s0 + e) - sw.connection(s0 - e)) / (2 * h)
            assert np.abs(fd - da[k]).max() <= 1e-7 * np.abs(da).max()
            h = 1e-4
            e[k] = h
            fd2 = (sw.connection_derivatives(s0 + e) - sw.connection_derivatives(s0 - e)) / (2 * h)
            assert np.abs(fd2 - d2a[k]).max() <= 1e-5 * np.abs(d2a).max()
        np.testing.assert_array_equal(d2a, np.transpose(d2a, (1, 0, 2, 3)))


def test_curvature_definition_and_batch(rng):
    from conftest import random_conformal

    sw = swimrs.Swimmer(swimrs.ConformalShape(2))
    s = np.array([random_conformal(rng, 2, t_max=0.5) for _ in range(5)])
    f = sw.curvature(s)
    for i in range(5):
        a, da = sw.connection(s[i]), sw.connection_derivatives(s[i])
        want = np.empty((3, 4, 4))
        for p in range(4):
            for q in range(4):
                want[:, p, q] = da[p][:, q] - da[q][:, p] - se2_bracket(a[:, p], a[:, q])
        np.testing.assert_allclose(f[i], want, atol=1e-15)
        np.testing.assert_array_equal(f[i], sw.curvature(s[i]))
        np.testing.assert_array_equal(f[i], -np.transpose(f[i], (0, 2, 1)))


def _loop_residuals(sw, s0, plane, radii, bracket_sign=1.0):
    i, j = plane
    a = sw.connection(s0)
    da = sw.connection_derivatives(s0)
    f = da[i][:, j] - da[j][:, i] - bracket_sign * se2_bracket(a[:, i], a[:, j])
    out = []
    for r in radii:
        c = np.array(s0, dtype=float)
        c[i] -= r  # the loop passes through the base point s0 = alpha(0)
        g = gaits.Circle(plane, r, T, len(s0), center=c)
        net = sw.simulate(g, T, rtol=1e-13, atol=1e-17).net_motion()[0]
        out.append(np.abs(net - (-f * np.pi * r * r)).max())
    return np.array(out)


@pytest.mark.parametrize("plane", [(0, 1), (0, 2), (1, 3), (2, 3), (0, 3), (1, 2)])
def test_small_loop_law_conformal(plane):
    sw = swimrs.Swimmer(swimrs.ConformalShape(2), mass=1.0, fluid_density=1.0)
    s0 = np.array([0.05, 0.02, 0.04, -0.03])
    radii = np.array([0.02, 0.01, 0.005, 0.002])
    res = _loop_residuals(sw, s0, plane, radii)
    slope = np.polyfit(np.log(radii), np.log(res), 1)[0]
    assert slope >= 2.7, (slope, res)


def test_small_loop_law_would_fail_with_the_wrong_bracket_sign():
    sw = swimrs.Swimmer(swimrs.ConformalShape(2), mass=1.0, fluid_density=1.0)
    s0 = np.array([0.05, 0.02, 0.04, -0.03])
    radii = np.array([0.02, 0.01, 0.005, 0.002])
    # in the (a1, a2) plane the bracket of the two fields does not vanish at s0
    wrong = _loop_residuals(sw, s0, (0, 2), radii, bracket_sign=-1.0)
    right = _loop_residuals(sw, s0, (0, 2), radii)
    slope = np.polyfit(np.log(radii), np.log(wrong), 1)[0]
    assert slope < 2.4 and wrong[-1] > 3 * right[-1], (slope, wrong, right)


def test_closed_form_curvature_against_the_conformal_model():
    # the conformal model of the Mason-Burdick shape: c = L s, L = d c / d s; F pulls back by L
    s = np.array([0.3, -0.2, 0.5])
    diffs = []
    for e in (0.1, 0.05, 0.025):
        cf = paper.ClosedFormModel(eps=e)
        lin = swimrs.ConformalShape.from_mason_burdick(np.eye(3), e).T
        f4 = swimrs.Swimmer(swimrs.ConformalShape(2)).curvature(lin @ s)
        fs = np.einsum("cab,ai,bj->cij", f4, lin, lin)
        np.testing.assert_allclose(
            np.einsum(
                "cab,ai,bj->cij",
                swimrs.Swimmer(swimrs.ConformalShape(2)).curvature(np.zeros(4)),
                lin,
                lin,
            ),
            cf.curvature(np.zeros(3)),
            atol=1e-16,
        )
        diffs.append(np.abs(fs - cf.curvature(s)).max() / np.abs(cf.curvature(s)).max())
    assert diffs[1] < 0.6 * diffs[0] and diffs[2] < 0.6 * diffs[1], diffs
    # numeric and sympy closed forms agree
    cf = paper.ClosedFormModel(eps=0.1)
    fsym = cf.curvature_sympy()
    sym = dict(zip(sp.symbols("s1:4", real=True), s, strict=True))
    sym.update({paper.M: 1.0, paper.rho: 1.0, paper.eps: 0.1})
    got = np.array(
        [[[float(fsym[c][i, j].subs(sym)) for j in range(3)] for i in range(3)] for c in range(3)]
    )
    np.testing.assert_allclose(got, cf.curvature(s), atol=1e-15)


def test_derivatives_need_the_spectral_solver():
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    with pytest.raises(swimrs.InputError, match="not built yet"):
        sw.curvature([0.1, 0.2, 0.3])
    with pytest.raises(swimrs.InputError, match="order=3"):
        swimrs.Swimmer(swimrs.ConformalShape(1)).connection_derivatives([0.1, 0.0], order=3)
    with pytest.raises(swimrs.ShapeError, match="T-norm"):
        swimrs.Swimmer(swimrs.ConformalShape(1)).curvature([1.5, 0.0])


@pytest.mark.parametrize(
    "model,gait",
    [
        (swimrs.Swimmer(swimrs.ConformalShape(2)), gaits.Circle((0, 2), 0.1, T, 4)),
        (
            swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1), n_boundary=64),
            gaits.Circle((1, 2), 1.0, T, 3),
        ),
        (paper.ClosedFormModel(eps=0.1), gaits.Circle((0, 1), 1.0, T, 3)),
    ],
    ids=["conformal", "radial", "closed-form"],
)
def test_geometric_plus_dynamic_phase_is_the_total(model, gait):
    p = model.phases(gait, impulse=(0.3, -0.1, 0.05))
    np.testing.assert_allclose(p["geometric"] + p["dynamic"], p["total"], atol=1e-9)
    assert np.abs(p["dynamic"]).max() > 1e-2 and np.abs(p["geometric"]).max() > 1e-4
    # against an independent run: the total is the fixed-frame displacement of simulate
    tr = model.simulate(gait, T, impulse=(0.3, -0.1, 0.05), rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(p["total"], tr.pose[-1] - tr.pose[0], atol=1e-9)
    # with zero impulse the motion is purely geometric and equals the holonomy
    q = model.phases(gait)
    assert np.abs(q["dynamic"]).max() == 0.0
    hol = model.holonomy(gait)
    np.testing.assert_allclose(hol[2], q["geometric"][2], atol=1e-12)
    np.testing.assert_allclose(np.hypot(*hol[:2]), np.hypot(*q["geometric"][:2]), atol=1e-12)


def test_holonomy_needs_a_closed_stroke():
    sw = swimrs.Swimmer(swimrs.ConformalShape(1))
    t = np.linspace(0, 1, 11)
    open_stroke = gaits.Samples(t, np.column_stack([0.1 * t, 0 * t]))
    with pytest.raises(swimrs.InputError, match="no period"):
        sw.holonomy(open_stroke)
    drifting = gaits.FunctionGait(lambda t: ([0.01 * t, 0.0], [0.01, 0.0]), 2, period=1.0)
    with pytest.raises(swimrs.InputError, match="not closed"):
        sw.phases(drifting)
