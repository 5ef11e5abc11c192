"""Simulated motions: the :class:`Trajectory` (its arrays, its dense output, files); the
drivers that make one are in :mod:`swimrs._simulate`."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _arrays, _core, _display, _files, _ranges
from ._animation import animate
from ._dense import Dense
from .gaits import Gait

if TYPE_CHECKING:
    import pandas

    from .model import Model
    from .shapes import Shape

_F = NDArray[np.float64]

#: Entries of a trajectory file written by :meth:`Trajectory.save`.
_FILE_KEYS = ("t", "state", "shape_velocity", "period", "stats")
_STATS = ("steps", "rejected", "evaluations")


def invariants(state: _F) -> tuple[_F, _F]:
    """Spatial impulse ``R(theta) (p1, p2)`` (k, 2) and angular impulse
    ``p3 + d x R(theta)(p1, p2)`` (k,) of states (k, 6 + n), computed once, in the core
    (``dynamics::invariants``)."""
    lin, ang = _core.invariants(np.ascontiguousarray(np.atleast_2d(state), dtype=np.float64))
    return np.asarray(lin, dtype=np.float64), np.asarray(ang, dtype=np.float64)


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
        The gait's period, ``> 0`` and ``<= 1e100``.
    stats : dict
        Accepted and rejected steps, right-hand side evaluations (str to int >= 0).
    gait : Gait or None
        The stroke that drove the motion (set by ``simulate``; not saved by :meth:`save`). The
        fluid functions (:mod:`swimrs.fluid`) need it for the shape acceleration ``s''``.
    model : Model or None
        The model that simulated it (set by ``simulate``; not saved by :meth:`save`).
    solver_info : dict or None
        Where the run's mass matrices came from (set by ``simulate``; not saved):
        ``{"method": "along_stroke", "samples": m, "estimate": e, "tol": solver_tol}`` when the
        rows were tabulated along a Fourier stroke (``m`` error-controlled solves per period, a
        trigonometric interpolant of estimated relative error ``e <= solver_tol``),
        ``{"method": "solve"}`` (one exterior solve per right-hand side) or
        ``{"method": "closed_form"}``.
    dense : swimrs._dense.Dense or None
        The integrator's continuous extension (see :meth:`__call__`), kept by default for
        ``"dopri5"`` and ``"rk4"`` and with ``dense_output=True`` for ``"dop853"``.
    t_events, y_events : list of arrays or None
        With ``simulate(..., events=...)``: per event, the times (m,) and states (m, 6 + n) of
        its zeros, as SciPy's ``solve_ivp`` reports them.
    status : int
        ``0``: the run reached ``t_end``; ``1``: a terminal event ended it (at ``t[-1]``).

    Notes
    -----
    Every number of a trajectory is finite (:class:`swimrs.InputError` otherwise). A trajectory
    may be empty (``k = 0``, e.g. the ``partial`` of a run that failed at its start): its arrays
    are empty and the methods that need a time (:meth:`net_motion`, :meth:`invariant_drift`)
    raise :class:`swimrs.InputError`.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import gaits, paper
    >>> tr = paper.ClosedFormModel().simulate(gaits.Circle((0, 1), 1.0, 2 * np.pi, 3), 2 * np.pi)
    >>> tr.pose.shape[1], tr.impulse.shape[1], tr.shape.shape[1]
    (3, 3, 3)
    >>> max(tr.invariant_drift().values()) < 1e-10
    True
    """

    def __init__(
        self,
        t: _F,
        state: _F,
        shape_velocity: _F,
        period: float | None = None,
        stats: dict[str, int] | None = None,
        phases: _F | None = None,
        dense: Dense | None = None,
    ) -> None:
        self.t = _arrays.finite(_arrays.real_array(t, "t", (1,)), "t")
        self.state = _arrays.finite(_arrays.real_array(state, "state", (2,)), "state")
        k = len(self.t)
        if self.state.shape[0] != k or self.state.shape[1] < 6:
            raise _arrays.InputError(
                f"state must have shape ({k}, 6 + n) for {k} times, got {self.state.shape}"
            )
        n = self.state.shape[1] - 6
        #: (k, 6) accumulated dynamic and geometric phases (fixed frame), when simulated with
        #: ``phases=True``: ``(d1, d2, theta)`` of each, eqs. (3.57), theta_dyn_phase /
        #: (3.59), state_dyn_phase.
        self.phases = (
            None
            if phases is None
            else _arrays.finite(_arrays.real_array(phases, "phases", (2,)), "phases")
        )
        if self.phases is not None and self.phases.shape != (k, 6):
            raise _arrays.InputError(f"phases must have shape ({k}, 6), got {self.phases.shape}")
        self.shape_velocity = _arrays.finite(
            _arrays.real_array(shape_velocity, "shape_velocity", (2,)), "shape_velocity"
        )
        if self.shape_velocity.shape != (k, n):
            raise _arrays.InputError(
                f"shape_velocity must have shape ({k}, {n}), got {self.shape_velocity.shape}"
            )
        self.period = None if period is None else _ranges.real(period, "period.trajectory")
        self.stats = _stats(stats)
        self.gait: Gait | None = None
        self.model: Model | None = None
        self.solver_info: dict[str, Any] | None = None
        if dense is not None and not isinstance(dense, Dense):
            raise _arrays.InputError(
                f"dense must be a Dense or None, got {_arrays.describe(dense)}"
            )
        if (
            dense is not None
            and k
            and not (dense.t[0] <= self.t[0] and self.t[-1] <= dense.t[-1] * (1 + 1e-12) + 1e-300)
        ):
            raise _arrays.InputError(
                f"the dense output spans [{dense.t[0]:g}, {dense.t[-1]:g}], the output times "
                f"[{self.t[0]:g}, {self.t[-1]:g}]"
            )
        self.dense = dense
        self.t_events: list[_F] | None = None
        self.y_events: list[_F] | None = None
        self.status = 0

    def __call__(self, t: ArrayLike) -> _F:
        """The state ``(d1, d2, theta, p1, p2, p3, s)`` at any time of the run, from the dense
        output of the integrator that ran (``(6 + n,)`` for a scalar ``t``, ``(k, 6 + n)`` for
        an array): Dormand–Prince's quartic extension (order 4), DOP853's ``contd8`` (order 7,
        with ``dense_output=True``) or, for RK4, the cubic Hermite interpolant of the state and
        its derivative at the step's ends (error :math:`O(h^4)`, RK4's own order). Between
        output times it is as accurate as the run (its ``rtol``, ``atol``).

        Raises :class:`swimrs.InputError` for a time outside ``[t[0], t[-1]]`` and for a
        trajectory without dense output (loaded from an old file, or DOP853 without
        ``dense_output=True``).

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import gaits, paper
        >>> tr = paper.ClosedFormModel().simulate(gaits.Circle((0, 1), 1.0, 2 * np.pi, 3), 1.0)
        >>> bool(np.allclose(tr(tr.t[5]), tr.state[5], rtol=0, atol=1e-13))
        True
        >>> tr([0.123, 0.5]).shape
        (2, 9)
        """
        if self.dense is None:
            raise _arrays.InputError(
                "this trajectory has no dense output: simulate with dense_output=True "
                "(DOP853 keeps none by default: it costs three evaluations per step)"
            )
        self._require_times("evaluating a trajectory")
        raw = _arrays.finite(_arrays.real_array(t, "t", (0, 1)), "t")
        tt = np.atleast_1d(raw).astype(np.float64)
        lo, hi = float(self.t[0]), float(self.t[-1])
        slack = 1e-12 * max(1.0, abs(lo), abs(hi))
        bad = np.flatnonzero((tt < lo - slack) | (tt > hi + slack))
        if len(bad):
            raise _arrays.InputError(
                f"t={_arrays.fmt(tt[bad[0]])} is outside the trajectory's span [{lo:g}, {hi:g}]"
            )
        y = self.dense(np.clip(tt, lo, hi))
        return y[0] if np.ndim(t) == 0 else y

    def animate(
        self,
        path: str | Path,
        shape: Shape | None = None,
        frames: int = 60,
        fps: int = 20,
        fluid: str | None = None,
        model: Model | None = None,
        grid: int = 64,
    ) -> Path:
        """An animated GIF (or MP4 with ffmpeg) of the body along the motion, with the fluid
        around it (``fluid="streamlines" | "pressure" | "speed"``, which needs ``model``, the
        swimmer that simulated it, on ``grid`` field points across): see
        :func:`swimrs.plotting.animate` (``shape`` is the swimmer's family, ``model.shape``)."""

        out: Path = animate(
            self, shape, path, frames=frames, fps=fps, fluid=fluid, model=model, grid=grid
        )
        return out

    def _require_times(self, what: str) -> None:
        if len(self.t) == 0:
            raise _arrays.InputError(f"{what} needs a trajectory with output times; it is empty")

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
        self._require_times("invariant_drift")
        sp, ang = invariants(self.state)
        scale = max(float(np.linalg.norm(self.impulse[0])), float(np.finfo(float).tiny))
        if np.linalg.norm(self.impulse[0]) == 0:
            scale = 1.0
        return {
            "spatial_impulse": float(np.abs(sp - sp[0]).max() / scale),
            "angular_impulse": float(np.abs(ang - ang[0]).max() / scale),
        }

    def net_motion(self, period: float | None = None) -> _F:
        """Net rigid motion over each full period, as SE(2) elements
        :math:`g(t_k)^{-1} g(t_k + T)`.

        Parameters
        ----------
        period : float, optional
            The period ``T`` (default: the gait's), ``> 0`` and ``<= 1e100``. Every multiple of
            it up to the last output time must be an output time (to ``1e-9`` relative).

        Returns
        -------
        (n_periods, 3) array
            ``(dx, dy, dtheta)`` in the body frame at the start of each period.
        """
        if period is None:
            if self.period is None:
                raise _arrays.InputError(
                    "net_motion needs a period (the gait has none; pass period=)"
                )
            T = float(self.period)
        else:
            T = _ranges.real(period, "period.trajectory")
        self._require_times("net_motion")
        if self.t[-1] - self.t[0] < T * (1 - 1e-9):
            raise _arrays.InputError(
                f"net_motion(period={_arrays.describe(T)}): the trajectory spans "
                f"[{self.t[0]:g}, {self.t[-1]:g}], less than one period; simulate to t_end >= "
                "the period"
            )
        count = np.ceil((self.t[-1] - T + 1e-9 * T) / T)
        if not count < len(self.t):  # each period needs its own start time
            raise _arrays.InputError(
                f"net_motion(period={_arrays.describe(T)}): {count:.3g} periods up to "
                f"t={self.t[-1]:g}, but "
                f"only {len(self.t)} output times; every multiple of the period must be one"
            )
        starts = np.asarray(T * np.arange(max(int(count), 0)), dtype=np.float64)
        i, j = self._time_index(starts, T), self._time_index(starts + T, T)
        a, b = self.pose[i], self.pose[j]
        c, s = np.cos(a[:, 2]), np.sin(a[:, 2])
        dx, dy = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
        return np.stack([c * dx + s * dy, -s * dx + c * dy, b[:, 2] - a[:, 2]], axis=1)

    def _time_index(self, times: _F, T: float) -> NDArray[np.intp]:
        """Index of the first output time within ``1e-9 max(T, |t|)`` of each of ``times``."""
        if np.any(np.diff(self.t) < 0):
            raise _arrays.InputError("net_motion needs output times in increasing order")
        tol = 1e-9 * np.maximum(T, np.abs(times))
        i = np.minimum(np.searchsorted(self.t, times - tol), len(self.t) - 1)
        missing = np.flatnonzero(np.abs(self.t[i] - times) > tol)
        if len(missing):
            t0 = times[missing[0]]
            raise _arrays.InputError(
                f"the output times do not contain t={t0}; simulate with the default output "
                "times or include multiples of the period"
            )
        return i

    def save(self, path: str | Path) -> Path:
        """Write the trajectory to a ``.npz`` file, atomically (a failure leaves no file).

        Parameters
        ----------
        path : str or Path
            Ends in ``.npz``, or has no suffix and ``.npz`` is added (as NumPy does); any other
            suffix is refused with :class:`swimrs.InputError` (use :meth:`to_csv` for CSV).

        Returns
        -------
        Path
            The file written.
        """
        p = _files.npz_path(path, "trajectory")
        arrays: dict[str, Any] = {
            "t": self.t,
            "state": self.state,
            "shape_velocity": self.shape_velocity,
            "period": np.nan if self.period is None else self.period,
            "stats": np.array([self.stats.get(k, 0) for k in _STATS]),
        }
        if self.phases is not None:
            arrays["phases"] = self.phases
        if self.dense is not None:
            arrays["dense_t"], arrays["dense_c"] = self.dense.t, self.dense.c
        _files.write_atomic(p, lambda fh: np.savez(fh, **arrays))
        return p

    @classmethod
    def load(cls, path: str | Path) -> Trajectory:
        """Read a trajectory written by :meth:`save` (``path`` without a suffix finds
        ``path.npz``); :class:`swimrs.InputError` names the path when the file is missing or is
        not a trajectory file."""
        d = _files.read_npz(path, _FILE_KEYS, "trajectory")
        try:
            period = float(d["period"])
            raw = np.asarray(d["stats"])
            if raw.shape != (len(_STATS),) or raw.dtype.kind not in "iu":
                raise ValueError(
                    f"its 'stats' entry must be {len(_STATS)} integers ({', '.join(_STATS)}), "
                    f"got an array of shape {raw.shape} and dtype {raw.dtype}"
                )
            stats = dict(zip(_STATS, (int(v) for v in raw), strict=True))
            state = np.asarray(d["state"])
            dense = None
            if "dense_t" in d and "dense_c" in d and state.ndim == 2:
                dense = Dense(d["dense_t"], d["dense_c"], state.shape[1])
            return cls(
                d["t"],
                state,
                d["shape_velocity"],
                None if np.isnan(period) else period,
                stats,
                d.get("phases"),
                dense,
            )
        except (TypeError, ValueError) as e:
            raise _arrays.InputError(f"{str(path)!r} is not a valid trajectory file: {e}") from None

    def to_pandas(self) -> pandas.DataFrame:
        """The trajectory as a ``pandas.DataFrame`` indexed by ``t``: columns ``d1, d2, theta,
        p1, p2, p3, s1.., sdot1..`` (as :meth:`to_csv`). Needs pandas (``pip install pandas``).

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import gaits, paper
        >>> tr = paper.ClosedFormModel().simulate(gaits.Circle((0, 1), 1.0, 2 * np.pi, 3), 1.0,
        ...                                       t_eval=np.linspace(0, 1, 5))
        >>> df = tr.to_pandas()
        >>> df.shape, list(df.columns[:3])
        ((5, 12), ['d1', 'd2', 'theta'])
        """
        try:
            import pandas as pd
        except ImportError:
            raise ModuleNotFoundError(
                "Trajectory.to_pandas needs pandas: pip install pandas"
            ) from None
        n = self.shape.shape[1]
        cols = ["d1", "d2", "theta", "p1", "p2", "p3"]
        cols += [f"s{i + 1}" for i in range(n)] + [f"sdot{i + 1}" for i in range(n)]
        data = np.column_stack([self.state, self.shape_velocity])
        return pd.DataFrame(data, columns=cols, index=pd.Index(self.t, name="t"))

    def to_csv(self, path: str | Path) -> Path:
        """Write ``t, d1, d2, theta, p1, p2, p3, s_1.., sdot_1..`` as CSV with a header,
        atomically (a failure leaves no file); returns the path written.
        :class:`swimrs.InputError` names the path when it cannot be written."""
        try:
            p = Path(path)
        except TypeError:
            raise _arrays.InputError(
                f"CSV path must be a str or a path, got {_arrays.describe(path)}"
            ) from None
        n = self.shape.shape[1]
        cols = ["t", "d1", "d2", "theta", "p1", "p2", "p3"]
        cols += [f"s{i + 1}" for i in range(n)] + [f"sdot{i + 1}" for i in range(n)]
        data = np.column_stack([self.t, self.state, self.shape_velocity])
        _files.write_atomic(
            p, lambda fh: np.savetxt(fh, data, delimiter=",", header=",".join(cols), comments="")
        )
        return p

    def __len__(self) -> int:
        return len(self.t)

    def _summary(self, full: bool) -> list[tuple[str, Any]]:
        """The rows of :meth:`__repr__` (``full=False``) and :meth:`_repr_html_`."""
        k = len(self.t)
        rows: list[tuple[str, Any]] = [("times", k)]
        if k:
            rows.append(("t", f"[{self.t[0]:g}, {self.t[-1]:g}]"))
        rows.append(("n", self.shape.shape[1]))
        if self.model is not None:
            rows.append(("model", type(self.model).__name__))
        if self.gait is not None:
            rows.append(("gait", repr(self.gait)))
        if k:
            rows.append(("impulse(0)", self.impulse[0]))
            rows.append(("pose(t_end)", self.pose[-1]))
        if full and k:
            if self.period is not None and self.t[-1] - self.t[0] >= self.period * (1 - 1e-9):
                try:
                    rows.append(("net motion, last period", self.net_motion()[-1]))
                except _arrays.InputError:
                    pass  # output times without the multiples of the period
            drift = self.invariant_drift()
            rows.append(("invariant drift", max(drift.values())))
        if self.stats:
            rows.append(("steps", self.stats.get("steps", 0)))
            if full:
                rows.append(("rejected", self.stats.get("rejected", 0)))
                rows.append(("evaluations", self.stats.get("evaluations", 0)))
        if full:
            dense = "none" if self.dense is None else f"degree {self.dense.degree} polynomials"
            rows.append(("dense output", dense))
        if full and self.solver_info is not None:
            info = self.solver_info
            where = str(info.get("method"))
            if where == "along_stroke":
                where += f" ({info['samples']} samples, estimate {info['estimate']:.1e})"
            rows.append(("mass matrices", where))
        if self.status:
            rows.append(("ended by", f"a terminal event at t={self.t[-1]:g}"))
        return rows

    def __repr__(self) -> str:
        """One line: times, span, n, model, gait, initial impulse, final pose, steps."""
        return _display.repr_line("Trajectory", self._summary(False))

    def _repr_html_(self) -> str:
        """A summary table for Jupyter (with the net motion, the invariants' drift, the
        solver's statistics and where the mass matrices came from)."""
        rows = [(name, _display.short(v, 80)) for name, v in self._summary(True)]
        return _display.summary_html("Trajectory", rows)


def _stats(stats: Any) -> dict[str, int]:
    """Counts of a run (``steps``, ``rejected``, ``evaluations``): a dict of str to int >= 0."""
    if stats is None:
        return {}
    if not isinstance(stats, dict):
        raise _arrays.InputError(
            f"stats must be None or a dict of counts such as {{'steps': 10}}, got "
            f"{_arrays.describe(stats)}"
        )
    out = {}
    for k, v in stats.items():
        if not isinstance(k, str):
            raise _arrays.InputError(f"stats keys must be str, got {_arrays.describe(k)}")
        out[k] = _arrays.integer(v, f"stats[{k!r}]", 0)
    return out
