"""swimrs.spatial: the general source solve outside a closed surface X(u, v), against Lamb
(Carlson's R_D), the star-shaped multipole solve, the parallel-axis law of the added mass and
the spectral moments; its refusals."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import spatial


def ellipsoid(a: float, b: float, c: float, shift=(0.0, 0.0, 0.0), flip: bool = False):
    """The affine parametrisation, optionally shifted and with the orientation reversed."""
    sign = -1.0 if flip else 1.0

    def f(u, v):
        return (
            a * np.sin(v) * np.cos(sign * u) + shift[0],
            b * np.sin(v) * np.sin(sign * u) + shift[1],
            c * np.cos(v) + shift[2],
        )

    return spatial.SurfaceShape(f, name=f"ellipsoid {a}:{b}:{c}")


def rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


def test_the_sphere_to_rounding() -> None:
    m, info = spatial.added_mass(ellipsoid(1.0, 1.0, 1.0), return_info=True)
    assert info["method"] == "sources" and info["estimate"] <= 1e-12
    assert rel(m, np.diag([2 * np.pi / 3] * 3 + [0.0] * 3)) < 1e-13


@pytest.mark.parametrize("axes", [(1.5, 1.2, 1.0), (1.0, 1.3, 1.6), (1.2, 0.9, 1.1)])
def test_triaxial_ellipsoids_match_carlson(axes) -> None:
    """A callable surface against Lamb's exact added mass through Carlson's R_D."""
    exact = spatial.added_mass(spatial.EllipsoidShape(), list(axes))
    m, info = spatial.added_mass(ellipsoid(*axes), solver_tol=1e-11, return_info=True)
    assert rel(m, exact) < 1e-11
    # the estimate is honest: the accepted resolution's error is below the tolerance
    assert info["estimate"] <= 1e-11 and info["tried"][-1][0] == info["n"]


@pytest.mark.slow
@pytest.mark.parametrize("axes", [(2.0, 1.0, 1.0), (1.0, 1.0, 2.0)])
def test_spheroids_beyond_the_star_solvers_reach(axes) -> None:
    """A 2:1 spheroid: the star solve stalls near 4e-5 (documented); the sources reach 1e-9."""
    exact = spatial.added_mass(spatial.EllipsoidShape(), list(axes))
    with pytest.raises(swimrs.SolverError):
        spatial.added_mass(spatial.EllipsoidShape(), list(axes), method="star", solver_tol=1e-9)
    m = spatial.added_mass(
        spatial.EllipsoidShape(), list(axes), method="sources", solver_tol=1e-9, max_resolution=96
    )
    assert rel(m, exact) < 1e-9


def test_every_pair_of_solvers_agrees() -> None:
    """Lamb, the star solve and the sources on an ellipsoid; the star solve and the sources on
    a near-spherical body (no exact answer): pairwise to 1e-10 or better."""
    ell, axes = spatial.EllipsoidShape(), [1.3, 1.1, 1.0]
    lamb = spatial.added_mass(ell, axes, method="lamb")
    star = spatial.added_mass(ell, axes, method="star")
    src = spatial.added_mass(ell, axes, method="sources")
    assert max(rel(star, lamb), rel(src, lamb), rel(src, star)) < 1e-11
    sph = spatial.SphericalShape([(2, 0), (3, 1), (1, -1)], eps=0.1)
    s = [1.0, 0.5, 0.3]
    a = spatial.added_mass(sph, s, method="star")
    b = spatial.added_mass(sph, s, method="sources")
    assert rel(a, b) < 1e-12
    # the same body through a callable: the shapes' own radius on the sphere, about its centre
    c = sph.centre(s)

    def f(u, v):
        r = sph.radius(s, v, u)
        return (
            r * np.sin(v) * np.cos(u) - c[0],
            r * np.sin(v) * np.sin(u) - c[1],
            r * np.cos(v) - c[2],
        )

    assert rel(spatial.added_mass(spatial.SurfaceShape(f)), a) < 1e-12


def test_the_parallel_axis_law_and_the_orientation() -> None:
    """Shifted by c, the data of the rotations gain c x n: M' = B M B^T with
    B = [[I, 0], [[c]x, I]]; reversing the parametrisation changes nothing."""
    axes, c = (1.4, 1.1, 1.0), np.array([0.3, -0.2, 0.5])
    base = spatial.added_mass(spatial.EllipsoidShape(), list(axes))
    cx = np.array([[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]])
    b = np.block([[np.eye(3), np.zeros((3, 3))], [cx, np.eye(3)]])
    shifted = spatial.added_mass(ellipsoid(*axes, shift=tuple(c), flip=True), solver_tol=1e-11)
    assert rel(shifted, b @ base @ b.T) < 1e-11
    assert np.allclose(shifted, shifted.T, rtol=0, atol=1e-15 * np.abs(shifted).max())


def test_the_spectral_moments() -> None:
    """Area, volume and centroid of a shifted ellipsoid; the sphere's area exactly."""
    area, vol, cen = ellipsoid(1.5, 1.2, 1.0, shift=(0.1, 0.2, -0.3)).moments()
    assert abs(vol - 4 * np.pi * 1.8 / 3) < 1e-13 * vol
    assert np.allclose(cen, [0.1, 0.2, -0.3], rtol=0, atol=1e-13)
    # Knud Thomsen's formula is approximate; the prolate spheroid's area is closed-form
    a, b = 2.0, 1.0
    e = np.sqrt(1 - b * b / (a * a))
    exact = 2 * np.pi * b * b * (1 + a / (b * e) * np.arcsin(e))
    area2 = ellipsoid(b, b, a).moments()[0]
    assert abs(area2 - exact) < 1e-12 * exact
    assert abs(ellipsoid(1, 1, 1).moments()[0] - 4 * np.pi) < 1e-13


