"""Closed strokes that stay admissible (:func:`gaits`) and states ``q`` of the control systems
(:func:`states`)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from hypothesis import strategies as st
from numpy.typing import NDArray

from .. import _arrays, _core, _ranges
from .. import gaits as _gaits
from ..shapes import Shape
from .shapes import SLACK, admissible_params, checked_margin, edge_gauge, value_range

_F = NDArray[np.float64]


def _stroke_bound(shape: Shape, cos: _F, sin: _F) -> float:
    """Upper bound of ``e(d(t))`` over the stroke's oscillating part ``d(t)``."""
    return sum(edge_gauge(shape, row) for row in (*cos, *sin))


@st.composite
def gaits(
    draw: Any,
    n_params: int,
    shape: Shape | None = None,
    kinds: Sequence[str] = ("circle", "ellipse", "fourier"),
    max_radius: float = 0.3,
    period: float | tuple[float, float] = 2 * np.pi,
    max_harmonics: int = 3,
    margin: float = 0.1,
) -> _gaits.Fourier:
    """Closed strokes: :class:`~swimrs.gaits.Circle`, :class:`~swimrs.gaits.Ellipse` and
    :class:`~swimrs.gaits.Fourier` gaits of ``n_params`` shape parameters.

    Radii and Fourier coefficients are drawn in ``[0.01 max_radius, max_radius]`` (signed for
    Fourier). With a ``shape`` the whole stroke stays admissible with the margin: the bound
    ``e(c + d(t)) <= e(c) + sum_h max(e(+-cos_h)) + max(e(+-sin_h))`` of the notes of
    :mod:`swimrs.testing` is kept ``<= 1 - margin`` (the oscillating part shrunk to at most half
    of it first); without one, centres lie in ``[-1, 1]^n``.

    Parameters
    ----------
    n_params : int
        Number of shape parameters (circles and ellipses need two or more).
    shape : ConformalShape or RadialShape, optional
        Keep the stroke inside this family's admissible set.
    kinds : sequence of {"circle", "ellipse", "fourier"}
    max_radius : float
        Largest radius, semi-axis or Fourier coefficient (``> 0``).
    period : float or (float, float)
        The period, or the range it is drawn from (``> 0``).
    max_harmonics : int
        Largest number of Fourier harmonics.
    margin : float
        See :func:`admissible_params`.

    Example
    -------
    >>> import numpy as np, swimrs
    >>> from swimrs.testing import gaits
    >>> shape = swimrs.ConformalShape(2)
    >>> g = gaits(shape.n_params, shape=shape, kinds=["circle"]).example()
    >>> s, _ = g(np.linspace(0.0, g.period, 50))
    >>> all(shape.is_admissible(x) for x in s)
    True
    """
    n = _ranges.integer(n_params, "n_params.strategy")
    m = checked_margin(margin)
    if shape is not None and not isinstance(shape, Shape):
        raise _core.InputError(
            f"shape must be None or a swimrs Shape, got {_arrays.describe(shape)}"
        )
    if shape is not None and shape.n_params != n:
        raise _core.InputError(f"n_params={n} but the shape has {shape.n_params} parameters")
    if (
        isinstance(kinds, str)
        or not isinstance(kinds, (list, tuple))
        or not all(isinstance(k, str) for k in kinds)
    ):
        raise _core.InputError(f"kinds={kinds!r} must be a list of gait kinds, e.g. ['circle']")
    usable = [k for k in kinds if k == "fourier" or n >= 2]
    bad = sorted(set(kinds) - {"circle", "ellipse", "fourier"})
    if bad or not usable or n < 1:
        raise _core.InputError(
            f"no gait of kinds {list(kinds)} exists for n_params={n} (circles and ellipses "
            "need two parameters; kinds are circle, ellipse, fourier)"
        )
    max_radius = _ranges.real(max_radius, "max_radius")
    plo, phi = value_range(period, "period", low=_arrays.TINY, high=_arrays.HUGE)
    kind = draw(st.sampled_from(usable))
    per = draw(st.floats(float(plo), float(phi)))
    radius = st.floats(0.01 * max_radius, max_radius)
    if kind == "fourier":
        h = draw(st.integers(1, _ranges.integer(max_harmonics, "max_harmonics")))
        coef = st.floats(-max_radius, max_radius)
        cos = np.array(draw(st.lists(coef, min_size=h * n, max_size=h * n))).reshape(h, n)
        sin = np.array(draw(st.lists(coef, min_size=h * n, max_size=h * n))).reshape(h, n)
        plane: tuple[int, int] | None = None
        radii = (0.0, 0.0)
        phase = 0.0
    else:
        i, j = draw(st.lists(st.integers(0, n - 1), min_size=2, max_size=2, unique=True))
        plane = (i, j)
        a = draw(radius)
        radii = (a, a) if kind == "circle" else (a, draw(radius))
        phase = draw(st.floats(-np.pi, np.pi))
        probe = _gaits.Ellipse(plane, radii, per, n, phase=phase)
        cos, sin = probe.cos, probe.sin
    top = 1.0 - m
    if shape is None:
        centre = np.array(draw(st.lists(st.floats(-1.0, 1.0), min_size=n, max_size=n)))
    else:
        bound = _stroke_bound(shape, cos, sin)
        if bound > top / 2:
            scale = top / 2 / bound
            cos, sin, radii = cos * scale, sin * scale, (radii[0] * scale, radii[1] * scale)
            bound = top / 2
        centre = draw(admissible_params(shape, margin=1.0 - (top - bound) * (1 - SLACK)))
    if kind == "fourier":
        return _gaits.Fourier(per, centre, cos, sin)
    assert plane is not None  # set for the circle and the ellipse
    if kind == "circle":
        return _gaits.Circle(plane, radii[0], per, n, center=centre, phase=phase)
    return _gaits.Ellipse(plane, radii, per, n, center=centre, phase=phase)


