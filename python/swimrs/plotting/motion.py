"""Figures of a motion: the path with body outlines, the stroke in shape space, the invariants."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _ranges
from ..shapes import Shape
from ..trajectory import Trajectory
from .base import check_axes, new_axes

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence

    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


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

    fig, ax = new_axes(ax, figsize=(6.5, 5))
    d = traj.pose[:, :2]
    t = traj.t
    seg = list(np.stack([d[:-1], d[1:]], axis=1))
    lc = LineCollection(seg, cmap="viridis", linewidths=2)
    lc.set_array(t[:-1])
    ax.add_collection(lc)
    cmap = lc.cmap
    norm = lc.norm
    norm.autoscale(t)
    for k in np.linspace(0, len(t) - 1, max(_ranges.integer(outlines, "outlines"), 2)).astype(int):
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
    fig, ax = new_axes(ax, figsize=(5, 4.5))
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
    ax = check_axes(ax, 2)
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
    fig, ax = new_axes(ax, figsize=(6.5, 4))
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
