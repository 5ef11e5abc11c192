"""Exact shape derivatives of the connection, its curvature, and the small-loop law."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import swimrs
from conftest import ALLOWED, BIG, EXTREME, extreme_params
from swimrs import gaits, geometry, paper
from swimrs.geometry import se2_bracket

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


def test_radial_derivatives_by_implicit_differentiation():
    for sw in (
        swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.2), n_boundary=96),
        swimrs.Swimmer(swimrs.RadialShape([("cos", 2), ("sin", 4)], 0.15), mass=2.0),
    ):
        for s0 in ([0.4, -0.3, 0.5], [-0.8, 0.2, 0.1]):
            s0 = np.array(s0[: sw.n_params])
            n = len(s0)
            da = sw.connection_derivatives(s0)
            d2a = sw.connection_derivatives(s0, order=2)
            for k in range(n):
                h = 1e-6
                e = np.zeros(n)
                e[k] = h
                fd = (sw.connection(s0 + e) - sw.connection(s0 - e)) / (2 * h)
                assert np.abs(fd - da[k]).max() <= 1e-7 * np.abs(da).max()
                e[k] = 1e-4
                fd2 = (sw.connection_derivatives(s0 + e) - sw.connection_derivatives(s0 - e)) / 2e-4
                assert np.abs(fd2 - d2a[k]).max() <= 1e-5 * np.abs(d2a).max()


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


@pytest.mark.parametrize("plane", [(0, 1), (0, 2), (1, 2)])
def test_small_loop_law_radial(plane):
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.2), n_boundary=96)
    s0 = np.array([0.4, -0.3, 0.5])
    radii = np.array([0.2, 0.1, 0.05, 0.02])
    res = _loop_residuals(sw, s0, plane, radii)
    slope = np.polyfit(np.log(radii), np.log(res), 1)[0]
    assert slope >= 2.7, (slope, res)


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


def test_closed_form_curvature_against_the_full_radial_model():
    # at s = 0, A(0) = 0 and d A(0) is exactly eps^2 times a constant (the eps^3 term of N is
    # quadratic in s), so the two agree to rounding; away from 0 they agree to leading order
    s = np.array([0.3, -0.2, 0.5])
    diffs = []
    for e in (0.1, 0.05, 0.025):
        full = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(e), n_boundary=64)
        cf = paper.ClosedFormModel(eps=e)
        f0 = cf.curvature(np.zeros(3))
        assert np.abs(full.curvature(np.zeros(3)) - f0).max() <= 1e-12 * np.abs(f0).max()
        diffs.append(np.abs(full.curvature(s) - cf.curvature(s)).max() / np.abs(f0).max())
    slope = np.polyfit(np.log([0.1, 0.05, 0.025]), np.log(diffs), 1)[0]
    assert slope > 0.8, (slope, diffs)  # the relative difference vanishes with eps


def test_derivatives_through_the_general_nystrom_solver_match_the_spectral_ones():
    # implicit differentiation of the Nyström system against dual numbers through Laurent
    # arithmetic: two independent ways to the same exact derivatives
    shape = swimrs.ConformalShape(2)
    s = [0.12, -0.05, 0.08, 0.1]
    spec, bie = swimrs.Swimmer(shape), swimrs.Swimmer(shape, solver="bie")
    np.testing.assert_allclose(bie.curvature(s), spec.curvature(s), rtol=0, atol=1e-12)
    d2s = spec.connection_derivatives(s, order=2)
    scale = np.abs(d2s).max()
    np.testing.assert_allclose(
        bie.connection_derivatives(s, order=2), d2s, rtol=0, atol=1e-12 * scale
    )


def test_derivative_errors():
    curve = swimrs.Swimmer(swimrs.CurveShape(np.exp(2j * np.pi * np.arange(16) / 16)))
    assert curve.curvature(np.zeros(0)).shape == (3, 0, 0)  # no shape parameters, no curvature
    with pytest.raises(swimrs.InputError, match="order=8"):
        swimrs.Swimmer(swimrs.ConformalShape(1)).connection_derivatives([0.1, 0.0], order=8)
    with pytest.raises(swimrs.ShapeError, match="T-norm"):
        swimrs.Swimmer(swimrs.ConformalShape(1)).curvature([1.5, 0.0])


def _phase_slopes(sw, s0, plane, radii, **kw):
    res = {2: [], 3: [], "printed": []}
    for r in radii:
        c = np.array(s0, dtype=float)
        c[plane[0]] -= r  # the loop starts at s0 = alpha(0)
        g = gaits.Circle(plane, r, T, len(s0), center=c)
        net = sw.holonomy(g, rtol=1e-13, atol=1e-17)
        res[2].append(np.abs(net - sw.geometric_phase(g, order=2)).max())
        res[3].append(np.abs(net - sw.geometric_phase(g, order=3)).max())
        res["printed"].append(np.abs(net - sw.geometric_phase(g, order=3, printed=True)).max())
    return {k: np.polyfit(np.log(radii), np.log(v), 1)[0] for k, v in res.items()}


CONF = swimrs.Swimmer(swimrs.ConformalShape(2))
RAD = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.2), n_boundary=96)


@pytest.mark.parametrize(
    "sw,s0,plane,radii",
    [
        (CONF, [0.05, 0.02, 0.04, -0.03], pl, [0.02, 0.01, 0.005, 0.002])
        for pl in [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
    ]
    + [(RAD, [0.4, -0.3, 0.5], (0, 1), [0.2, 0.1, 0.05, 0.02])]
    + [
        pytest.param(RAD, [0.4, -0.3, 0.5], pl, [0.2, 0.1, 0.05, 0.02], marks=pytest.mark.slow)
        for pl in [(0, 2), (1, 2)]
    ],
)
def test_second_and_third_order_phase_predictions(sw, s0, plane, radii):
    slopes = _phase_slopes(sw, s0, plane, np.array(radii))
    assert slopes[2] >= 2.7 and slopes[3] >= 3.7, slopes


def test_the_printed_third_order_sign_leaves_an_order_r3_remainder():
    s0 = [0.05, 0.02, 0.04, -0.03]
    slopes = _phase_slopes(CONF, s0, (1, 3), np.array([0.02, 0.01, 0.005, 0.0025]))
    assert slopes["printed"] < 3.3 < 3.7 <= slopes[3], slopes


def test_iterated_integrals_of_a_circle():
    from swimrs.geometry import iterated_integrals

    r = 0.3
    g = gaits.Circle((0, 1), r, T, 2, center=[-r, 0.0])  # starts at the origin
    i2, i3 = iterated_integrals(g, T, 2)
    np.testing.assert_allclose(i2, np.pi * r * r * np.array([[0, 1], [-1, 0]]), atol=1e-14)
    # shuffle identity: I_ijk + I_ikj + I_kij = int u^i u^k ds^j ... checked via
    # I_iij = (1/2) oint u_i^2 du_j; for this circle oint u_0^2 du_1 = -2 pi r^3
    np.testing.assert_allclose(2 * i3[0, 0, 1], -2 * np.pi * r**3, atol=1e-14)


#: a one-mode conformal swimmer, its stroke, and the closed form (robustness of the arguments)
SW1 = swimrs.Swimmer(swimrs.ConformalShape(1))
G1 = gaits.Circle((0, 1), 0.1, T, 2)
CFM = paper.ClosedFormModel()


@pytest.mark.parametrize("v", BIG)
@pytest.mark.parametrize(
    "call,name,rng",
    [
        (lambda v: SW1.geometric_phase(G1, order=v), "order", "between 2 and 3"),
    ],
)
def test_huge_integers_name_the_argument_and_range(call, name, rng, v):
    with pytest.raises(swimrs.InputError) as e:
        call(v)
    assert f"{name}={v} must be {rng}" in str(e.value)


def test_negative_sizes_and_bad_indices():
    with pytest.raises(swimrs.InputError, match=r"panels=0 must be between 1 and 10000"):
        geometry.iterated_integrals(G1, T, 2, panels=0)


def test_options_must_be_bools():
    with pytest.raises(swimrs.InputError, match="printed must be True(, False or None| or False)"):
        SW1.geometric_phase(G1, printed="yes")


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: geometry.se2_exp(np.nan), r"z must have shape \(\.\.\., 3\), got shape \(\)"),
        (lambda: geometry.se2_exp([0.0, np.inf, 0.0]), "z must be finite .* entry 1 is inf"),
        (lambda: geometry.se2_bracket(np.nan, np.zeros(3)), r"x must have shape \(\.\.\., 3\)"),
        (lambda: geometry.se2_bracket([], np.zeros(3)), r"x must have shape .* got shape \(0,\)"),
        (lambda: geometry.se2_bracket(np.zeros((2, 3)), np.zeros((3, 3))), "must broadcast"),
        (lambda: geometry.curvature_derivative(np.nan, 0, 0), "a must have 2 dimension"),
        (
            lambda: geometry.curvature_derivative(np.zeros((3, 2)), np.zeros((2, 3, 2)), 0),
            "d2a must have 4 dimension",
        ),
        (
            lambda: geometry.geometric_phase(np.nan, G1),
            "model must be a Swimmer or a paper.ClosedFormModel, got NaN",
        ),
        (lambda: geometry.geometric_phase(CFM, G1, order=3), "order=3 .* must be a Swimmer"),
    ],
)
def test_wrong_types_name_the_argument(call, match):
    with pytest.raises(swimrs.InputError, match=match):
        call()


EXTREME_CASES = {
    "geometric_phase order": "SW.geometric_phase(G, order=v)",
    "iterated_integrals panels": "geometry.iterated_integrals(G, 2 * np.pi, 2, panels=v)",
    "iterated_integrals nodes": "geometry.iterated_integrals(G, 2 * np.pi, 2, nodes=v)",
}


@pytest.mark.subprocess
@pytest.mark.parametrize("case", extreme_params(EXTREME_CASES, {"iterated_integrals panels"}))
def test_extreme_integers(case: str, extreme_sweeps: dict[str, dict[str, str]]) -> None:
    bad = {v: o for v, o in extreme_sweeps[case].items() if o not in ALLOWED}
    assert not bad, f"{case}: {bad}"
    assert len(extreme_sweeps[case]) == len(EXTREME)
