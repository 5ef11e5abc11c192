"""swimrs.spatial: added masses in 3-D against Lamb, Carlson, SciPy quadrature and an
independent NumPy solve; the star-shaped solve's convergence; shapes and their errors."""

from __future__ import annotations

import doctest
import importlib
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

import swimrs
from swimrs import spatial

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benches"))
import spatial_baseline as sb  # noqa: E402

SPHERE = 2 * np.pi / 3  # rho V / 2 of the unit sphere


def lamb_by_quadrature(a: float, b: float, c: float, rho: float = 1.0) -> np.ndarray:
    """Lamb's six added masses with the integrals by SciPy's adaptive quadrature, written from
    the printed formulas (Lamb, §§ 114-115, 373), independent of Carlson's R_D."""
    delta = lambda t: np.sqrt((a * a + t) * (b * b + t) * (c * c + t))  # noqa: E731

    def integral(f):
        return quad(f, 0, np.inf, epsabs=0, epsrel=1e-13, limit=500)[0]

    sq = [a * a, b * b, c * c]
    alpha = [a * b * c * integral(lambda t, q=q: 1 / ((q + t) * delta(t))) for q in sq]
    v = 4 * np.pi / 3 * a * b * c * rho
    out = [v * al / (2 - al) for al in alpha]
    for i in range(3):
        j, k = (i + 1) % 3, (i + 2) % 3
        bj, bk = sq[j], sq[k]
        if bj == bk:
            out.append(0.0)
            continue
        # Lamb's own form: (rho V / 5) (b^2 - c^2)^2 (gamma0 - beta0) / (2 (b^2 - c^2) + ...)
        gb = alpha[k] - alpha[j]
        out.append(v / 5 * (bj - bk) ** 2 * gb / (2 * (bj - bk) + (bj + bk) * (-gb)))
    return np.array(out)


@pytest.mark.parametrize("rho", [1.0, 2.5])
def test_the_sphere_has_half_its_displaced_mass_and_no_rotational_term(rho):
    want = np.diag([rho * SPHERE] * 3 + [0.0] * 3)
    for m in (
        spatial.added_mass(spatial.EllipsoidShape(), [1, 1, 1], rho),
        spatial.added_mass(spatial.EllipsoidShape(), [1, 1, 1], rho, method="star"),
        spatial.added_mass(spatial.SphericalShape([(2, 0), (3, 1)]), [0, 0], rho),
    ):
        assert np.max(np.abs(m - want)) < 1e-13 * rho


PRINTED = {  # Lamb, § 373: axis ratio -> (k1, k2, k')
    1.5: (0.30375, 0.62208, 0.09512),
    2.0: (0.21002, 0.70421, 0.23942),
    3.0: (0.12197, 0.80390, 0.46568),
    5.0: (0.05912, 0.89426, 0.69985),
    10.0: (0.02071, 0.96023, 0.88354),
}


@pytest.mark.parametrize("ratio", sorted(PRINTED))
def test_lambs_coefficients_of_prolate_spheroids(ratio):
    k = np.array(spatial.lamb_coefficients(ratio))
    assert np.all(np.abs(k - PRINTED[ratio]) <= 0.5e-5), (k, PRINTED[ratio])
    # against the integrals by quadrature, to 1e-11
    q = lamb_by_quadrature(ratio, 1.0, 1.0)
    v = 4 * np.pi / 3 * ratio
    mine = np.array([q[0] / v, q[1] / v, q[4] / (v * (ratio**2 + 1) / 5)])
    assert np.all(np.abs(k - mine) <= 1e-11 * np.abs(mine)), k - mine


@pytest.mark.parametrize("axes", [(3.0, 2.0, 1.0), (1.0, 0.5, 0.2), (1.2, 1.0, 0.9), (10, 1, 2)])
def test_triaxial_ellipsoids_match_the_quadrature_of_lambs_integrals(axes):
    m = spatial.added_mass(spatial.EllipsoidShape(), axes)
    q = lamb_by_quadrature(*axes)
    assert np.allclose(m, np.diag(np.diag(m)), rtol=0, atol=0)
    assert np.max(np.abs(np.diag(m) - q)) <= 1e-11 * np.max(q)


