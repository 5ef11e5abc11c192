"""Figures (matplotlib): the path with body outlines, the stroke in shape space, the invariants.

Every function returns the matplotlib ``Figure`` and draws into ``ax`` when one is given.

Example
-------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> import numpy as np
>>> from swimrs import gaits, paper, plotting
>>> cf = paper.ClosedFormModel()
>>> tr = cf.simulate(gaits.Circle((0, 1), 1.0, 2 * np.pi, 3), 2 * np.pi)
>>> fig = plotting.plot_path(tr, cf.shape)
>>> fig.axes[0].get_xlabel()
'$d_1$'
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ._flowplot import plot_flow, plot_forces
from .shapes import Shape
from .trajectory import Trajectory

if TYPE_CHECKING:
    import os
    from collections.abc import Mapping, Sequence
    from pathlib import Path

    from matplotlib.animation import FuncAnimation
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from numpy.typing import ArrayLike

    from ._planning import Plan
    from .control import ControlModel
    from .design import GaitOptimum
    from .gaits import Gait
    from .model import Model
    from .swimmer import Swimmer

__all__ = [
    "animate",
    "animation",
    "plot_connection_field",
    "plot_curvature_map",
    "plot_flow",
    "plot_forces",
    "plot_gait_family",
    "plot_gait_optimum",
    "plot_invariant_drift",
    "plot_invariants",
    "plot_path",
    "plot_plan",
    "plot_rank_map",
    "plot_stroke",
]


def _axes(ax: Any, **fig_kw: Any) -> tuple[Figure, Any]:
    if ax is None:
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(**fig_kw)
        return fig, ax
    return _figure(ax), ax


def _figure(ax: Any) -> Figure:
    """The top-level figure of an axes."""
    fig = ax.get_figure(root=True) if hasattr(ax, "get_figure") else ax.figure
    out: Figure = fig
    return out


def plot_path(
    traj: Trajectory,
    shape: Shape,
    ax: Axes | None = None,
    outlines: int = 10,
    title: str | None = None,
) -> Figure:
    """The path of the body frame's origin coloured by time, with the body drawn at
    ``outlines`` instants (fixed frame).

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use('Agg')
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import gaits, paper, plotting
    >>> cf = paper.ClosedFormModel()
    >>> g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
    >>> tr = cf.simulate(g, 2 * np.pi)
    >>> fig = plotting.plot_path(tr, cf.shape)
    >>> fig.axes[0].get_xlabel(), fig.axes[0].get_ylabel()
    ('$d_1$', '$d_2$')
    """
    from matplotlib.collections import LineCollection

    fig, ax = _axes(ax, figsize=(6.5, 5))
    d = traj.pose[:, :2]
    t = traj.t
    seg = list(np.stack([d[:-1], d[1:]], axis=1))
    lc = LineCollection(seg, cmap="viridis", linewidths=2)
    lc.set_array(t[:-1])
    ax.add_collection(lc)
    cmap = lc.cmap
    norm = lc.norm
    norm.autoscale(t)
    for k in np.linspace(0, len(t) - 1, max(outlines, 2)).astype(int):
        b = shape.boundary(traj.shape[k], 200) if shape.n_params else shape.boundary(None, 200)
        th = traj.pose[k, 2]
        w = d[k, 0] + 1j * d[k, 1] + np.exp(1j * th) * b
        w = np.append(w, w[0])
        ax.plot(w.real, w.imag, color=cmap(norm(t[k])), lw=1.0, alpha=0.8)
        head = d[k, 0] + 1j * d[k, 1] + np.exp(1j * th) * 0.3
        ax.plot([d[k, 0], head.real], [d[k, 1], head.imag], color=cmap(norm(t[k])), lw=0.8)
    ax.plot(*d[0], "o", color="k", ms=4, label="start")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("$d_1$")
    ax.set_ylabel("$d_2$")
    fig.colorbar(lc, ax=ax, label="$t$")
    ax.set_title(title or "path of the body frame and body outlines")
    ax.legend(loc="lower left", fontsize=8)
    _path_inset(ax, d, t, shape, traj)
    return fig


def _path_inset(ax: Any, d: Any, t: Any, shape: Shape, traj: Trajectory) -> None:
    """Where the path is small beside the body (the outlines pile up), a panel beside the
    figure shows the path magnified, coloured by time, with its scale and the end of each
    stroke marked and numbered (several strokes show the net motion per stroke)."""
    from matplotlib.collections import LineCollection

    body = shape.boundary(traj.shape[0], 64) if shape.n_params else shape.boundary(None, 64)
    size = float(np.ptp(body.real))
    extent = float(max(np.ptp(d[:, 0]), np.ptp(d[:, 1])))
    if not 0 < extent < 0.25 * size:
        return
    fig = ax.figure
    w, h = fig.get_size_inches()
    fig.set_size_inches(w * 1.75, h)
    # right of the main panel and its colour bar
    inset = ax.inset_axes([1.42, 0.05, 0.9, 0.9])
    seg = list(np.stack([d[:-1], d[1:]], axis=1))
    lc = LineCollection(seg, cmap="viridis", linewidths=1.5)
    lc.set_array(t[:-1])
    inset.add_collection(lc)
    inset.plot(*d[0], "ko", ms=3)
    if traj.period:
        ends = np.arange(1, int(np.floor((t[-1] - t[0]) / traj.period * (1 + 1e-12))) + 1)
        for k in ends:
            j = int(np.argmin(np.abs(t - (t[0] + k * traj.period))))
            inset.plot(*d[j], "o", color="C3", ms=3.5, zorder=5)
            inset.annotate(str(k), d[j], xytext=(3, 3), textcoords="offset points", fontsize=7)
    narrow = min(np.ptp(d[:, 0]), np.ptp(d[:, 1])) < 0.05 * extent
    if narrow:  # a path along a line: equal axes would squash it to a strip
        lo = d.mean(axis=0) - 0.6 * extent
        inset.set_xlim(lo[0], lo[0] + 1.2 * extent)
        inset.set_ylim(lo[1], lo[1] + 1.2 * extent)
    else:
        inset.autoscale_view()
        inset.margins(0.15)
    inset.set_aspect("equal")
    inset.ticklabel_format(useOffset=False)
    inset.tick_params(labelsize=7)
    inset.set_xlabel("$d_1$", fontsize=8)
    inset.set_ylabel("$d_2$", fontsize=8)
    marks = ", stroke ends numbered" if traj.period else ""
    inset.set_title(f"path magnified {size / extent:.3g}x{marks}", fontsize=8)


def _first_period(traj: Trajectory, period: float | None) -> tuple[Any, Any, float | None]:
    """The output times and shapes of the first period (all of them without a period)."""
    T = period if period is not None else traj.period
    if T is None or not traj.t[-1] > traj.t[0] + 0.5 * T:
        return traj.t, traj.shape, None
    keep = traj.t <= traj.t[0] + T * (1 + 1e-12)
    return traj.t[keep], traj.shape[keep], T


def plot_stroke(
    traj: Trajectory,
    dims: tuple[int, int] = (0, 1),
    ax: Axes | None = None,
    period: float | None = None,
) -> Figure:
    """The stroke in the plane ``dims`` of shape space: its first period (a closed stroke
    repeats itself), coloured by the phase ``t / T``, with arrows in its sense and its start
    marked (all the output times, coloured by ``t``, for a stroke without a period).

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use('Agg')
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import gaits, paper, plotting
    >>> cf = paper.ClosedFormModel()
    >>> g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
    >>> tr = cf.simulate(g, 2 * np.pi)
    >>> fig = plotting.plot_stroke(tr, (0, 1))
    >>> fig.axes[0].get_xlabel()
    '$s_1$'
    """
    fig, ax = _axes(ax, figsize=(5, 4.5))
    t, s, T = _first_period(traj, period)
    i, j = dims
    colour = (t - t[0]) / T if T else t
    sc = ax.scatter(s[:, i], s[:, j], c=colour, s=8, cmap="viridis", zorder=2)
    ax.plot(s[:, i], s[:, j], color="0.6", lw=0.8, zorder=1)
    step = max(len(t) // 8, 1)
    for k in range(0, len(t) - 1, step):  # direction of traversal
        ax.annotate(
            "",
            xy=(s[k + 1, i], s[k + 1, j]),
            xytext=(s[k, i], s[k, j]),
            arrowprops={"arrowstyle": "-|>", "color": "k", "lw": 1.0},
            zorder=3,
        )
    ax.plot(s[0, i], s[0, j], "ko", ms=5, label="start", zorder=4)
    ax.set_xlabel(f"$s_{i + 1}$")
    ax.set_ylabel(f"$s_{j + 1}$")
    ax.set_aspect("equal", adjustable="datalim")
    fig.colorbar(sc, ax=ax, label="$t / T$ (first period)" if T else "$t$")
    ax.set_title("the stroke in shape space" + (f" (period $T$ = {T:.4g})" if T else ""))
    ax.legend(loc="best", fontsize=8)
    return fig


def _drift(traj: Trajectory) -> tuple[Any, Any, float, str]:
    """Largest drift so far of the spatial and angular impulse, relative to the impulse's
    size (absolute when it is zero), the rounding level, and the axis label."""
    sp, ang = traj.spatial_impulse, traj.angular_impulse
    scale = float(np.abs(traj.impulse[0]).max())
    norm = scale if scale > 0 else 1.0
    d_sp = np.maximum.accumulate(np.linalg.norm(sp - sp[0], axis=1)) / norm
    d_ang = np.maximum.accumulate(np.abs(ang - ang[0])) / norm
    # rounding of the invariants' arithmetic: a few ulps of the impulse and of d x P
    size = max(1.0, float(np.abs(traj.pose[:, :2]).max()))
    floor = 4 * np.finfo(float).eps * size
    what = "relative to $|p(0)|$" if scale > 0 else "absolute ($p = 0$)"
    return d_sp, d_ang, floor, what


def plot_invariants(traj: Trajectory, ax: Sequence[Axes] | None = None) -> Figure:
    """The body-frame impulse, and the largest drift so far of the spatial impulse
    ``R(theta)(p1, p2)`` and the angular impulse ``p3 + d x R(theta)(p1, p2)`` (relative to the
    impulse), on a log axis down to the rounding level: values below it are drawn on it, so
    an exactly conserved invariant is a line on the floor, not a comb of clamped zeros.

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use('Agg')
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import gaits, paper, plotting
    >>> cf = paper.ClosedFormModel()
    >>> g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
    >>> tr = cf.simulate(g, 2 * np.pi, impulse=(0.3, 0, 0))
    >>> fig = plotting.plot_invariants(tr)
    >>> fig.axes[1].get_yscale()
    'log'
    """
    import matplotlib.pyplot as plt

    fig: Any
    if ax is None:
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.5, 5.5), sharex=True, constrained_layout=True)
    else:
        fig, a1, a2 = ax[0].figure, ax[0], ax[1]
    for i in range(3):
        a1.plot(traj.t, traj.impulse[:, i], label=f"$p_{i + 1}$")
    a1.set_ylabel("body-frame impulse $p$")
    a1.legend(fontsize=8, loc="best")
    d_sp, d_ang, floor, what = _drift(traj)
    a2.semilogy(traj.t, np.maximum(d_sp, floor), label=r"spatial impulse $R(\theta)(p_1, p_2)$")
    a2.semilogy(traj.t, np.maximum(d_ang, floor), label="angular impulse")
    a2.axhline(floor, color="0.5", ls=":", lw=1.0, label="rounding level")
    top = max(float(d_sp.max()), float(d_ang.max()), floor)
    a2.set_ylim(floor / 3, top * 30)
    a2.set_xlabel("$t$")
    a2.set_ylabel(f"largest drift so far\n{what}")
    a2.legend(fontsize=8, loc="upper left")
    a1.set_title("impulse, and the conservation of the invariants")
    out: Figure = fig
    return out


def plot_invariant_drift(trajectories: Mapping[str, Trajectory], ax: Axes | None = None) -> Figure:
    """The largest drift so far of the invariants (the worse of spatial and angular impulse,
    relative to the impulse) of several models on one log axis: ``{label: Trajectory}``. The
    models derived from the equations of motion stay at the rounding level; the paper's
    printed fields, whose impulse rows contradict them, drift.

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use('Agg')
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import gaits, paper, plotting
    >>> cf = paper.ClosedFormModel()
    >>> g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
    >>> tr = cf.simulate(g, 2 * np.pi, impulse=(0.3, 0, 0))
    >>> fig = plotting.plot_invariant_drift({'closed form': tr})
    >>> fig.axes[0].get_yscale()
    'log'
    """
    fig, ax = _axes(ax, figsize=(6.5, 4))
    floor = float(np.finfo(float).eps)
    top = floor
    for label, tr in dict(trajectories).items():
        d_sp, d_ang, fl, _ = _drift(tr)
        worst = np.maximum(d_sp, d_ang)
        floor = max(floor, fl)
        top = max(top, float(worst.max()))
        ax.semilogy(tr.t, np.maximum(worst, fl), label=label)
    ax.axhline(floor, color="0.5", ls=":", lw=1.0, label="rounding level")
    ax.set_ylim(floor / 3, top * 30)
    ax.set_xlabel("$t$")
    ax.set_ylabel("largest invariant drift so far\n(relative to $|p(0)|$)")
    ax.set_title("conservation of the spatial and angular impulse, by model")
    ax.legend(fontsize=8, loc="best")
    return fig


def _slice(base: Any, plane: tuple[int, int], extent: float, n: int) -> tuple[Any, Any, Any]:
    b = np.asarray(base, dtype=float)
    u = np.linspace(-extent, extent, n)
    uu, vv = np.meshgrid(u, u, indexing="xy")
    pts = np.repeat(b[None, :], n * n, axis=0)
    pts[:, plane[0]] += uu.ravel()
    pts[:, plane[1]] += vv.ravel()
    return uu + b[plane[0]], vv + b[plane[1]], pts


_LABELS = ("$x$", "$y$", r"$\theta$")


def plot_curvature_map(
    model: Swimmer,
    base: ArrayLike,
    plane: tuple[int, int] = (0, 1),
    extent: float = 1.0,
    n: int = 61,
    gait: Gait | None = None,
) -> Figure:
    """Heat maps of the three components of ``F_ij`` (``(i, j) = plane``) over the slice of
    shape space through ``base`` spanned by ``s_i`` and ``s_j`` (like the constraint-curvature
    plots of geometric-mechanics toolkits), smoothly shaded, each colour bar labelled with its
    component. With ``gait``, the stroke is drawn on top and each title gives its net motion:
    "integrated" by simulating the stroke, "curvature" the second-order prediction
    ``-(1/2) F_ij I_ij`` from the curvature at the stroke's start (:mod:`swimrs.geometry`). A
    component that vanishes on the slice (to rounding) is grey, without a colour bar.

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use('Agg')
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import plotting
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(2))
    >>> fig = plotting.plot_curvature_map(sw, np.zeros(4), (0, 1), extent=0.2, n=11)
    >>> fig.axes[0].get_xlabel()
    '$s_1$'
    """
    import matplotlib.pyplot as plt

    i, j = plane
    xx, yy, pts = _slice(base, plane, extent, n)
    inside = np.array([model.shape.is_admissible(p) for p in pts])
    f = np.full((len(pts), 3), np.nan)
    if inside.any():
        f[inside] = model.curvature(pts[inside])[:, :, i, j]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True)
    exact = pred = stroke = None
    if gait is not None:
        if gait.period is None:
            from . import _arrays

            raise _arrays.InputError("the stroke drawn on a curvature map needs a period")
        exact = model.holonomy(gait)
        pred = model.geometric_phase(gait, order=2)
        ts = np.linspace(0, gait.period, 400)
        stroke = gait(ts)[0]
    scale = np.nanmax(np.abs(f)) if np.isfinite(f).any() else 1.0
    for c, ax in enumerate(axes):
        z = f[:, c].reshape(xx.shape)
        lim = np.nanmax(np.abs(z)) if np.isfinite(z).any() else 1.0
        vanishes = lim <= 1e-12 * scale
        if vanishes:  # zero up to rounding: do not paint the rounding noise
            z = np.where(np.isfinite(z), 0.0, np.nan)
            lim = scale
        label = rf"$F_{{{i + 1}{j + 1}}}$, {_LABELS[c]} component"
        if vanishes:
            ax.pcolormesh(
                xx,
                yy,
                np.where(np.isfinite(z), 0.5, np.nan),
                cmap="Greys",
                vmin=0,
                vmax=1,
                shading="gouraud",
            )
            ax.text(
                0.5,
                0.5,
                f"{label}\nvanishes on this slice",
                transform=ax.transAxes,
                ha="center",
                va="center",
                fontsize=9,
            )
        else:
            im = ax.pcolormesh(xx, yy, z, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="gouraud")
            fig.colorbar(im, ax=ax, shrink=0.85, label=label)
        ax.set_xlabel(f"$s_{i + 1}$")
        ax.set_ylabel(f"$s_{j + 1}$")
        ax.set_aspect("equal")
        title = f"curvature $F_{{{i + 1}{j + 1}}}$, {_LABELS[c]}"
        if stroke is not None and exact is not None and pred is not None:
            ax.plot(stroke[:, i], stroke[:, j], "k-", lw=1.2)
            ax.plot(stroke[0, i], stroke[0, j], "ko", ms=3)
            title += f"\nnet motion: integrated {exact[c]:.3e}, curvature {pred[c]:.3e}"
        ax.set_title(title, fontsize=9)
    return fig


def _math_name(name: str) -> str:
    """A state coordinate's name (``d1``, ``theta``, ``p3``, ``s2``) in math text."""
    if name == "theta":
        return r"$\theta$"
    if len(name) > 1 and name[0] in "dps" and name[1:].isdigit():
        return f"${name[0]}_{{{name[1:]}}}$"
    return name