def test_refusals_name_the_bad_value() -> None:
    torus = spatial.SurfaceShape(
        lambda u, v: (
            (2 + np.cos(2 * v)) * np.cos(u),
            (2 + np.cos(2 * v)) * np.sin(u),
            np.sin(2 * v),
        )
    )
    with pytest.raises(swimrs.ShapeError, match="map of the sphere"):
        spatial.added_mass(torus)
    with pytest.raises(swimrs.InputError, match="callable"):
        spatial.SurfaceShape(3.0)  # type: ignore[arg-type]
    with pytest.raises(swimrs.InputError, match="shape"):
        spatial.SurfaceShape(lambda u, v: (u, v))
    with pytest.raises(swimrs.InputError, match="not finite"):
        spatial.SurfaceShape(lambda u, v: (np.full_like(u, np.nan), v, v))
    egg = ellipsoid(1.2, 1.0, 0.9)
    with pytest.raises(swimrs.InputError, match="max_resolution"):
        spatial.added_mass(egg, max_resolution=8)
    with pytest.raises(swimrs.InputError, match="no shape parameters"):
        spatial.added_mass(egg, [1.0])
    with pytest.raises(swimrs.InputError, match="not for a SurfaceShape"):
        spatial.added_mass(egg, method="star")
    with pytest.raises(swimrs.InputError, match="no shape derivatives"):
        spatial.added_mass_derivatives(egg)
    with pytest.raises(swimrs.InputError, match="max_resolution"):
        spatial.added_mass_derivatives(spatial.EllipsoidShape(), method="sources", max_resolution=9)
    with pytest.raises(swimrs.InputError, match="no radius"):
        egg.radius(None, 0.0, 0.0)
    # a thin disc is beyond a low resolution cap: SolverError, not a wrong number
    with pytest.raises(swimrs.SolverError, match="max_resolution"):
        spatial.added_mass(ellipsoid(1.0, 1.0, 0.1), solver_tol=1e-10, max_resolution=32)


def test_a_callable_that_raises_is_raised_unchanged() -> None:
    class Boom(RuntimeError):
        pass

    calls = []

    def f(u, v):
        calls.append(len(u))
        if len(calls) > 1:
            raise Boom("inside the solve")
        return (np.sin(v) * np.cos(u), np.sin(v) * np.sin(u), np.cos(v))

    shape = spatial.SurfaceShape(f)
    with pytest.raises(Boom, match="inside the solve"):
        spatial.added_mass(shape)


def test_the_derivatives_of_every_pair_of_solvers_agree() -> None:
    """Exact shape derivatives: the sources' (nodes moving, sources held) against Lamb's dual
    numbers on an ellipsoid, and against the star solve's on a near-spherical body."""
    ell, axes = spatial.EllipsoidShape(), [1.3, 1.1, 1.0]
    lamb = spatial.added_mass_derivatives(ell, axes, method="lamb")
    src, info = spatial.added_mass_derivatives(
        ell, axes, method="sources", solver_tol=1e-10, return_info=True
    )
    assert info["method"] == "sources" and info["estimate"] <= 1e-10
    assert rel(src, lamb) < 1e-11  # (the star solve's against Lamb's: test_spatial_derivatives)
    sph = spatial.SphericalShape([(2, 0), (3, 1), (1, -1)], eps=0.1)
    s = [1.0, 0.5, 0.3]
    a = spatial.added_mass_derivatives(sph, s, method="star", solver_tol=1e-11, max_degree=64)
    b = spatial.added_mass_derivatives(sph, s, method="sources", solver_tol=1e-10)
    assert rel(b, a) < 1e-11
    # and against central differences of the sources' own matrix (step 1e-4: error ~1e-9)
    h = 1e-4
    fd = np.stack(
        [
            (
                spatial.added_mass(sph, np.add(s, h * e), method="sources", solver_tol=1e-12)
                - spatial.added_mass(sph, np.subtract(s, h * e), method="sources", solver_tol=1e-12)
            )
            / (2 * h)
            for e in np.eye(3)
        ]
    )
    assert rel(fd, b) < 1e-7


