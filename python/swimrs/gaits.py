"""Gaits: shape strokes ``s(t)`` and their rates ``s'(t)``, the swimmer's controls.

Circles and ellipses in a plane of shape space and general Fourier strokes are evaluated in Rust,
as are interpolated samples. A Python callable ``t -> (s, s')`` also works, as the slow path
(Python is called at every stage of every step).

Example
-------
>>> import numpy as np
>>> from swimrs import gaits
>>> g = gaits.Circle(plane=(0, 1), radius=1.0, period=2 * np.pi, n_params=3)
>>> s, s_dot = g(np.pi / 2)
>>> np.round(s, 12) + 0.0, np.round(g.acceleration(0.0), 12) + 0.0
(array([0., 1., 0.]), array([-1., 0., 0.]))
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _arrays, _core, _ranges

if TYPE_CHECKING:
    pass

__all__ = [
    "Circle",
    "Ellipse",
    "Fourier",
    "FunctionGait",
    "Gait",
    "GaitLike",
    "Samples",
    "as_gait",
]

_F = NDArray[np.float64]

#: Largest number of shape parameters of a gait (no model has more than a few hundred).
MAX_PARAMS = int(_ranges.RANGES["n_params"].high or 0)


def _require_finite(name: str, what: str, values: _F) -> None:
    bad = np.flatnonzero(~np.isfinite(values))
    if len(bad):
        raise _arrays.InputError(
            f"{name}: {what} of parameter {bad[0]} is {_arrays.fmt(float(values[bad[0]]))}; "
            "the stroke must stay finite"
        )


class Gait:
    """Common interface: ``gait(t) -> (s, s_dot)``; ``period`` (None if not periodic).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import gaits
    >>> g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
    >>> isinstance(g, gaits.Gait), g.period == 2 * np.pi, g(0.0)[0].shape
    (True, True, (3,))
    """

    _core: Any
    n_params: int
    period: float | None

    def __call__(self, t: Any) -> tuple[_F, _F]:
        """``(s(t), s'(t))``: each ``(k, n)`` for ``t`` of shape ``(k,)``, ``(n,)`` for a scalar."""
        tt = np.atleast_1d(_arrays.real_array(t, "t", (0, 1)))
        s, ds = self._eval(tt)
        if np.ndim(t) == 0:
            return s[0], ds[0]
        return s, ds

    def _eval(self, t: _F) -> tuple[_F, _F]:
        s, ds = self._core.eval(t)
        return np.asarray(s, dtype=np.float64), np.asarray(ds, dtype=np.float64)

    def acceleration(self, t: ArrayLike) -> _F:
        """``s''(t)``: ``(k, n)`` for ``t`` of shape ``(k,)``, ``(n,)`` for a scalar.

        Exact for :class:`Fourier` strokes; for other gaits a sixth-order central difference of
        ``s'`` with step ``h = 1e-3 max(1, |t|)`` (or ``1e-3`` of the period), whose error is
        ``O(h^6)`` plus rounding of order ``1e-13`` relative: fine for smooth strokes, not at
        the knots of piecewise interpolants.
        """
        tt = np.atleast_1d(_arrays.real_array(t, "t", (0, 1)))
        a = self._acceleration(tt)
        return a[0] if np.ndim(t) == 0 else a

    def _acceleration(self, t: _F) -> _F:
        scale = np.maximum(1.0, np.abs(t))
        h = (1e-3 * self.period if self.period else 1e-3) * scale
        c = ((1, 45.0), (2, -9.0), (3, 1.0))
        acc = np.zeros((len(t), self.n_params))
        for k, w in c:
            acc += w * (self._eval(t + k * h)[1] - self._eval(t - k * h)[1])
        return acc / (60.0 * h[:, None])

    @property
    def _target(self) -> Any:
        return self._core

    def _rebuild(self) -> Any:
        """The Rust gait from the Python attributes (after unpickling)."""
        raise TypeError(f"{type(self).__name__} cannot be pickled")

    def __getstate__(self) -> dict[str, Any]:
        # the Rust gait does not pickle: it is rebuilt from the attributes (so that gaits go to
        # process-based clients)
        return {k: v for k, v in self.__dict__.items() if k != "_core"}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._core = self._rebuild()


class Fourier(Gait):
    r"""A Fourier stroke,
    :math:`s(t) = \bar s + \sum_h \bigl(a_h \cos(h \omega t) + b_h \sin(h \omega t)\bigr)`
    with :math:`\omega = 2\pi / T`: ``mean`` is :math:`\bar s`, ``cos[h]`` :math:`a_h`,
    ``sin[h]`` :math:`b_h` and ``period`` :math:`T`.

    Parameters
    ----------
    period : float
        Between ``1e-100`` and ``1e100``.
    mean : (n,) float array
    cos, sin : (H, n) float arrays
        Coefficients of the harmonics :math:`h = 1, \dots, H`. The bounds
        :math:`|\bar s| + \sum_h (|a_h| + |b_h|)` of :math:`|s|` and
        :math:`\omega \sum_h h\, (|a_h| + |b_h|)` of :math:`|\dot s|` must be finite (refused
        otherwise: the stroke would evaluate to inf or NaN).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import gaits
    >>> g = gaits.Fourier(2 * np.pi, mean=[0, 0], cos=[[1, 0]], sin=[[0, 1]])  # the unit circle
    >>> np.round(g(np.pi / 2)[0], 12) + 0.0
    array([0., 1.])
    """

    period: float

    def __init__(self, period: float, mean: ArrayLike, cos: ArrayLike, sin: ArrayLike) -> None:
        self.mean = _arrays.real_array(mean, "mean", (1,))
        self.cos = _arrays.real_array(cos, "cos", (2,))
        self.sin = _arrays.real_array(sin, "sin", (2,))
        self.period = _ranges.real(period, "period")
        self.n_params = int(self.mean.shape[0])
        self._core = _core.Gait.fourier(self.period, self.mean, self.cos, self.sin)
        with np.errstate(over="ignore", invalid="ignore"):
            size = np.abs(self.cos) + np.abs(self.sin)
            h = np.arange(1, size.shape[0] + 1)[:, None]
            omega = 2 * np.pi / self.period
            _require_finite("Fourier gait", "the bound of |s|", np.abs(self.mean) + size.sum(0))
            _require_finite(
                f"Fourier gait (period={_arrays.describe(self.period)})",
                "the bound of |s'| (sum_h h |coefficient| 2 pi/period)",
                omega * (h * size).sum(0),
            )

    def _rebuild(self) -> Any:
        return _core.Gait.fourier(self.period, self.mean, self.cos, self.sin)

    def _acceleration(self, t: _F) -> _F:
        # s'' = -sum_h (h w)^2 (cos[h] cos(h w t) + sin[h] sin(h w t)), exactly
        omega = 2 * np.pi / self.period
        h = np.arange(1, self.cos.shape[0] + 1)
        ph = np.outer(t, h * omega)
        w2 = (h * omega) ** 2
        return -(np.cos(ph) * w2) @ self.cos - (np.sin(ph) * w2) @ self.sin

    def reversed(self) -> Fourier:
        """The same closed stroke traversed backwards from the same start, ``s(-t)``."""
        return Fourier(self.period, self.mean, self.cos, -self.sin)

    def __repr__(self) -> str:
        return f"Fourier(period={self.period}, harmonics={self.cos.shape[0]}, n={self.n_params})"


def check_plane(plane: Sequence[int], n_params: int) -> tuple[int, int]:
    """The two different parameter indices ``plane`` names, each in ``0..n_params-1``."""
    try:
        i, j = (_arrays.integer(v, "plane index") for v in plane)
    except (TypeError, ValueError):
        raise _arrays.InputError(f"plane must be two parameter indices, got {plane!r}") from None
    if not (0 <= i < n_params and 0 <= j < n_params) or i == j:
        raise _arrays.InputError(
            f"plane={tuple(plane)} must be two different indices in 0..{n_params - 1}"
        )
    return i, j


class Ellipse(Fourier):
    r"""An ellipse in the plane ``(i, j)`` of shape space, counter-clockwise from ``phase``:
    :math:`s_i = c_i + a \cos(\omega t + \varphi)`, :math:`s_j = c_j + b \sin(\omega t + \varphi)`
    with :math:`\omega = 2\pi / T` and :math:`\varphi` the ``phase``.

    Parameters
    ----------
    plane : (int, int)
        Indices of the two shape parameters that move, counted from 0 as Python counts: the
        figures' :math:`(s_1, s_2)` plane is ``plane=(0, 1)``, :math:`(s_2, s_3)` is ``(1, 2)``.
    radii : (float, float)
        Semi-axes ``a`` (along ``s_i``) and ``b`` (along ``s_j``), ``> 0`` and ``<= 1e100``.
    period : float
        Between ``1e-100`` and ``1e100`` (default :math:`2\pi`).
    n_params : int, optional
        Number of shape parameters of the swimmer (2 to 10,000). Default: the length of
        ``center`` when it is given; else the fewest the plane needs, ``max(i, j) + 1``, and
        the model the stroke is given to completes it with its own ``n`` (the other parameters
        held at 0: see :attr:`inferred_n` and :func:`as_gait`).
    center : (n,) float array, optional
        Centre of the stroke (default: the origin).
    phase : float
        Starting angle.

    Attributes
    ----------
    plane : (int, int)
    radii : (float, float)
    inferred_n : bool
        ``True`` when ``n_params`` was taken from the plane: a model with more shape
        parameters completes the stroke (:meth:`with_n_params`).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import gaits
    >>> g = gaits.Ellipse((0, 1), (2.0, 1.0), 2 * np.pi, 2)
    >>> s = g(np.linspace(0, 2 * np.pi, 9)[:-1])[0]
    >>> np.round(np.ptp(s, axis=0), 12)  # the axes: 2 x 2 and 2 x 1
    array([4., 2.])

    Without ``period`` and ``n_params`` (:math:`2\pi`, and the model's ``n``):

    >>> from swimrs import paper
    >>> e = gaits.Ellipse((0, 1), (0.2, 0.1))
    >>> e.n_params, paper.ClosedFormModel().simulate(e, 1.0).shape.shape[1]
    (2, 3)
    """

    def __init__(
        self,
        plane: Sequence[int],
        radii: Sequence[float],
        period: float = 2 * np.pi,
        n_params: int | None = None,
        center: ArrayLike | None = None,
        phase: float = 0.0,
    ) -> None:
        self.inferred_n = n_params is None and center is None
        if n_params is not None:
            n = _ranges.integer(n_params, "n_params.circle")
        elif center is not None:
            size = _arrays.real_array(center, "center", (1,)).shape[0]
            n = _ranges.integer(size, "n_params.circle", "the length of center")
        else:
            n = max(check_plane(plane, MAX_PARAMS)) + 1
        i, j = check_plane(plane, n)
        try:
            a, b = (_arrays.real(r, "radius") for r in radii)
        except (TypeError, ValueError):
            raise _arrays.InputError(f"radii must be two numbers, got {radii!r}") from None
        a, b = _ranges.real(a, "radius", "radii[0]"), _ranges.real(b, "radius", "radii[1]")
        ph = _ranges.real(phase, "phase")
        mean = np.zeros(n) if center is None else _arrays.real_array(center, "center", (1,))
        if mean.shape != (n,):
            raise _arrays.InputError(f"center must have {n} entries, got shape {mean.shape}")
        cos, sin = np.zeros((1, n)), np.zeros((1, n))
        cos[0, i], sin[0, i] = a * np.cos(ph), -a * np.sin(ph)
        cos[0, j], sin[0, j] = b * np.sin(ph), b * np.cos(ph)
        self.plane, self.radii, self.phase = (i, j), (a, b), ph
        super().__init__(period, mean, cos, sin)

    def with_n_params(self, n_params: int) -> Ellipse:
        """The same stroke for a swimmer of ``n_params`` shape parameters (the others held at
        0), of the same class; only for a stroke whose ``n_params`` was inferred."""
        if not self.inferred_n:
            raise _arrays.InputError(
                f"{self!r} was given n_params={self.n_params} (or a center): it cannot be resized"
            )
        out = Ellipse.__new__(type(self))
        Ellipse.__init__(out, self.plane, self.radii, self.period, n_params, None, self.phase)
        return out

    def __repr__(self) -> str:
        return f"Ellipse(plane={self.plane}, radii={self.radii}, period={self.period})"


class Circle(Ellipse):
    r"""A circle of radius ``radius`` in the plane ``(i, j)`` of shape space (the parameters,
    ``period`` :math:`2\pi` and ``n_params`` from the model by default, as :class:`Ellipse`).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import gaits
    >>> g = gaits.Circle((0, 2), 0.5, 2 * np.pi, 3)
    >>> s, s_dot = g(np.linspace(0, 2 * np.pi, 7))
    >>> s.shape, bool(np.allclose(s[:, 1], s[0, 1]))  # s2 stays put
    ((7, 3), True)
    >>> gaits.as_gait(gaits.Circle((0, 1), 0.5), 3).n_params  # completed by a model's n
    3
    """

    def __init__(
        self,
        plane: Sequence[int],
        radius: float,
        period: float = 2 * np.pi,
        n_params: int | None = None,
        center: ArrayLike | None = None,
        phase: float = 0.0,
    ) -> None:
        r = _ranges.real(radius, "radius")
        super().__init__(plane, (r, r), period, n_params, center, phase)

    def __repr__(self) -> str:
        return f"Circle(plane={self.plane}, radius={self.radii[0]}, period={self.period})"


class Samples(Gait):
    """A stroke through samples ``(t_k, s_k)``.

    Parameters
    ----------
    t : (k,) float array
        Strictly increasing times.
    s : (k, n) float array
    kind : {"cubic", "periodic", "linear"}
        Natural cubic spline, periodic cubic spline (``s[-1] == s[0]``; the stroke repeats with
        period ``t[-1] - t[0]``), or piecewise linear. Outside ``[t_0, t_last]`` a non-periodic
        stroke holds its end shape.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import gaits
    >>> t = np.linspace(0, 2 * np.pi, 65)
    >>> g = gaits.Samples(t, np.c_[np.cos(t), np.sin(t)], kind='periodic')
    >>> bool(abs(g(1.0)[0][0] - np.cos(1.0)) < 1e-5), g.period == 2 * np.pi
    (True, True)
    """

    def __init__(self, t: ArrayLike, s: ArrayLike, kind: str = "cubic") -> None:
        self.t = _arrays.real_array(t, "t", (1,))
        self.s = _arrays.real_array(s, "s", (2,))
        if self.s.shape[0] != self.t.shape[0]:
            raise _arrays.InputError(
                f"s must have one row per time: t has {self.t.shape[0]}, s shape {self.s.shape}"
            )
        self.kind = str(kind)
        self._core = _core.Gait.samples(self.t, self.s, self.kind)
        self.n_params = int(self.s.shape[1])
        self.period = self._core.period
        self._check_finite()

    def _rebuild(self) -> Any:
        return _core.Gait.samples(self.t, self.s, self.kind)

    def _check_finite(self) -> None:
        # a spline is a polynomial between knots: finite at the knots and midpoints, it is
        # finite everywhere unless its coefficients overflowed (knots too close)
        t = np.concatenate([self.t, (self.t[:-1] + self.t[1:]) / 2])
        s, ds = self._core.eval(t)
        bad = ~(np.isfinite(s).all(1) & np.isfinite(ds).all(1))
        if bad.any():
            gap = float(np.diff(self.t).min())
            raise _arrays.InputError(
                f"Samples: the {self.kind} spline is not finite at t={float(t[bad][0])!r} (the "
                f"closest knots are {gap:.3g} apart; the spline's coefficients overflow)"
            )

    def __repr__(self) -> str:
        return f"Samples({len(self.t)} samples, kind={self.kind!r}, n={self.n_params})"


class FunctionGait(Gait):
    """A Python callable ``f(t) -> (s, s')`` (the slow path: Python runs at every stage).

    Parameters
    ----------
    f : callable
        Returns two length-``n`` sequences.
    n_params : int
        0 to 10,000.
    period : float, optional
        Between ``1e-100`` and ``1e100``.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import gaits
    >>> g = gaits.FunctionGait(lambda t: ([np.cos(t), np.sin(t)], [-np.sin(t), np.cos(t)]), 2)
    >>> np.round(g(0.0)[1], 12) + 0.0
    array([0., 1.])
    """

    def __init__(
        self,
        f: Callable[[float], tuple[ArrayLike, ArrayLike]],
        n_params: int,
        period: float | None = None,
    ) -> None:
        if not callable(f):
            raise _arrays.InputError(f"f must be callable, got {f!r}")
        self.f = f
        self.n_params = _ranges.integer(n_params, "n_params")
        self.period = None if period is None else _ranges.real(period, "period")

    def _eval(self, t: _F) -> tuple[_F, _F]:
        n = self.n_params
        s, ds = np.empty((len(t), n)), np.empty((len(t), n))
        for i, x in enumerate(t):
            # an exception raised by the callable itself propagates unchanged
            s[i], ds[i] = self._values(self.f(float(x)), float(x))
        return s, ds

    def _values(self, out: Any, t: float) -> tuple[_F, _F]:
        """The callable's return value at ``t`` as two finite ``(n,)`` arrays."""
        n = self.n_params
        where = f"the gait callable at t={_arrays.describe(t)}"
        try:
            a, b = out
            a, b = np.asarray(a), np.asarray(b)
        except (TypeError, ValueError):
            raise _arrays.InputError(
                f"{where}: must return two sequences of {n} numbers (s, s'), got "
                f"{_arrays.describe(out)}"
            ) from None
        for what, v in (("s", a), ("s'", b)):
            if v.dtype.kind not in "biuf":
                raise _arrays.InputError(f"{where}: {what} has dtype {v.dtype}, not real numbers")
            if v.shape != (n,):
                raise _arrays.InputError(f"{where}: {what} has shape {v.shape}, not {n} entries")
        a, b = a.astype(float), b.astype(float)
        for what, v in (("s", a), ("s'", b)):
            bad = np.flatnonzero(~np.isfinite(v))
            if len(bad):
                x = _arrays.fmt(float(v[bad[0]]))
                raise _arrays.InputError(
                    f"{where}: {what}[{bad[0]}] is {x}; the stroke must stay finite"
                )
        return a, b

    @property
    def _target(self) -> Any:
        return self.f

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)  # no Rust gait (pickles if the callable does)

    def __repr__(self) -> str:
        return f"FunctionGait({self.f!r}, n_params={self.n_params})"


