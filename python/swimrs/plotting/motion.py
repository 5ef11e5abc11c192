"""Figures of a motion: the path with body outlines, the stroke in shape space, the invariants."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _ranges
from .._arrays import InputError, describe
from ..gaits import check_plane
from ..shapes import Shape
from ..trajectory import Trajectory
from .base import (
    check_axes,
    check_instance,
    check_title,
    figure_of,
    new_axes,
    num,
    run_words,
    stroke_words,
    subplots,
)

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence

    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

#: A path whose extent is below this fraction of the body's size is rounding, not motion: far
#: below the integrators' tolerances, and where the translation vanishes exactly (a stroke
#: whose connection has no translation, such as a pure rotation) rounding leaves ~1e-16. Such
#: a path is not magnified; the figure says "no net translation" instead.
STILL = 1e-9
#: A path whose extent is below this fraction of the body's size is drawn again, magnified, in
#: a second panel: beside the body it is a dot under the outlines.
SMALL = 0.25


def path_shape(traj: Trajectory, shape: Shape | None) -> Shape:
    """``shape``, or the shape family of the model that simulated ``traj``."""
    if shape is None:
        model = getattr(traj, "model", None)
        # a chain draws all its links (ChainSwimmer.outline_shape)
        shape = getattr(model, "outline_shape", None) or getattr(model, "shape", None)
    if not isinstance(shape, Shape):
        raise InputError(
            "the path needs the swimmer's shape family: pass shape= (model.shape), or a "
            f"trajectory that knows its model; got shape={shape!r}"
        )
    return shape


def _outline(shape: Shape, s: Any, nodes: int = 200) -> Any:
    return shape.boundary(s, nodes) if shape.n_params else shape.boundary(None, nodes)


def body_size(traj: Trajectory, shape: Shape) -> float:
    """The width of the body at the first output time."""
    b = _outline(shape, traj.shape[0], 64)
    return float(max(np.nanmax(b.real) - np.nanmin(b.real), np.nanmax(b.imag) - np.nanmin(b.imag)))


def _periods(traj: Trajectory) -> int:
    """Whole periods of the stroke in the trajectory's span (0 without a period)."""
    if not traj.period:
        return 0
    return int(np.floor((traj.t[-1] - traj.t[0]) / traj.period * (1 + 1e-12)))


def _outline_indices(traj: Trajectory, outlines: int) -> Any:
    """Output times at which to draw the body: over several periods the start of each period
    (at most ``outlines`` of them), so that the body is seen where the stroke repeats and the
    outlines do not tangle; otherwise ``outlines`` evenly spaced times."""
    t = traj.t
    k = _periods(traj)
    if k >= 2 and traj.period:
        marks = t[0] + traj.period * np.arange(k + 1)
        idx = np.unique(np.argmin(np.abs(t[None, :] - marks[:, None]), axis=1))
        if len(idx) > outlines:
            idx = idx[np.linspace(0, len(idx) - 1, outlines).round().astype(int)]
        return np.unique(idx)
    return np.unique(np.linspace(0, len(t) - 1, outlines).round().astype(int))


def draw_path(ax: Any, traj: Trajectory, shape: Shape, outlines: int) -> Any:
    """The path coloured by time, the body and its heading at a few instants, the start and
    the end marked, a legend that names them; returns the path's ``LineCollection``."""
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D

    d = traj.pose[:, :2]
    t = traj.t
    lc = LineCollection(list(np.stack([d[:-1], d[1:]], axis=1)), cmap="viridis", linewidths=2.2)
    lc.set_array(t[:-1])
    lc.norm.autoscale(t)
    ax.add_collection(lc)
    cmap, norm = lc.cmap, lc.norm
    tick = 0.3 * body_size(traj, shape)
    idx = _outline_indices(traj, outlines)
    for k in idx:
        th = traj.pose[k, 2]
        c = d[k, 0] + 1j * d[k, 1]
        w = c + np.exp(1j * th) * _outline(shape, traj.shape[k])
        w = np.append(w, w[0])
        ax.plot(w.real, w.imag, color=cmap(norm(t[k])), lw=1.1, alpha=0.85)
        head = c + np.exp(1j * th) * tick
        ax.plot([c.real, head.real], [c.imag, head.imag], color=cmap(norm(t[k])), lw=1.4)
    ax.plot(*d[0], "o", color="k", ms=5, zorder=5)
    ax.plot(*d[-1], "s", color="k", ms=4, mfc="w", zorder=5)
    what = "body at the start of each period" if _periods(traj) >= 2 else "body outline"
    handles = [
        Line2D([], [], color="0.4", lw=2.2, label="path of the body frame"),
        Line2D([], [], color="0.4", lw=1.1, label=f"{what} (colour: $t$)"),
        Line2D([], [], color="0.4", lw=1.4, label="heading tick: the body's $x$ axis"),
        Line2D([], [], marker="o", color="k", ls="none", ms=5, label="start"),
        Line2D([], [], marker="s", color="k", mfc="w", ls="none", ms=4, label="end"),
    ]
    ax.legend(handles=handles, loc="upper left", fontsize=7, framealpha=0.85)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.08, 0.3)  # room above for the legend
    ax.set_xlabel("$d_1$")
    ax.set_ylabel("$d_2$")
    return lc