def plot_rank_map(
    models: ControlModel | Sequence[ControlModel],
    base: ArrayLike,
    plane: tuple[int, int] = (4, 5),
    extent: float = 5.0,
    n: int = 121,
    depth: int = 1,
    impulse: str = "zero",
    labels: Sequence[str] | None = None,
) -> Figure:
    """``log10(sigma_min / sigma_max)`` of the bracket matrix (``swimrs.control``) over the
    slice of state space through ``base`` spanned by the coordinates ``plane`` — one panel per
    model, white contour where the rank drops below the dimension. Singular sets of the rank
    condition show up as dark curves.

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use('Agg')
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import paper, plotting
    >>> cf = paper.ClosedFormModel()
    >>> fig = plotting.plot_rank_map([cf], np.zeros(6), extent=5.0, n=11)
    >>> fig.axes[0].get_xlabel()
    '$s_{2}$'
    """
    import matplotlib.pyplot as plt

    from . import control
    from .model import Model as _Model

    mlist: list[ControlModel]
    if isinstance(models, (_Model, control.SymbolicSystem)):
        mlist = [models]
    else:
        mlist = list(models)
    models = mlist
    labels = labels or [type(m).__name__ for m in models]
    b = np.asarray(base, dtype=float)
    u = np.linspace(-extent, extent, n)
    xx, yy = np.meshgrid(u + b[plane[0]], u + b[plane[1]], indexing="xy")
    pts = np.repeat(b[None, :], n * n, axis=0)
    pts[:, plane[0]] = xx.ravel()
    pts[:, plane[1]] = yy.ravel()
    fig, axes = plt.subplots(
        1, len(models), figsize=(5.6 * len(models), 4.4), squeeze=False, constrained_layout=True
    )
    names = control.state_names(len(b) - (6 if impulse == "free" else 3), impulse)
    for ax, model, label in zip(axes[0], models, labels, strict=True):
        ranks, sv = control.lie_ranks(model, pts, depth=depth, impulse=impulse)
        ratio = np.log10(np.maximum(sv[:, -1] / sv[:, 0], 1e-17)).reshape(xx.shape)
        im = ax.pcolormesh(xx, yy, ratio, cmap="magma", shading="auto", vmin=-4, vmax=0)
        full = (ranks == len(b)).reshape(xx.shape).astype(float)
        if full.min() < 1:
            ax.contour(xx, yy, full, levels=[0.5], colors="w", linewidths=1.2)
        fig.colorbar(im, ax=ax, shrink=0.85, label=r"$\log_{10}\,\sigma_{min}/\sigma_{max}$")
        ax.set_xlabel(_math_name(names[plane[0]]))
        ax.set_ylabel(_math_name(names[plane[1]]))
        ax.set_aspect("equal")
        hist = {int(k): int(v) for k, v in zip(*np.unique(ranks, return_counts=True), strict=True)}
        ax.set_title(f"{label}\ndepth {depth}, ranks {hist}", fontsize=9)
    return fig


