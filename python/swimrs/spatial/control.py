r"""Controllability of a 3-D swimmer [ZC, § 4] on SE(3) × shape space (× impulse).

Every field of the swimmer is invariant under the group: at a state ``(g, s, mu)`` it is
``(xi, s', mu')`` with the body-frame velocity ``xi`` (the left-invariant part, ``g' = g xi``)
and ``xi, s', mu'`` functions of ``(s, mu)`` alone:

- control field ``j``: ``xi = -A_j(s)``, ``s' = e_j``, ``mu' = B(mu, xi)``;
- drift (with impulse): ``xi = M_r(s)^-1 mu``, ``s' = 0``, ``mu' = B(mu, xi)``,

with Kirchhoff's ``B((P, Pi), (V, Omega)) = (P x Omega, Pi x Omega + P x V)``. The bracket of two
such fields is again one: ``xi_[X,Y] = [xi_X, xi_Y] + D xi_Y . v_X - D xi_X . v_Y`` (the se(3)
bracket ``[(V1, W1), (V2, W2)] = (W1 x V2 - W2 x V1, W1 x W2)``) and
``v_[X,Y] = D v_Y . v_X - D v_X . v_Y`` on ``v = (s', mu')``, with the Jacobians exact from the
differentiated exterior solve (:meth:`Swimmer.locked_jet`), so brackets to depth 2 are exact.
With zero impulse ``[X_i, X_j] = (-F_ij, 0)``, the curvature.

**What bounds the rank.** The spatial impulse ``Ad*_{g^-1} mu`` (six components) is conserved by
every field, so every field and bracket satisfies ``mu' = B(mu, xi)`` and the rank with impulse
is at most ``dim - 6 = 6 + n`` of the ``12 + n`` states; :func:`lie_brackets` reports how far
each column is from that (``"impulse_defect"``, zero to rounding: a check of the brackets).
With zero impulse the system lives on ``SE(3) x S`` and the rank is at most ``6 + n``.
"""

from __future__ import annotations

from itertools import combinations
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _arrays, _ranges
from .._progress import with_progress
from .swimmer import Swimmer

_F = NDArray[np.float64]

#: Deepest bracket served exactly (first shape derivatives of ``A`` and ``M_r^-1``).
MAX_DEPTH = 2


def _b(mu: _F, xi: _F) -> _F:
    """Kirchhoff's ``B(mu, xi)``: ``mu' = (P x Omega, Pi x Omega + P x V)``."""
    p, pi, v, w = mu[:3], mu[3:], xi[:3], xi[3:]
    return np.concatenate([np.cross(p, w), np.cross(pi, w) + np.cross(p, v)])


def _se3(x: _F, y: _F) -> _F:
    """The se(3) bracket of body velocities ``(V, Omega)``."""
    return np.concatenate([np.cross(x[3:], y[:3]) - np.cross(y[3:], x[:3]), np.cross(x[3:], y[3:])])


class _Field:
    """A group-invariant field: ``xi`` (6), ``v`` (m) and their Jacobians over ``p``."""

    def __init__(self, xi: _F, dxi: _F, v: _F, dv: _F, word: str) -> None:
        self.xi, self.dxi, self.v, self.dv, self.word = xi, dxi, v, dv, word

    def vector(self) -> _F:
        return np.concatenate([self.xi, self.v])


def _fields(jet: dict[str, Any], mu: _F | None) -> list[_Field]:
    """The drift (with impulse) and the control fields at ``(s, mu)``, with exact Jacobians
    over ``p = (s, mu)``."""
    a, da = jet["connection"], jet["connection_derivatives"]
    n = a.shape[1]
    free = mu is not None
    m = n + (6 if free else 0)
    out = []
    for j in range(n):
        xi = -a[:, j]
        dxi = np.zeros((6, m))
        dxi[:, :n] = -da[:, :, j].T
        v = np.zeros(m)
        v[j] = 1.0
        dv = np.zeros((m, m))
        if mu is not None:
            v[n:] = _b(mu, xi)
            for i in range(n):
                dv[n:, i] = _b(mu, dxi[:, i])
            for k in range(6):
                dv[n:, n + k] = _b(np.eye(6)[k], xi)
        out.append(_Field(xi, dxi, v, dv, f"X{j + 1}"))
    if mu is None:
        return out
    minv = np.linalg.inv(jet["mass"])
    dminv = -np.einsum("ab,ibc,cd->iad", minv, jet["mass_derivatives"], minv)
    xi = minv @ mu
    dxi = np.zeros((6, m))
    dxi[:, :n] = np.einsum("iab,b->ai", dminv, mu)
    dxi[:, n:] = minv
    v = np.zeros(m)
    v[n:] = _b(mu, xi)
    dv = np.zeros((m, m))
    for i in range(m):
        e = np.eye(6)[i - n] if i >= n else np.zeros(6)
        dv[n:, i] = _b(mu, dxi[:, i]) + _b(e, xi)
    return [_Field(xi, dxi, v, dv, "f"), *out]


def _bracket(x: _Field, y: _Field) -> _Field:
    """``[X, Y]`` of two group-invariant fields (the Jacobian convention ``DY X - DX Y``); its
    own Jacobian is not formed (depth 2 is the deepest)."""
    xi = _se3(x.xi, y.xi) + y.dxi @ x.v - x.dxi @ y.v
    v = y.dv @ x.v - x.dv @ y.v
    return _Field(xi, np.zeros((6, 0)), v, np.zeros((len(v), 0)), f"[{x.word},{y.word}]")


