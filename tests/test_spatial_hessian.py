"""Exact second shape derivatives of the 3-D added mass (``spatial.added_mass_hessian``).

Oracles: Lamb's formulas on nested dual numbers against differences of their exact first
derivatives and against Euler's identity for homogeneous functions; the twice-differentiated
star solve of an ellipsoid against Lamb's exact Hessian; and the near-spherical family's
Hessian (about its moving centre of mass) against central differences of the exact first
derivatives, which converge to it at second order in the step.
"""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import spatial

ELL = spatial.EllipsoidShape()


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


def test_lamb_hessian_against_differences_and_euler() -> None:
    axes = np.array([1.3, 1.0, 0.8])
    h = spatial.added_mass_hessian(ELL, axes)
    d = spatial.added_mass_derivatives(ELL, axes)
    step = 1e-5
    fd = np.stack(
        [
            (
                spatial.added_mass_derivatives(ELL, axes + step * e)
                - spatial.added_mass_derivatives(ELL, axes - step * e)
            )
            / (2 * step)
            for e in np.eye(3)
        ],
        axis=1,
    )
    assert _rel(h, fd) < 1e-9
    # the translational masses are homogeneous of degree 3, the rotational of degree 5:
    # sum_j a_j d_j (d_i m) = (deg - 1) d_i m, exactly
    euler = np.einsum("j,ijab->iab", axes, h)
    degree = np.array([3.0] * 3 + [5.0] * 3)
    expected = d * (degree - 1)[None, :, None]
    diag = np.arange(6)
    assert np.abs(euler[:, diag, diag] - expected[:, diag, diag]).max() < 1e-13 * np.abs(h).max()
    # the two nestings of the dual numbers round differently
    assert np.abs(h - h.transpose(1, 0, 2, 3)).max() < 1e-14 * np.abs(h).max()


@pytest.mark.slow
def test_the_star_solve_twice_differentiated_matches_lamb() -> None:
    axes = [1.15, 1.0, 0.9]
    lamb = spatial.added_mass_hessian(ELL, axes)
    star, info = spatial.added_mass_hessian(
        ELL, axes, method="star", solver_tol=1e-10, max_degree=64, return_info=True
    )
    assert info["method"] == "star" and info["estimate"] <= 1e-10
    assert _rel(star, lamb) < 1e-10


def test_near_spherical_hessian_is_the_limit_of_differences_of_the_exact_jacobian() -> None:
    shape = spatial.SphericalShape([(2, 0), (3, 1), (2, -2)], eps=0.1)
    s = np.array([0.5, -0.3, 0.4])
    h, info = spatial.added_mass_hessian(shape, s, solver_tol=1e-11, return_info=True)
    assert info["estimate"] <= 1e-11
    errors = []
    for step in (1e-3, 5e-4):
        fd = np.stack(
            [
                (
                    spatial.added_mass_derivatives(shape, s + step * e, solver_tol=1e-12)
                    - spatial.added_mass_derivatives(shape, s - step * e, solver_tol=1e-12)
                )
                / (2 * step)
                for e in np.eye(3)
            ],
            axis=1,
        )
        errors.append(_rel(fd, h))
    # central differences: the error falls as the step squared, towards the exact Hessian
    assert errors[1] < 1e-8 and 3.5 < errors[0] / errors[1] < 4.5, errors
    assert np.abs(h[:, :, :3, 3:]).max() > 1e-3 * np.abs(h).max()  # the coupling moves too


def test_bad_requests_are_refused() -> None:
    mesh = spatial.MeshShape.box()
    with pytest.raises(swimrs.InputError, match="no parameters"):
        spatial.added_mass_hessian(mesh)
    with pytest.raises(swimrs.InputError, match="no second derivatives"):
        spatial.added_mass_hessian(ELL, [1, 1, 1], method="sources")
    with pytest.raises(swimrs.InputError, match="for EllipsoidShape"):
        spatial.added_mass_hessian(spatial.SphericalShape([(2, 0)]), [0.1], method="lamb")
    with pytest.raises(swimrs.ShapeError):
        spatial.added_mass_hessian(ELL, [1.0, -1.0, 1.0])
