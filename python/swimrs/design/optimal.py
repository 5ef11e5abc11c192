"""Optimal gaits: the Fourier stroke of best efficiency in a direction (:func:`optimize_gait`)."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .. import _arrays, _clients, _core, _ranges
from ..gaits import Fourier
from ..model import Model
from .efficiency import COSTS, WALL, Constraint, Efficiency, check_direction, parse_bounds
from .gradient import fourier_coefficients, model_fourier, net_motion_gradient
from .monitor import Halt, Monitor
from .results import GaitOptimum as GaitOptimum

if TYPE_CHECKING:
    from numpy.typing import ArrayLike
    from scipy.optimize import OptimizeResult


def optimize_gait(
    model: Model,
    direction: str | ArrayLike = "x",
    cost: str = "euclidean_length",
    order: int = 4,
    period: float = 2 * np.pi,
    impulse: ArrayLike = (0.0, 0.0, 0.0),
    start: Fourier | None = None,
    bounds: ArrayLike | None = None,
    n_starts: int = 1,
    client: Any = None,
    margin: float = 0.1,
    seed: int = 0,
    maxiter: int = 200,
    progress: bool | None = None,
    callback: Callable[[OptimizeResult], object] | None = None,
) -> GaitOptimum:
    r"""The Fourier stroke of ``order`` harmonics that moves furthest in ``direction`` per cost.

    Maximises the efficiency :math:`\eta = w \cdot \Delta q / C` (:func:`gait_efficiency`;
    :math:`\Delta q` the net motion of a period, :math:`C` the cost) over the coefficients with
    SciPy's SLSQP [Kraft] and the exact gradient: ``net`` and its Jacobian from
    :func:`net_motion_gradient`, the cost's gradient from the Fourier basis (and the exact
    ``dG`` for ``"energy"``). Admissibility is a constraint, never a crash: the boundary
    function of the family (:math:`|p(\sigma)| \le 1 - \mathrm{margin}` conformal,
    :math:`F(\sigma) \ge \mathrm{margin}` radial) at sampled angles and times, with its exact
    gradient; a trial point outside it gets a steep finite wall instead of a simulation; the
    result is checked exactly at 512 times.

    Parameters
    ----------
    model : Swimmer or paper.ClosedFormModel
    direction : {"x", "y", "theta"} or (3,) weight ``w`` on the net motion ``(dx, dy, dtheta)``
    cost : {"euclidean_length", "metric_length", "energy"}
        :math:`C = \oint |\dot s|\,dt` (length in parameter space),
        :math:`C = \oint \sqrt{\dot s^T G \dot s}\,dt` (length in the kinetic shape metric
        :math:`G` of :meth:`Model.shape_metric`), or
        :math:`C = \sqrt{T \oint \dot s^T G \dot s\,dt}` (the metric's energy normalised by
        the period :math:`T`, scale-free as in Hatton's inertial costs; by Cauchy–Schwarz it is
        at least the metric length, with equality at constant metric speed). The metric costs
        need the exact ``dG``: the spectral solver.
    order : int
        Harmonics ``H`` (1 to 16).
    period : float
    impulse : (3,) float array
        Initial impulse.
    start : gaits.Fourier, optional
        First start, optimised at its own order (default: a random small stroke about the rest
        shape, optimised by continuation in the order: 1, 2, 4, ... harmonics, each from the
        previous optimum).
    bounds : optional
        Box on the shape along the stroke, ``lo_i <= s_i(t) <= hi_i``: ``n`` pairs
        ``(lo_i, hi_i)`` as SciPy's ``bounds`` (``None`` or an infinity for no bound). A
        linear constraint at 64 times per harmonic; between them the stroke may leave the
        box by up to 1e-3 of its width (checked at 4096 times; more raises ``SolverError``).
    n_starts : int
        Starts (the best optimum is returned; every start's efficiency is in ``starts``).
    client : optional
        Runs the starts in parallel: a ``dask.distributed.Client`` or a
        ``concurrent.futures`` executor (anything with ``submit(fn, *args)`` returning futures
        with ``result()``). The simulations release the GIL, so a ``ThreadPoolExecutor``
        already uses every core; models pickle, so process-based clients work too.
    margin : float
        Admissibility margin in ``(0, 1)``.
    seed, maxiter : int
        Random starts; SLSQP iterations per order of the continuation (per start).
    progress : bool or None
        A tqdm bar over the SLSQP iterations, with the order and efficiency reached (``None``:
        on a terminal or in a Jupyter kernel, once the run has taken two seconds).
    callback : callable, optional
        ``callback(intermediate_result)`` after every SLSQP iteration, SciPy's convention:
        ``intermediate_result`` is a :class:`scipy.optimize.OptimizeResult` with ``x`` (the
        present coefficients, ``(n (1 + 2h),)`` in the order of :func:`fourier_coefficients`),
        ``fun`` (the objective SLSQP minimises, ``-efficiency``), ``efficiency``, ``gait``
        (the present stroke, a :class:`~swimrs.gaits.Fourier`), ``order`` (``h``, the order of
        the continuation), ``start`` (the index of the start) and ``nit`` (iterations so far,
        over every order and start). Raising ``StopIteration`` stops the run: the best stroke
        reached so far is returned (its order may be below ``order``) with ``stopped=True``.
        ``progress`` and ``callback`` run in this process: not with a ``client``.

    Returns
    -------
    GaitOptimum

    Example
    -------
    >>> from swimrs import design, paper
    >>> cf = paper.ClosedFormModel()
    >>> opt = design.optimize_gait(cf, 'x', order=1, margin=0.3, maxiter=20)
    >>> bool(opt.net[0] > 0), opt.cost_kind
    (True, 'euclidean_length')

    Stopping early, once the efficiency passes a threshold:

    >>> def enough(intermediate_result):
    ...     if intermediate_result.efficiency > 0.002:
    ...         raise StopIteration
    >>> opt = design.optimize_gait(cf, 'x', order=2, margin=0.3, callback=enough)
    >>> opt.stopped, bool(opt.efficiency > 0.002)
    (True, True)
    """
    m = _arrays.model(model)
    w = check_direction(direction)
    h = _ranges.integer(order, "order.fourier")
    T = _ranges.real(period, "period.design")
    mg = _ranges.real(margin, "margin")
    starts_n = _ranges.integer(n_starts, "n_starts")
    iters = _ranges.integer(maxiter, "maxiter.optimize")
    eff = Efficiency(m, w, _arrays.choice(cost, "cost", COSTS), h, T, impulse)
    n = m.n_params
    p_count = n * (1 + 2 * h)
    parse_bounds(bounds, m.n_params)  # checked before any work

    scale = 1.0 - mg
    rng = np.random.default_rng(_ranges.integer(seed, "seed"))
    first = None
    if start is not None:
        start = model_fourier(start, n)
        first = fourier_coefficients(start)
        if start.n_params != n or start.cos.shape[0] != h or start.period != T:
            raise _arrays.InputError(
                f"start must be a Fourier gait of {n} parameters, order {h} and period {T}"
            )
    # every start drawn first, so that the result does not depend on the client
    thetas = [
        first if (k == 0 and first is not None) else _random_start(rng, p_count, n, scale)
        for k in range(starts_n)
    ]
    job = _Start(m, w, eff.cost_kind, h, T, mg, bounds, scale, iters, impulse)
    given = [k == 0 and first is not None for k in range(starts_n)]
    if client is None:
        with Monitor(progress, callback, "optimize_gait") as monitor:
            job.monitor = monitor if monitor.active else None
            results = []
            for k, (t, g) in enumerate(zip(thetas, given, strict=True)):
                results.append(job(t, g, k))
                if monitor.stopped:
                    break
    else:
        _clients.check_client(client)
        if _arrays.boolean(progress, "progress", allow_none=True) or callback is not None:
            raise _arrays.InputError(
                "progress and callback run in this process: not with a client (each start "
                "runs on the client's workers)"
            )
        futures = [_clients.submit(client, job, t, g) for t, g in zip(thetas, given, strict=True)]
        results = _clients.results(futures)
    best = max(results, key=lambda r: r.efficiency)
    best.starts = [r.efficiency for r in results]
    return best


def walled(val: Any, cjac: Any, evaluate: Any) -> tuple[float, NDArray[np.float64]]:
    """An objective behind a wall, for SLSQP's line search: ``evaluate()`` where the sampled
    constraint values ``val`` (Jacobian ``cjac``, in the optimiser's variables) hold; outside,
    a steep finite wall pointing back in (the step is rejected), never a simulation there; and
    where ``evaluate`` cannot resolve the stroke (the exterior solve's tolerance, between the
    sampled times or at a shape needing too many nodes) a wall too, pointing inward."""
    worst = int(np.argmin(val))
    if val[worst] < 0:
        return WALL * (1 - float(val[worst])), -WALL * cjac[worst]
    try:
        return evaluate()  # type: ignore[no-any-return]
    except (_core.SolverError, _core.IntegrationError):
        return WALL * (2 - float(val[worst])), -WALL * cjac[worst]


def _truncate(theta: NDArray[np.float64], n: int, h: int, order: int) -> NDArray[np.float64]:
    """Coefficients of order ``h`` as a stroke of ``order`` harmonics (cut or zero-padded)."""
    mean, cos, sin = theta[:n], theta[n : n + h * n], theta[n + h * n :]
    k = min(h, order) * n
    out = np.zeros(n * (1 + 2 * order))
    out[:n], out[n : n + k], out[n + order * n : n + order * n + k] = mean, cos[:k], sin[:k]
    return out


class _Start:
    """One run of :func:`optimize_gait` from ``theta0`` (a callable object, so that a client
    can run the starts in parallel): SLSQP by continuation in the order — 1, 2, 4, ... up to
    ``H`` harmonics, each order started from the previous optimum (its higher harmonics zero)
    and its coefficients scaled by ``1/h`` (the length of harmonic ``h`` grows with ``h``)."""

    def __init__(
        self,
        model: Model,
        w: NDArray[np.float64],
        cost: str,
        harmonics: int,
        period: float,
        margin: float,
        bounds: Any,
        scale: float,
        iters: int,
        impulse: Any,
    ) -> None:
        self.model, self.w, self.cost, self.h, self.period = model, w, cost, harmonics, period
        self.margin, self.bounds, self.scale = margin, bounds, scale
        self.iters, self.impulse = iters, impulse
        #: Set by :func:`optimize_gait` for a run in this process with a bar or a callback.
        self.monitor: Monitor | None = None

    def _stage(
        self, order: int, theta0: NDArray[np.float64], history: list[float], start: int
    ) -> tuple[NDArray[np.float64], Any, Efficiency, Constraint]:
        from scipy.optimize import OptimizeResult, minimize

        eff = Efficiency(self.model, self.w, self.cost, order, self.period, self.impulse)
        eff.rtol = 1e-10  # inside the optimiser; the result is re-evaluated at 1e-12
        constraint = Constraint(self.model, order, self.period, self.margin, self.bounds)
        # the wall stands at half the margin: between it and the constraint SLSQP's line search
        # sees the smooth efficiency (a wall at the constraint itself made it creep along the
        # boundary, 200 iterations at order 1)
        outer = Constraint(self.model, order, self.period, 0.5 * self.margin, None)
        n = self.model.n_params
        harmonic = np.concatenate([np.ones(n), np.tile(np.repeat(np.arange(1, order + 1), n), 2)])
        scale = self.scale / harmonic

        seen: dict[bytes, float] = {}
        # with a monitor, the best admissible point evaluated: what a stop returns (SLSQP's
        # start, the previous order's optimum, is the first)
        best: list[Any] = [-np.inf, None]

        def negative_efficiency(theta: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
            eta, grad = eff(theta)
            history.append(eta)
            if self.monitor is not None:
                seen.clear()
                seen[theta.tobytes()] = eta
                if eta > best[0] and constraint.ok(theta):
                    best[:] = [eta, theta.copy()]
            return -eta, -grad

        def objective(theta: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
            return walled(*outer(theta), lambda: negative_efficiency(theta))

        def watch(xk: NDArray[np.float64]) -> None:
            """SLSQP's callback (legacy signature: every SciPy >= 1.10 calls it so)."""
            assert self.monitor is not None
            theta = xk * scale
            eta = seen.get(theta.tobytes())
            if eta is None:  # not the last point evaluated (SLSQP's line search went on)
                eta = float("nan")
                if outer.ok(theta):
                    try:
                        eta = eff(theta)[0]
                    except (_core.SolverError, _core.IntegrationError):
                        pass  # a stroke the objective would have walled off: reported as nan
            if self.monitor.report(
                f"order {order}, efficiency {eta:.4g}",
                x=theta,
                fun=-eta,
                efficiency=eta,
                gait=eff.gait(theta),
                order=order,
                start=start,
            ):
                raise Halt

        # SLSQP works on x = theta / scale, of order one whatever the allowed amplitude
        # (1 - margin sets the size of the strokes; its tolerances are absolute)
        try:
            res = minimize(
                lambda x: _scaled(objective(x * scale), scale, self.scale),
                constraint.feasible(theta0) / scale,
                jac=True,
                method="SLSQP",
                constraints=[
                    {
                        "type": "ineq",
                        "fun": lambda x: constraint(x * scale)[0],
                        "jac": lambda x: constraint(x * scale)[1] * scale,
                    }
                ],
                options={"maxiter": self.iters, "ftol": 1e-12},
                callback=None if self.monitor is None else watch,
            )
        except Halt:
            res = OptimizeResult(
                x=(theta0 if best[1] is None else best[1]) / scale,
                success=False,
                message="stopped by the callback",
                nit=-1,
            )
        return constraint.feasible(res.x * scale), res, eff, constraint

    def __call__(
        self, theta0: NDArray[np.float64], given: bool = False, start: int = 0
    ) -> GaitOptimum:
        n, h = self.model.n_params, self.h
        # a given start is optimised at its own order (truncating it would lose its harmonics)
        orders = [h] if given else [k for k in (1, 2, 4, 8) if k < h] + [h]
        history: list[float] = []
        theta, prev, messages = theta0, h, []
        stopped = False
        for k in orders:
            theta, res, eff, constraint = self._stage(
                k, _truncate(theta, n, prev, k), history, start
            )
            done = "" if res.nit < 0 else f" ({res.nit} iterations)"
            messages.append(f"order {k}: {res.message}{done}")
            prev = k
            stopped = self.monitor is not None and self.monitor.stopped
            if stopped:
                break
        g = eff.gait(theta)
        constraint.check(g)
        # the result at rtol 1e-12 (the optimiser's objective integrates at 1e-10)
        net, _ = net_motion_gradient(eff.model, g, impulse=self.impulse)
        cost = eff.cost(theta)[0]
        if not cost > 0:
            raise _arrays.InputError(
                f"the optimum does not move (its {eff.cost_kind} is {cost}): its efficiency is "
                "undefined; give the start non-zero harmonics"
            )
        return GaitOptimum(
            gait=g,
            efficiency=float(eff.w @ net) / cost,
            net=net,
            cost=cost,
            cost_estimate=eff.cost_estimate(theta),
            history=np.array(history),
            success=bool(res.success),
            message="; ".join(messages),
            starts=[],
            direction=np.array(eff.w, dtype=float),
            cost_kind=eff.cost_kind,
            stopped=stopped,
        )


def _scaled(value_grad: tuple[float, NDArray[np.float64]], scale: Any, size: float) -> Any:
    """An objective's value and gradient over ``x = theta / scale``, both divided by ``size``
    (efficiencies of small strokes are proportional to their size)."""
    v, g = value_grad
    return v / size, g * scale / size


def _random_start(
    rng: np.random.Generator, p_count: int, n: int, scale: float
) -> NDArray[np.float64]:
    theta = rng.normal(size=p_count) * 0.05 * scale
    theta[:n] = 0.0  # about the rest shape
    return theta