def plot_connection_field(
    model: Model, base: ArrayLike, plane: tuple[int, int] = (0, 1), extent: float = 1.0, n: int = 17
) -> Figure:
    """The connection as vector fields on the slice: for each body velocity component ``c``,
    the arrows ``(A[c, i], A[c, j])`` of the one-form ``A_c`` restricted to the plane.

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use('Agg')
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import plotting
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(2))
    >>> fig = plotting.plot_connection_field(sw, np.zeros(4), (0, 1), extent=0.2, n=9)
    >>> len(fig.axes) >= 1
    True
    """
    import matplotlib.pyplot as plt

    i, j = plane
    xx, yy, pts = _slice(base, plane, extent, n)
    inside = np.array([model.shape.is_admissible(p) for p in pts])
    a = np.full((len(pts), 3, model.n_params), np.nan)
    if inside.any():
        a[inside] = model.connection(pts[inside])
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True)
    for c, ax in enumerate(axes):
        u, v = a[:, c, i].reshape(xx.shape), a[:, c, j].reshape(xx.shape)
        mag = np.hypot(u, v)
        q = ax.quiver(xx, yy, u, v, mag, cmap="viridis")
        fig.colorbar(q, ax=ax, shrink=0.85)
        ax.set_aspect("equal")
        ax.set_xlabel(f"$s_{i + 1}$")
        ax.set_ylabel(f"$s_{j + 1}$")
        ax.set_title(f"connection $A$, {_LABELS[c]} row", fontsize=9)
    return fig