@pytest.mark.parametrize("axes", [(1.2, 1.0, 0.9), (1.0, 0.9, 1.1), (1.15, 0.95, 1.05)])
def test_both_solvers_agree_on_triaxial_ellipsoids(axes):
    shape = spatial.EllipsoidShape()
    lamb = spatial.added_mass(shape, axes)
    star, info = spatial.added_mass(shape, axes, method="star", return_info=True)
    assert info["method"] == "star" and info["estimate"] <= 1e-12
    assert np.max(np.abs(star - lamb)) <= 1e-10 * np.max(np.abs(lamb)), info


@pytest.mark.parametrize("size", [1e-5, 3e-2, 7e3, 1e5])
def test_the_star_solve_holds_its_accuracy_at_any_size(size):
    # Translation scales as size^3, the coupling as size^4, rotation as size^5: each block
    # against Lamb, relative to the block's own scale.
    axes = size * np.array([1.2, 1.0, 0.9])
    lamb = spatial.added_mass(spatial.EllipsoidShape(), axes)
    star = spatial.added_mass(spatial.EllipsoidShape(), axes, method="star")
    for b in (slice(0, 3), slice(3, 6)):
        ref = np.abs(lamb[b, b]).max()
        assert np.abs(star[b, b] - lamb[b, b]).max() <= 1e-10 * ref, (size, b)
    assert np.abs(star[:3, 3:]).max() <= 1e-10 * size**4


def test_the_star_solve_matches_an_independent_numpy_solve():
    modes, eps, s = [(2, 0), (3, 1), (3, -2)], 0.05, [1.0, 0.7, -0.5]
    m, info = spatial.added_mass(spatial.SphericalShape(modes, eps), s, return_info=True)
    ref = sb.added_mass(modes, eps, s, 20)
    assert np.max(np.abs(m - ref)) <= 1e-10 * np.max(np.abs(m)), info
    # the centre of mass of the baseline's own fine quadrature
    c = spatial.SphericalShape(modes, eps).centre(s)
    assert np.max(np.abs(c - sb.centre(modes, eps, s)[1])) < 1e-14


def test_the_near_spherical_convergence_table():
    """The estimate at each degree bounds the true error of the level below it, and falls
    geometrically (modes l <= 3, eps = 0.1)."""
    shape = spatial.SphericalShape([(2, 0), (3, 1), (3, -2)], eps=0.1)
    s = [1.0, 0.7, -0.5]
    m, info = spatial.added_mass(shape, s, solver_tol=1e-13, max_degree=48, return_info=True)
    tried = [(n, e) for n, e in info["tried"] if np.isfinite(e)]
    est = np.array([e for _, e in tried])
    assert np.all(est[1:] < 0.1 * est[:-1]), tried
    assert info["estimate"] <= 1e-13
    # a fixed-degree baseline at the degrees tried: the true error of each
    big = np.max(np.abs(m))
    for n, e in tried[:3]:
        err = np.max(np.abs(sb.added_mass(shape.modes, shape.eps, s, n) - m)) / big
        assert err <= e, (n, err, e)


def test_an_axisymmetric_body_has_an_axisymmetric_added_mass():
    m = spatial.added_mass(spatial.SphericalShape([(2, 0), (4, 0)], 0.15), [1.0, -0.6])
    assert abs(m[0, 0] - m[1, 1]) < 1e-12 and abs(m[3, 3] - m[4, 4]) < 1e-12
    off = m - np.diag(np.diag(m))
    assert np.max(np.abs(off)) < 1e-12
    assert abs(m[5, 5]) < 1e-12  # no rotational added mass about the axis


def test_a_body_off_its_centre_couples_translation_and_rotation():
    """Y_21 leaves the body without a mirror plane through z; the coupling block is nonzero
    and the matrix symmetric positive definite."""
    m = spatial.added_mass(spatial.SphericalShape([(2, 1), (3, 0)], 0.1), [1.0, 0.8])
    assert np.max(np.abs(m[:3, 3:])) > 1e-3
    assert np.allclose(m, m.T, atol=1e-13)
    assert np.all(np.linalg.eigvalsh(m) > 0)


