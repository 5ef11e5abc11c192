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
from .base import impulse_words, model_words, new_axes, num, stroke_words, subplots, triple
from .motion import draw_path, path_shape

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
_ROW = ("x", "y", r"\theta")
_NET = (r"\Delta x", r"\Delta y", r"\Delta\theta")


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
    model = _arrays.model(model)
    base, (i, j), extent, n = map_args(base, plane, extent, n, model.n_params)
    xx, yy, pts = _slice(base, (i, j), extent, n)
    inside = np.array([model.shape.is_admissible(p) for p in pts])
    f = np.full((len(pts), 3), np.nan)
    if inside.any():
        f[inside] = model.curvature(pts[inside])[:, :, i, j]
    fig, axes = subplots(1, 3, figsize=(13, 4), constrained_layout=True)
    exact = pred = stroke = None
    if gait is not None:
        if gait.period is None:
            raise _arrays.InputError("the stroke drawn on a curvature map needs a period")
        exact = model.holonomy(gait)
        pred = model.geometric_phase(gait, order=2)
        ts = np.linspace(0, gait.period, 400)
        stroke = gait(ts)[0]
    big = np.nanmax(np.abs(f)) if np.isfinite(f).any() else 1.0
    for c, ax in enumerate(axes):
        z = f[:, c].reshape(xx.shape)
        lim = np.nanmax(np.abs(z)) if np.isfinite(z).any() else 1.0
        vanishes = lim <= 1e-12 * big
        if vanishes:  # zero up to rounding: do not paint the rounding noise
            z = np.where(np.isfinite(z), 0.0, np.nan)
            lim = big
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
            scale = float(np.abs(exact).max())
            title += (
                f"\nnet motion: integrated {num(exact[c], scale)}, curvature {num(pred[c], scale)}"
            )
        ax.set_title(title, fontsize=9)
    what = model_words(model) + (f", {stroke_words(gait)}" if gait is not None else "")
    fig.suptitle(f"curvature of {what}", fontsize=10)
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
    slice of state space through ``base`` spanned by the coordinates ``plane``, one panel per
    model, smoothly shaded. Singular sets of the rank condition show up as dark curves, and a
    white contour draws them: where the brackets are as many as the states (depth 1, zero
    impulse), the zero set of the determinant of the unit-column bracket matrix, which changes
    sign across the singular set (a grid seldom lands on it, so the ratio alone shows it
    broken); otherwise the level :data:`NEAR_SINGULAR` of the ratio. Points of the grid where
    the rank does drop are marked; the title says the rank found, in words.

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
    fig, axes = subplots(
        1, len(models), figsize=(5.6 * len(models), 4.4), squeeze=False, constrained_layout=True
    )
    names = control.state_names(len(b) - (6 if impulse == "free" else 3), impulse)
    level = float(np.log10(NEAR_SINGULAR))
    for ax, model, label in zip(axes[0], models, labels, strict=True):
        ranks, sv = control.lie_ranks(model, pts, depth=depth, impulse=impulse)
        ratio = np.log10(np.maximum(sv[:, -1] / sv[:, 0], 1e-17)).reshape(xx.shape)
        # a decade at least, four at most: a model without singular states is not a blank panel
        low_end = max(-4.0, min(-1.0, float(np.floor(ratio.min()))))
        im = ax.pcolormesh(xx, yy, ratio, cmap="magma", shading="gouraud", vmin=low_end, vmax=0)
        fig.colorbar(im, ax=ax, shrink=0.85, label=r"$\log_{10}\,\sigma_{min}/\sigma_{max}$")
        det = _bracket_determinant(model, pts, depth, impulse)
        if det is not None and det.min() < 0 < det.max():
            ax.contour(xx, yy, det.reshape(xx.shape), levels=[0.0], colors="w", linewidths=1.2)
            ax.plot([], [], "-", color="w", lw=1.2, label="singular set: det of the brackets = 0")
        elif det is None and ratio.min() < level < ratio.max():
            ax.contour(xx, yy, ratio, levels=[level], colors="w", linewidths=1.2)
            what = rf"$\sigma_{{min}}/\sigma_{{max}}$ = {NEAR_SINGULAR:g}"
            ax.plot([], [], "-", color="w", lw=1.2, label=what)
        low = (ranks < len(b)).reshape(xx.shape)
        if low.any():
            ax.plot(xx[low], yy[low], "c.", ms=3, label="rank below the dimension")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper right", fontsize=7, facecolor="0.3", labelcolor="w")
        ax.set_xlabel(_math_name(names[plane[0]]))
        ax.set_ylabel(_math_name(names[plane[1]]))
        ax.set_aspect("equal")
        ax.set_title(f"{label}\n{_rank_words(ranks, len(b), depth)}", fontsize=9)
    return fig


#: The singular-value ratio of the rank map's white contour, where the brackets outnumber the
#: states (no determinant to change sign).
NEAR_SINGULAR = 1e-2


def _bracket_determinant(model: Any, pts: Any, depth: int, impulse: str) -> Any:
    """The determinant of the unit-column bracket matrix at each point, ``(k,)``, where the
    bracket words are as many as the states; ``None`` otherwise."""
    from .. import control

    cols = []
    for q in pts:
        b = np.array(list(control.lie_brackets(model, q, depth=depth, impulse=impulse).values()))
        if b.shape[0] != b.shape[1]:
            return None
        norms = np.linalg.norm(b, axis=1)
        cols.append(b / np.where(norms > 0, norms, 1.0)[:, None])
    return np.linalg.det(np.array(cols))