def plot_gait_family(
    parameter: ArrayLike, net: ArrayLike, label: str = "stroke radius r", ax: Axes | None = None
) -> Figure:
    """Net displacement and rotation per cycle over a family of strokes (log-log when the
    family parameter and the motion are positive).

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use('Agg')
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import paper, plotting
    >>> cf = paper.ClosedFormModel()
    >>> from swimrs import analysis
    >>> strokes = analysis.circles(np.zeros(3), (0, 1), [0.5, 1.0])
    >>> net = analysis.net_motion_per_cycle(cf, strokes)
    >>> fig = plotting.plot_gait_family([0.5, 1.0], net)
    >>> len(fig.axes)
    1
    """
    fig, ax = _axes(ax, figsize=(6, 4))
    p = np.asarray(parameter, dtype=float)
    net = np.asarray(net, dtype=float)
    for c, name in enumerate(("dx", "dy", r"d$\theta$")):
        y = np.abs(net[:, c])
        if np.any(y > 0):
            ax.loglog(p, np.maximum(y, np.finfo(float).tiny), "o-", label=f"|{name}|")
    ax.set_xlabel(label)
    ax.set_ylabel("net motion per cycle")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    return fig


def _curvatures(model: Any, pts: Any) -> Any:
    """``model.curvature`` at many shapes, ``(k, 3, n, n)`` (batched where the model batches);
    a shape the exterior solve cannot resolve to its tolerance is left blank (NaN)."""
    from ._core import SolverError

    n = model.n_params
    out = np.full((len(pts), 3, n, n), np.nan)
    for a in range(0, len(pts), 64):  # batches; one point at a time in a batch that fails
        chunk = pts[a : a + 64]
        try:
            out[a : a + len(chunk)] = model.curvature(chunk)
            continue
        except SolverError:
            pass
        except ValueError:  # a model that takes one shape at a time
            pass
        for k, p in enumerate(chunk):
            try:
                out[a + k] = model.curvature(p)
            except SolverError:
                pass
    return out