def test_shapes_sample_their_surfaces():
    shape = spatial.SphericalShape([(2, 0)], eps=0.2)
    x, y, z = shape.surface([1.0], n=30)
    th = np.linspace(0, np.pi, 30)[:, None]
    r = 1 + 0.2 * np.sqrt(5 / (16 * np.pi)) * (3 * np.cos(th) ** 2 - 1)
    c = shape.centre([1.0])
    assert np.allclose(np.sqrt((x + c[0]) ** 2 + (y + c[1]) ** 2 + (z + c[2]) ** 2), r)
    assert np.allclose(c, 0, atol=1e-15)  # Y_20 is symmetric about the origin
    i = shape.inertia([1.0], mass=2.0)
    assert np.allclose(i, i.T) and abs(i[0, 0] - i[1, 1]) < 1e-14


@pytest.mark.parametrize(
    "module",
    [
        "swimrs.spatial",
        "swimrs.spatial.mass",
        "swimrs.spatial.shapes",
        "swimrs.spatial.swimmer",
        "swimrs.spatial.trajectory",
    ],
)
def test_every_example_of_the_subpackage_runs(module):
    """The examples of the methods too (the docs suite runs the public names' own)."""
    mod = importlib.import_module(module)
    res = doctest.testmod(mod, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert res.attempted > 0 and res.failed == 0, res


@pytest.mark.parametrize(("mode", "a"), [((8, 0), -0.87), ((7, 0), 0.95), ((5, 0), -1.1)])
def test_a_dent_at_a_pole_is_not_admissible(mode, a):
    # Y_l0 peaks at the poles, where a grid of Gauss rings has no node: r = 1 + a Y_l0(0)
    # (and Y_l0(pi) = (-1)^l Y_l0(0)) is the true minimum, a little below zero here.
    y0 = np.sqrt((2 * mode[0] + 1) / (4 * np.pi))
    rmin = min(1 + a * y0, 1 + a * y0 * (-1) ** mode[0])
    assert -0.05 < rmin < 0
    with pytest.raises(swimrs.ShapeError, match=f"min r = {rmin:.6f}"):
        spatial.SphericalShape([mode], eps=1.0).validate([a])


def test_bad_input_raises_clear_errors():
    with pytest.raises(swimrs.ShapeError, match="semi-axis s.1.=-1.0 must be > 0"):
        spatial.added_mass(spatial.EllipsoidShape(), [1, -1, 1])
    with pytest.raises(swimrs.ShapeError, match="min r"):
        spatial.SphericalShape([(2, 0)], eps=1.0).validate([5.0])
    with pytest.raises(swimrs.InputError, match="l=30"):
        spatial.SphericalShape([(30, 0)])
    with pytest.raises(swimrs.InputError, match="m"):
        spatial.SphericalShape([(2, 3)])
    with pytest.raises(swimrs.InputError, match="distinct"):
        spatial.SphericalShape([(2, 0), (2, 0)])
    with pytest.raises(swimrs.InputError, match="s must have 2 entries"):
        spatial.added_mass(spatial.SphericalShape([(2, 0), (3, 0)]), [1.0])
    with pytest.raises(swimrs.InputError, match="method='lamb'"):
        spatial.added_mass(spatial.SphericalShape([(2, 0)]), [1.0], method="lamb")
    with pytest.raises(swimrs.InputError, match="max_degree=4"):
        spatial.added_mass(spatial.SphericalShape([(2, 0)]), [1.0], max_degree=4)
    with pytest.raises(swimrs.SolverError, match="did not reach solver_tol"):
        spatial.added_mass(spatial.SphericalShape([(8, 3)], 0.2), [1.0], max_degree=12)
    with pytest.raises(swimrs.InputError, match="ratio"):
        spatial.lamb_coefficients(0.5)
