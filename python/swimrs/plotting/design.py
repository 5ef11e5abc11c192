"""Figures of :mod:`swimrs.design`: an optimal gait over the curvature it exploits, and a
point-to-point plan."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _ranges
from .._arrays import describe
from .._core import InputError, SolverError
from ..shapes import ConformalShape, Shape
from ..trajectory import Trajectory
from .base import impulse_words, model_words, num, subplots, triple
from .maps import slice_grid
from .motion import draw_path, path_shape

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..design import GaitOptimum, Plan
    from ..model import Model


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
#: are left out of the map: the exterior solve needs thousands of nodes there.
MAP_EDGE = 0.1


def _margin(shape: Any, pts: Any) -> Any:
    """How far inside the mapped part of the admissible set each shape is, ``(k,)``, positive
    inside: ``1 - MAP_EDGE - T-norm`` (conformal), ``min F - MAP_EDGE`` (radial), else
    ``+1`` or ``-1`` from admissibility. Its zero level is the map's smooth edge."""
    if isinstance(shape, ConformalShape):
        return np.array([1 - MAP_EDGE - shape.t_norm(p) for p in pts])
    if hasattr(shape, "min_radius"):
        return np.array([shape.min_radius(p) - MAP_EDGE for p in pts])
    return np.array([1.0 if shape.is_admissible(p) else -1.0 for p in pts])


def _widened(z: Any) -> Any:
    """``z`` (2-D) with each blank (NaN) point next to a value (8 neighbours) given their mean:
    the shaded cells then reach across the edge, where the edge's contour clips them."""
    out = z.copy()
    pad = np.pad(z, 1, constant_values=np.nan)
    rows, cols = z.shape
    near = np.stack(
        [pad[1 + a : 1 + a + rows, 1 + b : 1 + b + cols] for a in (-1, 0, 1) for b in (-1, 0, 1)]
    )
    count = np.isfinite(near).sum(axis=0)
    ring = ~np.isfinite(z) & (count > 0)
    out[ring] = np.nansum(near, axis=0)[ring] / count[ring]
    return out


def _main_plane(gait: Any) -> tuple[int, int]:
    """The two shape parameters the stroke moves most (its widest plane)."""
    amp = np.abs(gait.cos).sum(axis=0) + np.abs(gait.sin).sum(axis=0)
    i, j = sorted(int(k) for k in np.argsort(-amp)[:2])
    return i, j


