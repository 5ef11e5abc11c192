"""Curves with corners: graded quadrature against Schwarz–Christoffel, symmetry and convergence."""

from __future__ import annotations

import warnings

import mpmath
import numpy as np
import pytest

import swimrs
from swimrs import gaits

SQUARE = [1 - 1j, 1 + 1j, -1 + 1j, -1 - 1j]  # side 2
L_HEXAGON = [0, 2, 2 + 1j, 1 + 1j, 1 + 2j, 2j]


def square_mxx() -> float:
    """Translational added mass of the square of side 2 (rho = 1), from its exterior
    Schwarz–Christoffel map phi' = C (1 - z^-4)^(1/2): side 2 gives
    C = 2 / (sqrt(2)/2 sqrt(pi) Gamma(3/4) / Gamma(5/4)), and m_xx + m_yy = 4 pi C^2 - 2 A."""
    mpmath.mp.dps = 30
    c = 2 / (mpmath.sqrt(2) / 2 * mpmath.sqrt(mpmath.pi) * mpmath.gamma(0.75) / mpmath.gamma(1.25))
    return float(2 * mpmath.pi * c**2 - 4)


def fixed(shape, n):
    return swimrs.added_mass(shape, n_boundary=n, solver_tol=0.9)


def test_square_converges_to_the_schwarz_christoffel_value():
    exact = square_mxx()
    assert exact == pytest.approx(4.754, abs=1e-3)  # Sedov's 4.754 rho a^2
    sq = swimrs.CurveShape.polygon(SQUARE)
    m, info = swimrs.added_mass(sq, return_info=True)
    assert info["method"] == "bie-graded" and info["estimate"] <= 1e-12
    assert abs(m[0, 0] - exact) / exact < 1e-12
    assert m[0, 0] == pytest.approx(m[1, 1], rel=1e-13)
    assert 0.72 < m[2, 2] < 0.73  # Sedov: about 0.725 rho a^4
    # the convergence table: faster than N^-4 (a factor 16 per doubling), 10 digits by N = 512
    err = {n: abs(fixed(sq, n)[0, 0] - exact) / exact for n in (64, 128, 256, 512)}
    assert err[512] < 1e-10, err
    for n in (128, 256, 512):
        assert err[n] < err[n // 2] / 16, err


@pytest.mark.slow
def test_l_hexagon_converges_and_keeps_its_symmetry():
    L = swimrs.CurveShape.polygon(L_HEXAGON)
    m, info = swimrs.added_mass(L, return_info=True)
    assert info["estimate"] <= 1e-12
    # the L is symmetric about the diagonal y = x: m_xx = m_yy, m_x,theta = m_y,theta about it
    assert abs(m[0, 0] - m[1, 1]) < 1e-12 * m[0, 0]
    ref = fixed(L, 4096)
    assert np.abs(m - ref).max() < 1e-10 * np.abs(ref).max()
    diff = {n: np.abs(fixed(L, n) - ref).max() / np.abs(ref).max() for n in (512, 1024, 2048)}
    assert diff[2048] < 1e-10 and diff[1024] < diff[512] / 16 and diff[2048] < diff[1024] / 16


def test_rotating_a_polygon_conjugates_the_added_mass():
    th = 0.37
    r = np.exp(1j * th)
    tri = np.array([0, 1.5, 0.2 + 1j])
    a = swimrs.added_mass(swimrs.CurveShape.polygon(tri))
    b = swimrs.added_mass(swimrs.CurveShape.polygon(tri * r))
    q = np.array([[np.cos(th), -np.sin(th), 0], [np.sin(th), np.cos(th), 0], [0, 0, 1]])
    np.testing.assert_allclose(b, q @ a @ q.T, rtol=0, atol=1e-11 * np.abs(a).max())


def square_samples(per_edge: int) -> np.ndarray:
    v = np.array(SQUARE + SQUARE[:1])
    return np.concatenate([np.linspace(v[k], v[k + 1], per_edge, endpoint=False) for k in range(4)])


def test_corners_declared_on_sampled_data():
    pts = square_samples(25)
    with pytest.warns(swimrs.SwimrsWarning, match="do not resolve the curve"):
        smooth = swimrs.CurveShape(pts)  # the trigonometric interpolant wiggles at the corners
    assert smooth.data_tail > 1e-4
    declared = swimrs.CurveShape(pts, corners=[0, 25, 50, 75])
    assert declared.data_tail == 0.0
    exact = square_mxx()
    got = swimrs.added_mass(declared)[0, 0]
    assert abs(got - exact) / exact < 1e-11  # collinear samples: the spline arcs are the edges
    # the silent answer of the interpolant is only good to a few digits
    assert abs(swimrs.added_mass(smooth)[0, 0] - exact) / exact > 1e-4


def test_a_repeated_closing_point_is_dropped_with_a_warning():
    t = np.linspace(0, 2 * np.pi, 65)  # endpoint included: the first point again
    with pytest.warns(swimrs.SwimrsWarning, match="repeats the first"):
        c = swimrs.CurveShape(2 * np.cos(t) + 1j * np.sin(t))
    assert len(c.points) == 64
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ok = swimrs.CurveShape(2 * np.cos(t[:-1]) + 1j * np.sin(t[:-1]))
    np.testing.assert_allclose(swimrs.added_mass(c), swimrs.added_mass(ok), rtol=0, atol=1e-14)
    with pytest.warns(swimrs.SwimrsWarning):
        m = swimrs.added_mass(2 * np.cos(t) + 1j * np.sin(t))  # raw points too
    np.testing.assert_allclose(np.diag(m), np.pi * np.array([1, 4, 9 / 8]), rtol=1e-12)


def test_a_square_body_tumbles_with_its_impulse_conserved():
    sw = swimrs.Swimmer(swimrs.CurveShape.polygon(SQUARE), mass=2.0, fluid_density=1.0)
    mr = sw.mass_matrices()[0]
    np.testing.assert_allclose(np.diag(mr)[:2], 2.0 + square_mxx(), rtol=1e-12)
    still = gaits.Fourier(2 * np.pi, np.zeros(0), np.zeros((1, 0)), np.zeros((1, 0)))
    tr = sw.simulate(still, 20.0, impulse=(0.4, -0.2, 0.3), rtol=1e-12, atol=1e-14)
    drift = tr.invariant_drift()
    assert drift["spatial_impulse"] < 1e-10 and drift["angular_impulse"] < 1e-10, drift


def test_bad_corner_input():
    with pytest.raises(swimrs.InputError, match="corner index"):
        swimrs.CurveShape(square_samples(4), corners=[0, 20])
    with pytest.raises(swimrs.InputError, match="between 3"):
        swimrs.CurveShape.polygon([0j, 1 + 0j])
    with pytest.raises(swimrs.ShapeError, match="crosses itself"):
        swimrs.CurveShape.polygon(np.exp(4j * np.pi * np.arange(5) / 5))  # a pentagram
    with pytest.raises(swimrs.InputError):
        swimrs.CurveShape(square_samples(4), corners=[3, 3, 8])


def test_area_of_a_polygon():
    # the area used 4 graded nodes for 4 vertices (1.64 for this square of area 4)
    sq = swimrs.CurveShape.polygon([1 - 1j, 1 + 1j, -1 + 1j, -1 - 1j])
    assert abs(sq.area() - 4.0) < 1e-12
    el = swimrs.CurveShape.polygon([2, 1j, -1, -1j])
    assert abs(el.area() - 3.0) < 1e-12  # a kite with diagonals 3 and 2


# --- exact geometry of polygons and spline arcs ------------------------------------------------


def shoelace(v: np.ndarray) -> tuple[float, complex, float]:
    """Area, centroid and ``\\int |x - c|^2 dA / A`` of the polygon ``v`` by the shoelace-type
    formulas (counter-clockwise or clockwise; the orientation's sign cancels)."""
    # in extended precision, relative to the first vertex: a reference well below 1e-13
    o = v[0]
    x = (v.real - o.real).astype(np.longdouble)
    y = (v.imag - o.imag).astype(np.longdouble)
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cross = x * y1 - x1 * y
    a = cross.sum() / 2
    cx = ((x + x1) * cross).sum() / (6 * a)
    cy = ((y + y1) * cross).sum() / (6 * a)
    j = ((x * x + x * x1 + x1 * x1 + y * y + y * y1 + y1 * y1) * cross).sum() / 12
    g = j / a - (cx * cx + cy * cy)
    return float(abs(a)), complex(float(cx) + o.real, float(cy) + o.imag), float(g)


def gyration(shape: swimrs.CurveShape) -> float:
    """The body's rotational inertia per unit mass about its centroid (no fluid)."""
    mr = swimrs.Swimmer(shape, mass=1.0, fluid_density=0.0).mass_matrices([])[0]
    return float(mr[2, 2])


def random_star_polygon(rng: np.random.Generator, n: int) -> np.ndarray:
    """A star-shaped polygon with ``n`` vertices at random angles (so some edges are much
    shorter than others) and random radii, shifted off the origin."""
    t = np.sort(rng.uniform(0, 2 * np.pi, n))
    r = rng.uniform(0.5, 2.0, n)
    return r * np.exp(1j * t) + complex(*rng.normal(size=2))


def test_a_collinear_vertex_is_no_corner():
    v = np.array([1 - 1j, 1 + 1j, -1 + 1j, -1 + 0.99j, -1 - 1j])
    sq = swimrs.CurveShape.polygon(v)
    assert abs(sq.area() - 4) < 1e-14 and abs(sq.centroid()) < 1e-14
    assert abs(gyration(sq) - 2 / 3) < 1e-14  # (a^2 + b^2) / 12 for side 2
    # the fluid sees the square: the added mass of the square without the extra vertex
    m5 = swimrs.added_mass(sq)
    m4 = swimrs.added_mass(swimrs.CurveShape.polygon(SQUARE))
    np.testing.assert_allclose(m5, m4, rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("n", [3, 5, 9, 17])
def test_polygon_moments_are_the_shoelace_formulas(rng, n):
    worst = 0.0
    for _ in range(25):
        v = random_star_polygon(rng, n)
        for w in (v, v[::-1]):  # anticlockwise and clockwise
            a, c, g = shoelace(w)
            p = swimrs.CurveShape.polygon(w)
            scale = np.abs(w - w[0]).max()
            worst = max(
                worst,
                abs(p.area() - a) / scale**2,
                abs(p.centroid() - c) / scale,
                abs(gyration(p) - g) / scale**2,
            )
    assert worst < 1e-13, worst


def test_short_edges_and_collinear_runs(rng):
    for _ in range(20):
        v = random_star_polygon(rng, 7)
        # a very short edge and a run of collinear points on another edge
        v = np.insert(v, 1, v[0] + 1e-7 * (v[1] - v[0]))
        v = np.insert(v, 4, v[3] + np.array([0.25, 0.5]) * (v[4] - v[3]))
        a, c, g = shoelace(v)
        p = swimrs.CurveShape.polygon(v)
        assert abs(p.area() - a) < 1e-13 * a and abs(p.centroid() - c) < 1e-13
        assert abs(gyration(p) - g) < 1e-13 * g


def test_spline_arcs_with_corners_against_a_converged_reference():
    """A D-shape: a spline arc and a straight edge. The exact moments of the spline against a
    trapezoid rule on 2**16 points of the same arcs (converged to rounding)."""
    t = np.linspace(-np.pi / 2, np.pi / 2, 13)
    pts = np.concatenate([np.exp(1j * t), [1j * 0.5, -1j * 0.5]])
    d = swimrs.CurveShape(pts, corners=[0, 12])

    def inscribed(n: int) -> float:  # the area of the inscribed polygon: error O(n^-2)
        b = d.boundary(n=n)
        return 0.5 * float(np.sum((np.conj(b) * np.roll(b, -1)).imag))

    # Richardson on n and 2n: the n^-2 term cancels
    area = (4 * inscribed(2**17) - inscribed(2**16)) / 3
    assert abs(d.area() - area) < 1e-12, (d.area(), area)


@pytest.mark.parametrize("scale", [1e120, 1e-160, 1e150])
def test_curves_outside_the_scale_range_are_refused(scale):
    with pytest.raises(swimrs.InputError, match="size .* must be between 1e-100 and 1e"):
        swimrs.CurveShape.polygon(np.array(SQUARE) * scale)
    t = 2 * np.pi * np.arange(32) / 32
    with pytest.raises(swimrs.InputError, match="must be between"):
        swimrs.CurveShape(scale * np.exp(1j * t))


@pytest.mark.parametrize("scale", [1e-90, 1e90])
def test_curves_at_the_scale_edges_are_exact(scale):
    p = swimrs.CurveShape.polygon(np.array(SQUARE) * scale)
    assert abs(p.area() / scale**2 - 4) < 1e-14
    if abs(np.log10(scale)) <= 60:  # the fluid's rotational inertia grows like L^4
        assert abs(gyration(p) / scale**2 - 2 / 3) < 1e-14
    t = 2 * np.pi * np.arange(32) / 32
    c = swimrs.CurveShape(scale * (2 * np.cos(t) + 1j * np.sin(t)))
    assert abs(c.area() / scale**2 - 2 * np.pi) < 1e-13
