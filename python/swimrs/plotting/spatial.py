"""Figures of 3-D motion (:mod:`swimrs.spatial`): the body along its path on a matplotlib 3-D
axes (:func:`plot_path_3d`), its animation (:func:`animation_3d`, :func:`animate_3d`) and the
curvature over slices of shape space (:func:`plot_curvature_map_3d`)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from .. import _arrays, _ranges
from .._animation import gif_writer, save_atomic
from .._core import ShapeError, SolverError
from ..spatial import MeshShape, SpatialShape, SpatialTrajectory, Swimmer
from .base import check_title, figure_of, subplots
from .maps import draw_component, map_args, slice_grid


def plot_path_3d(
    traj: SpatialTrajectory,
    shape: SpatialShape,
    ax: Any | None = None,
    outlines: int = 4,
    title: str | None = None,
) -> Figure:
    """The path of the body frame's origin in the fixed frame (coloured by time) with the body's
    surface drawn at ``outlines`` instants, each in its pose, and the body's first axis.

    Parameters
    ----------
    traj : SpatialTrajectory
        From :meth:`swimrs.spatial.Swimmer.simulate`.
    shape : SpatialShape
        The swimmer's shape family (the surfaces are ``shape.surface(traj.shape[k])``).
    ax : matplotlib 3-D Axes, optional
    outlines : int
        How many times the body is drawn (0 to 50).
    title : str, optional

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from swimrs import plotting, spatial
    >>> sw = spatial.Swimmer(spatial.EllipsoidShape())
    >>> tr = sw.simulate([2.0, 1.0, 1.0], 5.0, impulse=[1, 0.3, 0, 0, 0, 0.2])
    >>> fig = plotting.plot_path_3d(tr, sw.shape, outlines=2)
    >>> fig.axes[0].get_zlabel()
    '$z$'
    """
    if not isinstance(traj, SpatialTrajectory):
        raise _arrays.InputError(f"traj must be a SpatialTrajectory, got {_arrays.describe(traj)}")
    if not isinstance(shape, SpatialShape):
        raise _arrays.InputError(f"shape must be a SpatialShape, got {_arrays.describe(shape)}")
    title = check_title(title)
    k = _ranges.integer(outlines, "outlines")
    if k > 50:
        raise _arrays.InputError(f"outlines={k} must be in [0, 50] for a 3-D figure")
    if ax is None:
        fig, ax = subplots(subplot_kw={"projection": "3d"}, figsize=(6.4, 5.6))
    elif getattr(ax, "name", "") != "3d":
        raise _arrays.InputError(f"ax must be a matplotlib 3-D Axes, got {_arrays.describe(ax)}")
    else:
        fig = figure_of(ax)
    x = traj.position
    t = traj.t
    for i in range(len(t) - 1):
        c = (t[i] - t[0]) / max(t[-1] - t[0], 1e-300)
        ax.plot(
            x[i : i + 2, 0],
            x[i : i + 2, 1],
            x[i : i + 2, 2],
            color=(0.1, 0.3 + 0.5 * c, 0.9 - 0.6 * c),
        )
    rot = traj.rotation
    shapes = traj.shape if traj.shape is not None else None
    pts = [x]
    for j in np.linspace(0, len(t) - 1, k).round().astype(int) if k else []:
        s = shapes[j] if shapes is not None else None
        if s is None:
            break
        body = _body(shape, s)
        p = body @ rot[j].T + x[j]
        _draw(ax, shape, p, "0.6", 0.35)
        axis = rot[j] @ np.array([1.0, 0.0, 0.0]) * float(np.abs(body[..., 0]).max())
        ax.plot(*np.stack([x[j], x[j] + axis]).T, color="C3", lw=1.5)
        pts.append(p.reshape(-1, 3))
    allp = np.concatenate(pts)
    centre = 0.5 * (allp.max(0) + allp.min(0))
    half = 0.5 * float(np.max(allp.max(0) - allp.min(0))) or 1.0
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre, strict=True):
        setter(c - half, c + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("$x$")
    ax.set_ylabel("$y$")
    ax.set_zlabel("$z$")
    net = traj.net_motion()
    ax.set_title(
        title
        or f"path over t in [{t[0]:.3g}, {t[-1]:.3g}]: displacement "
        f"{np.linalg.norm(net[:3]):.3g}, rotation {np.linalg.norm(net[3:]):.3g} rad",
        fontsize=10,
    )
    return fig


def _body(shape: SpatialShape, s: Any) -> Any:
    """The body in its own frame: a ``(n, 2n + 1, 3)`` grid of the surface, or for a
    :class:`MeshShape` its triangles ``(m, 3, 3)`` about the centroid (a rigid body's frame)."""
    if isinstance(shape, MeshShape):
        return shape.triangles() - shape.centre()
    return np.stack(shape.surface(s, n=16), -1)


def _draw(ax: Any, shape: SpatialShape, p: Any, color: str, alpha: float) -> None:
    """Draws a body of :func:`_body` moved to the fixed frame."""
    if isinstance(shape, MeshShape):
        from mpl_toolkits.mplot3d.art3d import Poly3DCollection

        faces = Poly3DCollection(p, facecolor=color, edgecolor="0.3", linewidths=0.1, alpha=alpha)
        ax.add_collection3d(faces)
    else:
        ax.plot_surface(p[..., 0], p[..., 1], p[..., 2], color=color, alpha=alpha, linewidth=0)


def _poses(traj: SpatialTrajectory, shape: SpatialShape, frames: int) -> tuple[Any, Any, Any]:
    """The frame indices, the body's surface points in the fixed frame at each, and the axes'
    limits that hold the whole motion."""
    if not isinstance(traj, SpatialTrajectory):
        raise _arrays.InputError(f"traj must be a SpatialTrajectory, got {_arrays.describe(traj)}")
    if not isinstance(shape, SpatialShape):
        raise _arrays.InputError(f"shape must be a SpatialShape, got {_arrays.describe(shape)}")
    if len(traj.t) < 2 or traj.shape is None:
        raise _arrays.InputError("the trajectory needs at least two output times to animate")
    nf = min(_ranges.integer(frames, "frames"), len(traj.t))
    idx = np.unique(np.linspace(0, len(traj.t) - 1, nf).round().astype(int))
    rot = traj.rotation
    bodies = []
    for j in idx:
        bodies.append(_body(shape, traj.shape[j]) @ rot[j].T + traj.position[j])
    allp = np.concatenate([b.reshape(-1, 3) for b in bodies] + [traj.position])
    centre = 0.5 * (allp.max(0) + allp.min(0))
    half = 0.5 * float(np.max(allp.max(0) - allp.min(0))) or 1.0
    return idx, bodies, (centre - half, centre + half)


def animation_3d(
    traj: SpatialTrajectory, shape: SpatialShape, frames: int = 40, fps: int = 20
) -> Any:
    """The motion as a ``matplotlib.animation.FuncAnimation``: the body's surface in its pose
    at ``frames`` evenly spaced output times and the path of its origin so far, on fixed
    axes that hold the whole motion.

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from swimrs import plotting, spatial
    >>> sw = spatial.Swimmer(spatial.EllipsoidShape())
    >>> tr = sw.simulate([2.0, 1.0, 1.0], 3.0, impulse=[1, 0.3, 0, 0, 0, 0.2])
    >>> anim = plotting.animation_3d(tr, sw.shape, frames=3)
    >>> type(anim).__name__
    'FuncAnimation'
    """
    return _build(traj, shape, frames, _ranges.integer(fps, "fps"))[1]


def _build(traj: SpatialTrajectory, shape: SpatialShape, frames: int, rate: int) -> tuple[Any, Any]:
    """The figure and the ``FuncAnimation`` of :func:`animation_3d`."""
    from matplotlib import animation as mpl_animation

    idx, bodies, (lo, hi) = _poses(traj, shape, frames)
    fig, ax = subplots(subplot_kw={"projection": "3d"}, figsize=(5.6, 5.2))

    def draw(k: int) -> list[Any]:
        ax.cla()
        j = idx[k]
        p = bodies[k]
        _draw(ax, shape, p, "0.55", 0.6)
        x = traj.position[: j + 1]
        ax.plot(x[:, 0], x[:, 1], x[:, 2], color="C0")
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect((1, 1, 1))
        ax.set_xlabel("$x$")
        ax.set_ylabel("$y$")
        ax.set_zlabel("$z$")
        ax.set_title(f"t = {traj.t[j]:.3g}", fontsize=10)
        return []

    draw(0)
    return fig, mpl_animation.FuncAnimation(fig, draw, frames=len(idx), interval=1000 / rate)


def animate_3d(
    traj: SpatialTrajectory,
    shape: SpatialShape,
    path: str | os.PathLike[str],
    frames: int = 40,
    fps: int = 20,
) -> Path:
    """Writes :func:`animation_3d` as a GIF (Pillow; written beside ``path`` and renamed, so a
    failure leaves no partial file) and returns the path.

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import os, tempfile
    >>> from swimrs import plotting, spatial
    >>> sw = spatial.Swimmer(spatial.EllipsoidShape())
    >>> tr = sw.simulate([2.0, 1.0, 1.0], 3.0, impulse=[1, 0.3, 0, 0, 0, 0.2])
    >>> out = plotting.animate_3d(tr, sw.shape, os.path.join(tempfile.mkdtemp(), "a.gif"), 3)
    >>> out.name
    'a.gif'
    """

    if not isinstance(path, (str, os.PathLike)):
        raise _arrays.InputError(f"path must be a file name, got {_arrays.describe(path)}")
    out = Path(path)
    if out.suffix.lower() != ".gif":
        raise _arrays.InputError(f"path={str(path)!r} must end in .gif")
    rate = _ranges.integer(fps, "fps")
    fig, anim = _build(traj, shape, frames, rate)
    return save_atomic(fig, anim, out, gif_writer(rate))


_COMPONENTS = ("$V_x$", "$V_y$", "$V_z$", r"$\Omega_x$", r"$\Omega_y$", r"$\Omega_z$")


def plot_curvature_map_3d(
    model: Swimmer,
    base: ArrayLike,
    plane: tuple[int, int] = (0, 1),
    extent: float = 0.5,
    n: int = 21,
    progress: bool | None = None,
) -> Figure:
    r"""Heat maps of the six components of the 3-D curvature ``F_ij`` (``(i, j) = plane``,
    exact, :meth:`swimrs.spatial.Swimmer.curvature`) over the slice of shape space through
    ``base`` spanned by ``s_i`` and ``s_j``, ``extent`` either side on an ``n x n`` grid:
    translation above, rotation below, each with its colour bar (diverging about zero, or its
    own range where the component has one sign on the slice). A small loop about a point
    moves the body by ``-F pi r^2``; a component that vanishes on the slice (to rounding, e.g.
    by a symmetry of the family) is grey. Shapes outside the admissible set, and any the solve
    refuses (``SolverError``, counted in the title), are blank.

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use('Agg')
    >>> from swimrs import plotting, spatial
    >>> sw = spatial.Swimmer(spatial.SphericalShape([(2, 0), (3, 0)], 0.1), solver_tol=1e-8)
    >>> fig = plotting.plot_curvature_map_3d(sw, [0.0, 0.0], extent=0.5, n=3)
    >>> fig.axes[0].get_xlabel(), len(fig.axes) >= 6
    ('$s_{1}$', True)
    """
    if not isinstance(model, Swimmer):
        raise _arrays.InputError(f"model must be a spatial.Swimmer, got {_arrays.describe(model)}")
    b, (i, j), ext, size = map_args(base, plane, extent, n, model.shape.n_params)
    xx, yy, pts = slice_grid(b, (i, j), ext, size)
    inside = np.zeros(len(pts), dtype=bool)
    for k, p in enumerate(pts):
        try:
            model.shape.validate(p)
            inside[k] = True
        except ShapeError:
            pass
    f = np.full((len(pts), 6), np.nan)
    unsolved = 0
    if inside.any():
        try:
            f[inside] = model.curvature(pts[inside], progress=progress)[:, :, i, j]
        except SolverError:  # one shape the solve refuses: each alone, that one left blank
            for q in np.flatnonzero(inside):
                try:
                    f[q] = model.curvature(pts[q])[:, i, j]
                except SolverError:
                    unsolved += 1
    fig, axes = subplots(2, 3, figsize=(13, 7.5), constrained_layout=True)
    big = float(np.nanmax(np.abs(f))) if np.isfinite(f).any() else 1.0
    for c, ax in enumerate(axes.ravel()):
        z = f[:, c].reshape(xx.shape)
        label = f"$F_{{{i + 1}{j + 1}}}$, {_COMPONENTS[c]}"
        label = draw_component(fig, ax, (xx, yy, z), label, big, one_sign=True)
        ax.set_xlabel(f"$s_{{{i + 1}}}$")
        ax.set_ylabel(f"$s_{{{j + 1}}}$")
        ax.set_aspect("equal")
        ax.set_title(f"{'translation' if c < 3 else 'rotation'}: {label}", fontsize=10)
    fig.suptitle(
        f"curvature of the 3-D connection on the slice $(s_{{{i + 1}}}, s_{{{j + 1}}})$ "
        f"through ({', '.join(f'{v:.3g}' for v in b)}); a small loop moves the body by "
        r"$-F\,\pi r^2$"
        + (f" ({unsolved} shapes the solve refused are blank)" if unsolved else ""),
        fontsize=11,
    )
    return fig