def _shade(fig: Any, ax: Any, xx: Any, yy: Any, z: Any, margin: Any, name: str) -> str:
    """``z`` in colour with a colour bar labelled ``name``: a diverging scale centred on 0
    where it changes sign, a sequential one where it does not; one flat colour (and the words
    returned for the title) where it is constant on the slice. The colour stops at the zero
    level of ``margin`` (the edge of the mapped shapes), drawn as a thin line, not at the
    grid's staircase."""
    from matplotlib.patches import PathPatch

    finite = z[np.isfinite(z)]
    if finite.size == 0:
        return "no admissible shape on this slice"
    lo, hi = float(finite.min()), float(finite.max())
    top = max(abs(lo), abs(hi))
    constant = ""
    if hi - lo <= 1e-9 * top:
        flat = np.where(np.isfinite(z), 0.35, np.nan)
        mesh = ax.pcolormesh(
            xx, yy, _widened(flat), cmap="Greys", vmin=0, vmax=1, shading="gouraud"
        )
        constant = f"{name} = {num(0.5 * (lo + hi))}, constant on this slice"
    else:
        if lo < 0 < hi:
            kw: dict[str, Any] = {"cmap": "RdBu_r", "vmin": -top, "vmax": top}
        else:
            kw = {"cmap": "Reds" if hi > 0 else "Blues_r", "vmin": lo, "vmax": hi}
        mesh = ax.pcolormesh(xx, yy, _widened(z), shading="gouraud", **kw)
        fig.colorbar(mesh, ax=ax, shrink=0.9, label=name + "$(s)$")
    if margin.min() < 0 < margin.max():
        region = ax.contourf(xx, yy, margin, levels=[0.0, float(margin.max())], alpha=0.0)
        mesh.set_clip_path(PathPatch(region.get_paths()[0], transform=ax.transData))
        region.remove()
        ax.contour(xx, yy, margin, levels=[0.0], colors="0.45", linewidths=0.8)
        ax.plot([], [], "-", color="0.45", lw=0.8, label="edge of the shapes mapped")
    return constant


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
    g = optimum.gait
    dims = g.n_params
    n = _ranges.integer(n, "n.map", "n")
    if dims < 2:
        raise InputError("plot_gait_optimum needs two shape parameters to span a slice")
    if plane is None:
        i, j = _main_plane(g)
    else:
        try:
            i, j = (int(x) for x in plane)
        except (TypeError, ValueError):
            raise InputError(f"plane={plane!r} must be two indices in 0..{dims - 1}") from None
        if not (0 <= i < dims and 0 <= j < dims and i != j):
            raise InputError(f"plane={plane!r} must be two different indices in 0..{dims - 1}")
    ts = np.linspace(0, g.period, 400)
    stroke = g(ts)[0]
    span = max(np.ptp(stroke[:, i]), np.ptp(stroke[:, j]))
    extent = 0.75 * span
    xx, yy, pts = slice_grid(g.mean, (i, j), extent, n)
    margin = _margin(model.shape, pts)
    inside = margin > 0
    w = np.asarray(getattr(optimum, "direction", (1.0, 0.0, 0.0)), dtype=float)
    f = np.full(len(pts), np.nan)
    if inside.any():
        f[inside] = np.einsum("c,kc->k", w, _curvatures(model, pts[inside])[:, :, i, j])
    fig, ax = subplots(figsize=(6.2, 5.2), constrained_layout=True)
    name = rf"$w \cdot F_{{{i + 1}{j + 1}}}$"
    constant = _shade(fig, ax, xx, yy, f.reshape(xx.shape), margin.reshape(xx.shape), name)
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
    ax.set_title(
        f"optimal gait over the curvature of {model_words(model)}\n"
        f"efficiency {num(optimum.efficiency, digits=4)}, "
        rf"net motion $(\Delta x, \Delta y, \Delta\theta)$ = {triple(optimum.net)}"
        + (f"\n{constant}" if constant else ""),
        fontsize=9,
    )
    ax.legend(loc="lower right", fontsize=8)
    return fig


#: The costs of a plan, in words.
COST_WORDS = {
    "energy": "stroke energy (the shape metric)",
    "euclidean_energy": "stroke energy (Euclidean in shape space)",
}


def _heading(ax: Any, pose: Any, length: float, colour: str) -> Any:
    """An arrow from the pose's position along its heading; returns the arrow's tip."""
    x0, y0, th = (float(v) for v in pose)
    tip = np.array([x0 + length * np.cos(th), y0 + length * np.sin(th)])
    ax.annotate(
        "",
        xy=tuple(tip),
        xytext=(x0, y0),
        arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 1.6},
        zorder=4,
    )
    return tip


def _zoomed_plan(ax: Any, plan: Plan) -> None:
    """The planned path at its own scale: start, end and target with their headings, and
    the drift of the rest shape held when there is impulse; limits that hold them all."""
    tr = plan.trajectory
    d = tr.pose[:, :2]
    drift = bool(np.any(plan.impulse))
    pts = np.vstack([d, plan.target[None, :2]] + [plan.drift[None, :2]] * drift)
    size = max(float(np.ptp(pts[:, 0])), float(np.ptp(pts[:, 1])), 1e-12)
    ax.plot(d[:, 0], d[:, 1], "-", color="C0", lw=1.8, label="path of the body frame")
    ax.plot(*d[0], "ko", ms=5, label="start")
    tips = [_heading(ax, tr.pose[-1], 0.15 * size, "C0")]
    tips.append(_heading(ax, plan.target, 0.15 * size, "crimson"))
    ax.plot(*plan.target[:2], "x", color="crimson", ms=10, mew=2, label="target (arrow: heading)")
    if drift:
        ax.plot(*plan.drift[:2], "+", color="0.4", ms=12, mew=2, label="drift (rest shape held)")
    box = np.vstack([pts, *tips])
    lo, hi = box.min(axis=0), box.max(axis=0)
    pad = 0.12 * max(float(np.max(hi - lo)), 1e-12)
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("$d_1$")
    ax.set_ylabel("$d_2$")
    ax.legend(loc="best", fontsize=7, framealpha=0.85)
    ax.set_title(f"the path, zoomed: final pose error {plan.error:.1e}", fontsize=9)