def path_extent(traj: Trajectory) -> float:
    """The larger side of the path's bounding box."""
    d = traj.pose[:, :2]
    return float(max(np.ptp(d[:, 0]), np.ptp(d[:, 1])))


def _no_translation(traj: Trajectory) -> str:
    """The words in place of a magnified path of rounding noise."""
    turn = float(traj.pose[-1, 2] - traj.pose[0, 2])
    return (
        f"no net translation: the path stays within $10^{{{np.log10(STILL):.0f}}}$ body sizes "
        f"(rounding)\nnet rotation $\\Delta\\theta$ = {num(turn)}"
    )


def draw_magnified(ax: Any, traj: Trajectory, size: float, fontsize: float = 9) -> None:
    """The path alone, magnified to its own size, coloured by time, with the end of each
    period marked and numbered (the net motion per stroke)."""
    from matplotlib.collections import LineCollection

    d, t = traj.pose[:, :2], traj.t
    extent = path_extent(traj)
    lc = LineCollection(list(np.stack([d[:-1], d[1:]], axis=1)), cmap="viridis", linewidths=1.8)
    lc.set_array(t[:-1])
    ax.add_collection(lc)
    ax.plot(*d[0], "ko", ms=4)
    for k in range(1, _periods(traj) + 1):
        j = int(np.argmin(np.abs(t - (t[0] + k * (traj.period or 0.0)))))
        ax.plot(*d[j], "o", color="C3", ms=4, zorder=5)
        ax.annotate(str(k), d[j], xytext=(3, 3), textcoords="offset points", fontsize=7)
    if min(np.ptp(d[:, 0]), np.ptp(d[:, 1])) < 0.05 * extent:
        # a path along a line: equal axes would squash it to a strip
        lo = d.mean(axis=0) - 0.6 * extent
        ax.set_xlim(lo[0], lo[0] + 1.2 * extent)
        ax.set_ylim(lo[1], lo[1] + 1.2 * extent)
    else:
        ax.autoscale_view()
        ax.margins(0.15)
    ax.set_aspect("equal")
    ax.ticklabel_format(useOffset=False)
    ax.tick_params(labelsize=7)
    ax.set_xlabel("$d_1$")
    ax.set_ylabel("$d_2$")
    marks = " (red: end of each period)" if _periods(traj) else ""
    ax.set_title(f"the path magnified {size / extent:.3g}x{marks}", fontsize=fontsize)


