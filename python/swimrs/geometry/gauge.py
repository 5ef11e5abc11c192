r"""Gauge: a change of the body frame by a shape-dependent rigid offset (equation (2.19),
gauge_equations).

A new choice of standard shapes :math:`\tilde S_0 = \Omega(s) S_0` with
:math:`\Omega(s) = (R(\phi(s)), d(s)) \in SE(2)` moves the body frame to
:math:`\tilde g = g\,\Omega^{-1}` (the located shapes do not change). The body velocity becomes
:math:`\tilde\xi = \mathrm{Ad}_\Omega \xi + \Omega\, \tfrac{d}{dt}\Omega^{-1}`, so with
:math:`\xi = -A \dot s`

.. math::

   \tilde A_i = \mathrm{Ad}_\Omega A_i - \Omega\, \partial_i \Omega^{-1}
              = \bigl(R v_i - w_i J d - (\partial_i \phi) J d + \partial_i d,\;
                      w_i + \partial_i \phi\bigr)

(equation (2.19), gauge_equations / (1.10), transformation_law); the curvature transforms
covariantly, :math:`\tilde F_{ij} = \mathrm{Ad}_\Omega F_{ij}`, and the net motion of a closed
stroke from :math:`s_0` is conjugated by :math:`\Omega(s_0)` (unchanged when
:math:`\Omega(s_0)` is the identity).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .. import _arrays

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from ..model import Model

__all__ = [
    "Gauge",
    "adjoint",
]

_F = NDArray[np.float64]


def adjoint(omega: _F, xi: _F) -> _F:
    r"""The adjoint action :math:`\mathrm{Ad}_\Omega (v, w) = (R v - w J d, w)` for
    :math:`\Omega = (d_1, d_2, \phi)`; ``xi`` (..., 3).

    Entries must be finite and within ``+-1e100`` (:class:`swimrs.InputError` otherwise).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import gauge
    >>> gauge.adjoint(np.array([0.0, 0.0, np.pi / 2]), np.array([1.0, 0.0, 0.0])).round(12) + 0.0
    array([0., 1., 0.])
    """
    om = _arrays.vectors(omega, "omega")
    if om.shape != (3,):
        raise _arrays.InputError(f"omega must be (d1, d2, phi), shape (3,), got {om.shape}")
    xi = _arrays.vectors(xi, "xi")
    d, phi = om[:2], float(om[2])
    c, s = np.cos(phi), np.sin(phi)
    out = np.empty_like(xi)
    v1, v2, w = xi[..., 0], xi[..., 1], xi[..., 2]
    out[..., 0] = c * v1 - s * v2 + w * d[1]
    out[..., 1] = s * v1 + c * v2 - w * d[0]
    out[..., 2] = w
    return out


def _shape(model: Any, s: Any) -> _F:
    """``s`` as one shape of ``model`` (a Swimmer or a ClosedFormModel), ``(n,)``."""
    n = _arrays.model(model).n_params
    a = _arrays.real_array(s, "s", (1,))
    if a.shape != (n,):
        raise _arrays.InputError(f"s must be one shape of {n} parameters, got shape {a.shape}")
    return a


class Gauge:
    r"""A shape-dependent rigid offset :math:`\Omega(s) = (d_1(s), d_2(s), \phi(s))`.

    Parameters
    ----------
    offset : callable ``s -> (3,)``
        ``(d1, d2, phi)`` of ``Omega(s)``.
    jacobian : callable ``s -> (3, n)``
        Its derivative with respect to ``s``.

    Example
    -------
    >>> import numpy as np, swimrs
    >>> from swimrs import gauge
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(1))
    >>> g = gauge.Gauge.linear(0.1 * np.eye(3)[:, :2], base=np.zeros(2))
    >>> g.connection(sw, [0.1, 0.0]).shape, g.curvature(sw, [0.1, 0.0]).shape
    ((3, 2), (3, 2, 2))
    """

    def __init__(
        self, offset: Callable[[_F], ArrayLike], jacobian: Callable[[_F], ArrayLike]
    ) -> None:
        if not (callable(offset) and callable(jacobian)):
            raise _arrays.InputError("offset and jacobian must be callables of s")
        self.offset, self.jacobian = offset, jacobian

    @classmethod
    def linear(cls, matrix: Any, base: ArrayLike) -> Gauge:
        """``Omega(s) = matrix (s - base)``: the identity at ``base``."""
        m = _arrays.bounded(_arrays.real_array(matrix, "matrix", (2,)), "matrix")
        b = _arrays.bounded(_arrays.real_array(base, "base", (1,)), "base")
        if m.shape != (3, b.shape[0]):
            raise _arrays.InputError(f"matrix must be (3, {b.shape[0]}), got {m.shape}")
        return cls(lambda s: m @ (np.asarray(s, dtype=float) - b), lambda s: m)

    def _at(self, s: Any) -> tuple[_F, _F]:
        s = _arrays.real_array(s, "s", (1,))
        om = _arrays.real_array(self.offset(s), "the gauge offset", (1,))
        jac = _arrays.real_array(self.jacobian(s), "the gauge jacobian", (2,))
        _arrays.bounded(om, f"the gauge offset at s={_arrays.describe(s.tolist())}")
        _arrays.bounded(jac, f"the gauge jacobian at s={_arrays.describe(s.tolist())}")
        if om.shape != (3,) or jac.shape != (3, len(s)):
            raise _arrays.InputError(
                f"the gauge must give an offset (3,) and a jacobian (3, {len(s)}); got "
                f"{om.shape} and {jac.shape}"
            )
        return om, jac

    def connection(self, model: Model, s: ArrayLike) -> _F:
        """The transformed connection ``A~(s)`` (3, n)."""
        s = _shape(model, s)
        om, jac = self._at(s)
        a = np.asarray(model.connection(s), dtype=float)
        d = om[:2]
        jd = np.array([-d[1], d[0]])
        out = adjoint(om, a.T).T
        out[:2] += -np.outer(jd, jac[2]) + jac[:2]
        out[2] += jac[2]
        return np.asarray(out, dtype=np.float64)

    def curvature(self, model: Model, s: ArrayLike) -> _F:
        r"""The transformed curvature :math:`\tilde F = \mathrm{Ad}_\Omega F` (3, n, n)."""
        s = _shape(model, s)
        om, _ = self._at(s)
        f = np.asarray(model.curvature(s), dtype=float)
        return np.moveaxis(adjoint(om, np.moveaxis(f, 0, -1)), -1, 0)
