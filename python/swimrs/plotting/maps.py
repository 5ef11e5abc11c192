"""Maps over shape space: curvature, rank, the connection field, gait families, optimal gaits and
plans."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _arrays, _ranges
from .._core import InputError, SolverError
from ..gaits import check_plane
from ..model import Model as _Model
from ..shapes import ConformalShape, Shape
from ..trajectory import Trajectory
from .base import new_axes
from .motion import plot_path

if TYPE_CHECKING:
    from collections.abc import Sequence

    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from numpy.typing import ArrayLike

    from ..control import ControlModel
    from ..design import GaitOptimum, Plan
    from ..gaits import Gait
    from ..model import Model
    from ..swimmer import Swimmer


def map_args(
    base: Any, plane: Any, extent: Any, n: Any, dims: int
) -> tuple[np.ndarray, tuple[int, int], float, int]:
    """A map's slice checked: ``base`` a finite ``(dims,)`` point, ``plane`` two different
    coordinates of it, ``extent`` and ``n`` from the range table."""
    b = _arrays.finite(_arrays.real_array(base, "base", (1,)), "base")
    if b.shape != (dims,):
        raise InputError(f"base must have {dims} entries, got shape {b.shape}")
    i, j = check_plane(plane, dims)
    return b, (i, j), _ranges.real(extent, "extent"), _ranges.integer(n, "n.map", "n")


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

    model = _arrays.model(model)
    base, (i, j), extent, n = map_args(base, plane, extent, n, model.n_params)
    xx, yy, pts = _slice(base, (i, j), extent, n)
    inside = np.array([model.shape.is_admissible(p) for p in pts])
    f = np.full((len(pts), 3), np.nan)
    if inside.any():
        f[inside] = model.curvature(pts[inside])[:, :, i, j]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True)
    exact = pred = stroke = None
    if gait is not None:
        if gait.period is None:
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

    from .. import control  # sympy

    mlist: list[ControlModel]
    kinds = (_Model, control.SymbolicSystem)
    if isinstance(models, kinds):
        mlist = [models]
    elif isinstance(models, (list, tuple)) and models and all(isinstance(m, kinds) for m in models):
        mlist = list(models)
    else:
        raise InputError(
            "models must be a model or a non-empty list of models (swimrs models or "
            f"control.SymbolicSystem), got {_arrays.describe(models)}"
        )
    models = mlist
    impulse = _arrays.choice(impulse, "impulse", ("zero", "free"))
    labels = labels or [type(m).__name__ for m in models]
    dims = {
        len(m.states)
        if isinstance(m, control.SymbolicSystem)
        else len(control.state_names(int(m.n_params), impulse))
        for m in models
    }
    if len(dims) != 1:
        raise InputError(f"the models' states have different sizes {sorted(dims)}")
    b, plane, extent, n = map_args(base, plane, extent, n, dims.pop())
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

    model = _arrays.model(model)
    base, (i, j), extent, n = map_args(base, plane, extent, n, model.n_params)
    xx, yy, pts = _slice(base, (i, j), extent, n)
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
    p = _arrays.finite(_arrays.real_array(parameter, "parameter", (1,)), "parameter")
    net = _arrays.finite(_arrays.real_array(net, "net", (2,)), "net")
    if net.shape != (len(p), 3):
        raise InputError(
            f"net must be one (dx, dy, dtheta) row per parameter, shape ({len(p)}, 3); got "
            f"shape {net.shape}"
        )
    fig, ax = new_axes(ax, figsize=(6, 4))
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
