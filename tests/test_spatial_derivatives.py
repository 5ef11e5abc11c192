"""Exact shape derivatives of the 3-D added mass: the star solve's derivative against Lamb's
(dual numbers through Carlson), Lamb's against finite differences, the near-sphere's against
first-order perturbation theory (an ellipsoid to first order) and against finite differences."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import spatial

ELL = spatial.EllipsoidShape()


def richardson(f, x, e, h):
    """The central difference of ``f`` at ``x`` along ``e``, extrapolated: error ``O(h^4)``."""
    d1 = (f(x + h * e) - f(x - h * e)) / (2 * h)
    d2 = (f(x + h / 2 * e) - f(x - h / 2 * e)) / h
    return (4 * d2 - d1) / 3


@pytest.mark.parametrize("axes", [(1.0, 0.9, 1.1), (3.0, 1.0, 0.5), (0.2, 5.0, 1.0)])
def test_lambs_exact_derivatives_match_finite_differences(axes):
    x = np.array(axes)
    d = spatial.added_mass_derivatives(ELL, x)
    for j in range(3):
        fd = richardson(lambda a: spatial.added_mass(ELL, a), x, np.eye(3)[j], 1e-3 * x[j])
        assert np.abs(d[j] - fd).max() <= 1e-9 * np.abs(d).max(), j


@pytest.mark.parametrize(
    "axes",
    [(1.05, 1.0, 0.97), pytest.param((1.2, 1.0, 0.9), marks=pytest.mark.slow)],
)
def test_the_star_solves_derivatives_match_lambs_to_1e_10(axes):
    lamb = spatial.added_mass_derivatives(ELL, axes)
    star, info = spatial.added_mass_derivatives(
        ELL, axes, method="star", max_degree=64, return_info=True
    )
    assert info["method"] == "star" and info["estimate"] <= 1e-12, info
    assert np.abs(star - lamb).max() <= 1e-10 * np.abs(lamb).max(), info
    assert np.allclose(star, np.transpose(star, (0, 2, 1)), rtol=0, atol=0)


def test_a_near_sphere_moves_as_the_ellipsoid_it_is_to_first_order():
    # At s = 0: r = 1 + eps Y_20 is to first order the spheroid with semi-axes
    # (1 - k eps, 1 - k eps, 1 + 2 k eps), k = sqrt(5 / 16 pi); r = 1 + eps Y_22 the ellipsoid
    # (1 + K eps, 1 - K eps, 1), K = sqrt(15 / 16 pi); r = 1 + eps Y_10 a translation.
    eps = 0.1
    sh = spatial.SphericalShape([(1, 0), (2, 0), (2, 2), (3, 1)], eps)
    d = spatial.added_mass_derivatives(sh, np.zeros(4))
    j = spatial.added_mass_derivatives(ELL, [1.0, 1.0, 1.0])
    k, kk = np.sqrt(5 / (16 * np.pi)), np.sqrt(15 / (16 * np.pi))
    assert np.abs(d[0]).max() < 1e-14
    assert np.abs(d[1] - eps * k * (-j[0] - j[1] + 2 * j[2])).max() < 1e-14
    assert np.abs(d[2] - eps * kk * (j[0] - j[1])).max() < 1e-14


def test_a_near_spheres_derivatives_match_finite_differences():
    sh = spatial.SphericalShape([(1, 0), (2, 0), (2, 2), (3, 1)], 0.1)
    s = np.array([0.3, -0.4, 0.5, 0.2])
    d, info = spatial.added_mass_derivatives(sh, s, return_info=True)
    assert info["estimate"] <= 1e-12, info
    for j in range(4):
        fd = richardson(lambda x: spatial.added_mass(sh, x), s, np.eye(4)[j], 1e-3)
        # Richardson's O(h^4) remainder and the solves' 1e-12 over h bound the agreement
        assert np.abs(d[j] - fd).max() <= 5e-11, j


def test_a_derivative_that_vanishes_is_accepted_not_chased_into_rounding():
    # a translation mode at the sphere moves nothing to first order: the derivatives are
    # zero, judged against the matrix's scale times eps (not their own rounding noise)
    d, info = spatial.added_mass_derivatives(
        spatial.SphericalShape([(1, 0)], 0.1), return_info=True
    )
    assert np.abs(d).max() < 1e-14 and info["estimate"] <= 1e-12
    sw = spatial.Swimmer(spatial.SphericalShape([(1, 0), (1, 1)], 0.1))
    assert np.abs(sw.curvature([0.0, 0.0])).max() < 1e-15


@pytest.mark.parametrize("size", [1.2e-30, 0.9e30])
def test_ellipsoids_keep_finite_derivatives_across_the_admitted_sizes(size):
    d = spatial.added_mass_derivatives(ELL, size * np.array([1.0, 1.1, 0.9]))
    assert np.isfinite(d).all() and np.abs(d).max() > 0
    with pytest.raises(swimrs.ShapeError, match=r"must be in \[1e-30, 1e\+30\]"):
        spatial.added_mass_derivatives(ELL, [1e-200, 1.0, 1.0])


def test_bad_input_raises_clear_errors():
    sh = spatial.SphericalShape([(2, 0)], 0.1)
    with pytest.raises(swimrs.InputError, match="method='lamb' is for EllipsoidShape"):
        spatial.added_mass_derivatives(sh, [0.1], method="lamb")
    with pytest.raises(swimrs.ShapeError, match="semi-axis"):
        spatial.added_mass_derivatives(ELL, [1.0, 0.0, 1.0])
    with pytest.raises(swimrs.SolverError, match="derivative of the star-shaped 3-D solve"):
        spatial.added_mass_derivatives(ELL, [2.0, 1.0, 0.5], method="star", max_degree=24)
    with pytest.raises(swimrs.InputError, match="max_degree"):
        spatial.added_mass_derivatives(sh, [0.1], max_degree=8)
