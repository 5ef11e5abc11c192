"""Shape derivatives of the connection to any order (issue 22): Taylor series along a lattice of
directions, solved order by order with one LU. Checked against finite differences of the order
below, against the Taylor remainder of direct solves, between the spectral and Nyström solvers,
and for the per-degree error estimates."""

import math

import numpy as np
import pytest

import swimrs

S = np.array([0.6, -0.4, 0.9])


@pytest.fixture(scope="module")
def mb():
    return swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1), mass=1.0, fluid_density=1.0)


@pytest.mark.parametrize("order", [3, 4])
def test_each_order_is_the_derivative_of_the_one_below(mb, order):
    d = mb.connection_derivatives(S, order=order)
    n = S.size
    assert d.shape == (n,) * order + (3, n)
    h = 1e-4
    for m in range(n):
        e = np.eye(n)[m] * h
        lo = lambda x: mb.connection_derivatives(x, order=order - 1)  # noqa: E731
        fd = (lo(S + e) - lo(S - e)) / (2 * h)
        # the derivative axes are symmetric: the last one is d/ds_m
        got = np.moveaxis(d, order - 1, 0)[m]
        scale = np.abs(d).max()
        assert np.abs(got - fd).max() < 1e-6 * scale, (order, m)
    # symmetric in the derivative axes
    assert np.allclose(d, np.swapaxes(d, 0, order - 1), rtol=0, atol=1e-12 * np.abs(d).max())


def test_the_taylor_polynomial_of_order_six_has_the_remainder_of_order_seven(mb):
    # A(s + h v) - sum_K (1/K!) d^K A [h v]^K falls like h^7 (the tensor layout and the
    # factorials are checked by this sum)
    v = np.array([0.7, 0.5, -0.5])
    tensors = [mb.connection(S)] + [mb.connection_derivatives(S, order=k) for k in range(1, 7)]

    def taylor(x):
        out = np.zeros((3, 3))
        for k, t in enumerate(tensors):
            c = t
            for _ in range(k):
                c = np.tensordot(x, c, axes=(0, 0))
            out += c / math.factorial(k)
        return out

    errs = []
    for h in (0.4, 0.2):
        exact = mb.connection(S + h * v)
        errs.append(np.abs(taylor(h * v) - exact).max() / np.abs(exact).max())
    slope = np.log2(errs[0] / errs[1])
    assert 6.5 < slope < 7.5, errs


def test_solver_info_reports_each_degree(mb):
    info = mb.solver_info(S, order=4)
    est = info["order_estimates"]
    assert len(est) == 5 and all(0 < e <= info["tol"] for e in est)
    assert "order_estimates" not in mb.solver_info(S, order=2)
    with pytest.raises(swimrs.InputError, match="order=8"):
        mb.solver_info(S, order=8)


def test_spectral_and_nystrom_derivatives_agree_to_order_five():
    shape = swimrs.ConformalShape(2)
    s = np.array([0.12, -0.05, 0.08, 0.1])
    a = swimrs.Swimmer(shape, solver="spectral").connection_derivatives(s, order=5)
    b = swimrs.Swimmer(shape, solver="bie").connection_derivatives(s, order=5)
    assert np.abs(a - b).max() < 1e-9 * np.abs(a).max()


def test_batches_equal_single_calls(mb):
    ss = np.array([S, S * 0.5, -S])
    batch = mb.connection_derivatives(ss, order=3)
    for k, s in enumerate(ss):
        assert np.array_equal(batch[k], mb.connection_derivatives(s, order=3))
