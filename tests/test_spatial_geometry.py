"""Exact shape derivatives of the 3-D swimmer: ``dM_r`` and ``dA`` against fourth-order
central differences, the curvature against the small-loop law (an independent route through
the motion itself), and the families' symmetries."""

from __future__ import annotations

import numpy as np

from swimrs import gaits, spatial

# no symmetry (Y_21 ~ xz, Y_2-1 ~ yz, Y_3-2 ~ xyz), with a translation mode (1, 0)
GENERIC = spatial.SphericalShape([(2, 1), (2, -1), (3, -2), (1, 0)], eps=0.15)
S0 = np.array([0.3, -0.2, 0.4, 0.1])
TWO_PI = 2 * np.pi


def central(f, s0, i, h=1e-3):
    """Fourth-order central difference of ``f`` along ``s_i``: error ``O(h^4)``."""
    e = np.zeros(len(s0))
    e[i] = h
    v = [f(s0 + k * e) for k in (-2, -1, 1, 2)]
    return (v[0] - 8 * v[1] + 8 * v[2] - v[3]) / (12 * h)


def bracket(x, y):
    """The se(3) bracket of body velocities (V, Omega): (W1 x V2 - W2 x V1, W1 x W2)."""
    return np.concatenate([np.cross(x[3:], y[:3]) - np.cross(y[3:], x[:3]), np.cross(x[3:], y[3:])])


def test_the_connections_derivatives_match_central_differences():
    sw = spatial.Swimmer(GENERIC, mass=1.3)
    da = sw.connection_derivatives(S0)
    dm = sw.mass_matrix_derivatives(S0)
    assert da.shape == (4, 6, 4) and dm.shape == (4, 6, 6)
    for i in range(4):
        fd_a = central(sw.connection, S0, i)
        fd_m = central(sw.mass_matrix, S0, i)
        # the differences' own error: h^4 ~ 1e-12 and the solves' 1e-12 over h
        assert np.abs(da[i] - fd_a).max() <= 1e-10 * max(np.abs(da).max(), 1e-3), i
        assert np.abs(dm[i] - fd_m).max() <= 1e-10 * np.abs(dm).max(), i
    assert np.abs(da).max() > 1e-3


def test_the_curvature_is_the_antisymmetric_derivative_minus_the_bracket():
    sw = spatial.Swimmer(GENERIC)
    f = sw.curvature(S0)
    da = sw.connection_derivatives(S0)
    a = sw.connection(S0)
    assert f.shape == (6, 4, 4)
    assert np.abs(f + np.transpose(f, (0, 2, 1))).max() == 0.0
    for i in range(4):
        for j in range(4):
            want = da[i][:, j] - da[j][:, i] - bracket(a[:, i], a[:, j])
            assert np.abs(f[:, i, j] - want).max() < 1e-15


def test_small_loops_move_the_body_by_minus_the_exact_curvature():
    """log g of a counterclockwise loop of radius r in the (s_0, s_1) plane about s0 is
    -F_01 pi r^2 + O(r^3): the simulated motion against the exact curvature."""
    sw = spatial.Swimmer(GENERIC)
    f = sw.curvature(S0)[:, 0, 1]
    assert np.abs(f[3:]).max() > 1e-4  # the loop turns the body
    radii = np.array([0.01, 0.02, 0.04])
    rem = []
    for r in radii:
        cos = np.zeros((1, 4))
        sin = np.zeros((1, 4))
        cos[0, 0], sin[0, 1] = r, r
        loop = gaits.Fourier(TWO_PI, mean=S0 - cos[0], cos=cos, sin=sin)
        net = sw.simulate(loop, TWO_PI, t_eval=[0, TWO_PI], rtol=1e-13).net_motion()
        rem.append(np.abs(net + f * np.pi * r * r).max())
    slope = np.polyfit(np.log(radii), np.log(rem), 1)[0]
    assert slope > 2.8, (slope, rem)
    assert rem[0] < 1e-2 * np.abs(f).max() * np.pi * radii[0] ** 2


def test_the_families_symmetries_hold_in_the_derivatives():
    # a mirror-symmetric ellipsoid has A = 0 at every shape: dA = 0 and F = 0; dM_r is Lamb's
    ell = spatial.Swimmer(spatial.EllipsoidShape(), mass=2.0)
    assert np.abs(ell.connection_derivatives([2.0, 1.0, 0.5])).max() == 0.0
    assert np.abs(ell.curvature([2.0, 1.0, 0.5])).max() == 0.0
    dm = ell.mass_matrix_derivatives([2.0, 1.0, 0.5])
    fd = central(ell.mass_matrix, np.array([2.0, 1.0, 0.5]), 1)
    assert np.abs(dm[1] - fd).max() < 1e-9 * np.abs(dm).max()
    # an axisymmetric family moves along its axis only: only V_z and no rotation in dA
    ax = spatial.Swimmer(spatial.SphericalShape([(2, 0), (3, 0)], eps=0.1))
    da = ax.connection_derivatives([0.5, 0.3])
    assert np.abs(np.delete(da, 2, axis=1)).max() < 1e-14
    assert np.abs(da[:, 2]).max() > 1e-4
