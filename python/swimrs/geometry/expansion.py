r"""Geometric phase: the curvature prediction of the net motion of small closed strokes.

For a closed stroke :math:`\alpha` with :math:`p = 0` the net motion is
:math:`g_\mathrm{disp} = \exp z(\alpha)` with (the paper's section *Curvature of the
connection*, expanded about the start :math:`\alpha(0)`)

.. math::

   z = -\tfrac12 F_{ij} I_{ij} + \tfrac13 \bigl(F_{ij,k} + [A_i, F_{jk}]\bigr) I_{ijk}
       + O(r^4),

where :math:`I_{ij} = \int_{t_1 < t_2} ds^i(t_1)\, ds^j(t_2)` and :math:`I_{ijk}` is the third
iterated integral, :math:`F_{ij} = \partial_i A_j - \partial_j A_i - [A_i, A_j]` and
:math:`F_{ij,k} = \partial_k F_{ij}`, all at :math:`\alpha(0)`.

The paper prints the third-order coefficient with :math:`-[A_i, F_{jk}]`; with that sign the
remainder is only :math:`O(r^3)` (``printed=True`` reproduces it); with :math:`+` it is
:math:`O(r^4)`, in agreement with the Magnus expansion [Magnus] of
:math:`\dot g = g\,(-A \dot s)` (tests check both).

Conventions: :math:`A_i` is column :math:`i` of the connection
(:math:`\xi = M_r^{-1} p - A \dot s`) read as :math:`(v_1, v_2, w)` in se(2);
:math:`[(v, w), (v', w')] = (w J v' - w' J v, 0)` with :math:`J(v_1, v_2) = (-v_2, v_1)`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.polynomial import chebyshev as cheb
from numpy.typing import NDArray

from .. import _arrays, _ranges
from ..gaits import as_gait
from .phases import closed_period

if TYPE_CHECKING:
    from ..gaits import GaitLike
    from ..model import Model

__all__ = [
    "curvature_derivative",
    "geometric_phase",
    "iterated_integrals",
    "se2_bracket",
    "se2_exp",
]

_F = NDArray[np.float64]


def se2_bracket(x: _F, y: _F) -> _F:
    r"""The se(2) bracket :math:`[(v, w), (v', w')] = (w J v' - w' J v, 0)` with
    :math:`J(v_1, v_2) = (-v_2, v_1)`: the matrix commutator of se(2) in the coordinates
    ``(v1, v2, w)``; works on trailing axes of size 3
    (leading axes broadcast). Entries must be finite and within ``+-1e100``.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import geometry
    >>> geometry.se2_bracket(np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0]))  # [x, theta]
    array([ 0., -1.,  0.])
    """
    x, y = _arrays.vectors(x, "x"), _arrays.vectors(y, "y")
    try:
        shape = np.broadcast_shapes(x.shape, y.shape)
    except ValueError:
        raise _arrays.InputError(
            f"x and y must broadcast together, got shapes {x.shape} and {y.shape}"
        ) from None
    out = np.zeros(shape)
    out[..., 0] = -x[..., 2] * y[..., 1] + y[..., 2] * x[..., 1]
    out[..., 1] = x[..., 2] * y[..., 0] - y[..., 2] * x[..., 0]
    return out


def se2_exp(z: _F) -> _F:
    """The exponential of :math:`z = (v_1, v_2, w)` in se(2), as the net motion
    ``(dx, dy, dtheta)``;
    entries finite and within ``+-1e100``.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import geometry
    >>> np.round(geometry.se2_exp(np.array([1.0, 0.0, np.pi])), 12) + 0.0  # a half turn
    array([0.        , 0.63661977, 3.14159265])
    """
    zz = _arrays.vectors(z, "z")
    if zz.shape != (3,):
        raise _arrays.InputError(f"z must be (v1, v2, w), shape (3,), got {zz.shape}")
    v, w = zz[:2], float(zz[2])
    if abs(w) < 1e-8:
        a, b = 1 - w * w / 6, w / 2 - w**3 / 24
    else:
        a, b = np.sin(w) / w, (1 - np.cos(w)) / w
    return np.array([a * v[0] - b * v[1], b * v[0] + a * v[1], w])


def iterated_integrals(
    gait: GaitLike, period: float, n: int, panels: int = 64, nodes: int = 24
) -> tuple[_F, _F]:
    r"""Iterated integrals of a stroke over one period, about its start :math:`s(0)`.

    :math:`I_2[i, j] = \oint u^i\, ds^j` and
    :math:`I_3[i, j, k] = \oint \bigl(\int u^i\, ds^j\bigr)\, ds^k` with
    :math:`u = s - s(0)` (Chebyshev spectral integration on ``panels`` panels).

    Returns
    -------
    I2 : (n, n) array
    I3 : (n, n, n) array

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import geometry
    >>> from swimrs import gaits
    >>> g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 2)
    >>> I2, I3 = geometry.iterated_integrals(g, 2 * np.pi, 2)
    >>> round(float(I2[0, 1] - I2[1, 0]), 10)  # twice the signed area, 2 pi
    6.2831853072
    """
    g = as_gait(gait, n)
    period = _ranges.real(period, "period")
    panels = _ranges.integer(panels, "panels")
    nodes = _ranges.integer(nodes, "nodes")
    x = np.cos(np.pi * np.arange(nodes) / (nodes - 1))[::-1]
    s0 = np.asarray(g(0.0)[0], dtype=float)
    i2 = np.zeros((n, n))
    i3 = np.zeros((n, n, n))
    for p in range(panels):
        a, b = period * p / panels, period * (p + 1) / panels
        t = a + (b - a) * (x + 1) / 2
        s, ds = g(t)
        u = s - s0

        def cumulative(vals: _F, a: float = a, b: float = b) -> _F:
            flat = vals.reshape(nodes, -1)
            coef = cheb.chebint(cheb.chebfit(x, flat, nodes - 1), lbnd=-1) * (b - a) / 2
            return np.asarray(cheb.chebval(x, coef).T.reshape(vals.shape), dtype=np.float64)

        j2 = i2 + cumulative(np.einsum("ti,tj->tij", u, ds))
        j3 = i3 + cumulative(np.einsum("tij,tk->tijk", j2, ds))
        i2, i3 = j2[-1], j3[-1]
    return i2, i3


def curvature_derivative(a: _F, da: _F, d2a: _F) -> _F:
    r"""The shape derivative of the curvature, ``dF[c, i, j, k]`` :math:`= \partial_k F_{ij}`.

    From ``A`` (3, n), ``dA`` (n, 3, n), ``d2A`` (n, n, 3, n) (entries finite and within
    ``+-1e100``).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import geometry
    >>> import swimrs
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(1))
    >>> s = np.array([0.1, 0.05])
    >>> a, da = sw.connection(s), sw.connection_derivatives(s)
    >>> d2a = sw.connection_derivatives(s, order=2)
    >>> geometry.curvature_derivative(a, da, d2a).shape  # dF[c, i, j, k]
    (3, 2, 2, 2)
    """
    a = _arrays.bounded(_arrays.real_array(a, "a", (2,)), "a")
    n = a.shape[1]
    da = _arrays.bounded(_arrays.real_array(da, "da", (3,)), "da")
    d2a = _arrays.bounded(_arrays.real_array(d2a, "d2a", (4,)), "d2a")
    if a.shape[0] != 3 or da.shape != (n, 3, n) or d2a.shape != (n, n, 3, n):
        raise _arrays.InputError(
            f"a, da, d2a must have shapes (3, n), (n, 3, n), (n, n, 3, n); got {a.shape}, "
            f"{da.shape}, {d2a.shape}"
        )
    ai = a.T  # (n, 3): A_i
    dai = np.transpose(da, (0, 2, 1))  # [k, i, :] = d_k A_i
    d2ai = np.transpose(d2a, (0, 1, 3, 2))  # [k, l, i, :] = d_k d_l A_i
    out = np.zeros((3, n, n, n))
    for k in range(n):
        dd = d2ai[k]  # dd[i, j] = d_k d_i A_j (the second derivatives are symmetric)
        for i in range(n):
            for j in range(n):
                out[:, i, j, k] = (
                    dd[i, j]
                    - dd[j, i]
                    - se2_bracket(dai[k, i], ai[j])
                    - se2_bracket(ai[i], dai[k, j])
                )
    return out


def geometric_phase(model: Model, gait: GaitLike, order: int = 3, printed: bool = False) -> _F:
    r"""Curvature prediction of the net motion of one period of a closed stroke with ``p = 0``.

    Parameters
    ----------
    model : Swimmer or paper.ClosedFormModel
        A Swimmer with exact connection derivatives (conformal spectral or radial); a
        ClosedFormModel only for ``order=2`` (it has no connection derivatives).
    gait : closed Gait
    order : {2, 3}
        2: :math:`\exp(-\tfrac12 F_{ij} I_{ij})`; 3: with the third-order term.
    printed : bool
        Use the paper's printed third-order coefficient
        :math:`\tfrac13 (F_{ij,k} - [A_i, F_{jk}])`.

    Returns
    -------
    (3,) array
        Predicted ``(dx, dy, dtheta)`` in the body frame at the start.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import geometry
    >>> from swimrs import gaits, paper
    >>> cf = paper.ClosedFormModel()
    >>> g = gaits.Circle((0, 1), 0.1, 2 * np.pi, 3)
    >>> pred = geometry.geometric_phase(cf, g, order=2)  # -F_12 times the area, to 2nd order
    >>> bool(abs(pred[0] - cf.holonomy(g)[0]) < 1e-2 * abs(pred[0]))
    True
    """
    o = _ranges.integer(order, "order.expansion")
    printed = _arrays.boolean(printed, "printed")
    _arrays.model(model)
    exact = callable(getattr(model, "connection_derivatives", None))  # the full model's
    if o == 3 and not exact:
        raise _arrays.InputError(
            f"order=3 needs connection derivatives: model must be a Swimmer, got "
            f"{_arrays.describe(model)} (use order=2)"
        )
    n = model.n_params
    g, period = closed_period(gait, n)
    s0 = np.asarray(g(0.0)[0], dtype=float)
    a = model.connection(s0)
    f = model.curvature(s0)
    i2, i3 = iterated_integrals(g, period, n)
    z = -0.5 * np.einsum("cij,ij->c", f, i2)
    if o == 3:  # refused above for models without connection derivatives
        full: Any = model  # has connection_derivatives (checked above)
        da = full.connection_derivatives(s0)
        d2a = full.connection_derivatives(s0, order=2)
        df = curvature_derivative(a, da, d2a)
        sign = -1.0 if printed else 1.0
        br = se2_bracket(a.T[:, None, None, :], np.transpose(f, (1, 2, 0))[None, :, :, :])
        coef = df + sign * np.transpose(br, (3, 0, 1, 2))  # [c, i, j, k]
        z = z + np.einsum("cijk,ijk->c", coef, i3) / 3
    return se2_exp(z)
