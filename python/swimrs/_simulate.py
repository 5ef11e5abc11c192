"""The simulation drivers shared by every model: output times, initial states and the calls
into the core's integrators (``Model.simulate``, ``Model.simulate_many`` and the phases of
:mod:`swimrs.geometry` run through here), returning :class:`~swimrs.trajectory.Trajectory`."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _arrays, _clients, _core, _ranges
from ._dense import Dense, EventWatch, check_events
from ._progress import progress_bar
from .gaits import Gait, GaitLike, as_gait
from .trajectory import Trajectory

_F = NDArray[np.float64]

#: Largest ``max_steps`` of a simulation (a billion steps run for hours).
MAX_STEPS = int(_ranges.RANGES["max_steps"].high or 0)
#: Admissible relative tolerance: below ``1e-16`` it is under the rounding of float64 states.
RTOL_RANGE = (float(_ranges.RANGES["rtol"].low or 0), float(_ranges.RANGES["rtol"].high or 0))
#: Output times per period when no ``t_eval`` is given.
TIMES_PER_PERIOD = 100
#: Methods that keep their dense output by default (at no extra cost; DOP853's costs three
#: right-hand side evaluations per step, so it is kept only with ``dense_output=True``).
DENSE_BY_DEFAULT = ("dopri5", "rk45", "rk4")


def output_times(
    t_end: float, period: float | None, t_eval: ArrayLike | None, values: int = 1, items: int = 1
) -> _F:
    """Output times: ``t_eval``, or 100 per period (multiples of the period included).

    ``items`` trajectories of ``values`` float64 numbers per output time are checked against
    the output limit before anything is allocated.
    """
    if t_eval is not None:
        t = _arrays.real_array(t_eval, "t_eval", (1,))
        if len(t) == 0:
            raise _arrays.InputError("t_eval must not be empty")
        count = float(len(t))
        how = "t_eval"
    elif period is not None and period > 0:
        count = np.ceil(TIMES_PER_PERIOD * t_end / period - 1e-9) + 1
        how = f"{TIMES_PER_PERIOD} per period {period:g} up to t_end={t_end:g}; pass t_eval="
    else:
        count = 1001.0
        how = "default"
    per_item = "" if items == 1 else f" x {items} items"
    _arrays.check_output(
        count * values * items, f"{count:.3g} output times ({how}) x {values} values{per_item}"
    )
    if t_eval is not None:
        return t
    if period is not None and period > 0:
        t = np.arange(int(count)) * period / TIMES_PER_PERIOD
        t = t[t < t_end * (1 - 1e-12)]
        return np.append(t, t_end)
    return np.linspace(0.0, t_end, 1001)


def initial_state(
    n: int, gait: Gait, pose: ArrayLike, impulse: ArrayLike, idx: int | None = None
) -> _F:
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


def check_common(t_end: Any, rtol: Any, atol: Any) -> tuple[float, float, float]:
    """``t_end``, ``rtol`` and ``atol`` of a simulation, checked (shared by every caller)."""
    te = _ranges.real(t_end, "t_end")
    rt = _ranges.real(rtol, "rtol")
    at = _ranges.real(atol, "atol")
    return te, rt, at


def _options(step: Any, max_steps: Any, fixed_step: Any) -> tuple[float | None, int, bool]:
    st = None if step is None else _ranges.real(step, "step")
    ms = _ranges.integer(max_steps, "max_steps")
    return st, ms, bool(_arrays.boolean(fixed_step, "fixed_step"))


def _attach_partial(e: _core.IntegrationError, g: Gait, n: int) -> None:
    """The partial trajectory of a failed run, as ``e.partial`` (the core sets ``e.t``,
    ``e.y``)."""
    if hasattr(e, "t"):
        err: Any = e  # the core sets the attributes t, y (and index) on the exception
        sv = g(err.t)[1] if len(err.t) else np.zeros((0, n))
        err.partial = Trajectory(err.t, err.y[:, : 6 + n], sv, g.period)


def per_item(x: Any, name: str, k: int) -> _F:
    """Impulses or poses of an ensemble: ``None`` (zeros) or one ``(3,)`` row per item."""
    if x is None:
        return np.zeros((k, 3))
    a = _arrays.numeric(x, name)
    if a.ndim != 2 or a.shape[1] != 3:
        raise _arrays.InputError(
            f"{name} must be one (3,) row per item, shape (k, 3); got shape {a.shape}"
        )
    return np.asarray(a, dtype=float)


def simulate(
    core_model: _core.Swimmer | _core.ClosedForm,
    n: int,
    gait: GaitLike,
    t_end: float,
    impulse: ArrayLike = (0.0, 0.0, 0.0),
    pose: ArrayLike = (0.0, 0.0, 0.0),
    rtol: float = 1e-10,
    atol: float = 1e-12,
    method: str = "dopri5",
    t_eval: ArrayLike | None = None,
    max_steps: int = 1_000_000,
    step: float | None = None,
    fixed_step: bool = False,
    progress: bool | None = None,
    phases: bool = False,
    dense_output: bool | None = None,
    events: Any = None,
) -> Trajectory:
    """Shared driver of ``Swimmer.simulate`` and ``ClosedFormModel.simulate`` (see there)."""
    g = as_gait(gait, n)
    te, rt, at = check_common(t_end, rtol, atol)
    ph = bool(_arrays.boolean(phases, "phases"))
    st, ms, fs = _options(step, max_steps, fixed_step)
    dense = _dense_flag(dense_output, method)
    evs = check_events(events)
    t_out = output_times(te, g.period, t_eval, 1 + 6 + 2 * n + (6 if ph else 0))
    q0 = initial_state(n, g, pose, impulse)
    watch = EventWatch(evs, 6 + n, 0.0, q0) if evs else None
    # appears only for runs longer than two seconds (unless progress=True)
    bar, cb = progress_bar(t_out[-1], progress, True, "t", "", quiet_delay=2.0)
    try:
        t, y, (steps, rej, nev), raw_dense, path = _core.simulate(
            core_model,
            g._target,
            q0,
            t_out,
            str(method),
            rt,
            at,
            ms,
            st,
            fs,
            cb,
            ph,
            dense,
            watch,
        )
        if cb is not None:
            cb(t_out[-1], t_out[-1])  # the monitor reports at most every 0.2 s: finish the bar
    except _core.IntegrationError as e:
        _attach_partial(e, g, n)
        raise
    finally:
        if bar is not None:
            bar.close()
    stats = {"steps": steps, "rejected": rej, "evaluations": nev}
    dim = 6 + n
    dn = None if raw_dense is None else Dense(raw_dense[0], raw_dense[1], dim)
    if watch is not None and watch.t_stop is not None and dn is not None:
        # a terminal event: the run ends at its time, the last output time
        t, y = _end_at(float(watch.t_stop), t, y, dn)
    extra = y[:, dim:] if ph else None
    traj = Trajectory(t, y[:, :dim], g(t)[1], g.period, stats, extra, dn if dense else None)
    traj.gait = g
    traj.solver_info = rows_info(path, core_model)
    if watch is not None:
        traj.t_events, traj.y_events = watch.results()
        traj.status = 0 if watch.t_stop is None else 1
    return traj


def _dense_flag(dense_output: Any, method: Any) -> bool:
    """Whether to keep the dense output: by default for the methods where it is free."""
    flag = _arrays.boolean(dense_output, "dense_output", allow_none=True)
    return str(method) in DENSE_BY_DEFAULT if flag is None else bool(flag)


def _end_at(t_stop: float, t: _F, y: _F, dense: Dense) -> tuple[_F, _F]:
    """Output times up to a terminal event at ``t_stop``, which becomes the last."""
    keep = t < t_stop
    t, y = t[keep], y[keep]
    row = dense(np.array([t_stop]), columns=y.shape[1])
    return np.append(t, t_stop), np.vstack([y, row])


def gait_list(
    gaits: GaitLike | Sequence[GaitLike],
    name: str = "gaits",
    what: str = "a gait or a list of gaits",
) -> list[GaitLike]:
    """The gaits of an ensemble: one gait (shared by every item) or a non-empty list."""
    if isinstance(gaits, Gait) or callable(gaits):
        return [gaits]
    try:
        glist = list(gaits)
    except TypeError:
        raise _arrays.InputError(f"{name} must be {what}, got {_arrays.describe(gaits)}") from None
    if not glist:
        raise _arrays.InputError(f"{name} must not be empty")
    return glist


def simulate_many(
    core_model: _core.Swimmer | _core.ClosedForm,
    n: int,
    gaits: GaitLike | Sequence[GaitLike],
    t_end: float,
    impulses: ArrayLike | None = None,
    poses: ArrayLike | None = None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    method: str = "dopri5",
    t_eval: ArrayLike | None = None,
    max_steps: int = 1_000_000,
    step: float | None = None,
    fixed_step: bool = False,
    progress: bool | None = None,
    dense_output: bool | None = None,
) -> list[Trajectory]:
    """Shared driver of the ensemble simulations (see ``Swimmer.simulate_many``)."""
    glist = [as_gait(g, n) for g in gait_list(gaits)]
    for i, g in enumerate(glist):
        if not hasattr(g, "_core"):
            raise _arrays.InputError(
                f"gait {i} is a Python callable; ensembles need Rust gaits (Fourier, Samples, ...)"
            )
    te, rt, at = check_common(t_end, rtol, atol)
    st, ms, fs = _options(step, max_steps, fixed_step)
    dense = _dense_flag(dense_output, method)
    given = {
        name: _arrays.numeric(x, name)
        for name, x in (("impulses", impulses), ("poses", poses))
        if x is not None
    }
    k = max([len(glist)] + [a.shape[0] for a in given.values() if a.ndim])
    imps = per_item(given.get("impulses"), "impulses", k)
    pos = per_item(given.get("poses"), "poses", k)
    if len(glist) not in (1, k) or len(imps) != k or len(pos) != k:
        raise _arrays.InputError(
            f"gaits ({len(glist)}), impulses ({len(imps)}) and poses ({len(pos)}) must have "
            "one entry per item (a single gait is shared)"
        )
    periods = {g.period for g in glist}
    period = glist[0].period if len(periods) == 1 else None
    t_out = output_times(te, period, t_eval, 1 + 6 + 2 * n, k)
    q0 = np.array(
        [initial_state(n, glist[i if len(glist) > 1 else 0], pos[i], imps[i], i) for i in range(k)]
    )
    bar, cb = progress_bar(k, progress, k >= 64, "strokes", "stroke")
    try:
        res = _core.simulate_many(
            core_model,
            [g._core for g in glist],
            q0,
            t_out,
            str(method),
            rt,
            at,
            ms,
            st,
            fs,
            cb,
            dense,
        )
    except _core.IntegrationError as e:
        index = getattr(e, "index", None)
        if index is not None:
            _attach_partial(e, glist[index if len(glist) > 1 else 0], n)
        raise
    finally:
        if bar is not None:
            bar.close()
    out = []
    for i, (t, y, (steps, rej, nev), raw, path) in enumerate(res):
        g = glist[i if len(glist) > 1 else 0]
        stats = {"steps": steps, "rejected": rej, "evaluations": nev}
        dn = None if raw is None else Dense(raw[0], raw[1], 6 + n)
        out.append(Trajectory(t, y, g(t)[1], g.period, stats, None, dn))
        out[-1].gait = g
        out[-1].solver_info = rows_info(path, core_model)
    return out


def rows_info(path: tuple[str, int, float], core_model: Any) -> dict[str, Any]:
    """``Trajectory.solver_info`` from the core's ``(method, samples, estimate)``."""
    method, samples, estimate = path
    if method != "along_stroke":
        return {"method": method}
    return {
        "method": method,
        "samples": samples,
        "estimate": estimate,
        "tol": core_model.solver_tol,
    }


