"""Point-to-point planning: :func:`plan`, a stroke that takes the body (or a symbolic system's
state) from a start to a target."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .. import _arrays, _ranges
from ..model import Model
from .monitor import Monitor
from .planning import PLAN_COSTS, Plan, check_final_impulse, plan_model
from .symbolic_plan import plan_symbolic

if TYPE_CHECKING:
    from numpy.typing import ArrayLike
    from scipy.optimize import OptimizeResult


def plan(
    model: Model,
    target: ArrayLike,
    start: ArrayLike | None = None,
    impulse: ArrayLike = (0.0, 0.0, 0.0),
    t_end: float = 2 * np.pi,
    rest_shape: ArrayLike | None = None,
    cost: str | None = None,
    bounds: ArrayLike | None = None,
    order: int = 4,
    margin: float = 0.1,
    optimize: bool = True,
    final_impulse: ArrayLike | None = None,
    tol: float = 1e-11,
    maxiter: int = 100,
    seed: int = 0,
    progress: bool | None = None,
    callback: Callable[[OptimizeResult], object] | None = None,
) -> Plan:
    r"""A shape stroke from rest shape to rest shape that carries the swimmer from ``start`` to
    ``target`` in time ``t_end``, minimising a cost (method: the notes of
    :mod:`swimrs.design.planning`: a guess from the curvature, Newton with the exact Jacobian of the
    final pose, SLSQP on the cost with the target as a constraint, Newton again).

    Parameters
    ----------
    model : Swimmer, paper.ClosedFormModel or control.SymbolicSystem
        For a SymbolicSystem the unknowns are its controls ``u(t)`` (a Fourier series over
        ``[0, t_end]``), ``target`` and ``start`` are states and the cost is
        :math:`\int_0^T |u|^2\,dt`.
    target : (3,) float array
        The lab-frame pose ``(d1, d2, theta)`` at ``t_end``.
    start : (3,) float array
        The pose at 0 (default ``(0, 0, 0)``).
    impulse : (3,) float array
        Initial body-frame impulse. The swimmer drifts; the spatial and angular impulse are
        conserved, which fixes the final impulse (``Plan.final_impulse``).
    t_end : float
        Duration, in ``[1e-6, 1e6]`` (the stroke's period). Without impulse the plan does not
        depend on it (geometric motion), except through the cost's time scale.
    rest_shape : (n,) float array
        ``s(0) = s(t_end)`` (default 0, the family's rest shape).
    cost : {"energy", "euclidean_energy"}, optional
        :math:`\int_0^T \dot s^T G \dot s\,dt` (the shape metric,
        :meth:`Model.shape_metric`; the spectral solver only, which has its exact derivative)
        or :math:`\int_0^T |\dot s|^2\,dt`. Default: ``"energy"`` where the model has it,
        else ``"euclidean_energy"`` (``Plan.cost_kind`` says which).
    bounds : optional
        ``n`` pairs ``(lo_i, hi_i)`` on ``s_i(t)`` (as :func:`optimize_gait`).
    order : int
        Harmonics of the stroke (1 to 16). Higher orders reach further (a loop run ``h`` times
        moves ``h`` times as far).
    margin : float
        Admissibility margin in ``(0, 1)`` (as :func:`optimize_gait`).
    optimize : bool
        Minimise the cost (default); ``False`` returns Newton's minimum-norm correction of the
        guess (faster).
    final_impulse : (3,) float array, optional
        A body-frame impulse required at ``t_end``: checked against the conserved quantities
        (an incompatible request raises and says which quantity forbids it).
    tol : float
        Newton's target on the pose residual (``1e-14`` to ``1e-4``).
    maxiter : int
        Newton and SLSQP iterations (each, per order of the continuation).
    seed : int
        The random start of a SymbolicSystem's controls.
    progress : bool or None
        A tqdm bar over the iterations (Newton steps and SLSQP iterations), with the order,
        stage and objective reached (``None``: on a terminal or in a Jupyter kernel, once the
        run has taken two seconds).
    callback : callable, optional
        ``callback(intermediate_result)`` after every accepted Newton step and every SLSQP
        iteration, SciPy's convention: ``intermediate_result`` is a
        :class:`scipy.optimize.OptimizeResult` with ``stage`` (``"newton"`` or
        ``"minimise"``), ``fun`` (the pose residual :math:`|q(T) - q_\mathrm{target}|` in
        Newton, which only decreases; the cost in the minimisation), ``x`` (the stroke's
        unknowns), ``gait`` (the present stroke), ``order`` (of the continuation) and ``nit``
        (iterations so far). Raising ``StopIteration`` stops the planner: it returns the best
        plan so far with ``stopped=True`` — the last stroke on the target, or, when none is
        yet, Newton's last iterate (its ``error`` then says how far it is, with a
        :class:`~swimrs.SwimrsWarning`).

    Returns
    -------
    Plan
        ``gait``, ``trajectory`` (re-simulated at rtol 1e-12), ``error`` (its final pose
        error), ``cost``, ...

    Raises
    ------
    InputError
        Bad arguments; a rest shape outside the admissible set or the bounds; a target that
        an invariant of a SymbolicSystem forbids; a ``final_impulse`` the conserved impulse
        forbids.
    SolverError
        A target out of reach of strokes of this order inside the admissible set (with the
        residual reached).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import design, paper
    >>> cf = paper.ClosedFormModel()
    >>> p = design.plan(cf, (0.01, -0.005, 0.01), order=2, optimize=False)
    >>> p.error < 1e-9, np.round(p.trajectory.pose[-1], 6)
    (True, array([ 0.01 , -0.005,  0.01 ]))
    """

    with Monitor(progress, callback, "plan") as monitor:
        return _plan(
            model,
            target,
            start,
            impulse,
            t_end,
            rest_shape,
            cost,
            bounds,
            order,
            margin,
            optimize,
            final_impulse,
            tol,
            maxiter,
            seed,
            monitor if monitor.active else None,
        )


def _plan(
    model: Model,
    target: ArrayLike,
    start: ArrayLike | None,
    impulse: ArrayLike,
    t_end: float,
    rest_shape: ArrayLike | None,
    cost: str | None,
    bounds: ArrayLike | None,
    order: int,
    margin: float,
    optimize: bool,
    final_impulse: ArrayLike | None,
    tol: float,
    maxiter: int,
    seed: int,
    monitor: Monitor | None,
) -> Plan:
    te = _ranges.real(t_end, "t_end.plan")
    h = _ranges.integer(order, "order.fourier")
    tl = _ranges.real(tol, "tol.plan")
    iters = _ranges.integer(maxiter, "maxiter.plan")
    opt = bool(_arrays.boolean(optimize, "optimize"))
    from ..control import SymbolicSystem  # sympy

    if isinstance(model, SymbolicSystem):
        given = {
            "impulse": np.any(np.asarray(impulse, dtype=object) != 0),
            "rest_shape": rest_shape is not None,
            "bounds": bounds is not None,
            "final_impulse": final_impulse is not None,
        }
        if any(given.values()):
            raise _arrays.InputError(
                f"{', '.join(k for k, v in given.items() if v)}: a SymbolicSystem has no "
                "impulse, rest shape or shape bounds; its state and controls are its own"
            )
        dim = model.dim
        tg = _state_vector(target, "target", dim)
        st = np.zeros(dim) if start is None else _state_vector(start, "start", dim)
        if cost not in (None, "euclidean_energy"):
            raise _arrays.InputError(
                f'cost={cost!r}: a SymbolicSystem has no shape metric; use "euclidean_energy"'
            )
        rng = _ranges.integer(seed, "seed")
        return plan_symbolic(model, tg, st, te, h, opt, tl, iters, rng, monitor)
    m = _arrays.model(model)
    if getattr(m, "printed", False):
        raise _arrays.InputError("the printed fields cannot be planned on: use printed=False")
    tg = _state_vector(target, "target", 3)
    st = np.zeros(3) if start is None else _state_vector(start, "start", 3)
    p0 = _state_vector(impulse, "impulse", 3)
    n = m.n_params
    rest = np.zeros(n) if rest_shape is None else _state_vector(rest_shape, "rest_shape", n)
    exact_metric = getattr(m, "solver", None) == "spectral"
    if cost is None:
        kind = "energy" if exact_metric else "euclidean_energy"
    else:
        kind = _arrays.choice(cost, "cost", PLAN_COSTS)
        if kind == "energy" and not exact_metric:
            raise _arrays.InputError(
                'cost="energy" needs the exact derivatives of the shape metric: the spectral '
                'solver (swimrs.Swimmer(swimrs.ConformalShape(...))); use "euclidean_energy"'
            )
    mg = _ranges.real(margin, "margin")
    if final_impulse is not None:
        check_final_impulse(st, p0, tg, final_impulse)
    return plan_model(m, tg, st, p0, te, rest, kind, bounds, h, mg, opt, tl, iters, monitor)


def _state_vector(x: Any, name: str, size: int) -> NDArray[np.float64]:
    v = _arrays.finite(_arrays.real_array(x, name, (1,)), name)
    if v.shape != (size,):
        raise _arrays.InputError(f"{name} must have {size} entries, got shape {v.shape}")
    return v
