"""Gauge: a change of the body frame by a shape-dependent rigid offset (eq. gauge_equations).

A new choice of standard shapes ``S~_0 = Omega(s) S_0`` with ``Omega(s) = (R(phi(s)), d(s))``
in SE(2) moves the body frame to ``g~ = g Omega^-1`` (the located shapes do not change). The
body velocity becomes ``xi~ = Ad_Omega xi + Omega d(Omega^-1)/dt``, so with ``xi = -A s'``

``A~_i = Ad_Omega A_i - Omega d_i Omega^-1``
``     = (R v_i - w_i J d - (d_i phi) J d + d_i d, w_i + d_i phi)``

(eq. gauge_equations / transformation_law), the curvature transforms covariantly,
``F~_ij = Ad_Omega F_ij``, and the net motion of a closed stroke from ``s_0`` is conjugated by
``Omega(s_0)`` (unchanged when ``Omega(s_0)`` is the identity).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _arrays

_F = NDArray[np.float64]


def adjoint(omega: _F, xi: _F) -> _F:
    """``Ad_Omega (v, w) = (R v - w J d, w)`` for ``Omega = (d1, d2, phi)``; ``xi`` (..., 3)."""
    d, phi = np.asarray(omega[:2], dtype=float), float(omega[2])
    c, s = np.cos(phi), np.sin(phi)
    xi = np.asarray(xi, dtype=float)
    out = np.empty_like(xi)
    v1, v2, w = xi[..., 0], xi[..., 1], xi[..., 2]
    out[..., 0] = c * v1 - s * v2 + w * d[1]
    out[..., 1] = s * v1 + c * v2 - w * d[0]
    out[..., 2] = w
    return out


class Gauge:
    """A shape-dependent rigid offset ``Omega(s) = (d1(s), d2(s), phi(s))``.

    Parameters
    ----------
    offset : callable ``s -> (3,)``
        ``(d1, d2, phi)`` of ``Omega(s)``.
    jacobian : callable ``s -> (3, n)``
        Its derivative with respect to ``s``.
    """

    def __init__(self, offset: Callable[[_F], Any], jacobian: Callable[[_F], Any]) -> None:
        if not (callable(offset) and callable(jacobian)):
            raise _arrays.InputError("offset and jacobian must be callables of s")
        self.offset, self.jacobian = offset, jacobian

    @classmethod
    def linear(cls, matrix: Any, base: Any) -> Gauge:
        """``Omega(s) = matrix (s - base)``: the identity at ``base``."""
        m = _arrays.real_array(matrix, "matrix", (2,))
        b = _arrays.real_array(base, "base", (1,))
        if m.shape != (3, b.shape[0]):
            raise _arrays.InputError(f"matrix must be (3, {b.shape[0]}), got {m.shape}")
        return cls(lambda s: m @ (np.asarray(s, dtype=float) - b), lambda s: m)

    def _at(self, s: Any) -> tuple[_F, _F]:
        om = np.asarray(self.offset(np.asarray(s, dtype=float)), dtype=float)
        jac = np.asarray(self.jacobian(np.asarray(s, dtype=float)), dtype=float)
        if om.shape != (3,) or jac.shape != (3, len(s)):
            raise _arrays.InputError(
                f"the gauge must give an offset (3,) and a jacobian (3, {len(s)}); got "
                f"{om.shape} and {jac.shape}"
            )
        return om, jac

    def connection(self, model: Any, s: Any) -> _F:
        """The transformed connection ``A~(s)`` (3, n)."""
        s = np.asarray(s, dtype=float)
        om, jac = self._at(s)
        a = np.asarray(model.connection(s), dtype=float)
        d = om[:2]
        jd = np.array([-d[1], d[0]])
        out = adjoint(om, a.T).T
        out[:2] += -np.outer(jd, jac[2]) + jac[:2]
        out[2] += jac[2]
        return out

    def curvature(self, model: Any, s: Any) -> _F:
        """The transformed curvature ``F~ = Ad_Omega F`` (3, n, n)."""
        s = np.asarray(s, dtype=float)
        om, _ = self._at(s)
        f = np.asarray(model.curvature(s), dtype=float)
        return np.moveaxis(adjoint(om, np.moveaxis(f, 0, -1)), -1, 0)