def _pose_over_time(ax: Any, plan: Plan) -> None:
    """The pose's components over time, each with its target as a dashed line."""
    tr = plan.trajectory
    names = ("$d_1$", "$d_2$", r"$\theta$")
    for k in range(3):
        ax.plot(tr.t, tr.pose[:, k], color=f"C{k}", lw=1.6, label=names[k])
        ax.axhline(plan.target[k], color=f"C{k}", ls="--", lw=1.0)
    ax.plot([], [], "--", color="0.4", lw=1.0, label="target")
    ax.set_xlabel("$t$")
    ax.set_ylabel("pose (fixed frame)")
    ax.legend(loc="best", fontsize=7, ncol=2)
    cost = COST_WORDS.get(plan.cost_kind, plan.cost_kind.replace("_", " "))
    ax.set_title(f"the pose reaches the target\n{cost}: {num(plan.cost, digits=4)}", fontsize=9)


def plot_plan(plan: Plan, shape: Shape | None = None, outlines: int = 6) -> Figure:
    """A point-to-point plan (:func:`swimrs.design.plan`) in four panels: the body at
    ``outlines`` instants along the path (true scale); the path alone, zoomed to its size,
    with the start, the target pose (marker and heading arrow) and, with impulse, the drift
    of the rest shape held; the shape parameters over time; the pose over time beside the
    target.

    Parameters
    ----------
    plan : swimrs.design.Plan
        A swimmer's plan (a :class:`~swimrs.control.SymbolicSystem` has no body to draw).
    shape : Shape, optional
        The swimmer's shape family; default: the shape of the model that simulated the plan
        (``plan.trajectory.model.shape``).
    outlines : int
        How many times the body is drawn.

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
    >>> len([a for a in fig.axes if a.get_label() != '<colorbar>'])
    4
    """
    if not hasattr(plan, "trajectory") or not hasattr(plan, "target"):
        raise InputError(f"plan must be a swimrs.design.Plan, got {describe(plan)}")
    if not isinstance(plan.trajectory, Trajectory):
        raise InputError(
            "plot_plan draws a swimmer's plan; a SymbolicSystem's plan has states "
            "(plan.trajectory.t, plan.trajectory.state) to plot as you like"
        )
    tr = plan.trajectory
    shape = path_shape(tr, shape)
    n_out = max(_ranges.integer(outlines, "outlines"), 2)
    fig, axes = subplots(2, 2, figsize=(11, 8.5), constrained_layout=True)
    (ax, cx), (bx, px) = axes
    lc = draw_path(ax, tr, shape, n_out)
    fig.colorbar(lc, ax=ax, label="$t$", shrink=0.9)
    ax.plot(*plan.target[:2], "x", color="crimson", ms=9, mew=2, zorder=6)
    ax.set_title("the body along the planned path (true scale)", fontsize=9)
    _zoomed_plan(cx, plan)
    styles = ("-", "--", "-.", ":")
    for k in range(tr.shape.shape[1]):
        bx.plot(tr.t, tr.shape[:, k], styles[k % 4], lw=1.5, label=f"$s_{{{k + 1}}}$")
    bx.set_xlabel("$t$")
    bx.set_ylabel("shape parameters $s(t)$")
    bx.set_title("the stroke: rest shape to rest shape", fontsize=9)
    bx.legend(loc="best", fontsize=7)
    _pose_over_time(px, plan)
    model = getattr(tr, "model", None)
    who = f" of {model_words(model)}" if model is not None else ""
    fig.suptitle(
        f"a plan{who}: to the pose {triple(plan.target)} in $t$ = {num(plan.t_end, digits=4)}, "
        f"{impulse_words(plan.impulse)}",
        fontsize=10,
    )
    return fig
