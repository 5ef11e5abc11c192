"""From analysis to design (issue 11, in progress): exact gradients of a stroke's net motion.

:func:`net_motion_gradient` integrates the motion of one period of a Fourier stroke together with
its forward sensitivities (the variational equations of Ham_reconstr, in Rust, with the exact
shape derivatives of ``A`` and ``M_r^-1``), so the derivative of the net motion with respect to
every Fourier coefficient is exact to the integrator's tolerance: the building block of gait
optimisation and point-to-point planning.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _arrays, _core
from .gaits import Fourier
from .model import Model

__all__ = [
    "GaitOptimum",
    "fourier_coefficients",
    "gait_efficiency",
    "net_motion_gradient",
    "optimize_gait",
]


def fourier_coefficients(gait: Fourier) -> NDArray[np.float64]:
    """The coefficient vector ``theta = (mean, cos_1..cos_H, sin_1..sin_H)`` of a Fourier gait,
    ``n (1 + 2H)`` entries, the order of the columns of :func:`net_motion_gradient`."""
    if not isinstance(gait, Fourier):
        raise _arrays.InputError(
            f"gait must be a gaits.Fourier (or Circle, Ellipse), got {_arrays.describe(gait)}"
        )
    return np.concatenate([gait.mean, gait.cos.ravel(), gait.sin.ravel()])


def net_motion_gradient(
    model: Model,
    gait: Fourier,
    impulse: Any = (0.0, 0.0, 0.0),
    rtol: float = 1e-12,
    atol: float = 1e-14,
    max_steps: int = 1_000_000,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Net motion of one period and its exact gradient in the Fourier coefficients.

    Parameters
    ----------
    model : Swimmer or paper.ClosedFormModel (derived fields, ``printed=False``)
    gait : gaits.Fourier
        The stroke, started at pose 0 (Circle and Ellipse are Fourier gaits).
    impulse : (3,) float array
        Initial body-frame impulse.
    rtol, atol : float
        Tolerances of the Dormand–Prince integration of motion and sensitivities together.

    Returns
    -------
    net : (3,) array
        ``(dx, dy, dtheta)`` after one period, in the body frame at the start (as
        :meth:`Model.holonomy`).
    jacobian : (3, P) array
        ``d net / d theta`` over :func:`fourier_coefficients` (``P = n (1 + 2H)``).
    """
    m = _arrays.model(model)
    if getattr(m, "printed", False):
        raise _arrays.InputError(
            "the printed fields have no connection to differentiate; use the derived closed "
            "form (printed=False)"
        )
    theta = fourier_coefficients(gait)
    if gait.n_params != m.n_params:
        raise _arrays.InputError(
            f"the gait has {gait.n_params} shape parameters, the model {m.n_params}"
        )
    p0 = _arrays.real_array(impulse, "impulse", (1,))
    if p0.shape != (3,):
        raise _arrays.InputError(f"impulse must have 3 entries, got shape {p0.shape}")
    _t, y, _ = _core.stroke_sensitivity(
        m._core,
        int(gait.cos.shape[0]),
        float(gait.period),
        theta,
        (float(p0[0]), float(p0[1]), float(p0[2])),
        _arrays.real(rtol, "rtol", 1e-16, 1.0),
        _arrays.real(atol, "atol", 0.0, 1e100, open_low=True),
        _arrays.integer(max_steps, "max_steps", 1, 10**9),
    )
    final = y[-1]
    jac = final[6:].reshape(6, len(theta))
    return final[:3].copy(), jac[:3].copy()


# ---- optimal gaits --------------------------------------------------------------------------

#: Times per period of the trapezoidal cost integrals and of the sampled admissibility constraint.
COST_TIMES = 128
CONSTRAINT_TIMES = 32
DIRECTIONS = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "theta": (0.0, 0.0, 1.0)}
COSTS = ("euclidean_length", "energy")
#: Angles of the boundary function in the sampled admissibility constraint (the result is
#: checked exactly; the margin absorbs what the samples miss between them).
CONSTRAINT_ANGLES = 48
#: Objective value outside the sampled admissible set (efficiencies are far below it).
WALL = 1e3


def _direction(direction: Any) -> NDArray[np.float64]:
    if isinstance(direction, str):
        if direction not in DIRECTIONS:
            raise _arrays.InputError(
                f"direction={direction!r} must be one of {tuple(DIRECTIONS)} or a (3,) weight"
            )
        return np.array(DIRECTIONS[direction])
    w = _arrays.finite(_arrays.real_array(direction, "direction", (1,)), "direction")
    if w.shape != (3,) or not np.any(w):
        raise _arrays.InputError(f"direction must be a non-zero (3,) weight, got {w!r}")
    return w