def _impulse(sw: Swimmer, impulse: ArrayLike | None) -> _F | None:
    if impulse is None:
        return None
    mu = _arrays.finite(_arrays.real_array(impulse, "impulse", (1,)), "impulse")
    if mu.shape != (6,):
        raise _arrays.InputError(f"impulse must be (P, Pi) of shape (6,), got {mu.shape}")
    return mu


def lie_brackets(
    sw: Swimmer, s: ArrayLike, impulse: ArrayLike | None = None, depth: int = 2
) -> dict[str, Any]:
    """The fields and their brackets to ``depth`` (1 or 2) at the shape ``s`` and, with
    ``impulse`` (the body-frame ``(P, Pi)``, shape (6,)), the impulse ``mu``; without it the
    driftless system of zero impulse on ``SE(3) x S``.

    Returns
    -------
    dict
        ``words`` (names, ``"f"`` the drift, ``"X1"``.. the controls, ``"[X1,X2]"``..),
        ``vectors`` (k, dim): each as ``(xi (6), s' (n)[, mu' (6)])``, ``dim`` (the state's
        dimension: ``6 + n`` or ``12 + n``), ``impulse_defect`` (the largest
        ``|mu' - B(mu, xi)|`` over the columns relative to their scale: zero to rounding, the
        conservation of the spatial impulse), ``info`` (the solve).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import spatial
    >>> sw = spatial.Swimmer(spatial.SphericalShape([(2, 1), (2, -1), (3, -2)], 0.15))
    >>> br = spatial.lie_brackets(sw, [0.3, -0.2, 0.4])
    >>> f = sw.curvature([0.3, -0.2, 0.4])
    >>> br["words"][3], bool(np.allclose(br["vectors"][3][:6], -f[:, 0, 1], rtol=0, atol=1e-15))
    ('[X1,X2]', True)
    """
    if not isinstance(sw, Swimmer):
        raise _arrays.InputError(f"sw must be a spatial.Swimmer, got {_arrays.describe(sw)}")
    d = _ranges.integer(depth, "depth.spatial", "depth")
    mu = _impulse(sw, impulse)
    jet = sw.locked_jet(s)
    fields = _fields(jet, mu)
    cols = list(fields)
    if d >= 2:
        cols += [_bracket(x, y) for x, y in combinations(fields, 2)]
    vec = np.array([c.vector() for c in cols])
    n = jet["connection"].shape[1]
    defect = 0.0
    if mu is not None:
        scale = max(float(np.abs(vec).max()), 1e-300) * max(1.0, float(np.abs(mu).max()))
        defect = max(float(np.abs(c.v[n:] - _b(mu, c.xi)).max()) for c in cols) / scale
    return {
        "words": [c.word for c in cols],
        "vectors": vec,
        "dim": 6 + n + (6 if mu is not None else 0),
        "impulse_defect": defect,
        "info": jet["info"],
    }


def _rank(vectors: _F, tol: float) -> tuple[int, _F]:
    """The house's rank: unit columns, zero ones dropped, singular values above ``tol``."""
    norms = np.linalg.norm(vectors, axis=1)
    keep = norms > 1e-12 * max(float(norms.max()), 1e-300)
    if not keep.any():
        return 0, np.zeros(0)
    sv = np.linalg.svd(vectors[keep] / norms[keep, None], compute_uv=False)
    return int((sv > tol * sv[0]).sum()), sv


def lie_rank(
    sw: Swimmer,
    s: ArrayLike,
    impulse: ArrayLike | None = None,
    depth: int = 2,
    tol: float = 1e-8,
) -> tuple[int, NDArray[np.float64]]:
    """The rank of the fields and brackets to ``depth`` at ``(s, impulse)`` (as
    :func:`lie_brackets`) and the singular values of the unit columns: full rank is
    ``6 + n`` (zero impulse), and with impulse at most ``6 + n`` of ``12 + n`` (the spatial
    impulse is conserved).

    Example
    -------
    >>> from swimrs import spatial
    >>> sw = spatial.Swimmer(spatial.SphericalShape([(2, 1), (2, -1), (3, -2), (1, 0)], 0.15))
    >>> spatial.lie_rank(sw, [0.3, -0.2, 0.4, 0.1])[0]  # 4 controls and 6 curvatures
    10
    """
    t = _ranges.real(tol, "tol.rank", "tol")
    return _rank(lie_brackets(sw, s, impulse, depth)["vectors"], t)


def lie_rank_scan(
    sw: Swimmer,
    samples: ArrayLike,
    impulse: ArrayLike | None = None,
    depth: int = 2,
    tol: float = 1e-8,
    progress: bool | None = None,
) -> NDArray[np.int64]:
    """:func:`lie_rank` at each row of ``samples`` (k, n), with the same impulse, under a
    progress bar (default: for 8 shapes or more on a terminal). Each state costs one
    differentiated solve (about 0.1-1 s), so a scan is of hundreds of states, not millions.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import spatial
    >>> sw = spatial.Swimmer(spatial.SphericalShape([(2, 0), (3, 0)], 0.1), solver_tol=1e-8)
    >>> spatial.lie_rank_scan(sw, [[0.3, 0.2], [0.5, -0.1]], progress=False).tolist()
    [3, 3]
    """
    a, batched = _arrays.shape_params(samples, sw.shape.n_params, "samples")
    rows = a if batched else a[None, :]
    show = _arrays.boolean(progress, "progress", allow_none=True)

    def work(cb: Any) -> NDArray[np.int64]:
        out = np.zeros(len(rows), dtype=np.int64)
        for k, r in enumerate(rows):
            out[k] = lie_rank(sw, r, impulse, depth, tol)[0]
            if cb is not None:
                cb(k + 1, len(rows))
        return out

    return with_progress(work, len(rows), show, len(rows) >= 8, "3-D Lie ranks")
