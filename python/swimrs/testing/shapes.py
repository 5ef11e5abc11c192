"""Admissible shapes: the edge gauge ``e(s)`` of each family and strategies for parameters
``s`` with ``e(s) <= 1 - margin`` (the margin is explained in :mod:`swimrs.testing`)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from hypothesis import strategies as st
from numpy.typing import NDArray

from .. import _arrays, _core, _ranges
from ..shapes import ConformalShape, CurveShape, RadialShape, Shape

_F = NDArray[np.float64]
#: Relative slack of the margin checks: ``t_norm`` and ``min_radius`` are numerical extrema.
SLACK = 1e-9


def value_range(
    value: int | float | tuple[Any, Any],
    name: str,
    integer: bool = False,
    low: float | None = None,
    high: float | None = None,
) -> tuple[Any, Any]:
    """``(low, high)`` of a strategy argument given as a value or a ``(low, high)`` pair, each
    an int (``integer``) or a real number within ``[low, high]``."""
    if isinstance(value, tuple):
        if len(value) != 2:
            raise _core.InputError(f"{name}={value!r} must be a value or a (low, high) pair")
        pair = value
    else:
        pair = (value, value)
    a: int | float
    b: int | float
    if integer:
        lo = None if low is None else int(low)
        hi = None if high is None else int(high)
        a, b = (_arrays.integer(v, name, lo, hi) for v in pair)
    else:
        a, b = (_arrays.real(v, name, low, high) for v in pair)
    if a > b:
        raise _core.InputError(f"{name}={value!r}: the low end is above the high end")
    return a, b


def checked_margin(margin: float) -> float:
    """A strategy's ``margin`` as a float, refused outside ``[0, 1)``."""
    return _ranges.real(margin, "margin.strategy")


def edge_gauge(shape: Shape, s: Any) -> float:
    """The edge gauge ``e(s)`` of ``shape``'s family (see the notes of :mod:`swimrs.testing`):
    ``e(s) < 1`` implies admissible.

    ``shape.t_norm(s)`` for a :class:`~swimrs.ConformalShape` (admissible iff below 1);
    ``sup |F - 1| = max(1 - min F(s), 1 - min F(-s))`` for a :class:`~swimrs.RadialShape`;
    defined for any finite ``s`` (inside the set or not).

    Example
    -------
    >>> import swimrs
    >>> from swimrs.testing import edge_gauge
    >>> edge_gauge(swimrs.ConformalShape(1), [0.3, 0.4])  # |c_1| = 0.5
    0.5
    """
    if not isinstance(shape, (ConformalShape, RadialShape)):
        raise _core.InputError(
            f"edge_gauge needs a ConformalShape or a RadialShape, got {_arrays.describe(shape)}"
        )
    a = _arrays.finite(_arrays.real_array(s, "s", (1,)), "s")
    if a.shape != (shape.n_params,):
        raise _core.InputError(f"s must have {shape.n_params} entries, got shape {a.shape}")
    if isinstance(shape, ConformalShape):
        return float(shape.t_norm(a))
    if isinstance(shape, RadialShape):
        return max(1.0 - float(shape.min_radius(a)), 1.0 - float(shape.min_radius(-a)))
    raise _core.InputError(
        f"edge_gauge needs a ConformalShape or a RadialShape, got {type(shape).__name__}"
    )


def _unit_direction(draw: Any, n: int) -> _F:
    u = np.array(draw(st.lists(st.floats(-1.0, 1.0), min_size=n, max_size=n)), dtype=float)
    top = np.abs(u).max() if n else 0.0
    return u / top if top > 0 else u


def _fit(shape: Shape, s: _F, level: float) -> _F:
    """``s`` scaled toward the origin until ``e(s) <= level`` holds numerically too."""
    for _ in range(60):
        if edge_gauge(shape, s) <= level:
            return s
        s = s * (1 - 1e-6)
    return s * 0.0


