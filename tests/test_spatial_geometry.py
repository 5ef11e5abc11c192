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
        # the differences' own error: h^4 ~ 1e-12, and the solves' 1e-12 over h when the
        # stencil's shapes land on different degrees (here they share one, so it is smaller)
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
    """log g of a counterclockwise loop of radius r in the (s_0, s_1) plane centred on s0 is
    -F_01(s0) pi r^2 + O(r^3): centred, the O(r) drift of F over the loop cancels, the
    remainder falls as r^3 in every component above a floor of 1e-7 |F|, and a missing or
    wrong bracket term shows in the components where it is visible."""
    sw = spatial.Swimmer(GENERIC)
    jet = sw.locked_jet(S0)
    f = jet["curvature"][:, 0, 1]
    a = jet["connection"]
    br = bracket(a[:, 0], a[:, 1])
    assert np.abs(f[3:]).max() > 1e-4  # the loop turns the body
    radii = np.array([0.01, 0.02, 0.04])
    nets = []
    for r in radii:
        cos = np.zeros((1, 4))
        sin = np.zeros((1, 4))
        cos[0, 0], sin[0, 1] = r, r
        loop = gaits.Fourier(TWO_PI, mean=S0, cos=cos, sin=sin)
        nets.append(sw.simulate(loop, TWO_PI, t_eval=[0, TWO_PI], rtol=1e-13).net_motion())
    big = np.abs(f).max()
    for c in range(6):
        rem = np.array([abs(n[c] + f[c] * np.pi * r * r) for n, r in zip(nets, radii, strict=True)])
        # far below the bracket's share wherever it is visible: a missing or wrong bracket
        # would not fit; and below 1e-7 |F| everywhere (an O(r^2) offset of about 5e-8 |F|
        # remains in two small components, see docs/accuracy.md)
        floor = 1e-7 * big * np.pi * radii**2
        if abs(br[c]) >= 0.05 * abs(f[c]):  # the bracket is visible in this component
            assert rem[0] < 0.1 * abs(br[c]) * np.pi * radii[0] ** 2 + floor[0], (c, rem, br[c])
        if rem[0] > 10 * floor[0]:  # the O(r^3) remainder shows above that floor
            slope = np.polyfit(np.log(radii), np.log(rem), 1)[0]
            assert slope > 2.8, (c, slope, rem)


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


def test_a_batch_of_curvatures_is_bitwise_the_single_calls():
    sw = spatial.Swimmer(GENERIC, solver_tol=1e-8, max_degree=24)
    pts = S0 + np.array([[0.0, 0.0, 0.0, 0.0], [0.1, -0.2, 0.0, 0.3], [-0.3, 0.1, 0.2, 0.0]])
    batch = sw.curvature(pts, progress=False)
    assert batch.shape == (3, 6, 4, 4)
    for k in range(3):
        assert np.array_equal(batch[k], sw.curvature(pts[k]))


def test_the_curvature_map_greys_what_the_symmetry_removes():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from swimrs import plotting

    # axisymmetric about z: only V_z of F_12 survives (the others vanish by the symmetry)
    sw = spatial.Swimmer(spatial.SphericalShape([(2, 0), (3, 0)], eps=0.1), solver_tol=1e-8)
    fig = plotting.plot_curvature_map_3d(sw, [0.2, 0.1], extent=0.3, n=5)
    texts = [" ".join(t.get_text() for t in ax.texts) for ax in fig.axes[:6]]
    grey = [("vanishes" in t) for t in texts]
    assert grey.count(False) == 1 and not grey[2], texts
    assert sw.curvature([0.2, 0.1])[2, 0, 1] != 0.0
    plt.close(fig)
