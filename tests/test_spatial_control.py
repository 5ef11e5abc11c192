"""Controllability of the 3-D swimmer: brackets against finite-difference Jacobians of the
fields (built from the connection and mass matrix alone), the zero-impulse brackets against
the curvature, the conservation of the spatial impulse by every bracket, and the ranks."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import spatial

FOUR = spatial.SphericalShape([(2, 1), (2, -1), (3, -2), (1, 0)], eps=0.15)
THREE = spatial.SphericalShape([(2, 1), (2, -1), (3, -2)], eps=0.15)
S4 = np.array([0.3, -0.2, 0.4, 0.1])
MU = np.array([0.05, -0.02, 0.03, 0.01, 0.02, -0.04])


def kirchhoff(mu, xi):
    p, pi, v, w = mu[:3], mu[3:], xi[:3], xi[3:]
    return np.concatenate([np.cross(p, w), np.cross(pi, w) + np.cross(p, v)])


def se3(x, y):
    return np.concatenate([np.cross(x[3:], y[:3]) - np.cross(y[3:], x[:3]), np.cross(x[3:], y[3:])])


def fd_brackets(sw, s, mu, h=1e-4):
    """The fields as functions of p = (s, mu) from ``connection`` and ``mass_matrix`` only, their
    Jacobians by fourth-order central differences, and every pairwise bracket."""
    n = len(s)

    def fields(p):
        ss, m = p[:n], p[n:]
        a = sw.connection(ss)
        out = [
            np.concatenate(
                [xi := np.linalg.solve(sw.mass_matrix(ss), m), np.zeros(n), kirchhoff(m, xi)]
            )
        ]
        for j in range(n):
            xi = -a[:, j]
            out.append(np.concatenate([xi, np.eye(n)[j], kirchhoff(m, xi)]))
        return np.array(out)

    p0 = np.concatenate([s, mu])
    f0 = fields(p0)
    jac = np.zeros((*f0.shape, len(p0)))
    for i in range(len(p0)):
        e = np.zeros(len(p0))
        e[i] = h
        v = [fields(p0 + k * e) for k in (-2, -1, 1, 2)]
        jac[:, :, i] = (v[0] - 8 * v[1] + 8 * v[2] - v[3]) / (12 * h)
    out = []
    for x in range(len(f0)):
        for y in range(x + 1, len(f0)):
            vx, vy = f0[x][6:], f0[y][6:]
            xi = se3(f0[x][:6], f0[y][:6]) + jac[y][:6] @ vx - jac[x][:6] @ vy
            v = jac[y][6:] @ vx - jac[x][6:] @ vy
            out.append(np.concatenate([xi, v]))
    return np.array(out)


def test_brackets_with_impulse_match_finite_difference_jacobians():
    sw = spatial.Swimmer(FOUR, mass=1.3)
    br = spatial.lie_brackets(sw, S4, impulse=MU)
    assert br["dim"] == 16 and len(br["words"]) == 5 + 10
    assert br["words"][:6] == ["f", "X1", "X2", "X3", "X4", "[f,X1]"]
    fd = fd_brackets(sw, S4, MU)
    got = br["vectors"][5:]
    assert np.abs(got - fd).max() <= 1e-9 * np.abs(got).max(), np.abs(got - fd).max()


def test_every_bracket_conserves_the_spatial_impulse_and_the_rank_meets_its_bound():
    sw = spatial.Swimmer(FOUR)
    br = spatial.lie_brackets(sw, S4, impulse=MU)
    # mu' = B(mu, xi) for every column: tangent to the level sets of the spatial impulse
    assert br["impulse_defect"] < 1e-15
    rank, sv = spatial.lie_rank(sw, S4, impulse=MU)
    assert rank == br["dim"] - 6 == 10
    assert sv[rank - 1] > 1e-3 and sv[rank] < 1e-14  # a clean gap at the bound


def test_zero_impulse_brackets_are_minus_the_curvature():
    sw = spatial.Swimmer(FOUR)
    br = spatial.lie_brackets(sw, S4)
    f = sw.curvature(S4)
    words = br["words"]
    for i in range(4):
        for j in range(i + 1, 4):
            col = br["vectors"][words.index(f"[X{i + 1},X{j + 1}]")]
            assert np.abs(col[:6] + f[:, i, j]).max() < 1e-15
            assert np.abs(col[6:]).max() == 0.0
    # the free system at mu = 0 has the same control brackets
    free = spatial.lie_brackets(sw, S4, impulse=np.zeros(6))
    col = free["vectors"][free["words"].index("[X1,X2]")]
    assert np.abs(col[:10] - br["vectors"][words.index("[X1,X2]")]).max() < 1e-15


@pytest.mark.parametrize(
    ("shape", "s", "zero", "free"),
    [
        (FOUR, S4, 10, 10),  # 4 controls + 6 curvatures span se(3) x R^4
        (THREE, S4[:3], 6, 9),  # 3 curvatures; the drift lifts it to the bound 6 + n
        (spatial.SphericalShape([(2, 0), (3, 0)], 0.1), [0.3, 0.2], 3, None),  # axisymmetric
    ],
)
def test_ranks_at_depth_two(shape, s, zero, free):
    sw = spatial.Swimmer(shape, solver_tol=1e-10)
    assert spatial.lie_rank(sw, s)[0] == zero
    assert spatial.lie_rank(sw, s, depth=1)[0] == len(s)
    if free is not None:
        assert spatial.lie_rank(sw, s, impulse=MU)[0] == free
    scan = spatial.lie_rank_scan(sw, np.array([s, s]), progress=False)
    assert scan.tolist() == [zero, zero]


def test_bad_input_raises_clear_errors():
    sw = spatial.Swimmer(THREE, solver_tol=1e-8)
    with pytest.raises(swimrs.InputError, match="depth"):
        spatial.lie_rank(sw, S4[:3], depth=3)
    with pytest.raises(swimrs.InputError, match="impulse"):
        spatial.lie_brackets(sw, S4[:3], impulse=[1.0, 2.0])
    with pytest.raises(swimrs.InputError, match="sw must be a spatial.Swimmer"):
        spatial.lie_rank("swimmer", S4[:3])
    with pytest.raises(swimrs.InputError, match="samples"):
        spatial.lie_rank_scan(sw, np.zeros((2, 5)))