class _Basis:
    """``s(t) = B(t) theta`` and ``s'(t) = B'(t) theta`` at fixed times, as dense matrices."""

    def __init__(self, n: int, harmonics: int, period: float, times: NDArray[np.float64]):
        w = 2 * np.pi / period
        k = np.arange(1, harmonics + 1)
        phase = np.outer(times, k) * w  # (M, H)
        blocks = np.concatenate([np.ones((len(times), 1)), np.cos(phase), np.sin(phase)], axis=1)
        dblocks = np.concatenate(
            [np.zeros((len(times), 1)), -k * w * np.sin(phase), k * w * np.cos(phase)], axis=1
        )
        eye = np.eye(n)
        self.b = np.einsum("mc,ij->micj", blocks, eye).reshape(len(times), n, -1)
        self.db = np.einsum("mc,ij->micj", dblocks, eye).reshape(len(times), n, -1)


def _edge_rows(shape: Any, n_sigma: int) -> tuple[str, NDArray[Any]]:
    """The boundary functions the admissible set constrains, linear in ``s`` at ``n_sigma``
    angles: conformal ``p(sigma) = sum_k k c_k e^{ik sigma}`` (complex rows; ``|p| < 1``),
    radial ``F(sigma) - 1 = eps sum_j s_j f_j(sigma)`` (real rows; ``F > 0``)."""
    from .shapes import ConformalShape, RadialShape

    sigma = 2 * np.pi * np.arange(n_sigma) / n_sigma
    if isinstance(shape, ConformalShape):
        rows = np.zeros((n_sigma, 2 * shape.m), dtype=complex)
        for k in range(shape.m):
            z = (k + 1) * np.exp(1j * (k + 1) * sigma)
            rows[:, 2 * k], rows[:, 2 * k + 1] = z, 1j * z
        return "conformal", rows
    if isinstance(shape, RadialShape):
        cols = [
            np.cos(k * sigma) if kind == "cos" else np.sin(k * sigma) for kind, k in shape.modes
        ]
        return "radial", shape.eps * np.stack(cols, axis=1)
    raise _arrays.InputError("optimize_gait needs a conformal or radial shape family")


