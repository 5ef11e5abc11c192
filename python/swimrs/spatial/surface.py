"""Static closed surfaces given as a map of the sphere: ``X(u, v)``, ``u`` the azimuth on
``[0, 2 pi)``, ``v`` the polar angle on ``[0, pi]``."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _arrays, _core, _ranges
from .shapes import SpatialShape

#: A surface function: ``(u, v)`` (float arrays of one shape) to ``(x, y, z)``.
SurfaceFunction = Callable[[NDArray[np.float64], NDArray[np.float64]], Any]


class SurfaceShape(SpatialShape):
    """A static closed surface ``X(u, v) = (x, y, z)`` on ``[0, 2 pi) x [0, pi]``: a smooth
    one-to-one map of the sphere, ``u`` the azimuth and ``v`` the polar angle (one point at
    each pole, ``X(u, 0)`` and ``X(u, pi)`` independent of ``u``). Smooth means smooth as a
    function on the sphere, ``X = F(sin v cos u, sin v sin u, cos v)`` with ``F`` smooth: a
    reparametrised polar angle that is not odd at the poles, or a twist ``u + f(v)``, is only
    finitely smooth there. The solvers check how well the grid resolves the map (its Fourier
    tail enters every estimate), refuse a fold or a map covering the body more than once, and
    raise ``SolverError`` rather than return an unresolved number.

    ``function(u, v)`` takes two float arrays of one shape and returns ``(x, y, z)`` (three
    arrays of that shape, or one array with a last axis of 3); it must be vectorised. The
    shape has no parameters (``n_params = 0``); :func:`swimrs.spatial.added_mass` solves the
    exterior problem by fundamental solutions on the double Fourier sphere
    (``method="sources"``), error-controlled, about the coordinates' origin.

    Parameters
    ----------
    function : callable
    name : str
        For ``repr`` and messages.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import spatial
    >>> egg = spatial.SurfaceShape(
    ...     lambda u, v: (1.5 * np.sin(v) * np.cos(u), 1.2 * np.sin(v) * np.sin(u), np.cos(v))
    ... )
    >>> round(egg.volume(), 12) == round(4 * np.pi * 1.5 * 1.2 / 3, 12)
    True
    """

    n_params = 0

    def __init__(self, function: SurfaceFunction, *, name: str = "surface") -> None:
        if not callable(function):
            raise _arrays.InputError(
                f"function must be a callable (u, v) -> (x, y, z), got {_arrays.describe(function)}"
            )
        if not isinstance(name, str):
            raise _arrays.InputError(f"name must be a str, got {_arrays.describe(name)}")
        self.function = function
        self.name = name
        # one call on a small grid: a malformed function fails here, not inside a solve
        self.points(np.array([0.0, 1.0]), np.array([0.5, 2.0]))

    def __repr__(self) -> str:
        return f"SurfaceShape({self.name})"

    def points(self, u: ArrayLike, v: ArrayLike) -> NDArray[np.float64]:
        """The points ``X(u, v)``: an array of shape ``u.shape + (3,)``; raises ``InputError``
        if the function returns anything else or a value that is not finite.

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import spatial
        >>> ball = spatial.SurfaceShape(
        ...     lambda u, v: (np.sin(v) * np.cos(u), np.sin(v) * np.sin(u), np.cos(v))
        ... )
        >>> ball.points([0.0], [np.pi / 2]).round(12).tolist()
        [[1.0, 0.0, 0.0]]
        """
        au, av = _arrays.real_array(u, "u", (0, 1, 2)), _arrays.real_array(v, "v", (0, 1, 2))
        try:
            uu, vv = np.broadcast_arrays(au, av)
        except ValueError as e:
            raise _arrays.InputError(
                f"u and v must have one shape (or broadcast), got {au.shape} and {av.shape}"
            ) from e
        out = self.function(np.array(uu), np.array(vv))
        try:
            x = np.asarray(out, dtype=np.float64)
        except (TypeError, ValueError) as e:
            raise _arrays.InputError(
                f"{self.name}: function(u, v) must return (x, y, z) arrays, got "
                f"{_arrays.describe(out)}"
            ) from e
        # three arrays (a tuple or list, or an array of that layout) stack on a last axis; an
        # array already of shape u.shape + (3,) is taken as it is
        stacked = isinstance(out, (tuple, list)) or x.shape != (*uu.shape, 3)
        if stacked and x.shape == (3, *uu.shape):
            x = np.moveaxis(x, 0, -1)
        if x.shape != (*uu.shape, 3):
            raise _arrays.InputError(
                f"{self.name}: function(u, v) returned shape {x.shape} for parameters of shape "
                f"{uu.shape}; expected three arrays of that shape"
            )
        bad = ~np.isfinite(x).all(axis=-1)
        if bad.any():
            k = np.argwhere(bad)[0]
            raise _arrays.InputError(
                f"{self.name}: X(u, v) is not finite at u={float(uu[tuple(k)])!r}, "
                f"v={float(vv[tuple(k)])!r}: {x[tuple(k)].tolist()}"
            )
        return np.ascontiguousarray(x)

    def rows(self, u: NDArray[np.float64], v: NDArray[np.float64]) -> NDArray[np.float64]:
        """:meth:`points` at flat ``u``, ``v``: shape ``(n, 3)`` (what the solvers call).

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import spatial
        >>> ball = spatial.SurfaceShape(
        ...     lambda u, v: (np.sin(v) * np.cos(u), np.sin(v) * np.sin(u), np.cos(v))
        ... )
        >>> ball.rows(np.zeros(4), np.full(4, np.pi)).shape
        (4, 3)
        """
        return self.points(np.ravel(u), np.ravel(v))

    def _check(self, s: NDArray[np.float64]) -> None:
        return None

    def radius(self, s: ArrayLike, theta: ArrayLike, phi: ArrayLike) -> NDArray[np.float64]:
        """A surface given by a map has no radius function: raises ``InputError`` (use
        :meth:`points`)."""
        raise _arrays.InputError(f"{self.name}: a SurfaceShape has no radius; use points(u, v)")

    def surface(
        self, s: ArrayLike | None = None, n: int = 40
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Points on an ``(n, 2n + 1)`` grid of ``(v, u)``, the seam repeated: ``x, y, z`` for
        plotting (in the surface's own coordinates).

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import spatial
        >>> ball = spatial.SurfaceShape(
        ...     lambda u, v: (np.sin(v) * np.cos(u), np.sin(v) * np.sin(u), np.cos(v))
        ... )
        >>> x, y, z = ball.surface(n=9)
        >>> x.shape
        (9, 19)
        """
        self._no_params(s)
        n = _ranges.integer(n, "n.surface", "n")
        v, u = np.meshgrid(np.linspace(0.0, np.pi, n), np.linspace(0.0, 2 * np.pi, 2 * n + 1))
        p = self.points(u.T, v.T)
        return p[..., 0], p[..., 1], p[..., 2]

    def _no_params(self, s: ArrayLike | None) -> None:
        if s is not None:
            self.validate(s)

    def moments(self, solver_tol: float = 1e-12) -> tuple[float, float, NDArray[np.float64]]:
        """The area, the enclosed volume and the centroid, by the spectral quadrature of the
        double Fourier sphere: resolutions ``N = 16, 24, ...`` until two successive ones agree
        to ``solver_tol`` (relative to the area, the volume and the size), else
        ``SolverError``.

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import spatial
        >>> ball = spatial.SurfaceShape(
        ...     lambda u, v: (np.sin(v) * np.cos(u), np.sin(v) * np.sin(u), np.cos(v) + 2.0)
        ... )
        >>> area, volume, c = ball.moments()
        >>> round(area / np.pi, 12), round(volume / np.pi, 12), (c.round(12) + 0.0).tolist()
        (4.0, 1.333333333333, [0.0, 0.0, 2.0])
        """
        tol = _ranges.real(solver_tol, "solver_tol")
        prev = None
        why = "no resolution compared"
        for n in range(16, int(_core.LIMITS["max_resolution_3d"]) + 1, 8):
            area, volume, c, tail, fold = _core.spatial_surface_moments(self.rows, n)
            cur = np.array([area, volume, *c])
            if prev is not None:
                size = np.array([area, volume] + [np.sqrt(area)] * 3)
                diff = float(np.max(np.abs(cur - prev) / size))
                why = (
                    f"at N={n} successive resolutions differ by {diff:.3e}, the map's Fourier "
                    f"tail is {tail:.3e}"
                )
                if max(diff, tail) <= tol:
                    if fold is not None:
                        raise _core.ShapeError(f"{self.name}: {fold}")
                    return area, volume, np.asarray(c)
            prev = cur
        raise _core.SolverError(
            f"{self.name}: the moments did not reach solver_tol={tol:g} ({why}); relax "
            "solver_tol, or make X(u, v) smooth as a function on the sphere"
        )

    def volume(self, s: ArrayLike | None = None) -> float:
        """The enclosed volume (:meth:`moments` at its default resolution)."""
        self._no_params(s)
        return self.moments()[1]

    def centre(self, s: ArrayLike | None = None) -> NDArray[np.float64]:
        """The centroid of the enclosed volume (uniform density)."""
        self._no_params(s)
        return self.moments()[2]