#: Chunks an ensemble is split into on a client.
CLIENT_CHUNKS = 8


def on_client(client: Any, model: Any, gaits: Any, t_end: float, kw: dict[str, Any]) -> Any:
    """``Model.simulate_many`` in chunks on ``client`` (item ``i`` of every per-item
    argument goes to the chunk holding item ``i``)."""
    _clients.check_client(client)
    glist = gait_list(gaits)
    raw = {k: _arrays.numeric(kw.pop(k), k) for k in ("impulses", "poses") if kw.get(k) is not None}
    k = max([len(glist)] + [len(v) for v in raw.values() if np.ndim(v) == 2])
    # the checks of the call without a client, on the whole ensemble
    items = {name: per_item(v, name, k) for name, v in raw.items()}
    if len(glist) not in (1, k) or any(len(v) != k for v in items.values()):
        raise _arrays.InputError(
            f"gaits ({len(glist)}) and {', '.join(f'{n} ({len(v)})' for n, v in items.items())}"
            " must have one entry per item (a single gait is shared)"
        )
    kw.setdefault("progress", False)
    if kw.get("t_eval") is None:
        # the whole ensemble's output times (one chunk's gaits may share a period the others
        # do not)
        te = check_common(t_end, kw.get("rtol", 1e-10), kw.get("atol", 1e-12))[0]
        periods = {as_gait(g, model.n_params).period for g in glist}
        period = periods.pop() if len(periods) == 1 else None
        kw["t_eval"] = output_times(te, period, None, 1 + 6 + 2 * model.n_params, k)
    edges = np.linspace(0, k, min(CLIENT_CHUNKS, k) + 1).astype(int)
    futures = []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        part = glist if len(glist) == 1 else glist[a:b]
        extra = {name: v[a:b] for name, v in items.items()}
        futures.append(_clients.submit(client, _chunk, model, part, t_end, extra, kw))
    out: list[Trajectory] = []
    for a, f in zip(edges[:-1], futures, strict=True):
        try:
            out += _clients.result(f)
        except _core.IntegrationError as e:
            _clients.cancel(futures)
            err: Any = e  # the core sets ``index`` on the exception
            if getattr(err, "index", None) is not None:
                err.index += int(a)
            raise
        except BaseException:
            _clients.cancel(futures)
            raise
    return out


def _chunk(model: Any, gaits: Any, t_end: float, extra: dict[str, Any], kw: dict[str, Any]) -> Any:
    """One chunk of :func:`on_client` (module level, and models pickle by their
    constructors' arguments: process-based clients can run it)."""
    return model.simulate_many(gaits, t_end, **extra, **kw)