class _Efficiency:
    """``eta(theta) = w . net / C`` of Fourier strokes of ``harmonics`` harmonics and ``period``,
    with its exact gradient."""

    def __init__(
        self,
        model: Model,
        w: Any,
        cost: str,
        harmonics: int,
        period: float,
        impulse: Any,
        times: int = COST_TIMES,
    ) -> None:
        self.model, self.w, self.cost_kind, self.impulse = model, w, cost, impulse
        self.n, self.h, self.period = model.n_params, harmonics, period
        if cost == "energy" and getattr(model, "solver", None) != "spectral":
            raise _arrays.InputError(
                'cost="energy" needs the exact derivatives of the shape metric: the spectral '
                "solver (swimrs.Swimmer(swimrs.ConformalShape(...)))"
            )
        self.basis = _Basis(self.n, harmonics, period, np.arange(times) * period / times)
        self.dt = period / times

    def gait(self, theta: NDArray[np.float64]) -> Fourier:
        n, h = self.n, self.h
        cos, sin = theta[n : n + h * n].reshape(h, n), theta[n + h * n :].reshape(h, n)
        return Fourier(self.period, theta[:n], cos, sin)

    def cost(self, theta: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
        """``C`` and ``dC/dtheta`` by the periodic trapezoid at :data:`COST_TIMES` times."""
        b, T, dt = self.basis, self.period, self.dt
        ds = b.db @ theta  # (M, n)
        if self.cost_kind == "euclidean_length":
            speed = np.linalg.norm(ds, axis=1)
            unit = ds / np.where(speed > 0, speed, 1.0)[:, None]
            return float(speed.sum() * dt), np.einsum("mi,mij->j", unit, b.db) * dt
        g, dg = self.model.shape_metric(b.b @ theta, order=1, progress=False)
        e = np.einsum("mi,mij,mj->", ds, g, ds) * dt
        # d(s'^T G s') = 2 s'^T G B' + s'^T (sum_k dG_k B_k) s'
        de = 2 * np.einsum("mi,mij,mjp->p", ds, g, b.db)
        de += np.einsum("mi,mkij,mj,mkp->p", ds, dg, ds, b.b)
        c = float(np.sqrt(T * e))
        return c, T * de * dt / (2 * c)

    def cost_estimate(self, theta: NDArray[np.float64]) -> float:
        """The trapezoid's error estimate: the relative difference of the cost on the even
        half of the times (exponentially small for a smooth periodic integrand; larger where
        the stroke stops, ``|s'| = 0``, for the length)."""
        full = self.cost(theta)[0]
        half = _Efficiency(
            self.model,
            self.w,
            self.cost_kind,
            self.h,
            self.period,
            self.impulse,
            len(self.basis.b) // 2,
        )
        return abs(full - half.cost(theta)[0]) / max(abs(full), np.finfo(float).tiny)

    def __call__(self, theta: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
        net, jac = net_motion_gradient(self.model, self.gait(theta), impulse=self.impulse)
        c, dc = self.cost(theta)
        eta = float(self.w @ net) / c
        return eta, (self.w @ jac) / c - eta * dc / c


def gait_efficiency(
    model: Model,
    gait: Fourier,
    direction: Any = "x",
    cost: str = "euclidean_length",
    impulse: Any = (0.0, 0.0, 0.0),
) -> tuple[float, NDArray[np.float64]]:
    """The efficiency ``eta = w . net / C`` of one period of a Fourier stroke and its exact
    gradient over :func:`fourier_coefficients` (see :func:`optimize_gait` for ``direction``
    and ``cost``).

    Returns
    -------
    eta : float
    gradient : (P,) array
    """
    m = _arrays.model(model)
    theta = fourier_coefficients(gait)
    eff = _Efficiency(
        m,
        _direction(direction),
        _arrays.choice(cost, "cost", COSTS),
        int(gait.cos.shape[0]),
        float(gait.period),
        impulse,
    )
    return eff(theta)


def optimize_gait(
    model: Model,
    direction: Any = "x",
    cost: str = "euclidean_length",
    order: int = 4,
    period: float = 2 * np.pi,
    impulse: Any = (0.0, 0.0, 0.0),
    start: Fourier | None = None,
    n_starts: int = 1,
    margin: float = 0.1,
    seed: int = 0,
    maxiter: int = 200,
) -> GaitOptimum:
    """The Fourier stroke of ``order`` harmonics that moves furthest in ``direction`` per cost.

    Maximises the efficiency ``eta = w . net / C`` (:func:`gait_efficiency`) over the
    coefficients with SciPy's SLSQP and the exact gradient: ``net`` and its Jacobian from
    :func:`net_motion_gradient`, the cost's gradient from the Fourier basis (and the exact
    ``dG`` for ``"energy"``). Admissibility is a constraint, never a crash: the boundary
    function of the family (``|p(sigma)| <= 1 - margin`` conformal, ``F(sigma) >= margin`` radial)
    at sampled angles and times, with its exact gradient; a trial point outside it gets a steep
    finite wall instead of a simulation; the result is checked exactly at 512 times.

    Parameters
    ----------
    model : Swimmer or paper.ClosedFormModel
    direction : {"x", "y", "theta"} or (3,) weight ``w`` on the net motion ``(dx, dy, dtheta)``
    cost : {"euclidean_length", "energy"}
        ``C = oint |s'| dt`` (length in parameter space), or ``C = sqrt(T oint s'^T G s' dt)``
        (the shape metric's energy normalised by the period ``T``, scale-free as in Hatton's
        inertial costs; the spectral solver only, which has the exact ``dG``).
    order : int
        Harmonics ``H`` (1 to 16).
    period : float
    impulse : (3,) float array
        Initial impulse.
    start : gaits.Fourier, optional
        First start (default: a random small stroke about the rest shape).
    n_starts : int
        Starts (the best optimum is returned; every start's efficiency is in ``starts``).
    margin : float
        Admissibility margin in ``(0, 1)``.
    seed, maxiter : int
        Random starts; SLSQP iterations per start.

    Returns
    -------
    GaitOptimum
    """
    from scipy.optimize import minimize

    m = _arrays.model(model)
    w = _direction(direction)
    h = _arrays.integer(order, "order", 1, 16)
    T = _arrays.real(period, "period", 1e-6, 1e6)
    mg = _arrays.real(margin, "margin", 0.0, 1.0, open_low=True)
    if mg >= 1.0:
        raise _arrays.InputError(f"margin={mg} must be below 1")
    starts_n = _arrays.integer(n_starts, "n_starts", 1, 1000)
    iters = _arrays.integer(maxiter, "maxiter", 1, 100_000)
    eff = _Efficiency(m, w, _arrays.choice(cost, "cost", COSTS), h, T, impulse)
    n = m.n_params
    p_count = n * (1 + 2 * h)
    kind, edge = _edge_rows(m.shape, CONSTRAINT_ANGLES)
    cbasis = _Basis(n, h, T, np.arange(CONSTRAINT_TIMES) * T / CONSTRAINT_TIMES)

    def constraint(theta: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        s = cbasis.b @ theta  # (Mt, n)
        if kind == "conformal":
            p = s @ edge.T  # (Mt, Ms), complex, linear in theta
            dp = np.einsum("as,tsp->tap", edge, cbasis.b)
            val, jac = (1 - mg) ** 2 - np.abs(p) ** 2, -2 * np.real(np.conj(p)[:, :, None] * dp)
        else:
            val, jac = 1 + s @ edge.T - mg, np.einsum("as,tsp->tap", edge, cbasis.b)
        return val.ravel(), jac.reshape(-1, p_count)

    def objective(theta: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
        val, cjac = constraint(theta)
        if val.min() < 0:
            # SLSQP's line search may try a stroke outside the admissible set: a steep, finite
            # wall pointing back in (the step is rejected), never a simulation there
            worst = int(np.argmin(val))
            return WALL * (1 - float(val[worst])), -WALL * cjac[worst]
        eta, grad = eff(theta)
        history.append(eta)
        return -eta, -grad

    scale = 1.0 - mg
    rng = np.random.default_rng(_arrays.integer(seed, "seed", 0, 2**63 - 1))
    first = None
    if start is not None:
        first = fourier_coefficients(start)
        if start.n_params != n or start.cos.shape[0] != h or start.period != T:
            raise _arrays.InputError(
                f"start must be a Fourier gait of {n} parameters, order {h} and period {T}"
            )
    results = []
    for k in range(starts_n):
        theta0 = first if (k == 0 and first is not None) else _random_start(rng, p_count, n, scale)
        history: list[float] = []
        # SLSQP works on x = theta / scale, of order one whatever the allowed amplitude
        # (1 - margin sets the size of the strokes; its tolerances are absolute)
        res = minimize(
            lambda x: _scaled(objective(x * scale), scale),
            _feasible(theta0, constraint) / scale,
            jac=True,
            method="SLSQP",
            constraints=[
                {
                    "type": "ineq",
                    "fun": lambda x: constraint(x * scale)[0],
                    "jac": lambda x: constraint(x * scale)[1] * scale,
                }
            ],
            options={"maxiter": iters, "ftol": 1e-12},
        )
        theta = _feasible(res.x * scale, constraint)
        g = eff.gait(theta)
        _check_admissible(m.shape, g, mg)
        eta, _ = eff(theta)
        net, _ = net_motion_gradient(m, g, impulse=impulse)
        results.append(
            GaitOptimum(
                gait=g,
                efficiency=eta,
                net=net,
                cost=eff.cost(theta)[0],
                cost_estimate=eff.cost_estimate(theta),
                history=np.array(history),
                success=bool(res.success),
                message=str(res.message),
                starts=[],
            )
        )
    best = max(results, key=lambda r: r.efficiency)
    best.starts = [r.efficiency for r in results]
    return best


def _scaled(value_grad: tuple[float, NDArray[np.float64]], scale: float) -> Any:
    """An objective's value and gradient over ``x = theta / scale``, the value divided by the
    scale too (efficiencies of small strokes are proportional to their size)."""
    v, g = value_grad
    return v / scale, g


def _random_start(
    rng: np.random.Generator, p_count: int, n: int, scale: float
) -> NDArray[np.float64]:
    theta = rng.normal(size=p_count) * 0.05 * scale
    theta[:n] = 0.0  # about the rest shape
    return theta


def _feasible(theta: NDArray[np.float64], constraint: Any) -> NDArray[np.float64]:
    """``theta`` shrunk toward zero until the sampled constraint holds (the set is star-shaped
    about the rest shape: both gauges are sublinear)."""
    for _ in range(200):
        if constraint(theta)[0].min() >= 0:
            return theta
        theta = theta * 0.9
    raise _core.SolverError("no admissible stroke found near the start (is the margin too large?)")


def _check_admissible(shape: Any, g: Fourier, margin: float) -> None:
    """The exact edge of the stroke at 512 times (T-norm, or one minus the minimum radius):
    the sampled constraint must have kept it at least half the margin inside."""
    from .shapes import ConformalShape

    s, _ = g(np.arange(512) * g.period / 512)
    if isinstance(shape, ConformalShape):
        worst = max(shape.t_norm(x) for x in s)
    else:
        worst = max(1 - shape.min_radius(x) for x in s)
    if worst > 1 - margin / 2:
        raise _core.SolverError(
            f"the optimal stroke comes within {1 - worst:.3g} of the edge of the admissible set "
            f"(margin {margin}): refine the constraint sampling"
        )


@dataclasses.dataclass
class GaitOptimum:
    """The result of :func:`optimize_gait`."""

    gait: Fourier
    efficiency: float
    net: NDArray[np.float64]
    cost: float
    #: Estimated relative error of ``cost`` (the trapezoid against its even half).
    cost_estimate: float
    history: NDArray[np.float64]
    success: bool
    message: str
    starts: list[float]
