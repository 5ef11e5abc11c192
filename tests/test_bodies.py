"""Several bodies in one fluid: the multiply connected exterior problem against independent
oracles (a closed form in a tank, multipole collocation, the far-field decay, Lamb)."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import CurveShape

RHO = 1.3


def multipole_added_mass(
    centres: list[complex], radii: list[float], order: int, rho: float = RHO
) -> np.ndarray:
    """The (3K, 3K) added mass of K circular cylinders by multipole expansions about each
    centre, solved by least-squares collocation of the Neumann condition.

    The complex potential is ``w(z) = sum_k sum_{n=1}^{P} A_kn (a_k / (z - c_k))^n``: decaying,
    single-valued (zero circulation) and without sources (a rigid body has no net flux). On circle
    ``k`` at ``z = c_k + a_k e^{i theta}`` the condition is ``Re(w'(z) e^{i theta}) = V.n``, and
    the energy is ``M_pq = -rho sum_k \\oint phi_p (V_q . n) ds`` (trapezoid rule on the circle,
    spectral).
    """
    k_bodies, p = len(centres), order
    m = 4 * p + 16
    theta = 2 * np.pi * np.arange(m) / m
    e = np.exp(1j * theta)
    c = np.asarray(centres, dtype=complex)
    a = np.asarray(radii, dtype=float)
    z = c[:, None] + a[:, None] * e[None, :]  # (K, m) points
    n = np.arange(1, p + 1)
    # columns: for body l, order n: the normal velocity Re(w' e^{i theta}) of A = 1 and A = i
    cols = []
    for ll in range(k_bodies):
        q = a[ll] / (z - c[ll])  # (K, m)
        # d/dz (a/(z-c))^n = -n (a/(z-c))^n / (z - c)
        dw = -n[None, None, :] * q[..., None] ** n / (z - c[ll])[..., None]  # (K, m, P)
        vn = dw * e[None, :, None]
        cols.append(np.concatenate([vn.real, (1j * vn).real], axis=-1))
    mat = np.concatenate(cols, axis=-1).reshape(k_bodies * m, 2 * k_bodies * p)
    # the 3K rigid fields: translation x, y and rotation about the origin of each body
    data = np.zeros((3 * k_bodies, k_bodies, m))
    for k in range(k_bodies):
        data[3 * k, k] = e.real
        data[3 * k + 1, k] = e.imag
        data[3 * k + 2, k] = (np.conj(1j * z[k]) * e).real
    sol, *_ = np.linalg.lstsq(mat, data.reshape(3 * k_bodies, -1).T, rcond=None)
    out = np.zeros((3 * k_bodies, 3 * k_bodies))
    for f in range(3 * k_bodies):
        coef = sol[:, f].reshape(k_bodies, 2, p)
        amp = coef[:, 0] + 1j * coef[:, 1]  # (K, P)
        phi = np.zeros((k_bodies, m))
        for ll in range(k_bodies):
            q = a[ll] / (z - c[ll])
            phi += (q[..., None] ** n * amp[ll]).sum(-1).real
        for g in range(3 * k_bodies):
            ds = a[:, None] * (2 * np.pi / m)
            out[f, g] = -rho * float((phi * data[g] * ds).sum())
    return 0.5 * (out + out.T)


def two_circles(gap: float, r2: float = 1.0) -> tuple[list[complex], list[float]]:
    return [-1.0 - gap / 2, r2 + gap / 2], [1.0, r2]


def test_the_multipole_oracle_converges_and_gives_one_circle_its_added_mass() -> None:
    one = multipole_added_mass([0.3 + 0.2j], [1.5], 4)
    assert np.allclose(np.diag(one)[:2], RHO * np.pi * 1.5**2, rtol=1e-14, atol=0)
    lo, hi = (multipole_added_mass(*two_circles(0.5), p) for p in (40, 60))
    assert np.abs(lo - hi).max() < 1e-13 * np.abs(hi).max()


@pytest.mark.parametrize("gap", [10.0, 3.0, 1.0, 0.3, 0.1, 0.03, 0.01])
def test_two_cylinders_agree_with_multipole_collocation(gap: float) -> None:
    centres, radii = two_circles(gap, 0.7)
    shapes = [CurveShape.circle(r, centre=c) for c, r in zip(centres, radii, strict=False)]
    m, info = swimrs.added_mass(shapes, RHO, return_info=True)
    order = int(np.ceil(30 / np.log(1 + np.sqrt(gap)))) + 20
    ref = multipole_added_mass(centres, radii, order)
    err = np.abs(m - ref).max() / np.abs(ref).max()
    assert err < 1e-10, (gap, err, info)
    assert err < 10 * info["estimate"] + 1e-13, (err, info)


def test_three_cylinders_off_a_line_agree_with_multipole_collocation() -> None:
    centres, radii = [0.0, 2.6 + 0.4j, -0.5 + 2.4j], [1.0, 0.8, 0.6]
    shapes = [CurveShape.circle(r, centre=c) for c, r in zip(centres, radii, strict=False)]
    m = swimrs.added_mass(shapes, RHO)
    ref = multipole_added_mass(centres, radii, 120)
    assert m.shape == (9, 9)
    assert np.abs(m - ref).max() < 1e-10 * np.abs(ref).max()


@pytest.mark.parametrize(("a", "b"), [(1.0, 2.0), (0.5, 0.6), (1.0, 10.0)])
def test_a_cylinder_centred_in_a_circular_tank(a: float, b: float) -> None:
    m = swimrs.added_mass(CurveShape.circle(a), RHO, container=CurveShape.circle(b))
    exact = RHO * np.pi * a**2 * (b**2 + a**2) / (b**2 - a**2)
    assert np.allclose(m, np.diag([exact, exact, 0.0]), rtol=0, atol=1e-12 * exact)


def test_far_apart_bodies_decouple_like_the_inverse_square_of_the_distance() -> None:
    single = [swimrs.added_mass(CurveShape.ellipse(1.0, 0.4, angle=0.3), RHO)]
    couplings = []
    for d in (8.0, 16.0, 32.0, 64.0):
        shapes = [
            CurveShape.ellipse(1.0, 0.4, angle=0.3),
            CurveShape.ellipse(0.5, 0.5, centre=(d, 0.0)),
        ]
        m = swimrs.added_mass(shapes, RHO)
        # the own block of body 0 tends to its single-body matrix (rotation about the origin)
        assert np.abs(m[:3, :3] - single[0]).max() < 40 / d**2
        couplings.append(np.abs(m[:2, 3:5]).max())
    slopes = np.diff(np.log(couplings)) / np.log(2.0)
    assert np.allclose(slopes, -2.0, atol=0.05), slopes


def test_a_rotated_shifted_ellipse_has_lambs_matrix() -> None:
    a, b, phi, c = 2.0, 0.5, 0.4, 0.7 - 0.3j
    m = swimrs.added_mass(CurveShape.ellipse(a, b, centre=c, angle=phi), RHO)
    # Lamb in the ellipse's axes about its centre, rotated, then moved to the origin
    local = RHO * np.pi * np.diag([b**2, a**2, (a**2 - b**2) ** 2 / 8])
    rot = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
    t = np.eye(3)
    t[:2, :2] = rot.T
    # a rotation about the origin moves the centre with velocity omega * i c
    t[:2, 2] = rot.T @ np.array([-c.imag, c.real])
    want = t.T @ local @ t
    assert np.abs(m - want).max() < 1e-13 * np.abs(want).max()


def test_bad_body_lists_are_refused_clearly() -> None:
    one = CurveShape.circle(1.0)
    with pytest.raises(swimrs.ShapeError, match="overlap"):
        swimrs.added_mass([one, CurveShape.circle(1.0, centre=1.0)])
    with pytest.raises(swimrs.ShapeError, match="outside the container"):
        swimrs.added_mass([one], container=CurveShape.circle(0.5))
    with pytest.raises(swimrs.InputError, match=r"shapes\[1\]"):
        swimrs.added_mass([one, np.exp(1j * np.linspace(0, 6, 32))])
    with pytest.raises(swimrs.SolverError, match="closest approach"):
        swimrs.added_mass([one, CurveShape.circle(1.0, centre=2 + 1e-7)], max_boundary=256)


def _near_touching(gap: float, side: bool) -> list[CurveShape]:
    # two links of length 1 and aspect 0.1: tip to tip along x, or side by side
    a, b = 0.5, 0.05
    if side:
        return [
            CurveShape.ellipse(a, b, centre=(0, -(b + gap / 2))),
            CurveShape.ellipse(a, b, centre=(0, b + gap / 2)),
        ]
    return [
        CurveShape.ellipse(a, b, centre=(-(a + gap / 2), 0)),
        CurveShape.ellipse(a, b, centre=(a + gap / 2, 0)),
    ]


@pytest.mark.parametrize("side", [False, pytest.param(True, marks=pytest.mark.slow)])
@pytest.mark.parametrize("gap", [1e-1, 1e-2, 1e-3])
def test_near_touching_links_are_resolved_within_the_estimate_or_refused(
    gap: float, side: bool
) -> None:
    shapes = _near_touching(gap, side)
    try:
        m, info = swimrs.added_mass(shapes, RHO, return_info=True)
    except swimrs.SolverError as e:
        assert "closest approach" in str(e)
        return
    # the reference: every link on as many nodes as both had together (twice as fine)
    n_ref = int(info["n"])  # type: ignore[call-overload]
    ref = swimrs.added_mass(shapes, RHO, n_boundary=n_ref, solver_tol=1e-10, max_boundary=8192)
    err = np.abs(m - ref).max() / np.abs(ref).max()
    assert err <= info["estimate"] + 1e-14, (gap, err, info)


def _wavy(k: int, amp: float) -> CurveShape:
    t = 2 * np.pi * np.arange(256) / 256
    return CurveShape(np.exp(1j * t) * (1 + 0.2 * np.cos(2 * t) + amp * np.cos(k * t)))


@pytest.mark.parametrize("shape", [_wavy(12, 1 / 60), _wavy(23, 1 / 134)])
def test_a_wavy_body_beside_a_circle_meets_its_estimate(shape: CurveShape) -> None:
    # a wavenumber above the resonant one: the estimate must not trust a measured rate
    shapes = [shape, CurveShape.circle(0.5, centre=(2.0, 0.3))]
    m, info = swimrs.added_mass(shapes, RHO, return_info=True)
    ref = swimrs.added_mass(shapes, RHO, n_boundary=int(info["n"]), solver_tol=1e-10)  # type: ignore[call-overload]
    assert np.abs(m - ref).max() <= info["estimate"] * np.abs(ref).max() + 1e-15  # type: ignore[operator]


@pytest.mark.parametrize(
    "shape",
    [
        CurveShape.polygon([1 - 1j, 1 + 1j, -1 + 1j, -1 - 1j]),
        CurveShape(
            np.exp(2j * np.pi * np.arange(64) / 64)
            * (1 + 0.2 * np.cos(3 * 2 * np.pi * np.arange(64) / 64))
        ),
    ],
)
def test_one_body_through_the_many_body_path_equals_the_one_body_solver(shape: CurveShape) -> None:
    one, info1 = swimrs.added_mass(shape, RHO, return_info=True)
    many, info2 = swimrs.added_mass([shape], RHO, return_info=True)
    assert info2["method"] == "bie-bodies" and info1["method"] != "bie-bodies"
    tol = max(info1["estimate"], info2["estimate"])  # type: ignore[type-var]
    assert np.abs(one - many).max() <= 2 * tol * np.abs(one).max()


def test_a_square_and_a_circle_far_apart_decouple() -> None:
    square = CurveShape.polygon([1 - 1j, 1 + 1j, -1 + 1j, -1 - 1j])
    alone = swimrs.added_mass(square, RHO)
    for d in (20.0, 40.0):
        m = swimrs.added_mass([square, CurveShape.circle(0.5, centre=(d, 0.0))], RHO)
        assert np.abs(m[:3, :3] - alone).max() < 20 / d**2 * np.abs(alone).max()
