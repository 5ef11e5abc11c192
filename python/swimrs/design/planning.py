"""Point-to-point motion planning a shape stroke from rest shape to rest shape
that carries the swimmer to a target pose in a given time, with or without initial impulse.

The stroke is a Fourier series of period ``T = t_end`` whose value at ``t = 0`` (and so at ``T``)
is the rest shape: ``s(t) = rest + sum_h cos_h (cos(h w t) - 1) + sin_h sin(h w t)``, the
unknowns ``z = (cos_1..cos_H, sin_1..sin_H)``. The final pose and its exact Jacobian in ``z``
come from :func:`swimrs.design.net_motion_gradient` (single shooting over the whole horizon: the
reconstruction equations are not stiff, and one sensitivity integration gives the exact
Jacobian). Three stages:

1. **Constructive guess from the geometry.** To second order a closed loop moves the swimmer by
   ``sum_{i<j} V_ij A_ij``: ``A`` the loop's area 2-form in shape space, ``V_ij`` the net motion
   per unit area in the plane ``(i, j)`` (measured with a small probing loop: the curvature at
   the rest shape, in the package's sign convention by construction). The guess solves for the
   minimum-norm 2-form, splits it by a real Schur decomposition into ``floor(n/2)`` planar
   loops and runs each in its own harmonic (areas of different harmonics add exactly; harmonic
   ``h`` runs its loop ``h`` times). With impulse, the guess aims at the target minus the drift
   of the rest shape held.
2. **Newton on the pose** (Levenberg–Marquardt [LM], minimum-norm steps, the exact Jacobian):
   quadratic convergence to the target; trial strokes outside the admissible set are never
   simulated.
3. **The cost minimised** with the target as an equality constraint (SciPy's SLSQP [Kraft],
   exact Jacobians), then Newton again to put the pose back on the target to ``tol``.

The plan is then re-simulated with :meth:`Model.simulate` at rtol 1e-12 (no sensitivities) and
``error`` is that simulation's final pose error: the number a test can check.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _arrays, _core
from ..gaits import Fourier
from ..model import Model
from ..shapes import SwimrsWarning
from ..trajectory import invariants
from .efficiency import Constraint, Efficiency
from .gradient import net_motion_gradient
from .monitor import Halt, Monitor
from .optimal import walled
from .results import Plan as Plan

_F = NDArray[np.float64]


PLAN_COSTS = ("energy", "euclidean_energy")
#: Newton's target on the pose residual of the sensitivity integration (absolute).
TOL = 1e-11


def _se2_relative(start: _F, pose: _F) -> _F:
    """``pose`` in the body frame of ``start`` (the inverse of the composition in
    :meth:`Trajectory.net_motion`)."""
    c, s = np.cos(start[2]), np.sin(start[2])
    d = pose[:2] - start[:2]
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1], pose[2] - start[2]])


def _se2_compose(start: _F, rel: _F) -> _F:
    c, s = np.cos(start[2]), np.sin(start[2])
    return np.array(
        [start[0] + c * rel[0] - s * rel[1], start[1] + s * rel[0] + c * rel[1], start[2] + rel[2]]
    )


def conserved_final_impulse(start: _F, impulse: _F, target: _F) -> _F:
    """The body-frame impulse at the target pose that the conserved spatial impulse
    ``R(theta)(p1, p2)`` and angular impulse ``p3 + d x R(theta)(p1, p2)`` leave possible."""
    q0 = np.concatenate([start, impulse])[None, :]
    (P,), (L,) = invariants(q0)
    c, s = np.cos(target[2]), np.sin(target[2])
    p12 = np.array([c * P[0] + s * P[1], -s * P[0] + c * P[1]])
    p3 = L - (target[0] * P[1] - target[1] * P[0])
    return np.array([p12[0], p12[1], p3])


def reached_message(error: float, tol: float, residual: float, start: _F, target: _F) -> str:
    """The first words of a plan's message: whether the re-simulated final pose is within
    ``tol`` of the target. When it is not, the message says by how much and a
    :class:`swimrs.SwimrsWarning` is issued: the plan is returned, never called a success."""
    if error <= tol:
        return "target reached; "
    far = float(max(np.abs(start).max(), np.abs(target).max()))
    why = (
        f"; at poses of size {far:.1e} the float64 rounding of the pose alone is about "
        f"{far * 2.2e-16:.1e}"
        if far * 2.2e-16 > 0.1 * tol
        else ""
    )
    text = (
        f"target missed: the re-simulated final pose is {error:.2e} from the target, above "
        f"tol={tol:.1e} (planner residual {residual:.1e}{why}); "
    )
    warnings.warn(text.rstrip("; "), SwimrsWarning, stacklevel=4)
    return text


def check_final_impulse(start: _F, impulse: _F, target: _F, wanted: Any) -> None:
    want = _arrays.finite(_arrays.vectors(wanted, "final_impulse"), "final_impulse")
    if want.shape != (3,):
        raise _arrays.InputError(f"final_impulse must have 3 entries, got shape {want.shape}")
    forced = conserved_final_impulse(start, impulse, target)
    q0 = np.concatenate([start, impulse])[None, :]
    (P,), (L,) = invariants(q0)
    qT = np.concatenate([target, want])[None, :]
    (PT,), (LT,) = invariants(qT)
    scale = 1e-9 * (1.0 + np.abs(impulse).max() + np.abs(target).max())
    if np.abs(PT - P).max() > scale:
        raise _arrays.InputError(
            f"final_impulse={want.tolist()} is incompatible with the conserved spatial impulse "
            f"R(theta)(p1, p2) = ({P[0]:.6g}, {P[1]:.6g}): at the target angle "
            f"{target[2]:.6g} it forces (p1, p2) = ({forced[0]:.6g}, {forced[1]:.6g})"
            + (" (a swimmer with impulse cannot come to rest)" if not np.any(want) else "")
        )
    if abs(LT - L) > scale:
        raise _arrays.InputError(
            f"final_impulse={want.tolist()} is incompatible with the conserved angular impulse "
            f"p3 + d x R(theta)(p1, p2) = {L:.6g}: at the target pose it forces "
            f"p3 = {forced[2]:.6g}"
        )


class _Reduced:
    """The stroke ``s = rest + sum_h cos_h (cos - 1) + sin_h sin`` in its unknowns ``z`` (the
    mean eliminated: ``theta = E z + theta_rest``)."""

    def __init__(self, n: int, harmonics: int, period: float, rest: _F) -> None:
        self.n, self.h, self.period = n, harmonics, period
        hn = harmonics * n
        self.e = np.zeros((n + 2 * hn, 2 * hn))
        self.e[n:, :] = np.eye(2 * hn)
        for k in range(harmonics):
            self.e[:n, k * n : (k + 1) * n] = -np.eye(n)
        self.theta_rest = np.concatenate([rest, np.zeros(2 * hn)])

    def theta(self, z: _F) -> _F:
        return np.asarray(self.e @ z + self.theta_rest, dtype=np.float64)

    def gait(self, z: _F) -> Fourier:
        th, n, hn = self.theta(z), self.n, self.h * self.n
        return Fourier(
            self.period, th[:n], th[n : n + hn].reshape(-1, n), th[n + hn :].reshape(-1, n)
        )

    def loop(self, harmonic: int, a: _F, b: _F) -> _F:
        """``z`` of the loop ``a (cos(h w t) - 1) + b sin(h w t)``."""
        z = np.zeros(2 * self.h * self.n)
        k, n, hn = harmonic - 1, self.n, self.h * self.n
        z[k * n : (k + 1) * n] = a
        z[hn + k * n : hn + (k + 1) * n] = b
        return z

    def euclidean_energy(self, z: _F) -> tuple[float, _F]:
        r""":math:`\int_0^T |\dot s|^2 dt = \tfrac T2 \sum_h (h\omega)^2 (|c_h|^2 + |s_h|^2)`
        over the cosine and sine coefficients :math:`c_h, s_h`, exactly."""
        w = 2 * np.pi / self.period
        k = np.repeat(np.arange(1, self.h + 1), self.n)
        d = 0.5 * self.period * (np.concatenate([k, k]) * w) ** 2
        return float(d @ z**2), 2 * d * z


def newton(
    residual: Any, z0: _F, admissible: Any, tol: float, maxiter: int, report: Any = None
) -> tuple[_F, _F, _F, list[float]]:
    r"""Levenberg–Marquardt with minimum-norm steps
    :math:`\delta z = -J^T (J J^T + \lambda I)^{-1} r` on an underdetermined ``r(z) = 0``;
    inadmissible or unresolvable trial points are rejected.
    ``report(z, |r|)``, when given, is called after each accepted step; it returns ``True``
    to stop there (the residual only decreases: the last point is the best)."""
    z = z0
    r, jac = residual(z)
    history = [float(np.linalg.norm(r))]
    mu = 1e-6
    for _ in range(maxiter):
        if history[-1] <= tol or mu > 1e12:
            break
        jj = jac @ jac.T
        if not (np.isfinite(jj).all() and np.trace(jj) > 0 and np.isfinite(r).all()):
            break  # no direction to move in (or a non-finite residual): the caller says so
        lam = mu * np.trace(jj)
        try:
            dz = -jac.T @ np.linalg.solve(jj + lam * np.eye(len(r)), r)
        except np.linalg.LinAlgError:
            mu *= 10
            continue
        z1 = z + dz
        if not admissible(z1):
            mu *= 10
            continue
        try:
            r1, j1 = residual(z1)
        except (_core.SolverError, _core.IntegrationError):
            mu *= 10
            continue
        if np.linalg.norm(r1) < history[-1]:
            z, r, jac = z1, r1, j1
            history.append(float(np.linalg.norm(r)))
            mu = max(mu / 10, 1e-15)
            if report is not None and report(z, history[-1]):
                break
        else:
            mu *= 10
    return z, r, jac, history


def guess(
    red: _Reduced,
    holonomy: Any,
    rel: _F,
    admissible: Any,
    amplitude: Any,
) -> _F:
    """The constructive guess (module notes, stage 1)."""
    from scipy.linalg import schur

    n = red.n
    if n < 2 or not np.any(rel):
        return np.zeros(2 * red.h * n)
    planes = [(i, j) for i in range(n) for j in range(i + 1, n)]
    v = np.zeros((3, len(planes)))
    for k, (i, j) in enumerate(planes):
        ei, ej = np.eye(n)[i], np.eye(n)[j]
        r = 0.1 * amplitude(ei, ej)  # signed: the side of the rest shape the loop fits on
        # area pi (a_i b_j - a_j b_i) = pi r |r|
        v[:, k] = holonomy(red.loop(1, r * ei, abs(r) * ej)) / (np.pi * r * abs(r))
    areas = np.linalg.lstsq(v, rel, rcond=None)[0]
    skew = np.zeros((n, n))
    for k, (i, j) in enumerate(planes):
        skew[i, j], skew[j, i] = areas[k], -areas[k]
    t, zq = schur(skew, output="real")
    blocks, row = [], 0
    tiny = 1e-12 * max(np.abs(t).max(), np.finfo(float).tiny)
    while row < n - 1:
        if abs(t[row + 1, row]) > tiny:  # a 2x2 block [[0, sigma], [-sigma, 0]]
            blocks.append((row, t[row, row + 1]))
            row += 2
        else:
            row += 1
    for mult in range(1, red.h + 1):
        if mult * len(blocks) > red.h and mult > 1:
            break
        for flip in (1.0, -1.0):  # (-a) ^ (-b) = a ^ b: the same area, the other side
            z = np.zeros(2 * red.h * n)
            for b, (row, sigma) in enumerate(blocks):
                # more blocks than harmonics: the last ones share the top harmonic (their
                # cross terms spoil the guess a little; Newton corrects it)
                h = min(mult * (b + 1), red.h)
                size = flip * np.sqrt(abs(sigma) / (h * np.pi))
                # area of a (cos - 1) + b sin run h times: h pi (a_i b_j - a_j b_i)
                z += red.loop(h, size * zq[:, row], np.sign(sigma) * size * zq[:, row + 1])
            if admissible(z):
                return z
    raise _core.SolverError(
        f"target out of reach of strokes of order {red.h}: the loops whose curvature-predicted "
        f"net motion is the target ({rel.tolist()} in the start's body frame) leave the "
        "admissible set even run several times; raise order, or plan shorter legs"
    )


def _amplitude(red: _Reduced, admissible: Any) -> Any:
    """The largest radius of a harmonic-1 loop in the plane of ``(a, b)`` that stays inside the
    sampled admissible set (bisection; the set is convex in the coefficients)."""

    def one_side(a: _F, b: _F) -> float:
        lo, hi = 0.0, 1.0
        while admissible(red.loop(1, hi * a, hi * b)) and hi < 1e6:
            lo, hi = hi, 2 * hi
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if admissible(red.loop(1, mid * a, mid * b)) else (lo, mid)
        return lo

    def radius(a: _F, b: _F) -> float:
        """Signed: positive if the loop fits on the side of ``-a`` (``s = rest + r a (cos - 1)
        + ...``), negative if only the other side does."""
        plus, minus = one_side(a, b), one_side(-a, b)
        if plus == 0.0 and minus == 0.0:
            raise _core.SolverError(
                "no admissible loop about the rest shape in a coordinate plane (is the rest "
                "shape at a corner of the bounds, or the margin too large?)"
            )
        return plus if plus >= minus else -minus

    return radius


class _Stage:
    """The planning problem at one order: the stroke's unknowns, the constraints, the pose
    residual with its exact Jacobian and the cost."""

    def __init__(
        self,
        m: Model,
        order: int,
        t_end: float,
        rest: _F,
        rel: _F,
        impulse: _F,
        cost: str,
        margin: float,
        bounds: Any,
        tol: float,
        maxiter: int,
        monitor: Monitor | None = None,
    ) -> None:
        self.monitor = monitor
        self.m, self.order, self.n, self.rel, self.impulse = m, order, m.n_params, rel, impulse
        self.tol, self.maxiter, self.t_end = tol, maxiter, t_end
        self.red = _Reduced(self.n, order, t_end, rest)
        self.constraint = Constraint(m, order, t_end, margin, bounds)
        self.outer = Constraint(m, order, t_end, 0.5 * margin, None)
        self.cache: dict[bytes, tuple[_F, _F]] = {}
        self.size = 2 * order * self.n
        self.eff = None
        if cost == "energy":
            self.eff = Efficiency(m, np.ones(3), "energy", order, t_end, impulse)

    def admissible(self, z: _F) -> bool:
        return self.constraint.ok(self.red.theta(z))

    def solve(self, z: _F) -> tuple[_F, _F]:
        """Net motion in the start's body frame and its Jacobian in ``z`` (one entry cached:
        SLSQP asks for the value and the Jacobian at the same point)."""

        key = z.tobytes()
        if key not in self.cache:
            self.cache.clear()
            # rtol 1e-10: 2.7x fewer right-hand sides than 1e-12 for a net motion within 4e-13
            # of it (measured on Mason-Burdick eps 0.1); the plan's error comes from the
            # re-simulation at 1e-12 below, checked against tol
            net, jac = net_motion_gradient(
                self.m, self.red.gait(z), impulse=self.impulse, rtol=1e-10, atol=1e-12
            )
            self.cache[key] = (net, jac @ self.red.e)
        return self.cache[key]

    def residual(self, z: _F) -> tuple[_F, _F]:
        net, jac = self.solve(z)
        return net - self.rel, jac

    def cost(self, z: _F) -> tuple[float, _F]:
        if self.eff is None:
            return self.red.euclidean_energy(z)
        c, dc = self.eff.cost(self.red.theta(z))
        return c * c / self.t_end, (2 * c / self.t_end) * (dc @ self.red.e)

    def inside(self, z: _F) -> _F:
        """``z`` scaled toward the rest shape, as little as needed, into the sampled
        admissible set of this order (it samples more times than a lower order did)."""
        if self.admissible(z):
            return z
        lo, hi = 0.0, 1.0
        for _ in range(30):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self.admissible(mid * z) else (lo, mid)
        return lo * z

    def embed(self, z: _F, order: int) -> _F:
        """``z`` of a stroke of ``order`` harmonics as this order's unknowns."""
        out, n = np.zeros(self.size), self.n
        k = order * n
        out[:k], out[self.order * n : self.order * n + k] = z[:k], z[k:]
        return out

    def guess(self, drift: _F) -> _F:
        return guess(
            self.red,
            lambda z: self.m.holonomy(self.red.gait(z)),
            self.rel - drift,
            self.admissible,
            _amplitude(self.red, self.admissible),
        )

    def reach(self, z0: _F) -> tuple[_F, _F, _F, list[float]]:
        report = None if self.monitor is None else lambda z, fun: self.watch("newton", z, fun)
        return newton(self.residual, z0, self.admissible, self.tol, self.maxiter, report)

    def watch(self, stage: str, z: _F, fun: float) -> bool:
        """One iteration of ``stage`` done, for the bar and the callback (see :func:`plan`);
        ``True`` when the callback asked to stop."""
        assert self.monitor is not None
        return self.monitor.report(
            f"order {self.order}, {stage} {fun:.3g}",
            x=z,
            fun=fun,
            stage=stage,
            order=self.order,
            gait=self.red.gait(z),
        )

    def minimise(self, z: _F, r: _F, jac: _F) -> tuple[_F, _F, list[float], str]:
        """SLSQP on the cost with the target as an equality constraint, then Newton back onto
        the target; the result replaces ``z`` only if it is on the target and cheaper."""
        from scipy.optimize import minimize

        red, constraint = self.red, self.constraint
        c0 = self.cost(z)[0]
        if c0 <= 0.0:  # the rest shape held reaches the target: nothing is cheaper
            return z, r, [], f"order {self.order}: holding the rest shape reaches the target"
        # SLSQP works on x = z / scale: harmonic h's coefficients scaled by 1/h, so that the
        # Euclidean part of the cost, sum_h h^2 |z_h|^2, is isotropic in x (BFGS starts from
        # the identity)
        harmonic = np.tile(np.repeat(np.arange(1.0, self.order + 1), self.n), 2)
        scale = max(np.abs(z * harmonic).max(), 1e-300) / harmonic
        last = [z, r, jac]

        def scaled_cost(x: _F) -> tuple[float, _F]:
            # the wall at half the margin, as optimize_gait's (design.walled)
            val, cjac = self.outer(red.theta(x * scale))

            def cost() -> tuple[float, _F]:
                c, dc = self.cost(x * scale)
                return c / c0, dc * scale / c0

            return walled(val, (cjac @ red.e) * scale, cost)

        def safe_residual(zz: _F) -> tuple[_F, _F]:
            """The pose residual, or outside the admissible set its linearisation at the last
            admissible point (SLSQP evaluates the constraints at its trial points)."""
            if self.admissible(zz):
                try:
                    rr, jj = self.residual(zz)
                    last[:] = [zz, rr, jj]
                    return rr, jj
                except (_core.SolverError, _core.IntegrationError):
                    pass
            return last[1] + last[2] @ (zz - last[0]), last[2]

        def watch(xk: _F) -> None:
            if self.watch("minimise", xk * scale, self.cost(xk * scale)[0]):
                raise Halt

        try:
            res = minimize(
                scaled_cost,
                z / scale,
                jac=True,
                method="SLSQP",
                constraints=[
                    {
                        "type": "eq",
                        "fun": lambda x: safe_residual(x * scale)[0],
                        "jac": lambda x: safe_residual(x * scale)[1] * scale,
                    },
                    {
                        "type": "ineq",
                        "fun": lambda x: constraint(red.theta(x * scale))[0],
                        "jac": lambda x: constraint(red.theta(x * scale))[1] @ red.e * scale,
                    },
                ],
                options={"maxiter": self.maxiter, "ftol": 1e-10},
                callback=None if self.monitor is None else watch,
            )
        except Halt:
            return z, r, [], f"order {self.order}: SLSQP stopped by the callback"
        z1 = res.x * scale
        what = f"order {self.order}: SLSQP {res.message.lower()} after {res.nit} iterations"
        if self.admissible(z1):
            try:
                z2, r2, _, h2 = self.reach(z1)
            except (_core.SolverError, _core.IntegrationError):
                return z, r, [], what + "; its point could not be put back on the target"
            if np.linalg.norm(r2) <= self.tol and self.cost(z2)[0] <= c0:  # NaN: not taken
                return z2, r2, h2[1:], what
        return z, r, [], what + "; no cheaper point on the target found"

    def optimality(self, z: _F) -> float:
        """First-order optimality: the cost's gradient projected on the tangent space of the
        target set ``{net(z) = target}``, relative to the gradient (0 at a constrained minimum
        away from the admissibility and bound constraints)."""
        g = self.cost(z)[1]
        jac = self.solve(z)[1]
        tangent = g - jac.T @ np.linalg.lstsq(jac.T, g, rcond=None)[0]
        return float(np.linalg.norm(tangent) / max(np.linalg.norm(g), np.finfo(float).tiny))


