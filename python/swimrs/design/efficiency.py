"""What an optimal gait trades: the efficiency of a stroke (net motion per cost) and the
constraints that keep its shapes admissible."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .. import _arrays, _core
from ..chain import ChainShape
from ..gaits import Fourier
from ..model import Model
from ..shapes import ConformalShape, RadialShape
from .gradient import fourier_coefficients, model_fourier, net_motion_gradient

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

# ---- optimal gaits --------------------------------------------------------------------------

#: Times per period of the trapezoidal cost integrals and of the sampled admissibility constraint.
COST_TIMES = 128
CONSTRAINT_TIMES = 32
#: ... at least this many times per harmonic (a harmonic sampled 16 times per period dips
#: at most ``1 - cos(pi / 16) = 1.9 %`` of its amplitude below its samples).
CONSTRAINT_TIMES_PER_HARMONIC = 16
#: Times per harmonic of the sampled box constraint: a harmonic sampled at 64 points per
#: period overshoots its samples by at most ``1 - cos(pi / 64) = 1.2e-3`` of its amplitude.
BOX_TIMES_PER_HARMONIC = 64
#: Largest excursion out of the box between the sampled times, relative to its width (or
#: absolute for a one-sided bound), that :meth:`Constraint.check` accepts.
BOX_TOLERANCE = 1e-3
DIRECTIONS = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "theta": (0.0, 0.0, 1.0)}
COSTS = ("euclidean_length", "metric_length", "energy")
#: Angles of the boundary function in the sampled admissibility constraint (the result is
#: checked exactly; the margin absorbs what the samples miss between them).
CONSTRAINT_ANGLES = 48
#: The default box on a chain's joint angles, ``|s_i| <= CHAIN_BOUND`` (radians), where no
#: ``bounds`` are given: inside it GSP's ellipse chains keep their links apart.
CHAIN_BOUND = 0.5 * np.pi
#: Objective value outside the sampled admissible set (efficiencies are far below it).
WALL = 1e3


def check_direction(direction: Any) -> NDArray[np.float64]:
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
    if isinstance(shape, ChainShape):
        # the links' clearance is not linear in the joint angles: a box on them instead
        # (CHAIN_BOUND by default), the clearance checked exactly on the result
        return "chain", np.zeros((0, len(shape.links) - 1))
    raise _arrays.InputError(
        "optimize_gait and plan need a conformal or radial shape family (the admissible set "
        "of a static curve has no shape parameters to move)"
    )


def parse_bounds(bounds: Any, n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``bounds`` as ``(lo, hi)`` arrays of ``n`` entries (``-inf`` / ``inf``: no bound)."""
    lo, hi = np.full(n, -np.inf), np.full(n, np.inf)
    if bounds is None:
        return lo, hi
    try:
        pairs = list(bounds)
    except TypeError:
        raise _arrays.InputError(
            f"bounds must be {n} (lo_i, hi_i) pairs, one per shape parameter, got "
            f"{_arrays.describe(bounds)}"
        ) from None

    def is_pair(p: Any) -> bool:
        try:
            return len(p) == 2 and not isinstance(p, (str, bytes))
        except TypeError:
            return False

    if len(pairs) != n or not all(is_pair(p) for p in pairs):
        raise _arrays.InputError(
            f"bounds must give {n} (lo_i, hi_i) pairs (one per shape parameter), got "
            f"{_arrays.describe(bounds)}"
        )
    for i, (a, b) in enumerate(pairs):
        for k, (v, out) in enumerate(((a, lo), (b, hi))):
            if v is None:
                continue
            try:
                x = float(v)
            except (TypeError, ValueError):
                raise _arrays.InputError(
                    f"bounds[{i}][{k}] = {_arrays.describe(v)} must be a number, an infinity "
                    "or None"
                ) from None
            if np.isnan(x):
                raise _arrays.InputError(f"bounds[{i}][{k}] is NaN; use None for no bound")
            out[i] = x
        if not lo[i] < hi[i]:
            raise _arrays.InputError(
                f"bounds[{i}] = ({lo[i]}, {hi[i]}): the lower bound must be below the upper"
            )
    return lo, hi