def plot_path(
    traj: Trajectory,
    shape: Shape | None = None,
    ax: Axes | None = None,
    outlines: int = 10,
    title: str | None = None,
) -> Figure:
    """The path of the body frame's origin coloured by time, with the body and its heading
    drawn at ``outlines`` instants (fixed frame; over several periods, at the start of each
    period, at most ``outlines`` of them).

    A path smaller than :data:`SMALL` times the body's size is drawn again, magnified, in a
    second panel (an inset in the corner of ``ax`` when ``ax`` is given); a path smaller than
    :data:`STILL` times the body's size is rounding, and the figure says "no net translation"
    instead.

    Parameters
    ----------
    traj : Trajectory
    shape : Shape, optional
        The swimmer's shape family; default: the shape of the model that simulated ``traj``
        (``traj.model.shape``).
    ax : matplotlib Axes, optional
    outlines : int
        How many times the body is drawn.
    title : str, optional
        Default: what the trajectory is (model, stroke, impulse) in words.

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
    check_instance(traj, Trajectory, "traj")
    title = check_title(title)
    shape = path_shape(traj, shape)
    n_out = max(_ranges.integer(outlines, "outlines"), 2)
    size = body_size(traj, shape)
    extent = path_extent(traj)
    still = extent < STILL * size
    small = not still and extent < SMALL * size
    ax = check_axes(ax)
    given = ax is not None
    if ax is None:
        if small:
            fig, (ax, mx) = subplots(1, 2, figsize=(11.5, 5), constrained_layout=True)
        else:
            fig, ax = subplots(figsize=(6.5, 5), constrained_layout=True)
    else:
        fig = figure_of(ax)
        mx = ax.inset_axes((0.6, 0.06, 0.37, 0.37)) if small else None
    lc = draw_path(ax, traj, shape, n_out)
    fig.colorbar(lc, ax=ax, label="$t$")
    words = title or run_words(traj, first="path and body outlines")
    if still:
        words += "\n" + _no_translation(traj)
    ax.set_title(words, fontsize=9)
    if small:
        draw_magnified(mx, traj, size, fontsize=7 if given else 9)
    return fig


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
    check_instance(traj, Trajectory, "traj")
    i, j = check_plane(dims, traj.shape.shape[1])
    fig, ax = new_axes(ax, figsize=(5, 4.5))
    t, s, T = _first_period(traj, period)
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
    what = stroke_words(getattr(traj, "gait", None))
    ax.set_title(f"{what}\n(shape space" + (f", period $T$ = {T:.4g})" if T else ")"), fontsize=9)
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


def plot_invariants(
    traj: Trajectory, ax: Sequence[Axes] | None = None, title: str | None = None
) -> Figure:
    """The body-frame impulse, and the largest drift so far of the spatial impulse
    ``R(theta)(p1, p2)`` and the angular impulse ``p3 + d x R(theta)(p1, p2)`` (relative to the
    impulse), on a log axis down to the rounding level: values below it are drawn on it, so
    an exactly conserved invariant is a line on the floor, not a comb of clamped zeros.
    ``title`` (default) says what the trajectory is: model, stroke and impulse in words.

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
    fig: Any
    check_instance(traj, Trajectory, "traj")
    title = check_title(title)
    ax = check_axes(ax, 2)
    if ax is None:
        fig, (a1, a2) = subplots(2, 1, figsize=(6.5, 5.5), sharex=True, constrained_layout=True)
    else:
        fig, a1, a2 = figure_of(ax[0]), ax[0], ax[1]
    # components that coincide (p2 = p3 = 0 throughout) stay visible: lines, dashes, markers
    every = max(len(traj.t) // 12, 1)
    styles: tuple[dict[str, Any], ...] = (
        {"ls": "-"},
        {"ls": "--", "lw": 2.0},
        {"ls": ":", "marker": "o"},
    )
    for i, style in enumerate(styles):
        a1.plot(traj.t, traj.impulse[:, i], label=f"$p_{i + 1}$", markevery=every, ms=4, **style)
    a1.set_ylabel("body-frame impulse $p$")
    a1.legend(fontsize=8, loc="best")
    d_sp, d_ang, floor, what = _drift(traj)
    a2.semilogy(traj.t, np.maximum(d_sp, floor), label=r"spatial impulse $R(\theta)(p_1, p_2)$")
    a2.semilogy(traj.t, np.maximum(d_ang, floor), "--", lw=2.0, label="angular impulse")
    a2.axhline(floor, color="0.5", ls=":", lw=1.0, label="rounding level")
    top = max(float(d_sp.max()), float(d_ang.max()), floor)
    a2.set_ylim(floor / 3, top * 30)
    a2.set_xlabel("$t$")
    a2.set_ylabel(f"largest drift so far\n{what}")
    a2.legend(fontsize=8, loc="upper left")
    a1.set_title(
        title or run_words(traj, first="impulse and the conservation of the invariants"),
        fontsize=9,
    )
    out: Figure = fig
    return out


def plot_invariant_drift(
    trajectories: Mapping[str, Trajectory], ax: Axes | None = None, title: str | None = None
) -> Figure:
    """The largest drift so far of the invariants (the worse of spatial and angular impulse,
    relative to the impulse) of several models on one log axis: ``{label: Trajectory}``. The
    models derived from the equations of motion stay at the rounding level; the paper's
    printed fields, whose impulse rows contradict them, drift. ``title`` (default) says the
    stroke and the impulse of the first trajectory in words.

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
    if not isinstance(trajectories, dict):
        raise InputError(
            f"trajectories must be a dict {{label: Trajectory}}, got {describe(trajectories)}"
        )
    runs = dict(trajectories)
    for label, tr in runs.items():
        check_instance(tr, Trajectory, f"trajectories[{label!r}]")
    title = check_title(title)
    if not runs:
        raise InputError("trajectories must name at least one Trajectory")
    fig, ax = new_axes(ax, figsize=(6.5, 4))
    floor = float(np.finfo(float).eps)
    top = floor
    styles = ("-", "--", "-.", ":")
    for k, (label, tr) in enumerate(runs.items()):
        d_sp, d_ang, fl, _ = _drift(tr)
        worst = np.maximum(d_sp, d_ang)
        floor = max(floor, fl)
        top = max(top, float(worst.max()))
        ax.semilogy(tr.t, np.maximum(worst, fl), styles[k % 4], lw=1.6, label=label)
    ax.axhline(floor, color="0.5", ls=":", lw=1.0, label="rounding level")
    ax.set_ylim(floor / 3, top * 30)
    ax.set_xlabel("$t$")
    ax.set_ylabel("largest invariant drift so far\n(relative to $|p(0)|$)")
    first = next(iter(runs.values()))
    ax.set_title(
        title
        or "conservation of the spatial and angular impulse, by model\n"
        + run_words(first, with_model=False),
        fontsize=9,
    )
    ax.legend(fontsize=8, loc="best")
    return fig