@st.composite
def admissible_params(draw: Any, shape: Shape, margin: float = 0.1) -> _F:
    """Shape parameters ``s`` (``(n_params,)`` float64) of ``shape`` inside its admissible set,
    with ``e(s) <= 1 - margin`` (see the notes of :mod:`swimrs.testing`).

    A direction is drawn in the unit cube and scaled to a drawn level of the edge gauge in
    ``[0, 1 - margin]`` (the end ``1 - margin`` itself is drawn often), so the shapes reach the
    margin's edge. A :class:`~swimrs.CurveShape` has no parameters: the strategy gives
    ``np.zeros(0)``.

    Parameters
    ----------
    shape : ConformalShape, RadialShape or CurveShape
    margin : float
        In ``[0, 1)``: T-norm ``<= 1 - margin`` (conformal), ``margin <= F <= 2 - margin``
        (radial).

    Example
    -------
    >>> import swimrs
    >>> from swimrs.testing import admissible_params
    >>> shape = swimrs.RadialShape.mason_burdick(0.1)
    >>> s = admissible_params(shape, margin=0.2).example()
    >>> bool(shape.min_radius(s) >= 0.2 - 1e-9)
    True
    """
    m = checked_margin(margin)
    if isinstance(shape, CurveShape):
        return np.zeros(0)
    if not isinstance(shape, (ConformalShape, RadialShape)):
        raise _core.InputError(
            f"admissible_params needs a swimrs shape family, got {type(shape).__name__}"
        )
    n = shape.n_params
    u = _unit_direction(draw, n)
    top = 1.0 - m
    level = draw(st.one_of(st.just(top), st.floats(0.0, top)))
    e = edge_gauge(shape, u)
    # a norm: zero only at u = 0 (the zero direction of an all-zero draw)
    s = u * (level / e) if e > 0 else u
    return _fit(shape, s, top * (1 + SLACK))


@st.composite
def conformal_shapes(
    draw: Any,
    m: int | tuple[int, int] = (1, 4),
    margin: float = 0.1,
    normalize_area: bool | None = None,
) -> tuple[ConformalShape, _F]:
    """Pairs ``(shape, s)``: a :class:`~swimrs.ConformalShape` and admissible parameters of it
    with T-norm ``<= 1 - margin`` (:func:`admissible_params`).

    Parameters
    ----------
    m : int or (int, int)
        Number of complex coefficients, or the range it is drawn from (within 1..64).
    margin : float
        Distance of the T-norm to 1, in ``[0, 1)``.
    normalize_area : bool, optional
        Fix the family's ``normalize_area``; ``None`` draws it.

    Example
    -------
    >>> from swimrs.testing import conformal_shapes
    >>> shape, s = conformal_shapes(m=2, margin=0.3).example()
    >>> shape.m, s.shape, bool(shape.t_norm(s) <= 0.7 + 1e-9)
    (2, (4,), True)
    """
    lo, hi = value_range(m, "m", integer=True, low=1, high=int(_core.LIMITS["max_coefficients"]))
    mm = draw(st.integers(lo, hi))
    norm = draw(st.booleans()) if normalize_area is None else bool(normalize_area)
    shape = ConformalShape(mm, normalize_area=norm)
    return shape, draw(admissible_params(shape, margin))


@st.composite
def radial_shapes(
    draw: Any,
    modes: Sequence[tuple[str, int]] | None = None,
    eps: float | tuple[float, float] = (0.02, 0.3),
    max_modes: int = 4,
    max_wavenumber: int = 6,
    margin: float = 0.1,
) -> tuple[RadialShape, _F]:
    """Pairs ``(shape, s)``: a :class:`~swimrs.RadialShape` and admissible parameters of it
    with ``margin <= F <= 2 - margin`` (:func:`admissible_params`).

    Parameters
    ----------
    modes : sequence of (str, int), optional
        Fix the modes (e.g. Mason–Burdick's); by default 1 to ``max_modes`` distinct modes
        ``("cos", k)``, ``k >= 0``, or ``("sin", k)``, ``k >= 1``, with ``k <= max_wavenumber``.
    eps : float or (float, float)
        The amplitude scale, or the range it is drawn from (``> 0``).
    margin : float
        Smallest radius of the body, in ``[0, 1)``.

    Example
    -------
    >>> from swimrs.testing import radial_shapes
    >>> shape, s = radial_shapes(modes=[("cos", 2), ("sin", 3)], eps=0.1).example()
    >>> shape.n_params, bool(shape.min_radius(s) >= 0.1 - 1e-9)
    (2, True)
    """
    lo, hi = value_range(eps, "eps", low=_arrays.TINY, high=_arrays.HUGE)
    mm = _ranges.integer(max_modes, "max_modes")
    kmax = _ranges.integer(max_wavenumber, "max_wavenumber")
    e = draw(st.floats(float(lo), float(hi)))
    if modes is None:
        pool = [("cos", k) for k in range(kmax + 1)]
        pool += [("sin", k) for k in range(1, kmax + 1)]
        picked = draw(st.lists(st.sampled_from(pool), min_size=1, max_size=mm, unique=True))
    else:
        try:
            picked = [(kind, k) for kind, k in modes]
        except (TypeError, ValueError):
            raise _core.InputError(
                f"modes must be a list of (kind, wavenumber) pairs, got {_arrays.describe(modes)}"
            ) from None
    shape = RadialShape(picked, e)
    return shape, draw(admissible_params(shape, margin))