#: Shapes of a map closer than this to the edge of the admissible set (1 - T-norm, or min F)
#: are left blank: the exterior solve needs thousands of nodes there.
MAP_EDGE = 0.1


def _inside(shape: Any, pts: Any) -> Any:
    from .shapes import ConformalShape

    if isinstance(shape, ConformalShape):
        return np.array([shape.t_norm(p) < 1 - MAP_EDGE for p in pts])
    if hasattr(shape, "min_radius"):
        return np.array([shape.min_radius(p) > MAP_EDGE for p in pts])
    return np.array([shape.is_admissible(p) for p in pts])


def _main_plane(gait: Any) -> tuple[int, int]:
    """The two shape parameters the stroke moves most (its widest plane)."""
    amp = np.abs(gait.cos).sum(axis=0) + np.abs(gait.sin).sum(axis=0)
    i, j = sorted(int(k) for k in np.argsort(-amp)[:2])
    return i, j


def plot_gait_optimum(
    model: Model, optimum: GaitOptimum, plane: tuple[int, int] | None = None, n: int = 41
) -> Figure:
    """The optimal loop of :func:`swimrs.design.optimize_gait` over the curvature it exploits:
    ``w . F_ij`` (the optimised direction's component of the curvature, ``w`` the direction's
    weight) on the slice of shape space through the loop's mean spanned by ``s_i, s_j``
    (default: the stroke's widest plane), the loop with arrows in its sense of traversal, the
    net motion and the efficiency in the title (the picture of GeometricSystemPlotter's gait
    optimiser, on the exact model).

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use('Agg')
    >>> import swimrs
    >>> from swimrs import paper, plotting
    >>> cf = paper.ClosedFormModel()
    >>> from swimrs import design
    >>> opt = design.optimize_gait(cf, 'x', order=1, margin=0.3, maxiter=20)
    >>> fig = plotting.plot_gait_optimum(cf, opt)
    >>> 'efficiency' in fig.axes[0].get_title()
    True
    """
    import matplotlib.pyplot as plt

    from ._arrays import InputError

    g = optimum.gait
    n = g.n_params
    if n < 2:
        raise InputError("plot_gait_optimum needs two shape parameters to span a slice")
    if plane is None:
        i, j = _main_plane(g)
    else:
        try:
            i, j = (int(x) for x in plane)
        except (TypeError, ValueError):
            raise InputError(f"plane={plane!r} must be two indices in 0..{n - 1}") from None
        if not (0 <= i < n and 0 <= j < n and i != j):
            raise InputError(f"plane={plane!r} must be two different indices in 0..{n - 1}")
    ts = np.linspace(0, g.period, 400)
    stroke = g(ts)[0]
    span = max(np.ptp(stroke[:, i]), np.ptp(stroke[:, j]))
    extent = 0.75 * span
    xx, yy, pts = _slice(g.mean, (i, j), extent, n)
    inside = _inside(model.shape, pts)
    w = np.asarray(getattr(optimum, "direction", (1.0, 0.0, 0.0)), dtype=float)
    f = np.full(len(pts), np.nan)
    if inside.any():
        f[inside] = np.einsum("c,kc->k", w, _curvatures(model, pts[inside])[:, :, i, j])
    fig, ax = plt.subplots(figsize=(6.2, 5.2), constrained_layout=True)
    z = f.reshape(xx.shape)
    lim = np.nanmax(np.abs(z)) if np.isfinite(z).any() else 1.0
    im = ax.pcolormesh(xx, yy, z, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="gouraud")
    fig.colorbar(im, ax=ax, shrink=0.9, label=rf"$w \cdot F_{{{i + 1}{j + 1}}}(s)$")
    ax.plot(stroke[:, i], stroke[:, j], "k-", lw=1.6, label="optimal stroke")
    for k in range(0, 400, 50):  # direction of traversal
        ax.annotate(
            "",
            xy=(stroke[k + 1, i], stroke[k + 1, j]),
            xytext=(stroke[k, i], stroke[k, j]),
            arrowprops={"arrowstyle": "-|>", "color": "k", "lw": 1.2},
        )
    ax.plot(stroke[0, i], stroke[0, j], "ko", ms=4)
    ax.set_xlabel(f"$s_{i + 1}$")
    ax.set_ylabel(f"$s_{j + 1}$")
    ax.set_aspect("equal")
    net = optimum.net
    ax.set_title(
        f"optimal gait: efficiency {optimum.efficiency:.4g}\n"
        rf"net $(\Delta x, \Delta y, \Delta\theta)$ = ({net[0]:.3g}, {net[1]:.3g}, {net[2]:.3g})",
        fontsize=10,
    )
    ax.legend(loc="lower right", fontsize=8)
    return fig