class Constraint:
    """The admissible set with a margin, and an optional box, as inequalities ``c(theta) >= 0``
    on a Fourier stroke's coefficients at sampled angles and times, with the exact Jacobian
    (both are linear or quadratic in ``theta``)."""

    def __init__(self, model: Model, harmonics: int, period: float, margin: float, bounds: Any):
        self.shape, self.margin, self.n = model.shape, margin, model.n_params
        self.kind, self.edge = _edge_rows(model.shape, CONSTRAINT_ANGLES)
        m_t = max(CONSTRAINT_TIMES, CONSTRAINT_TIMES_PER_HARMONIC * harmonics)
        self.basis = _Basis(self.n, harmonics, period, np.arange(m_t) * period / m_t)
        self.lo, self.hi = parse_bounds(bounds, self.n)
        if self.kind == "chain":
            self.lo = np.where(np.isfinite(self.lo), self.lo, -CHAIN_BOUND)
            self.hi = np.where(np.isfinite(self.hi), self.hi, CHAIN_BOUND)
        self.model: Any = model  # a ChainSwimmer checks its shapes exactly (check)
        self.p_count = self.n * (1 + 2 * harmonics)
        m_box = BOX_TIMES_PER_HARMONIC * harmonics
        self.box = _Basis(self.n, harmonics, period, np.arange(m_box) * period / m_box).b
        #: d(boundary function)/d theta at the samples: constant (linear in theta)
        self.dedge = np.einsum("as,tsp->tap", self.edge, self.basis.b)

    def _values(self, theta: NDArray[np.float64]) -> tuple[Any, list[NDArray[np.float64]]]:
        """The boundary function at the samples (complex ``p`` or real ``F - 1``) and the
        constraint values, edge first, then the box."""
        mg = self.margin
        edge_values = (self.basis.b @ theta) @ self.edge.T  # (Mt, Ms), linear in theta
        if self.kind == "conformal":
            val = (1 - mg) ** 2 - np.abs(edge_values) ** 2
        else:
            val = 1 + edge_values - mg
        vals = [val.ravel()]
        for i in range(self.n):
            if np.isfinite(self.lo[i]):
                vals.append(self.box[:, i, :] @ theta - self.lo[i])
            if np.isfinite(self.hi[i]):
                vals.append(self.hi[i] - self.box[:, i, :] @ theta)
        return edge_values, vals

    def __call__(self, theta: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[Any]]:
        p, vals = self._values(theta)
        if self.kind == "conformal":
            jac = -2 * np.real(np.conj(p)[:, :, None] * self.dedge)
        else:
            jac = self.dedge
        jacs = [jac.reshape(-1, self.p_count)]
        for i in range(self.n):
            if np.isfinite(self.lo[i]):
                jacs.append(self.box[:, i, :])
            if np.isfinite(self.hi[i]):
                jacs.append(-self.box[:, i, :])
        return np.concatenate(vals), np.concatenate(jacs)

    def ok(self, theta: NDArray[np.float64]) -> bool:
        """Whether the sampled constraint holds (values only, no Jacobian)."""
        return bool(min(v.min(initial=np.inf) for v in self._values(theta)[1]) >= 0)

    def feasible(self, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        """``theta`` scaled toward zero, as little as needed, until the sampled constraint
        holds (the set is star-shaped about the rest shape: both gauges are sublinear):
        bisection on the factor, to 1e-9."""
        if self.ok(theta):
            return theta
        lo, hi = 0.0, 1.0
        if not self.ok(0.0 * theta):
            raise _core.SolverError(
                "no admissible stroke found near the start (is the margin too large, or the "
                "rest shape outside the bounds?)"
            )
        for _ in range(30):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self.ok(mid * theta) else (lo, mid)
        if lo == 0.0:
            raise _core.SolverError(
                "no admissible stroke found near the start: only the rest shape itself meets "
                "the sampled constraint (is it on a bound, or is the margin too large?)"
            )
        return lo * theta

    def check(self, g: Fourier) -> None:
        """The exact edge of the stroke at 512 times (T-norm, or one minus the minimum
        radius): the sampled constraint must have kept it at least half the margin inside;
        the box holds to :data:`BOX_TOLERANCE` of its width (absolute for a one-sided
        bound)."""

        s, _ = g(np.arange(4096) * g.period / 4096)
        if isinstance(self.shape, ConformalShape):
            worst = max(self.shape.t_norm(x) for x in s[::8])
        elif isinstance(self.shape, RadialShape):
            worst = max(1 - self.shape.min_radius(x) for x in s[::8])
        elif isinstance(self.shape, ChainShape):
            worst = 0.0
            for x in s[::8]:
                try:
                    self.model.check_shape(x)
                except _core.ShapeError as e:
                    raise _core.SolverError(
                        f"the stroke leaves the chain's admissible set between the sampled "
                        f"times ({e}); tighten bounds"
                    ) from None
        else:
            raise _core.InputError("gait design needs the conformal or the radial family")
        if worst > 1 - self.margin / 2:
            raise _core.SolverError(
                f"the stroke comes within {1 - worst:.3g} of the edge of the admissible set "
                f"(margin {self.margin}): refine the constraint sampling"
            )
        width = np.where(np.isfinite(self.hi - self.lo), self.hi - self.lo, 1.0)
        over = np.maximum(self.lo - s, s - self.hi) / width
        if over.max() > BOX_TOLERANCE:
            i = int(np.argmax(over.max(axis=0)))
            raise _core.SolverError(
                f"s_{i} leaves its bounds [{self.lo[i]}, {self.hi[i]}] by "
                f"{over.max() * width[i]:.3g} between the sampled times"
            )


class Efficiency:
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
        #: tolerance of the net motion's integration: 1e-12 for a result, 1e-10 inside an
        #: optimiser (2.7x fewer right-hand sides, the gradient within 7e-12 relative of 1e-12,
        #: measured on Mason-Burdick eps 0.1; benches/bench_jets.py)
        self.rtol = 1e-12
        self.n, self.h, self.period = model.n_params, harmonics, period
        if self.n < 1:
            raise _arrays.InputError(
                "the model has no shape parameters (a static curve): it has no strokes to design"
            )
        if cost in ("energy", "metric_length") and getattr(model, "solver", None) != "spectral":
            raise _arrays.InputError(
                f"cost={cost!r} needs the exact derivatives of the shape metric: the spectral "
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
        q = np.einsum("mi,mij,mj->m", ds, g, ds)  # s'^T G s' at each time
        # d(s'^T G s') = 2 s'^T G B' + s'^T (sum_k dG_k B_k) s'
        dq = 2 * np.einsum("mi,mij,mjp->mp", ds, g, b.db)
        dq += np.einsum("mi,mkij,mj,mkp->mp", ds, dg, ds, b.b)
        if self.cost_kind == "metric_length":
            # oint sqrt(s'^T G s') dt: the length of the loop in the kinetic metric
            root = np.sqrt(np.maximum(q, 0.0))
            safe = np.where(root > 0, root, 1.0)
            return float(root.sum() * dt), (dq / (2 * safe)[:, None]).sum(axis=0) * dt
        e = q.sum() * dt
        c = float(np.sqrt(T * e))
        if c == 0.0:  # the stroke does not move: the cost's minimum, gradient 0
            return 0.0, np.zeros_like(theta)
        return c, T * dq.sum(axis=0) * dt / (2 * c)

    def cost_estimate(self, theta: NDArray[np.float64]) -> float:
        """The trapezoid's error estimate: the relative difference of the cost on the even
        half of the times (exponentially small for a smooth periodic integrand; larger where
        the stroke stops, ``|s'| = 0``, for the length)."""
        full = self.cost(theta)[0]
        half = Efficiency(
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
        # rtol 1e-10: 2.7x fewer right-hand sides than 1e-12, the gradient within 7e-12 of it
        # relative (measured on Mason-Burdick eps 0.1, benches/bench_jets.py)
        net, jac = net_motion_gradient(
            self.model, self.gait(theta), impulse=self.impulse, rtol=1e-10, atol=1e-12
        )
        c, dc = self.cost(theta)
        if not c > 0:
            raise _arrays.InputError(
                f"the stroke does not move (its {self.cost_kind} is {c}): its efficiency is "
                "undefined; give it non-zero harmonics"
            )
        eta = float(self.w @ net) / c
        return eta, (self.w @ jac) / c - eta * dc / c


def gait_efficiency(
    model: Model,
    gait: Fourier,
    direction: str | ArrayLike = "x",
    cost: str = "euclidean_length",
    impulse: ArrayLike = (0.0, 0.0, 0.0),
) -> tuple[float, NDArray[np.float64]]:
    """The efficiency ``eta = w . net / C`` of one period of a Fourier stroke and its exact
    gradient over :func:`fourier_coefficients` (see :func:`optimize_gait` for ``direction``
    and ``cost``).

    Returns
    -------
    eta : float
    gradient : (P,) array

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import design, gaits, paper
    >>> cf = paper.ClosedFormModel()
    >>> g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
    >>> eta, grad = design.gait_efficiency(cf, g, 'x')
    >>> round(eta, 8), grad.shape
    (-0.00758547, (9,))
    """
    m = _arrays.model(model)
    gait = model_fourier(gait, m.n_params)
    theta = fourier_coefficients(gait)
    eff = Efficiency(
        m,
        check_direction(direction),
        _arrays.choice(cost, "cost", COSTS),
        int(gait.cos.shape[0]),
        float(gait.period),
        impulse,
    )
    return eff(theta)
