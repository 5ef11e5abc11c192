"""Point-to-point planning for a :class:`~swimrs.control.SymbolicSystem`: Fourier controls,
the exact variational equations, Newton and the control cost."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _arrays, _core
from ..gaits import Fourier
from .monitor import Halt, Monitor
from .planning import Plan, newton

_F = NDArray[np.float64]


@dataclasses.dataclass
class StateTrajectory:
    """States of a :class:`~swimrs.control.SymbolicSystem` at output times."""

    t: _F
    state: _F


def plan_symbolic(
    sysm: Any,
    target: _F,
    start: _F,
    t_end: float,
    order: int,
    optimize: bool,
    tol: float,
    maxiter: int,
    seed: int,
    monitor: Monitor | None = None,
) -> Plan:
    """:func:`swimrs.design.plan` for a :class:`~swimrs.control.SymbolicSystem`: controls
    ``u(t)`` a Fourier series of ``order`` harmonics over ``[0, t_end]``, the final state's
    Jacobian from the variational equations ``S' = (Df + sum_i u_i Dg_i) S + G B`` (sympy's
    exact Jacobians, lambdified), Newton from a small random start (the first-order directions
    ``G(q0)`` alone do not span a nonholonomic system's state: the random start lets the
    brackets act), the cost ``int |u|^2 dt`` minimised under the target constraint; the final
    controls are re-integrated with the fields from the compiled Rust tape (an independent
    evaluation) for ``error``."""
    import sympy as sp
    from scipy.integrate import solve_ivp
    from scipy.optimize import OptimizeResult, minimize

    from .. import control  # sympy

    for name, expr in sysm.invariants.items():
        subs0 = dict(zip(sysm.states, start, strict=True))
        subs1 = dict(zip(sysm.states, target, strict=True))
        try:
            v0, v1 = float(expr.subs(subs0)), float(expr.subs(subs1))
        except (TypeError, ValueError):
            raise _arrays.InputError(
                f"the invariant {name!r} = {expr} is not a real number at the start or the "
                "target (a complex or symbolic value; invariants must be real functions of "
                "the states)"
            ) from None
        if abs(v0 - v1) > 1e-9 * (1 + abs(v0)):
            raise _arrays.InputError(
                f"target unreachable: the system conserves its invariant {name!r} = {expr}, "
                f"{v0:.6g} at the start and {v1:.6g} at the target"
            )
    dim, m = sysm.dim, sysm.n_controls
    q = sp.Matrix(sysm.states)
    fields = sysm.fields
    f_num = [sp.lambdify(sysm.states, f, "numpy") for f in fields]
    jac_num = [sp.lambdify(sysm.states, f.jacobian(q), "numpy") for f in fields]
    drift = int(sysm.has_drift)
    p_count = m * (1 + 2 * order)
    w = 2 * np.pi / t_end
    k = np.arange(1, order + 1)

    def basis(t: float) -> _F:
        return np.concatenate([[1.0], np.cos(k * w * t), np.sin(k * w * t)])

    def controls(theta: _F, t: float) -> tuple[_F, _F]:
        b = basis(t)  # (1 + 2H,)
        big = np.asarray(np.kron(b, np.eye(m)), dtype=np.float64)  # (m, P): u = big @ theta
        return big @ theta, big

    def rhs(t: float, y: _F, theta: _F) -> _F:
        x = y[:dim]
        u, big = controls(theta, t)
        vals = [np.asarray(fn(*x), dtype=float).ravel() for fn in f_num]
        jacs = [np.asarray(fn(*x), dtype=float).reshape(dim, dim) for fn in jac_num]
        if not (
            all(np.isfinite(v).all() for v in vals) and all(np.isfinite(j).all() for j in jacs)
        ):
            raise _core.IntegrationError(
                f"at t={t}: the fields or their Jacobians are not finite at the state "
                f"{x.tolist()} (outside the domain of the system's expressions)"
            )
        g = np.stack(vals[drift:], axis=1)  # (dim, m)
        dq = g @ u + (vals[0] if drift else 0.0)
        a = sum((ui * ji for ui, ji in zip(u, jacs[drift:], strict=True)), np.zeros((dim, dim)))
        if drift:
            a = a + jacs[0]
        sens = y[dim:].reshape(dim, p_count)
        return np.concatenate([dq, (a @ sens + g @ big).ravel()])

    def solve(theta: _F) -> tuple[_F, _F]:
        y0 = np.concatenate([start, np.zeros(dim * p_count)])
        sol = solve_ivp(
            rhs, (0.0, t_end), y0, method="DOP853", rtol=1e-12, atol=1e-14, args=(theta,)
        )
        if not sol.success:
            raise _core.IntegrationError(f"the variational equations failed: {sol.message}")
        y = sol.y[:, -1]
        return y[:dim] - target, y[dim:].reshape(dim, p_count)

    d = t_end * np.concatenate([np.ones(m), 0.5 * np.ones(2 * order * m)])

    def cost_fn(theta: _F) -> tuple[float, _F]:
        r""":math:`\int_0^T |u|^2 \, dt`, exactly."""
        return float(d @ theta**2), 2 * d * theta

    def optimality(theta: _F) -> float:
        g, jac = cost_fn(theta)[1], solve(theta)[1]
        tangent = g - jac.T @ np.linalg.lstsq(jac.T, g, rcond=None)[0]
        return float(np.linalg.norm(tangent) / max(np.linalg.norm(g), np.finfo(float).tiny))

    def gait_of(theta: _F) -> Fourier:
        return Fourier(
            t_end,
            theta[:m],
            theta[m : m + order * m].reshape(order, m),
            theta[m + order * m :].reshape(order, m),
        )

    rng = np.random.default_rng(seed)
    theta0 = 0.1 * rng.normal(size=p_count) / t_end
    with np.errstate(invalid="ignore"):
        finite_start = all(np.isfinite(np.asarray(fn(*start), dtype=float)).all() for fn in f_num)
    if not finite_start:
        raise _arrays.InputError(
            f"start={start.tolist()}: the system's fields are not finite there (outside the "
            "domain of its expressions)"
        )

    def watch(stage: str, theta: _F, fun: float) -> bool:
        if monitor is None:
            return False
        return monitor.report(
            f"{stage} {fun:.3g}", x=theta, fun=fun, stage=stage, order=order, gait=gait_of(theta)
        )

    def newton_report(theta: _F, fun: float) -> bool:
        return watch("newton", theta, fun)

    def slsqp_report(xk: _F) -> None:
        if watch("minimise", xk, cost_fn(xk)[0]):
            raise Halt

    report = None if monitor is None else newton_report
    theta, r, _, history = newton(solve, theta0, lambda _z: True, tol, maxiter, report)
    stopped = monitor is not None and monitor.stopped
    if not np.linalg.norm(r) <= tol and not stopped:
        raise _core.SolverError(
            f"the planner did not reach the target {target.tolist()}: state residual "
            f"{np.linalg.norm(r):.3g} after {len(history) - 1} Newton steps (order {order}); "
            "raise order"
        )
    message = "target reached; cost not minimised (optimize=False)"
    if stopped:
        message = "stopped by the callback in Newton's iteration"
    elif optimize:
        c0 = max(cost_fn(theta)[0], np.finfo(float).tiny)
        try:
            res = minimize(
                lambda x: (cost_fn(x)[0] / c0, cost_fn(x)[1] / c0),
                theta,
                jac=True,
                method="SLSQP",
                constraints=[
                    {"type": "eq", "fun": lambda x: solve(x)[0], "jac": lambda x: solve(x)[1]}
                ],
                options={"maxiter": maxiter, "ftol": 1e-12},
                callback=None if monitor is None else slsqp_report,
            )
        except Halt:
            res = OptimizeResult(x=theta, message="stopped by the callback")
        try:
            t2, r2, _, h2 = newton(solve, res.x, lambda _z: True, tol, maxiter, report)
        except (_core.SolverError, _core.IntegrationError):
            t2, r2, h2 = res.x, np.array([np.inf]), []
        if np.linalg.norm(r2) <= tol and cost_fn(t2)[0] <= c0:
            theta, r = t2, r2
            history += h2[1:]
            message = f"target reached; cost minimised by SLSQP ({res.message})"
        else:
            message = (
                f"target reached; SLSQP ({res.message}) found no cheaper point on the target: "
                "the cost is Newton's"
            )
    gait = gait_of(theta)

    def tape_rhs(t: float, x: _F) -> _F:
        f, g = control.vector_fields(sysm, x)
        return f + g @ controls(theta, t)[0]

    times = np.linspace(0.0, t_end, 201)
    sol = solve_ivp(
        tape_rhs, (0.0, t_end), start, method="DOP853", rtol=1e-13, atol=1e-15, t_eval=times
    )
    hold = solve_ivp(
        lambda _t, x: control.vector_fields(sysm, x)[0],
        (0.0, t_end),
        start,
        method="DOP853",
        rtol=1e-13,
        atol=1e-15,
    )
    if not (sol.success and hold.success):
        why = sol.message if not sol.success else hold.message
        raise _core.IntegrationError(f"the re-integration of the plan failed: {why}")
    state = sol.y.T
    return Plan(
        gait=gait,
        trajectory=StateTrajectory(sol.t, state),
        error=float(np.abs(state[-1] - target).max()),
        cost=cost_fn(theta)[0],
        cost_kind="euclidean_energy",
        optimality=optimality(theta),
        target=target,
        start=start,
        impulse=np.zeros(0),
        t_end=t_end,
        residual=float(np.linalg.norm(r)),
        history=np.array(history),
        drift=hold.y[:, -1],
        final_impulse=np.zeros(0),
        optimized=optimize,
        message=message,
        stopped=monitor is not None and monitor.stopped,
    )
