"""Maps over shape space and state space: the curvature, the rank of the brackets, the
connection field; and the net motion over a family of strokes."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _arrays, _ranges
from .._core import InputError
from ..gaits import check_plane
from ..model import Model as _Model
from .base import model_words, new_axes, num, stroke_words, subplots

if TYPE_CHECKING:
    from collections.abc import Sequence

    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from numpy.typing import ArrayLike

    from ..control import ControlModel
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


def slice_grid(base: Any, plane: tuple[int, int], extent: float, n: int) -> tuple[Any, Any, Any]:
    """The ``n x n`` grid of the slice through ``base`` spanned by the coordinates ``plane``,
    ``extent`` either side: its two coordinate arrays ``(n, n)`` and its points ``(n*n, dim)``."""
    b = np.asarray(base, dtype=float)
    u = np.linspace(-extent, extent, n)
    uu, vv = np.meshgrid(u, u, indexing="xy")
    pts = np.repeat(b[None, :], n * n, axis=0)
    pts[:, plane[0]] += uu.ravel()
    pts[:, plane[1]] += vv.ravel()
    return uu + b[plane[0]], vv + b[plane[1]], pts


def draw_component(
    fig: Figure,
    ax: Axes,
    grid: tuple[Any, Any, Any],
    label: str,
    big: float,
    one_sign: bool = False,
) -> str:
    """One component ``z`` of a map on ``grid = (xx, yy, z)``, smoothly shaded: grey with a
    note where it vanishes to rounding (``|z| <= 1e-12 big``) or nothing was computed, else a
    diverging map about zero, or with ``one_sign`` its own range where it keeps one sign; the
    colour bar carries ``label``. Returns the label as drawn."""
    xx, yy, z = grid
    lim = float(np.nanmax(np.abs(z))) if np.isfinite(z).any() else 0.0
    if not np.isfinite(z).any() or lim <= 1e-12 * big:
        note = "vanishes on this slice" if np.isfinite(z).any() else "no shape solved here"
        grey = np.where(np.isfinite(z), 0.5, np.nan)
        ax.pcolormesh(xx, yy, grey, cmap="Greys", vmin=0, vmax=1, shading="gouraud")
        ax.text(
            0.5,
            0.5,
            f"{label}\n{note}",
            transform=ax.transAxes,
            ha="center",
            va="center",
            fontsize=9,
        )
        return label
    lo, hi = float(np.nanmin(z)), float(np.nanmax(z))
    if one_sign and lo * hi > 0:  # its own range, so its variation shows
        label += " (one sign)"
        cmap, vmin, vmax = ("Reds" if lo > 0 else "Blues_r"), lo, hi
    else:
        cmap, vmin, vmax = "RdBu_r", -lim, lim
    im = ax.pcolormesh(xx, yy, z, cmap=cmap, vmin=vmin, vmax=vmax, shading="gouraud")
    fig.colorbar(im, ax=ax, shrink=0.85, label=label)
    return label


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
    r"""Heat maps of the three components of ``F_ij`` (``(i, j) = plane``) over the slice of
    shape space through ``base`` spanned by ``s_i`` and ``s_j`` (like the constraint-curvature
    plots of geometric-mechanics toolkits), smoothly shaded, each colour bar labelled with its
    component. With ``gait``, the stroke is drawn on top and each title gives its net motion:
    "integrated" by simulating the stroke, "curvature" the second-order prediction
    :math:`-\tfrac12 F_{ij} I_{ij}` from the curvature at the stroke's start
    (:mod:`swimrs.geometry`). A component that vanishes on the slice (to rounding) is grey,
    without a colour bar.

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
    xx, yy, pts = slice_grid(base, (i, j), extent, n)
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
        label = rf"$F_{{{i + 1}{j + 1}}}$, {_LABELS[c]} component"
        draw_component(fig, ax, (xx, yy, z), label, big)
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
    if labels is None:
        labels = [type(m).__name__ for m in models]
    elif not (
        isinstance(labels, (list, tuple))
        and len(labels) == len(models)
        and all(isinstance(x, str) for x in labels)
    ):
        raise InputError(
            f"labels must be a list of {len(models)} str (one per model), got "
            f"{_arrays.describe(labels)}"
        )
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
    xx, yy, pts = slice_grid(base, (i, j), extent, n)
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
