r"""The dense output of a simulation and the events located on it.

The core keeps, for every accepted step :math:`[t_i, t_{i+1}]`, the continuous extension of the
method that ran as a polynomial in :math:`x = (t - t_i)/h_i \in [0, 1]`,

.. math:: y(t_i + x h_i) = \sum_{m=0}^{D} c_{i,m}\, x^m, \qquad c_{i,0} = y(t_i),

(``rust/src/integrate/dense.rs``): Dormand–Prince's quartic extension (order 4, :math:`D = 4`),
Hairer's ``contd8`` for DOP853 (order 7, :math:`D = 7`, three extra evaluations per step) and,
for RK4, the cubic Hermite interpolant of :math:`y` and :math:`y'` at the step's ends
(:math:`D = 3`, error :math:`O(h^4)` like RK4's own). :class:`Dense` evaluates it;
:class:`EventWatch` finds events on it during the run, with SciPy's conventions
(``solve_ivp``: an event is a function ``g(t, y)`` whose sign change is located by Brent's method
on the interpolant; attributes ``terminal`` and ``direction``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _arrays

_F = NDArray[np.float64]

#: An event: ``g(t, state) -> float`` with optional attributes ``terminal`` (bool, or the number
#: of occurrences that end the run) and ``direction`` (> 0: only rising zeros; < 0: falling).
Event = Callable[[float, _F], float]


class Dense:
    """Piecewise polynomials of a run: step boundaries ``t`` (steps + 1,) and coefficients ``c``
    (steps, degree + 1, columns); the state is the first ``dim`` columns."""

    def __init__(self, t: Any, c: Any, dim: int) -> None:
        self.t = _arrays.finite(_arrays.real_array(t, "dense_t", (1,)), "dense_t")
        self.c = _arrays.finite(_arrays.real_array(c, "dense_c", (3,)), "dense_c")
        if self.c.shape[0] != max(len(self.t) - 1, 0) or self.c.shape[2] < dim:
            raise _arrays.InputError(
                f"dense output: {len(self.t)} step boundaries need coefficients of shape "
                f"({len(self.t) - 1}, degree + 1, >= {dim}), got {self.c.shape}"
            )
        if np.any(np.diff(self.t) <= 0):
            raise _arrays.InputError("dense output: step boundaries must increase")
        self.dim = dim

    @property
    def degree(self) -> int:
        return int(self.c.shape[1] - 1)

    def __call__(self, t: _F, columns: int | None = None) -> _F:
        """The state at times ``t`` (k,) inside the steps: (k, dim), or the first ``columns``
        columns of the polynomials (the phases beside the state, for instance)."""
        i = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.c) - 1)
        x = (t - self.t[i]) / (self.t[i + 1] - self.t[i])
        return horner(self.c[i, :, : self.dim if columns is None else columns], x)


def horner(c: _F, x: Any) -> _F:
    r""":math:`\sum_m c_m x^m` by Horner's rule: ``c`` (..., degree + 1, m) and ``x`` of the
    leading shape; result (..., m)."""
    xx = np.asarray(x, dtype=np.float64)[..., None]
    y = c[..., -1, :].copy()
    for m in range(c.shape[-2] - 2, -1, -1):
        y = y * xx + c[..., m, :]
    return np.asarray(y, dtype=np.float64)


def check_events(events: Any) -> list[Event]:
    """One event or a sequence of them, each callable; ``terminal`` and ``direction`` checked."""
    if events is None:
        return []
    evs = [events] if callable(events) else events
    try:
        evs = list(evs)
    except TypeError:
        raise _arrays.InputError(
            f"events must be a callable g(t, state) or a list of them, got "
            f"{_arrays.describe(events)}"
        ) from None
    for i, e in enumerate(evs):
        if not callable(e):
            raise _arrays.InputError(f"event {i} must be callable g(t, state), got {e!r}")
        _terminal(e, i)
        _arrays.finite(
            _arrays.real_array(getattr(e, "direction", 0.0), f"event {i} direction", (0,)),
            f"event {i} direction",
        )
    return evs


def _terminal(e: Any, i: int) -> int:
    """Occurrences that end the run (0: never), from ``e.terminal`` (bool or int >= 0)."""
    term = getattr(e, "terminal", False)
    if isinstance(term, (bool, np.bool_)):
        return int(term)
    return _arrays.integer(term, f"event {i} terminal", 0)


class EventWatch:
    """The step hook of the core: after each accepted step, the sign of every event at its end;
    a sign change (in the event's ``direction``) is located by Brent's method on the step's
    polynomial (``xtol`` ``4 eps`` of the step). Returns ``True`` (end the run) once a terminal
    event has occurred its ``terminal`` number of times."""

    def __init__(self, events: Sequence[Event], dim: int, t0: float, y0: _F) -> None:
        self.events = list(events)
        self.dim = dim
        self.terminal = [_terminal(e, i) for i, e in enumerate(self.events)]
        self.direction = [float(getattr(e, "direction", 0.0)) for e in self.events]
        self.g = [self._value(i, t0, y0[:dim]) for i in range(len(self.events))]
        self.found: list[list[tuple[float, _F]]] = [[] for _ in self.events]
        self.t_stop: float | None = None

    def _value(self, i: int, t: float, y: _F) -> float:
        v = self.events[i](t, y)
        try:
            g = float(v)
        except (TypeError, ValueError):
            raise _arrays.InputError(
                f"event {i} must return a real number, got {_arrays.describe(v)} at t={t:g}"
            ) from None
        if not np.isfinite(g):
            raise _arrays.InputError(f"event {i} returned {g} at t={t:g}: it must be finite")
        return g

    def __call__(self, t0: float, t1: float, c: _F) -> bool:
        from scipy.optimize import brentq

        c = np.asarray(c)[:, : self.dim]
        h = t1 - t0
        hits: list[tuple[float, int, _F]] = []
        for i in range(len(self.events)):
            g0, g1 = self.g[i], self._value(i, t1, horner(c, 1.0))
            self.g[i] = g1
            up, down = g0 <= 0 <= g1, g0 >= 0 >= g1
            d = self.direction[i]
            if not ((up and d >= 0) or (down and d <= 0)) or g0 == g1 == 0:
                continue
            if g0 == 0:  # a zero at the step's start was reported by the step before
                continue

            def f(x: float, i: int = i) -> float:
                return self._value(i, t0 + x * h, horner(c, x))

            x = 1.0 if g1 == 0 else float(brentq(f, 0.0, 1.0, xtol=4 * np.finfo(float).eps))
            hits.append((t0 + x * h, i, horner(c, x)))
        stop = False
        for t, i, y in sorted(hits, key=lambda r: r[0]):
            if self.t_stop is not None:
                break
            self.found[i].append((t, y))
            if self.terminal[i] and len(self.found[i]) >= self.terminal[i]:
                self.t_stop, stop = t, True
        return stop

    def results(self) -> tuple[list[_F], list[_F]]:
        """``t_events`` (one (m_i,) array per event) and ``y_events`` (one (m_i, dim) array)."""
        ts = [np.array([t for t, _ in f], dtype=np.float64) for f in self.found]
        ys = [
            np.array([y for _, y in f], dtype=np.float64).reshape(len(f), self.dim)
            for f in self.found
        ]
        return ts, ys