def plot_plan(plan: Plan, shape: Shape, outlines: int = 6) -> Figure:
    """A point-to-point plan (:func:`swimrs.design.plan`), in three panels: the body at
    ``outlines`` instants along the path (true scale); the path alone, zoomed to its size,
    with the start, the target pose (marker and heading) and, with impulse, the drift of the
    rest shape held; the shape parameters over time.

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use('Agg')
    >>> import swimrs
    >>> from swimrs import paper, plotting
    >>> cf = paper.ClosedFormModel()
    >>> from swimrs import design
    >>> p = design.plan(cf, (0.01, 0.0, 0.0), order=1, optimize=False)
    >>> fig = plotting.plot_plan(p, cf.shape)
    >>> len(fig.axes) >= 3
    True
    """
    import matplotlib.pyplot as plt

    from ._arrays import InputError

    if not isinstance(plan.trajectory, Trajectory):
        raise InputError(
            "plot_plan draws a swimmer's plan; a SymbolicSystem's plan has states "
            "(plan.trajectory.t, plan.trajectory.state) to plot as you like"
        )
    fig, (ax, cx, bx) = plt.subplots(1, 3, figsize=(16, 4.8), constrained_layout=True)
    tr = plan.trajectory
    plot_path(tr, shape, ax=ax, outlines=outlines, title="the body along the planned path")
    d = tr.pose[:, :2]
    pts = np.vstack(
        [d, plan.target[None, :2]] + ([plan.drift[None, :2]] * bool(np.any(plan.impulse)))
    )
    size = max(np.ptp(pts[:, 0]), np.ptp(pts[:, 1]), 1e-12)
    cx.plot(d[:, 0], d[:, 1], "-", color="C0", lw=1.8, label="path of the body frame")
    cx.plot(*d[0], "ko", ms=5, label="start")
    for pose, colour, what in ((tr.pose[-1], "C0", None), (plan.target, "crimson", "target")):
        x0, y0, th0 = pose
        cx.quiver(
            x0,
            y0,
            0.15 * size * np.cos(th0),
            0.15 * size * np.sin(th0),
            angles="xy",
            scale_units="xy",
            scale=1.0,
            color=colour,
            width=0.006,
        )
        if what:
            cx.plot(x0, y0, "x", color=colour, ms=10, mew=2, label=f"{what} (heading arrow)")
    if np.any(plan.impulse):
        cx.plot(*plan.drift[:2], "+", color="gray", ms=12, mew=2, label="drift (rest shape held)")
    cx.set_aspect("equal")
    cx.margins(0.15)
    cx.set_xlabel("$d_1$")
    cx.set_ylabel("$d_2$")
    cx.legend(loc="best", fontsize=8)
    cx.set_title(
        f"the path, zoomed: final pose error {plan.error:.1e}\n{plan.cost_kind} {plan.cost:.4g}",
        fontsize=10,
    )
    for k in range(tr.shape.shape[1]):
        bx.plot(tr.t, tr.shape[:, k], label=f"$s_{k + 1}$")
    bx.set_xlabel("$t$")
    bx.set_ylabel("shape parameters $s(t)$")
    bx.set_title("the stroke: rest shape to rest shape", fontsize=10)
    bx.legend(loc="best", fontsize=8)
    return fig


