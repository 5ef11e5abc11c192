r"""Holonomy and the split of a stroke's motion into geometric and dynamic phase.

For a closed stroke of period :math:`T` the net motion :math:`g(0)^{-1} g(T)` is the holonomy
(with :math:`p = 0`, a purely geometric phase). With an initial impulse the body-frame velocity
is :math:`\xi = M_r^{-1} p - A(s)\, \dot s` (equation (3.55), dynamic_phase); the paper calls
the integral of the first part the dynamic phase (equations (3.57), theta_dyn_phase, and
(3.59), state_dyn_phase) and of the second the geometric one:

.. math::

   \Delta\theta = \int (M_r^{-1} p)_3\, dt + \int (-A \dot s)_3\, dt, \qquad
   \Delta d = \int R(\theta)\, (M_r^{-1} p)_{1,2}\, dt + \int R(\theta)\, (-A \dot s)_{1,2}\, dt.

Both are integrated beside the motion, by the same steps; their sum is checked against the
total on every call.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .. import _arrays, _core
from .._simulate import simulate
from ..gaits import as_gait

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from ..gaits import GaitLike

__all__ = [
    "holonomy",
    "phase_split",
]

_F = NDArray[np.float64]


def closed_period(gait: Any, n: int) -> tuple[Any, float]:
    """``gait`` as a :class:`swimrs.gaits.Gait` of ``n`` parameters and its period, when it is a
    closed stroke (``s(T) = s(0)``); an :class:`swimrs.InputError` otherwise."""
    g = as_gait(gait, n)
    if g.period is None:
        raise _arrays.InputError("the stroke has no period; holonomy needs a closed stroke")
    s0, _ = g(0.0)
    s1, _ = g(g.period)
    gap = float(np.abs(np.asarray(s1) - np.asarray(s0)).max()) if n else 0.0
    scale = max(1.0, float(np.abs(s0).max()) if n else 1.0)
    if gap > 1e-12 * scale:
        raise _arrays.InputError(
            f"the stroke is not closed: |s(T) - s(0)| = {gap:.3e} over one period T={g.period}"
        )
    return g, g.period


def holonomy(
    core: _core.Swimmer | _core.ClosedForm,
    n: int,
    gait: GaitLike,
    impulse: ArrayLike = (0.0, 0.0, 0.0),
    **kw: Any,
) -> _F:
    """Net rigid motion over one period, ``(dx, dy, dtheta)`` in the body frame at the start.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import gaits, paper, phases
    >>> cf = paper.ClosedFormModel()
    >>> g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
    >>> bool(np.allclose(phases.holonomy(cf._core, 3, g), cf.holonomy(g)))
    True
    """
    g, period = closed_period(gait, n)
    kw.setdefault("rtol", 1e-12)
    kw.setdefault("atol", 1e-14)
    tr = simulate(core, n, g, period, impulse=impulse, t_eval=[0.0, period], **kw)
    return np.asarray(tr.net_motion(period)[0], dtype=np.float64)


def phase_split(
    core: _core.Swimmer | _core.ClosedForm,
    n: int,
    gait: GaitLike,
    impulse: ArrayLike = (0.0, 0.0, 0.0),
    **kw: Any,
) -> dict[str, NDArray[np.float64] | float]:
    """Total, dynamic and geometric phase of one period, as fixed-frame increments
    ``(d1, d2, theta)``; ``residual`` is ``|dynamic + geometric - total|``.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import gaits, paper, phases
    >>> cf = paper.ClosedFormModel()
    >>> g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
    >>> out = phases.phase_split(cf._core, 3, g, impulse=(0.2, 0.0, 0.0))
    >>> sorted(out), out['residual'] < 1e-10
    (['dynamic', 'geometric', 'residual', 'total'], True)
    """
    g, period = closed_period(gait, n)
    kw.setdefault("rtol", 1e-12)
    kw.setdefault("atol", 1e-14)
    tr = simulate(core, n, g, period, impulse=impulse, t_eval=[0.0, period], phases=True, **kw)
    total = tr.pose[-1] - tr.pose[0]
    assert tr.phases is not None  # simulated with phases=True
    dynamic, geometric = tr.phases[-1, :3], tr.phases[-1, 3:]
    residual = float(np.abs(dynamic + geometric - total).max())
    scale = 1.0 + float(np.abs(total).max()) + float(np.abs(dynamic).max())
    if residual > 1e-9 * scale:
        raise _core.SolverError(
            f"geometric + dynamic phase differ from the total motion by {residual:.3e} "
            f"(tolerance {1e-9 * scale:.1e}); tighten rtol"
        )
    return {"total": total, "dynamic": dynamic, "geometric": geometric, "residual": residual}
