"""3-D shape families: ellipsoids and near-spherical star-shaped bodies."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _arrays, _core, _ranges


class SpatialShape:
    """A family of closed surfaces with ``n_params`` real shape parameters (the base of
    :class:`EllipsoidShape` and :class:`SphericalShape`).

    Example
    -------
    >>> from swimrs import spatial
    >>> isinstance(spatial.SphericalShape([(2, 0)]), spatial.SpatialShape)
    True
    """

    #: Number of shape parameters.
    n_params: int

    def validate(self, s: ArrayLike) -> NDArray[np.float64]:
        """``s`` as a float array of shape ``(n_params,)``; raises ``ShapeError`` outside the
        admissible set and ``InputError`` for a wrong length or a non-finite entry."""
        a = _arrays.real_array(s, "s", (1,))
        if a.shape[0] != self.n_params:
            raise _arrays.InputError(f"s must have {self.n_params} entries, got shape {a.shape}")
        _arrays.finite(a, "s")
        self._check(a)
        return a

    def _check(self, s: NDArray[np.float64]) -> None:
        raise NotImplementedError  # pragma: no cover - abstract

    def radius(self, s: ArrayLike, theta: ArrayLike, phi: ArrayLike) -> NDArray[np.float64]:
        """The distance ``r(theta, phi)`` of the surface from the parametrisation's origin."""
        raise NotImplementedError  # pragma: no cover - abstract

    def surface(
        self, s: ArrayLike, n: int = 40
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Points of the surface on an ``(n, 2n)`` grid of ``(theta, phi)`` in the body frame:
        three arrays ``x, y, z`` of shape ``(n, 2n + 1)`` (the seam repeated), for plotting.

        Example
        -------
        >>> from swimrs import spatial
        >>> x, y, z = spatial.EllipsoidShape().surface([2.0, 1.0, 1.0], n=9)
        >>> x.shape, round(float(x.max()), 12)
        ((9, 19), 2.0)
        """
        a = self.validate(s)
        n = _ranges.integer(n, "n.surface", "n")
        th = np.linspace(0.0, np.pi, n)
        ph = np.linspace(0.0, 2 * np.pi, 2 * n + 1)
        T, P = np.meshgrid(th, ph, indexing="ij")
        r = self.radius(a, T, P)
        c = self.centre(a)
        return (
            r * np.sin(T) * np.cos(P) - c[0],
            r * np.sin(T) * np.sin(P) - c[1],
            r * np.cos(T) - c[2],
        )

    def centre(self, s: ArrayLike) -> NDArray[np.float64]:
        """The centre of mass (uniform density) in the parametrisation's coordinates: the
        origin of the body frame."""
        raise NotImplementedError  # pragma: no cover - abstract


#: The smallest and largest semi-axis of an ellipsoid (``rho a^5`` stays a finite double).
AXIS_MIN, AXIS_MAX = 1e-30, 1e30


class EllipsoidShape(SpatialShape):
    """Ellipsoids ``x^2/a^2 + y^2/b^2 + z^2/c^2 = 1`` with the semi-axes ``s = (a, b, c)`` as
    the shape parameters; admissible while every semi-axis is positive. Mirror-symmetric about
    its three planes, so strokes of the semi-axes alone give no net motion.

    Example
    -------
    >>> from swimrs import spatial
    >>> shape = spatial.EllipsoidShape()
    >>> shape.n_params, shape.validate([2, 1, 1]).tolist()
    (3, [2.0, 1.0, 1.0])
    """

    n_params = 3

    def __repr__(self) -> str:
        return "EllipsoidShape()"

    def _check(self, s: NDArray[np.float64]) -> None:
        bad = np.flatnonzero(~(s > 0))
        if len(bad):
            raise _core.ShapeError(
                f"semi-axis s[{bad[0]}]={_arrays.fmt(float(s[bad[0]]))} must be > 0"
            )
        out = np.flatnonzero(~((s >= AXIS_MIN) & (s <= AXIS_MAX)))
        if len(out):
            raise _core.ShapeError(
                f"semi-axis s[{out[0]}]={_arrays.fmt(float(s[out[0]]))} must be in "
                f"[{AXIS_MIN:g}, {AXIS_MAX:g}] (the rotational added mass grows as the fifth "
                "power of the size and must stay a finite double)"
            )

    def radius(self, s: ArrayLike, theta: ArrayLike, phi: ArrayLike) -> NDArray[np.float64]:
        """``r = (sin^2 t cos^2 p / a^2 + sin^2 t sin^2 p / b^2 + cos^2 t / c^2)^(-1/2)``.

        Example
        -------
        >>> from swimrs import spatial
        >>> float(spatial.EllipsoidShape().radius([2, 1, 3], 0.0, 0.0))
        3.0
        """
        a, b, c = self.validate(s)
        t, p = _angles(theta, phi)
        f = (np.sin(t) * np.cos(p) / a) ** 2 + (np.sin(t) * np.sin(p) / b) ** 2
        return np.asarray(1.0 / np.sqrt(f + (np.cos(t) / c) ** 2))

    def centre(self, s: ArrayLike) -> NDArray[np.float64]:
        """The origin: an ellipsoid is centred by construction.

        Example
        -------
        >>> from swimrs import spatial
        >>> spatial.EllipsoidShape().centre([2, 1, 1]).tolist()
        [0.0, 0.0, 0.0]
        """
        self.validate(s)
        return np.zeros(3)


def _angles(theta: Any, phi: Any) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``theta``, ``phi`` as finite float arrays of one broadcast shape."""
    t = _arrays.finite(np.asarray(_arrays.numeric(theta, "theta"), dtype=float), "theta")
    p = _arrays.finite(np.asarray(_arrays.numeric(phi, "phi"), dtype=float), "phi")
    try:
        tb, pb = np.broadcast_arrays(t, p)
    except ValueError:
        raise _arrays.InputError(
            f"theta and phi must broadcast together, got shapes {t.shape} and {p.shape}"
        ) from None
    return np.asarray(tb, dtype=float), np.asarray(pb, dtype=float)


def _modes(modes: Any) -> list[tuple[int, int]]:
    if not isinstance(modes, Sequence) or isinstance(modes, str):
        raise _arrays.InputError(
            f"modes must be a sequence of (l, m) pairs, got {_arrays.describe(modes)}"
        )
    _ranges.integer(len(modes), "n_modes.spatial", "len(modes)")
    out = []
    for k, lm in enumerate(modes):
        if not isinstance(lm, Sequence) or len(lm) != 2:
            raise _arrays.InputError(
                f"modes[{k}] must be a pair (l, m), got {_arrays.describe(lm)}"
            )
        lv = _ranges.integer(lm[0], "l.spatial", f"modes[{k}] l")
        mv = _arrays.integer(lm[1], f"modes[{k}] m", -lv, lv)
        out.append((lv, mv))
    if len(set(out)) != len(out):
        raise _arrays.InputError(f"modes must be distinct, got {out}")
    return out


class SphericalShape(SpatialShape):
    """Near-spherical star-shaped bodies ``r(theta, phi) = 1 + eps sum_j s_j Y_{l_j m_j}``,
    the 3-D analogue of the Mason–Burdick family.

    ``Y_lm`` are the real orthonormal spherical harmonics without the Condon–Shortley phase
    (``Y_l,m>0 ~ cos(m phi)``, ``Y_l,-m ~ sin(m phi)``). Admissible while ``min r > 0`` (the
    error message gives the measured minimum). The body has uniform density; its frame's origin
    is its centre of mass, its axes those of the parametrisation.

    Parameters
    ----------
    modes : sequence of (l, m)
        Distinct modes, ``0 <= l <= 24``, ``|m| <= l``.
    eps : float
        Amplitude scale.

    Example
    -------
    >>> from swimrs import spatial
    >>> shape = spatial.SphericalShape([(2, 0), (3, 1)], eps=0.1)
    >>> shape.n_params, round(shape.volume([0.0, 0.0]), 12)
    (2, 4.188790204786)
    """

    def __init__(self, modes: Sequence[tuple[int, int]], eps: float = 0.1) -> None:
        self.modes = _modes(modes)
        self.eps = _ranges.real(eps, "eps.conversion", "eps")
        self.n_params = len(self.modes)

    def __repr__(self) -> str:
        return f"SphericalShape({self.modes}, eps={self.eps})"

    def _moments(
        self, s: NDArray[np.float64]
    ) -> tuple[float, NDArray[np.float64], NDArray[np.float64]]:
        v, c, inertia = _core.spatial_star_moments(self.modes, self.eps, s.tolist())
        return float(v), np.asarray(c), np.asarray(inertia)

    def _check(self, s: NDArray[np.float64]) -> None:
        self._moments(s)

    def radius(self, s: ArrayLike, theta: ArrayLike, phi: ArrayLike) -> NDArray[np.float64]:
        """``r(theta, phi)`` about the parametrisation's origin.

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import spatial
        >>> shape = spatial.SphericalShape([(1, 0)], eps=0.1)
        >>> r = shape.radius([1.0], 0.0, 0.0)
        >>> bool(np.isclose(r, 1 + 0.1 * np.sqrt(3 / (4 * np.pi))))
        True
        """
        a = self.validate(s)
        t, p = _angles(theta, phi)
        _arrays.check_output(float(t.size), "radius samples")
        r = _core.spatial_star_radius(
            self.modes, self.eps, a.tolist(), np.ravel(t).tolist(), np.ravel(p).tolist()
        )
        return np.asarray(r, dtype=float).reshape(t.shape)

    def centre(self, s: ArrayLike) -> NDArray[np.float64]:
        """The centre of mass of the uniform solid in the parametrisation's coordinates.

        Example
        -------
        >>> from swimrs import spatial
        >>> c = spatial.SphericalShape([(1, 0)], eps=1e-3).centre([1.0])
        >>> round(float(c[2]), 6)
        0.000489
        """
        return self._moments(self.validate(s))[1]

    def volume(self, s: ArrayLike) -> float:
        """The enclosed volume ``int r^3 / 3 dOmega``.

        Example
        -------
        >>> from swimrs import spatial
        >>> round(spatial.SphericalShape([(2, 0)], eps=0.1).volume([0.0]), 12)
        4.188790204786
        """
        return self._moments(self.validate(s))[0]

    def inertia(self, s: ArrayLike, mass: float = 1.0) -> NDArray[np.float64]:
        """The (3, 3) inertia tensor of the uniform solid of mass ``mass`` about its centre.

        Example
        -------
        >>> from swimrs import spatial
        >>> i = spatial.SphericalShape([(2, 0)], eps=0.1).inertia([0.0], mass=5.0)
        >>> round(float(i[0, 0]), 12)  # 2/5 M R^2
        2.0
        """
        m = _ranges.scale(mass, "mass")
        return m * self._moments(self.validate(s))[2]