#: Largest number of frames of an animation.
MAX_FRAMES = 10_000


def animate(
    traj: Trajectory,
    shape: Shape | None,
    path: str | os.PathLike[str],
    frames: int = 60,
    fps: int = 20,
    trail: bool = True,
    fluid: str | None = None,
    model: Model | None = None,
    grid: int = 64,
) -> Path:
    """An animation of the swimmer: the body outline at ``frames`` evenly spaced output times,
    its heading, and the trail of the body frame's origin, on fixed axes that hold the whole
    motion; with ``fluid``, the fluid around it. Written with Pillow as a GIF (no ffmpeg
    needed), or as MP4 when the path ends in ``.mp4`` and ffmpeg is installed.

    Parameters
    ----------
    traj : Trajectory
        At least two output times.
    shape : Shape or None
        The swimmer's shape family (the outline of ``traj.shape[k]``); None takes
        ``model.shape``.
    path : str or Path
        ``.gif`` or ``.mp4``.
    frames : int
        1 to 10,000 (at most the trajectory's output times).
    fps : int
        Frames per second, 1 to 100.
    trail : bool
        Draw the path travelled so far.
    fluid : {None, "streamlines", "pressure", "speed"}
        The lab-frame flow at each frame (:mod:`swimrs.fluid`): streamlines of the velocity,
        or the pressure or the speed in colour (one colour scale for all frames, labelled)
        with the streamlines over it. Needs ``model``, the swimmer that simulated ``traj``.
    model : swimrs.Swimmer, optional
    grid : int
        Field points across the frame (16 to 256).

    Returns
    -------
    pathlib.Path
        The file written (atomically: a failure leaves no partial file).

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use('Agg')
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import gaits, paper, plotting
    >>> cf = paper.ClosedFormModel()
    >>> g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
    >>> import tempfile, os
    >>> tr = cf.simulate(g, 1.0, t_eval=np.linspace(0, 1, 4))
    >>> out = plotting.animate(tr, cf.shape, os.path.join(tempfile.mkdtemp(), 'swim.gif'),
    ...                        frames=4)
    >>> out.name
    'swim.gif'
    """
    import os
    from pathlib import Path

    import matplotlib.pyplot as plt
    from matplotlib import animation as mpl_animation

    from . import _arrays

    if not isinstance(path, (str, os.PathLike)):
        raise _arrays.InputError(f"path must be a file name, got {_arrays.describe(path)}")
    out = Path(path)
    suffix = out.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise _arrays.InputError(f"path={str(path)!r} must end in .gif or .mp4")
    rate = _arrays.integer(fps, "fps", 1, 100)
    if suffix == ".mp4" and not mpl_animation.writers.is_available("ffmpeg"):
        raise _arrays.InputError("writing .mp4 needs ffmpeg, which is not installed; use .gif")
    fig, anim = _animation(traj, shape, frames, rate, trail, fluid, model, grid)
    writer: Any = (
        mpl_animation.PillowWriter(fps=rate)
        if suffix == ".gif"
        else mpl_animation.FFMpegWriter(fps=rate)
    )
    # written beside the target under another name, then renamed: no partial file is left
    tmp = out.with_name(f".{out.name}.partial{suffix}")
    try:
        anim.save(str(tmp), writer=writer)
        tmp.replace(out)
    except OSError as e:
        raise _arrays.InputError(f"cannot write {str(out)!r}: {e.strerror or e}") from None
    finally:
        tmp.unlink(missing_ok=True)
        plt.close(fig)
    return out


def animation(
    traj: Trajectory,
    shape: Shape | None = None,
    frames: int = 60,
    fps: int = 20,
    trail: bool = True,
    fluid: str | None = None,
    model: Model | None = None,
    grid: int = 64,
) -> FuncAnimation:
    """The animation :func:`animate` writes, as a ``matplotlib.animation.FuncAnimation`` (for
    notebooks and galleries: ``anim.to_jshtml()``, or ``anim.save`` with a writer of your
    choice); same parameters.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import gaits, paper, plotting
    >>> cf = paper.ClosedFormModel()
    >>> tr = cf.simulate(gaits.Circle((0, 1), 1.0, 2 * np.pi, 3), 1.0,
    ...                  t_eval=np.linspace(0, 1, 4))
    >>> anim = plotting.animation(tr, cf.shape, frames=4)
    >>> type(anim).__name__, "<script" in anim.to_jshtml()
    ('FuncAnimation', True)
    """
    from . import _arrays

    rate = _arrays.integer(fps, "fps", 1, 100)
    anim: FuncAnimation = _animation(traj, shape, frames, rate, trail, fluid, model, grid)[1]
    return anim


