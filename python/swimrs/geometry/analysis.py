"""Gait analysis: net motion per cycle over families of strokes, batched in Rust."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .. import _arrays
from .._simulate import gait_list
from ..gaits import Circle, Ellipse, Gait, check_plane

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from ..model import Model

__all__ = [
    "circles",
    "ellipses_by_phase",
    "net_motion_per_cycle",
    "table",
]


def circles(
    base: ArrayLike, plane: Sequence[int], radii: ArrayLike, period: float = 2 * np.pi
) -> list[Gait]:
    """Counter-clockwise circles of each radius in ``plane``, all starting at the shape ``base``.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import analysis
    >>> strokes = analysis.circles(np.zeros(3), (0, 1), [0.5, 1.0])
    >>> len(strokes), type(strokes[0]).__name__
    (2, 'Circle')
    """
    b = _arrays.real_array(base, "base", (1,))
    i, _ = check_plane(plane, len(b))
    out: list[Gait] = []
    for r in _arrays.real_array(radii, "radii", (1,)):
        c = b.copy()
        c[i] -= r
        out.append(Circle(plane, r, period, len(b), center=c))
    return out


def ellipses_by_phase(
    center: ArrayLike,
    plane: Sequence[int],
    radii: Sequence[float],
    phases: ArrayLike,
    period: float = 2 * np.pi,
) -> list[Gait]:
    """Ellipses about ``center`` started at each phase (same loop, different starting shape).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import analysis
    >>> strokes = analysis.ellipses_by_phase(np.zeros(3), (0, 1), (1.0, 0.5), [0.0, np.pi / 2])
    >>> len(strokes)
    2
    """
    c = _arrays.real_array(center, "center", (1,))
    return [
        Ellipse(plane, radii, period, len(c), center=c, phase=float(p))
        for p in _arrays.real_array(phases, "phases", (1,))
    ]


def net_motion_per_cycle(
    model: Model, strokes: Sequence[Gait], impulse: ArrayLike = (0.0, 0.0, 0.0), **kwargs: Any
) -> NDArray[np.float64]:
    """Net motion of one cycle of each stroke, ``(dx, dy, dtheta)`` in the body frame at its
    start, integrated in parallel (``model.simulate_many``). Returns ``(k, 3)``.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import analysis, paper
    >>> cf = paper.ClosedFormModel()
    >>> net = analysis.net_motion_per_cycle(cf, analysis.circles(np.zeros(3), (0, 1), [0.5, 1.0]))
    >>> net.shape, bool(abs(net[1, 0]) > abs(net[0, 0]))  # larger loops move further
    ((2, 3), True)
    """
    _arrays.model(model)
    given = gait_list(strokes, "strokes", "a list of gaits")
    family = [g for g in given if isinstance(g, Gait)]
    if len(family) != len(given):
        raise _arrays.InputError("strokes must be swimrs gaits (Circle, Ellipse, Fourier, ...)")
    periods = {g.period for g in family}
    period = periods.pop() if len(periods) == 1 else None
    if period is None:
        raise _arrays.InputError("the strokes of a family must share one period")
    kwargs.setdefault("rtol", 1e-11)
    kwargs.setdefault("progress", False)
    trs = model.simulate_many(
        family, period, impulses=np.array([impulse] * len(family)), t_eval=[0.0, period], **kwargs
    )
    return np.array([tr.net_motion(period)[0] for tr in trs])


def table(parameter: ArrayLike, net: ArrayLike, name: str = "r") -> str:
    """A plain-text table of a family's net motion per cycle: ``parameter`` (k,) against the
    rows ``(dx, dy, dtheta)`` of ``net`` (k, 3), the parameter's column headed ``name``.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import analysis, paper
    >>> cf = paper.ClosedFormModel()
    >>> net = analysis.net_motion_per_cycle(cf, analysis.circles(np.zeros(3), (0, 1), [1.0]))
    >>> print(analysis.table([1.0], net).splitlines()[0])
             r             dx             dy         dtheta
    """
    if not isinstance(name, str):
        raise _arrays.InputError(f"name must be a str, got {_arrays.describe(name)}")
    par = _arrays.real_array(parameter, "parameter", (1,))
    rows = _arrays.real_array(net, "net", (2,))
    if rows.shape != (len(par), 3):
        raise _arrays.InputError(
            f"net must have one (dx, dy, dtheta) row per parameter value, shape "
            f"({len(par)}, 3); got {rows.shape}"
        )
    lines = [f"{name:>10s} {'dx':>14s} {'dy':>14s} {'dtheta':>14s}"]
    for p, row in zip(par, rows, strict=True):
        lines.append(f"{p:10.4g} {row[0]:14.6e} {row[1]:14.6e} {row[2]:14.6e}")
    return "\n".join(lines)