def _model_shape(model: Any) -> tuple[int, Shape | None]:
    from ..control import SymbolicSystem

    if isinstance(model, SymbolicSystem):
        raise _core.InputError(
            "states(model) takes a Swimmer or a paper.ClosedFormModel; for a SymbolicSystem "
            "draw len(model.states) coordinates directly"
        )
    shape = getattr(model, "shape", None)
    if not isinstance(shape, Shape):
        raise _core.InputError(
            f"model must be a Swimmer or a paper.ClosedFormModel, got {type(model).__name__}"
        )
    return shape.n_params, shape


@st.composite
def states(
    draw: Any,
    model: Any,
    impulse: str = "zero",
    position: float = 1.0,
    momentum: float = 1.0,
    margin: float = 0.1,
) -> _F:
    """States ``q`` of ``model``'s control system for :mod:`swimrs.control`.

    ``(d1, d2, theta, [p1, p2, p3,] s)`` in the order of
    :func:`swimrs.control.state_names`: positions in ``[-position, position]``, ``theta`` in
    ``[-pi, pi]``, impulses (``impulse="free"``) in ``[-momentum, momentum]`` and ``s`` from
    :func:`admissible_params` of the model's shape.

    Parameters
    ----------
    model : Swimmer or paper.ClosedFormModel
    impulse : {"zero", "free"}
        As in :func:`swimrs.control.lie_rank` (whose default is ``"zero"``).
    position, momentum : float
        Half-widths of the boxes of ``d`` and ``p``.
    margin : float
        See :func:`admissible_params`.

    Example
    -------
    >>> import swimrs
    >>> from swimrs import control
    >>> from swimrs.testing import states
    >>> sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    >>> q = states(sw, impulse="free").example()
    >>> q.shape == (len(control.state_names(3, "free")),)
    True
    """
    from ..control import state_names

    n, shape = _model_shape(model)
    names = state_names(n, impulse)
    rigid = len(names) - n
    position = _arrays.real(position, "position", 0.0, _arrays.HUGE, open_low=True)
    momentum = _arrays.real(momentum, "momentum", 0.0, _arrays.HUGE, open_low=True)
    box = st.floats(-float(position), float(position))
    q = np.empty(len(names))
    q[:2] = draw(st.lists(box, min_size=2, max_size=2))
    q[2] = draw(st.floats(-np.pi, np.pi))
    if rigid == 6:
        mom = st.floats(-float(momentum), float(momentum))
        q[3:6] = draw(st.lists(mom, min_size=3, max_size=3))
    q[rigid:] = draw(admissible_params(shape, margin)) if shape is not None else 0.0
    return q