#: What the simulation functions take as a stroke: a gait, or a callable ``t -> (s, s')``.
GaitLike = Gait | Callable[[float], tuple[ArrayLike, ArrayLike]]


def as_gait(g: GaitLike, n_params: int) -> Gait:
    """A :class:`Gait` from a gait or a callable; checks the number of parameters. A circle
    or ellipse built without ``n_params`` (:attr:`Ellipse.inferred_n`) is completed to
    ``n_params`` (:meth:`Ellipse.with_n_params`).

    Example
    -------
    >>> from swimrs import gaits
    >>> g = gaits.as_gait(lambda t: ([t, 0.0], [1.0, 0.0]), 2)
    >>> type(g).__name__, g.n_params
    ('FunctionGait', 2)
    """
    n_params = _ranges.integer(n_params, "n_params")
    if not isinstance(g, Gait):
        if callable(g):
            g = FunctionGait(g, n_params)
        else:
            raise _arrays.InputError(
                f"gait must be a swimrs gait or a callable, got {_arrays.describe(g)}"
            )
    out: Gait = g
    if isinstance(out, Ellipse) and out.inferred_n and out.n_params != n_params:
        if out.n_params > n_params:
            raise _arrays.InputError(
                f"{out!r} needs at least {out.n_params} shape parameters (plane={out.plane}); "
                f"the model has {n_params}"
            )
        out = out.with_n_params(n_params)
    if out.n_params != n_params:
        raise _arrays.InputError(
            f"the gait has {out.n_params} shape parameters, the model {n_params}"
        )
    return out