def _rank_words(ranks: Any, dim: int, depth: int) -> str:
    """The ranks of a map in words: full everywhere, or how many points fall short."""
    brackets = f"brackets to depth {depth}"
    short = int(np.count_nonzero(ranks < dim))
    if short == 0:
        return f"{brackets}: full rank {dim} at all {len(ranks)} points"
    lowest = int(ranks.min())
    return (
        f"{brackets}: full rank {dim} except at {short} of {len(ranks)} points "
        f"(rank down to {lowest})"
    )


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
    model = _arrays.model(model)
    base, (i, j), extent, n = map_args(base, plane, extent, n, model.n_params)
    xx, yy, pts = _slice(base, (i, j), extent, n)
    inside = np.array([model.shape.is_admissible(p) for p in pts])
    a = np.full((len(pts), 3, model.n_params), np.nan)
    if inside.any():
        a[inside] = model.connection(pts[inside])
    fig, axes = subplots(1, 3, figsize=(13, 4), constrained_layout=True)
    big = float(np.nanmax(np.abs(a[:, :, [i, j]]))) if np.isfinite(a).any() else 0.0
    for c, ax in enumerate(axes):
        u, v = a[:, c, i].reshape(xx.shape), a[:, c, j].reshape(xx.shape)
        mag = np.hypot(u, v)
        top = float(np.nanmax(mag)) if np.isfinite(mag).any() else 0.0
        pad = extent / max(n - 1, 1)  # half an arrow beyond the grid
        ax.set_xlim(xx.min() - pad, xx.max() + pad)
        ax.set_ylim(yy.min() - pad, yy.max() + pad)
        if top <= 1e-12 * big or top == 0:  # zero up to rounding: no arrows of noise
            ax.set_facecolor("0.8")
            ax.text(
                0.5,
                0.5,
                f"the {_LABELS[c]} row of $A$\nvanishes on this slice",
                transform=ax.transAxes,
                ha="center",
                va="center",
                fontsize=9,
            )
        else:
            q = ax.quiver(xx, yy, u, v, mag, cmap="viridis")
            label = rf"$|(A_{{{_ROW[c]}{i + 1}}}, A_{{{_ROW[c]}{j + 1}}})|$"
            fig.colorbar(q, ax=ax, shrink=0.85, label=label)
        ax.set_aspect("equal")
        ax.set_xlabel(f"$s_{i + 1}$")
        ax.set_ylabel(f"$s_{j + 1}$")
        ax.set_title(f"connection $A$, {_LABELS[c]} row", fontsize=9)
    fig.suptitle(f"the connection of {model_words(model)} on the slice", fontsize=10)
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
    for c, (name, style) in enumerate(zip(_NET, ("o-", "s--", "^:"), strict=True)):
        y = np.abs(net[:, c])
        if np.any(y > 0):
            ax.loglog(p, np.maximum(y, np.finfo(float).tiny), style, label=f"$|{name}|$")
    ax.set_xlabel(label)
    ax.set_ylabel("net motion per cycle")
    ax.set_title(f"net motion per cycle over a family of strokes ({len(p)} strokes)", fontsize=9)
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


def _shade(fig: Any, ax: Any, xx: Any, yy: Any, z: Any, name: str) -> str:
    """``z`` in colour with a colour bar labelled ``name``: a diverging scale centred on 0
    where it changes sign, a sequential one where it does not; one flat colour (and the words
    returned for the title) where it is constant on the slice."""
    finite = z[np.isfinite(z)]
    if finite.size == 0:
        return "no admissible shape on this slice"
    lo, hi = float(finite.min()), float(finite.max())
    top = max(abs(lo), abs(hi))
    if hi - lo <= 1e-9 * top:
        flat = np.where(np.isfinite(z), 0.35, np.nan)
        ax.pcolormesh(xx, yy, flat, cmap="Greys", vmin=0, vmax=1, shading="gouraud")
        return f"{name} = {num(0.5 * (lo + hi))}, constant on this slice"
    if lo < 0 < hi:
        kw: dict[str, Any] = {"cmap": "RdBu_r", "vmin": -top, "vmax": top}
    else:
        kw = {"cmap": "Reds" if hi > 0 else "Blues_r", "vmin": lo, "vmax": hi}
    im = ax.pcolormesh(xx, yy, z, shading="gouraud", **kw)
    fig.colorbar(im, ax=ax, shrink=0.9, label=name + "$(s)$")
    return ""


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
    xx, yy, pts = _slice(g.mean, (i, j), extent, n)
    inside = _inside(model.shape, pts)
    w = np.asarray(getattr(optimum, "direction", (1.0, 0.0, 0.0)), dtype=float)
    f = np.full(len(pts), np.nan)
    if inside.any():
        f[inside] = np.einsum("c,kc->k", w, _curvatures(model, pts[inside])[:, :, i, j])
    fig, ax = subplots(figsize=(6.2, 5.2), constrained_layout=True)
    name = rf"$w \cdot F_{{{i + 1}{j + 1}}}$"
    constant = _shade(fig, ax, xx, yy, f.reshape(xx.shape), name)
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
        f"optimal gait of {model_words(model)}: efficiency {num(optimum.efficiency, digits=4)}\n"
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