def plan_model(
    m: Model,
    target: _F,
    start: _F,
    impulse: _F,
    t_end: float,
    rest: _F,
    cost: str,
    bounds: Any,
    order: int,
    margin: float,
    optimize: bool,
    tol: float,
    maxiter: int,
    monitor: Monitor | None = None,
) -> Plan:
    """:func:`swimrs.design.plan` for a swimmer model (arguments checked there). With
    ``optimize``, the cost is minimised by continuation in the order (1, 2, 4, ..., ``order``),
    each order started from the previous optimum: SLSQP started at a high order from the
    guess stalls (100 iterations at order 4 ended 1.5 % above the order-1 optimum). A
    ``monitor`` whose callback stops the run ends it at the best stroke so far: the last one
    on the target, else Newton's last iterate (short of the target: the message says so)."""
    rel = _se2_relative(start, target)
    orders = [order]
    if optimize:
        orders = [k for k in (1, 2, 4, 8) if k < order] + [order]
    messages, history = [], []
    z_prev, k_prev, drift_rel = None, 0, None
    stage: _Stage | None = None
    z = r = np.zeros(0)
    for k in orders:
        st = _Stage(m, k, t_end, rest, rel, impulse, cost, margin, bounds, tol, maxiter, monitor)
        if not st.admissible(np.zeros(st.size)):
            raise _arrays.InputError(
                f"rest_shape={rest.tolist()} is outside the admissible set with margin {margin} "
                "or outside the bounds"
            )
        if drift_rel is None:
            drift_rel = st.solve(np.zeros(st.size))[0]
        try:
            z0 = st.guess(drift_rel) if z_prev is None else st.inside(st.embed(z_prev, k_prev))
            zk, rk, jk, hk = st.reach(z0)
        except _core.SolverError:
            if k != order:
                continue  # a low order may not reach the target: go on at the next
            raise
        stopped = monitor is not None and monitor.stopped
        if stopped and not np.linalg.norm(rk) <= tol:
            if stage is None:  # nothing on the target yet: the best is Newton's last point
                z, r, stage = zk, rk, st
                history += hk
            break
        if not np.linalg.norm(rk) <= tol:
            if k != order:
                continue
            raise _core.SolverError(
                f"the planner did not reach the target {target.tolist()} from "
                f"{start.tolist()}: pose residual {np.linalg.norm(rk):.3g} after "
                f"{len(hk) - 1} Newton steps (order {order}, t_end {t_end}); raise order, or "
                "plan shorter legs"
            )
        history += hk
        if optimize and not stopped:
            zk, rk, hm, what = st.minimise(zk, rk, jk)
            history += hm + [st.cost(zk)[0]]
            messages.append(what)
        z, r, stage, z_prev, k_prev = zk, rk, st, zk, k
        if monitor is not None and monitor.stopped:
            break
    assert stage is not None
    gait = stage.red.gait(z)
    stage.constraint.check(gait)
    traj = m.simulate(
        gait,
        t_end,
        impulse=impulse,
        pose=start,
        rtol=1e-12,
        atol=1e-14,
        method="dop853",
        t_eval=np.linspace(0.0, t_end, 201),
    )
    error = float(np.abs(traj.pose[-1] - target).max())
    stopped = monitor is not None and monitor.stopped
    message = reached_message(error, tol, float(np.linalg.norm(r)), start, target) + (
        "cost minimised: " + "; ".join(messages) if optimize and messages else "cost not minimised"
    )
    if stopped:
        message += f"; stopped by the callback at order {stage.order}"
    return Plan(
        gait=gait,
        trajectory=traj,
        error=error,
        cost=stage.cost(z)[0],
        cost_kind=cost,
        optimality=stage.optimality(z),
        target=target,
        start=start,
        impulse=impulse,
        t_end=t_end,
        residual=float(np.linalg.norm(r)),
        history=np.array(history),
        drift=_se2_compose(start, np.zeros(3) if drift_rel is None else drift_rel),
        final_impulse=traj.impulse[-1].copy(),
        optimized=optimize,
        message=message,
        stopped=stopped,
    )