def sphere_map(theta, phi=lambda u, v: u):
    """The unit sphere through a reparametrised polar angle ``theta(v)`` and azimuth."""

    def f(u, v):
        t, p = theta(v), phi(u, v)
        return (np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t))

    return spatial.SurfaceShape(f)


def test_folds_covers_and_sizes_are_refused() -> None:
    """The maps the last review found answered wrongly: a triple cover, a fold, a huge body."""
    triple = sphere_map(lambda v: v, lambda u, v: 3 * u)
    with pytest.raises(swimrs.ShapeError, match="3 times"):
        spatial.added_mass(triple, solver_tol=1e-8)
    with pytest.raises(swimrs.ShapeError, match="3 times"):
        triple.moments(solver_tol=1e-8)
    fold = sphere_map(lambda v: v + 0.6 * np.sin(2 * v))
    with pytest.raises(swimrs.ShapeError, match="folds"):
        fold.moments(solver_tol=1e-4)
    with pytest.raises(swimrs.ShapeError, match="folds"):
        spatial.added_mass(fold, solver_tol=1e-6, max_resolution=40)
    with pytest.raises(swimrs.ShapeError, match="size"):
        spatial.added_mass(ellipsoid(1.5e62, 1.2e62, 1e62))


def test_a_map_not_smooth_on_the_sphere_is_not_under_reported() -> None:
    """A twisted azimuth u + v is only finitely smooth at the poles: the Fourier tail enters
    the estimate, so the call either meets its tolerance or raises."""
    a, b, c = 1.5, 1.2, 1.0

    def twisted(u, v):
        w = u + v
        return (a * np.sin(v) * np.cos(w), b * np.sin(v) * np.sin(w), c * np.cos(v))

    exact = spatial.added_mass(spatial.EllipsoidShape(), [a, b, c])
    try:
        m, info = spatial.added_mass(
            spatial.SurfaceShape(twisted), solver_tol=1e-6, return_info=True
        )
    except swimrs.SolverError as e:
        assert "tail" in str(e)
    else:
        assert rel(m, exact) <= 1e-6, info


def test_round_bodies_at_high_resolution_stay_finite() -> None:
    """Deep sources in a sphere are numerically dependent past N = 40: they are thinned, the
    ladder goes on, and an unreachable tolerance ends in SolverError naming the last
    resolution, never in a non-finite solve."""

    def rippled(u, v):
        r = 1 + 0.002 * np.cos(12 * u) * np.sin(v) ** 12 + 0.001 * np.cos(v)
        return (r * np.sin(v) * np.cos(u), r * np.sin(v) * np.sin(u), r * np.cos(v))

    ripple = spatial.SurfaceShape(rippled)
    try:
        m = spatial.added_mass(ripple, solver_tol=1e-10, max_resolution=72)
        assert np.isfinite(m).all()
    except swimrs.SolverError as e:
        assert "not finite" not in str(e) and "N=72" in str(e)
    with pytest.raises(swimrs.SolverError, match="max_resolution=40"):
        spatial.added_mass(ripple, solver_tol=1e-13, max_resolution=40)


def test_points_keeps_a_last_axis_of_three() -> None:
    """Exactly three points returned as one (3, 3) array are not transposed."""
    f = lambda u, v: np.stack(  # noqa: E731
        [np.sin(v) * np.cos(u), np.sin(v) * np.sin(u), np.cos(v)], -1
    )
    u, v = np.array([0.0, 1.0, 2.0]), np.array([0.5, 1.0, 1.5])
    assert np.array_equal(spatial.SurfaceShape(f).points(u, v), f(u, v))


def test_the_numpy_baseline_of_the_benchmark_agrees() -> None:
    """benches/spatial_baseline.sources_added_mass (FFTs and numpy.linalg.lstsq, written apart
    from the Rust solve) against Lamb at one resolution."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benches"))
    import spatial_baseline as sb

    exact = spatial.added_mass(spatial.EllipsoidShape(), [1.5, 1.2, 1.0])
    assert rel(sb.sources_added_mass(ellipsoid(1.5, 1.2, 1.0).rows, 48), exact) < 1e-10
