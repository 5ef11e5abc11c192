"""Simulated motions: the :class:`Trajectory` and the simulation driver shared by every model."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _arrays, _core
from ._progress import progress_bar
from .gaits import Gait, as_gait

_F = NDArray[np.float64]


def invariants(state: _F) -> tuple[_F, _F]:
    """Spatial impulse ``R(theta) (p1, p2)`` (k, 2) and angular impulse
    ``p3 + d x R(theta)(p1, p2)`` (k,) of states (k, 6 + n)."""
    th = state[:, 2]
    c, s = np.cos(th), np.sin(th)
    px = c * state[:, 3] - s * state[:, 4]
    py = s * state[:, 3] + c * state[:, 4]
    return np.stack([px, py], axis=1), state[:, 5] + state[:, 0] * py - state[:, 1] * px


class Trajectory:
    """A simulated motion at output times.

    Attributes
    ----------
    t : (k,) array
    pose : (k, 3) array
        ``(d1, d2, theta)``: position of the body frame's origin and its angle, fixed frame.
    impulse : (k, 3) array
        Body-frame impulse ``(p1, p2, p3)``.
    shape : (k, n) array
    shape_velocity : (k, n) array
        The gait's ``s'(t)``.
    period : float or None
        The gait's period.
    stats : dict
        Accepted and rejected steps, right-hand side evaluations.
    """

    def __init__(
        self,
        t: _F,
        state: _F,
        shape_velocity: _F,
        period: float | None = None,
        stats: dict[str, int] | None = None,
        phases: _F | None = None,
    ) -> None:
        self.t = np.asarray(t, dtype=float)
        self.state = np.asarray(state, dtype=float)
        #: (k, 6) accumulated dynamic and geometric phases (fixed frame), when simulated with
        #: ``phases=True``: ``(d1, d2, theta)`` of each, eqs. theta_dyn_phase / state_dyn_phase.
        self.phases = None if phases is None else np.asarray(phases, dtype=float)
        self.shape_velocity = np.asarray(shape_velocity, dtype=float)
        self.period = period
        self.stats = dict(stats or {})

    @property
    def pose(self) -> _F:
        return self.state[:, 0:3]

    @property
    def impulse(self) -> _F:
        return self.state[:, 3:6]

    @property
    def shape(self) -> _F:
        return self.state[:, 6:]

    @property
    def spatial_impulse(self) -> _F:
        """``R(theta)(p1, p2)``, (k, 2): constant along every motion."""
        return invariants(self.state)[0]

    @property
    def angular_impulse(self) -> _F:
        """``p3 + d x R(theta)(p1, p2)``, (k,): constant along every motion."""
        return invariants(self.state)[1]

    def invariant_drift(self) -> dict[str, float]:
        """Largest deviation of the invariants from their initial values, relative to the
        initial impulse norm (absolute when the impulse is zero)."""
        sp, ang = invariants(self.state)
        scale = max(np.linalg.norm(self.impulse[0]), np.finfo(float).tiny)
        if np.linalg.norm(self.impulse[0]) == 0:
            scale = 1.0
        return {
            "spatial_impulse": float(np.abs(sp - sp[0]).max() / scale),
            "angular_impulse": float(np.abs(ang - ang[0]).max() / scale),
        }

    def net_motion(self, period: float | None = None) -> _F:
        """Net rigid motion over each full period, as SE(2) elements ``g(t_k)^-1 g(t_k + T)``.

        Returns
        -------
        (n_periods, 3) array
            ``(dx, dy, dtheta)`` in the body frame at the start of each period.
        """
        T = self.period if period is None else float(period)
        if T is None or not T > 0:
            raise _arrays.InputError("net_motion needs a period (the gait has none; pass period=)")
        starts = np.arange(0.0, self.t[-1] - T + 1e-9 * T, T)
        out = []
        for t0 in starts:
            i = np.flatnonzero(np.abs(self.t - t0) <= 1e-9 * max(T, abs(t0)))
            j = np.flatnonzero(np.abs(self.t - (t0 + T)) <= 1e-9 * max(T, abs(t0 + T)))
            if len(i) == 0 or len(j) == 0:
                raise _arrays.InputError(
                    f"the output times do not contain t={t0} and t={t0 + T}; simulate with the "
                    "default output times or include multiples of the period"
                )
            a, b = self.pose[i[0]], self.pose[j[0]]
            c, s = np.cos(a[2]), np.sin(a[2])
            dx, dy = b[0] - a[0], b[1] - a[1]
            out.append([c * dx + s * dy, -s * dx + c * dy, b[2] - a[2]])
        return np.array(out).reshape(-1, 3)

    def save(self, path: str | Path) -> None:
        """Write the trajectory to a ``.npz`` file."""
        np.savez(
            path,
            t=self.t,
            state=self.state,
            shape_velocity=self.shape_velocity,
            period=np.nan if self.period is None else self.period,
            stats=np.array([self.stats.get(k, 0) for k in ("steps", "rejected", "evaluations")]),
        )

    @classmethod
    def load(cls, path: str | Path) -> Trajectory:
        """Read a trajectory written by :meth:`save`."""
        with np.load(path) as d:
            period = float(d["period"])
            stats = dict(
                zip(("steps", "rejected", "evaluations"), map(int, d["stats"]), strict=True)
            )
            return cls(
                d["t"], d["state"], d["shape_velocity"], None if np.isnan(period) else period, stats
            )

    def to_csv(self, path: str | Path) -> None:
        """Write ``t, d1, d2, theta, p1, p2, p3, s_1.., sdot_1..`` as CSV with a header."""
        n = self.shape.shape[1]
        cols = ["t", "d1", "d2", "theta", "p1", "p2", "p3"]
        cols += [f"s{i + 1}" for i in range(n)] + [f"sdot{i + 1}" for i in range(n)]
        data = np.column_stack([self.t, self.state, self.shape_velocity])
        np.savetxt(path, data, delimiter=",", header=",".join(cols), comments="")

    def __len__(self) -> int:
        return len(self.t)

    def __repr__(self) -> str:
        return f"Trajectory({len(self.t)} times, t_end={self.t[-1]:g}, n={self.shape.shape[1]})"


def output_times(t_end: float, period: float | None, t_eval: Any) -> _F:
    """Output times: ``t_eval``, or 100 per period (multiples of the period included)."""
    if t_eval is not None:
        t = _arrays.real_array(t_eval, "t_eval", (1,))
        if len(t) == 0:
            raise _arrays.InputError("t_eval must not be empty")
        return t
    if period is not None and period > 0:
        per = int(np.ceil(100 * t_end / period - 1e-9))
        t = np.arange(per + 1) * period / 100
        t = t[t < t_end * (1 - 1e-12)]
        return np.append(t, t_end)
    return np.linspace(0.0, t_end, 1001)


def initial_state(n: int, gait: Gait, pose: Any, impulse: Any, idx: int | None = None) -> _F:
    """``(d1, d2, theta, p1, p2, p3, s(0))``."""
    where = "" if idx is None else f" of item {idx}"
    po = _arrays.real_array(pose, f"pose{where}", (1,))
    im = _arrays.real_array(impulse, f"impulse{where}", (1,))
    if po.shape != (3,) or im.shape != (3,):
        raise _arrays.InputError(
            f"pose and impulse{where} must have 3 entries (d1, d2, theta) and (p1, p2, p3), "
            f"got {po.shape} and {im.shape}"
        )
    s0, _ = gait(0.0)
    return np.concatenate([po, im, np.asarray(s0, dtype=float).reshape(n)])


def _check_common(t_end: Any, rtol: Any, atol: Any) -> tuple[float, float, float]:
    te = _arrays.real(t_end, "t_end")
    if not (np.isfinite(te) and te > 0):
        raise _arrays.InputError(f"t_end={te} must be finite and > 0")
    return te, _arrays.real(rtol, "rtol"), _arrays.real(atol, "atol")


def simulate(
    core_model: Any,
    n: int,
    gait: Any,
    t_end: float,
    impulse: Any = (0.0, 0.0, 0.0),
    pose: Any = (0.0, 0.0, 0.0),
    rtol: float = 1e-10,
    atol: float = 1e-12,
    method: str = "dopri5",
    t_eval: Any = None,
    max_steps: int = 1_000_000,
    step: float | None = None,
    fixed_step: bool = False,
    progress: bool | None = None,
    phases: bool = False,
) -> Trajectory:
    """Shared driver of ``Swimmer.simulate`` and ``ClosedFormModel.simulate`` (see there)."""
    g = as_gait(gait, n)
    te, rt, at = _check_common(t_end, rtol, atol)
    t_out = output_times(te, g.period, t_eval)
    q0 = initial_state(n, g, pose, impulse)
    st = None if step is None else _arrays.real(step, "step")
    ms = _arrays.integer(max_steps, "max_steps")
    # appears only for runs longer than two seconds (unless progress=True)
    bar, cb = progress_bar(t_out[-1], progress, True, "t", "", delay=0.0 if progress else 2.0)
    try:
        t, y, (steps, rej, nev) = _core.simulate(
            core_model,
            g._target,
            q0,
            t_out,
            str(method),
            rt,
            at,
            ms,
            st,
            bool(fixed_step),
            cb,
            bool(phases),
        )
        if cb is not None:
            cb(t_out[-1], t_out[-1])  # the monitor reports at most every 0.2 s: finish the bar
    except _core.IntegrationError as e:
        if hasattr(e, "t"):
            sv = g(e.t)[1] if len(e.t) else np.zeros((0, n))
            e.partial = Trajectory(e.t, e.y[:, : 6 + n], sv, g.period)
        raise
    finally:
        if bar is not None:
            bar.close()
    stats = {"steps": steps, "rejected": rej, "evaluations": nev}
    dim = 6 + n
    extra = y[:, dim:] if phases else None
    return Trajectory(t, y[:, :dim], g(t)[1], g.period, stats, extra)


def simulate_many(
    core_model: Any,
    n: int,
    gaits: Any,
    t_end: float,
    impulses: Any = None,
    poses: Any = None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    method: str = "dopri5",
    t_eval: Any = None,
    max_steps: int = 1_000_000,
    step: float | None = None,
    fixed_step: bool = False,
    progress: bool | None = None,
) -> list[Trajectory]:
    """Shared driver of the ensemble simulations (see ``Swimmer.simulate_many``)."""
    glist = [gaits] if isinstance(gaits, Gait) else list(gaits)
    if not glist:
        raise _arrays.InputError("gaits must not be empty")
    glist = [as_gait(g, n) for g in glist]
    for i, g in enumerate(glist):
        if not hasattr(g, "_core"):
            raise _arrays.InputError(
                f"gait {i} is a Python callable; ensembles need Rust gaits (Fourier, Samples, ...)"
            )
    te, rt, at = _check_common(t_end, rtol, atol)
    k = max(
        len(glist), 1 if impulses is None else len(impulses), 1 if poses is None else len(poses)
    )
    imps: Sequence[Any] = [(0.0, 0.0, 0.0)] * k if impulses is None else list(impulses)
    pos: Sequence[Any] = [(0.0, 0.0, 0.0)] * k if poses is None else list(poses)
    if len(glist) not in (1, k) or len(imps) != k or len(pos) != k:
        raise _arrays.InputError(
            f"gaits ({len(glist)}), impulses ({len(imps)}) and poses ({len(pos)}) must have "
            "one entry per item (a single gait is shared)"
        )
    periods = {g.period for g in glist}
    period = glist[0].period if len(periods) == 1 else None
    t_out = output_times(te, period, t_eval)
    q0 = np.array(
        [initial_state(n, glist[i if len(glist) > 1 else 0], pos[i], imps[i], i) for i in range(k)]
    )
    bar, cb = progress_bar(k, progress, k >= 64, "strokes", "stroke")
    st = None if step is None else _arrays.real(step, "step")
    try:
        res = _core.simulate_many(
            core_model,
            [g._core for g in glist],
            q0,
            t_out,
            str(method),
            rt,
            at,
            _arrays.integer(max_steps, "max_steps"),
            st,
            bool(fixed_step),
            cb,
        )
    finally:
        if bar is not None:
            bar.close()
    out = []
    for i, (t, y, (steps, rej, nev)) in enumerate(res):
        g = glist[i if len(glist) > 1 else 0]
        stats = {"steps": steps, "rejected": rej, "evaluations": nev}
        out.append(Trajectory(t, y, g(t)[1], g.period, stats))
    return out