def _animation(
    traj: Trajectory,
    shape: Shape | None,
    frames: int,
    rate: int,
    trail: bool,
    fluid: str | None,
    model: Any,
    grid: int,
) -> tuple[Any, Any]:
    """The figure and the ``FuncAnimation`` of :func:`animate` (inputs checked here)."""
    import matplotlib.pyplot as plt
    from matplotlib import animation as mpl_animation

    from . import _arrays, _flowplot

    kind = _flowplot.field_kind(fluid)
    if kind is not None and model is None:
        raise _arrays.InputError(
            f"fluid={kind!r} needs model= (the swimrs.Swimmer that simulated the trajectory)"
        )
    if shape is None and model is not None:
        shape = getattr(model, "shape", None)
    if not isinstance(shape, Shape):
        raise _arrays.InputError(
            f"shape must be the swimmer's shape family (model.shape), got {_arrays.describe(shape)}"
        )
    if not isinstance(traj, Trajectory):
        raise _arrays.InputError(f"traj must be a Trajectory, got {_arrays.describe(traj)}")
    if len(traj.t) < 2:
        raise _arrays.InputError("the trajectory needs at least two output times to animate")
    nf = _arrays.integer(frames, "frames", 1, MAX_FRAMES)
    nf = min(nf, len(traj.t))
    draw_trail = bool(_arrays.boolean(trail, "trail"))
    if traj.shape.shape[1] != shape.n_params:
        raise _arrays.InputError(
            f"the trajectory has {traj.shape.shape[1]} shape parameters, the shape family "
            f"{shape.n_params}"
        )
    idx = np.unique(np.linspace(0, len(traj.t) - 1, nf).round().astype(int))
    outline = [
        shape.boundary(traj.shape[k], 200) if shape.n_params else shape.boundary(None, 200)
        for k in idx
    ]
    d = traj.pose[:, :2]
    reach = max(float(np.abs(b).max()) for b in outline)
    # with the fluid, room for the flow around the body (2.5 body sizes)
    margin = 2.5 if kind is not None else 1.15
    lo, hi = d.min(axis=0) - margin * reach, d.max(axis=0) + margin * reach
    fig, ax = plt.subplots(figsize=(5.8 if kind in ("speed", "pressure") else 5, 5))
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("$d_1$")
    ax.set_ylabel("$d_2$")
    fields = None
    if kind is not None:
        ng = _arrays.integer(grid, "grid", 16, 256)
        gx, gy, pts = _flowplot.grid(lo, hi, ng)
        fields = _flow_frames(model, traj, idx, kind, pts, (len(gy), len(gx)))
        if kind in ("speed", "pressure"):
            vals = np.array([f[0] for f in fields])
            if kind == "pressure":
                lim = float(np.nanpercentile(np.abs(vals), 99)) or 1.0
                norm_kw: dict[str, Any] = {"cmap": "RdBu_r", "vmin": -lim, "vmax": lim}
            else:
                norm_kw = {"cmap": "magma", "vmin": 0.0, "vmax": float(np.nanpercentile(vals, 99))}
            mesh = ax.pcolormesh(gx, gy, vals[0], shading="gouraud", **norm_kw)
            fig.colorbar(mesh, ax=ax, label=_flowplot._LABELS[kind])
        stream: list[Any] = []
    fill = None
    if kind is not None:
        from matplotlib.patches import Polygon

        fill = Polygon(np.zeros((3, 2)), closed=True, color="0.85", zorder=3)
        ax.add_patch(fill)
    (body,) = ax.plot([], [], color="C0", lw=1.8, zorder=4)
    (head,) = ax.plot([], [], color="C3", lw=1.2, zorder=5)
    (path_line,) = ax.plot([], [], color="0.4", lw=1.0)
    label = ax.set_title("")

    def draw(f: int) -> Any:
        k = idx[f]
        x0, y0, th = traj.pose[k]
        w = x0 + 1j * y0 + np.exp(1j * th) * outline[f]
        w = np.append(w, w[0])
        body.set_data(w.real, w.imag)
        if fill is not None:
            fill.set_xy(np.column_stack([w.real, w.imag]))
        tip = x0 + 1j * y0 + np.exp(1j * th) * 0.3 * reach
        head.set_data([x0, tip.real], [y0, tip.imag])
        if draw_trail:
            path_line.set_data(d[: k + 1, 0], d[: k + 1, 1])
        label.set_text(f"$t$ = {traj.t[k]:.3f}")
        if fields is not None:
            val, vel = fields[f]
            if kind in ("speed", "pressure"):
                mesh.set_array(val)
            for artist in stream:
                artist.remove()
            stream.clear()
            before = set(ax.patches)
            sp = ax.streamplot(
                gx, gy, vel.real, vel.imag, color="0.2", linewidth=0.5, density=0.9, arrowsize=0.6
            )
            # the arrows are patches of the axes (the returned collection is not drawn)
            stream.append(sp.lines)
            stream.extend(p for p in ax.patches if p not in before)
        return body, head, path_line, label

    anim = mpl_animation.FuncAnimation(
        fig, draw, frames=len(idx), blit=False, interval=1000.0 / rate
    )
    return fig, anim


def _flow_frames(
    model: Any, traj: Trajectory, idx: Any, kind: str, pts: Any, shape: tuple[int, int]
) -> list[tuple[Any, Any]]:
    """Per frame: the coloured field (or None) and the lab velocity on the grid."""
    from . import _flowplot
    from . import fluid as _fluid

    out = []
    for k in idx:
        f = _fluid.flow(model, traj, float(traj.t[k]))
        vel = _flowplot.field_values(f, "streamlines", pts, shape)
        val = None
        if kind in ("speed", "pressure"):
            val = _flowplot.field_values(f, kind, pts, shape)
        out.append((val, vel))
    return out
