"""Animations of a motion, with the fluid around the body (:func:`swimrs.plotting.animate`,
:meth:`swimrs.Trajectory.animate`).

This module sits just above the trajectory: it takes the trajectory and the model as objects
(the flow at each frame is ``model.flow(traj, t)``) and imports matplotlib only when it draws,
so that ``Trajectory.animate`` needs nothing above it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from . import _arrays, _ranges
from .shapes import Shape

if TYPE_CHECKING:
    import os
    from pathlib import Path

    from matplotlib.animation import FuncAnimation
    from matplotlib.figure import Figure
    from numpy.typing import ArrayLike

    from .fluid import Flow
    from .model import Model
    from .trajectory import Trajectory


#: Largest number of frames of an animation.
MAX_FRAMES = int(_ranges.RANGES["frames"].high or 0)


#: Resolution of the frames written (dots per inch of a 5-inch figure): 400 pixels across.
DPI = 80
#: Colours of a GIF, one palette shared by every frame: no flicker between frames, and the
#: parts of a frame that do not change are not written again.
GIF_COLOURS = 96


def gif_writer(fps: int) -> Any:
    """A Pillow GIF writer that quantises every frame to one shared palette of
    :data:`GIF_COLOURS` colours (taken from the first, middle and last frames) without
    dithering: a smooth animation of 60 frames stays under a megabyte."""
    from matplotlib.animation import PillowWriter
    from PIL import Image

    class SharedPalette(PillowWriter):
        def finish(self) -> None:
            grabbed: list[Any] = getattr(self, "_frames")  # noqa: B009 (PillowWriter's frames)
            frames = [f.convert("RGB") for f in grabbed]
            picks = [frames[0], frames[len(frames) // 2], frames[-1]]
            w, h = picks[0].size
            mosaic = Image.new("RGB", (w, h * len(picks)))
            for k, f in enumerate(picks):
                mosaic.paste(f, (0, h * k))
            palette = mosaic.quantize(GIF_COLOURS, method=Image.Quantize.MEDIANCUT)
            out = [f.quantize(palette=palette, dither=Image.Dither.NONE) for f in frames]
            out[0].save(
                self.outfile,
                save_all=True,
                append_images=out[1:],
                duration=int(round(1000 / self.fps)),
                loop=0,
                optimize=False,
            )

    return SharedPalette(fps=fps)


#: The fields an animation or a snapshot can show.
FIELDS = ("speed", "pressure", "streamlines")
#: Colour-bar labels of the coloured fields.
LABELS = {
    "speed": r"$|\mathbf{u}|$ (lab frame)",
    "pressure": r"$p - p_\infty$",
}


def field_kind(fluid: Any) -> str | None:
    """``None`` or one of :data:`FIELDS`."""
    if fluid is None:
        return None
    return _arrays.choice(fluid, "fluid", FIELDS)


def field_grid(lo: Any, hi: Any, n: int) -> tuple[Any, Any, Any]:
    """An ``n``-point-wide lab grid over the box ``lo..hi``: x, y (1-D) and the points."""
    w, h = hi[0] - lo[0], hi[1] - lo[1]
    nx = n
    ny = max(8, int(round(n * h / max(w, 1e-300))))
    x = np.linspace(lo[0], hi[0], nx)
    y = np.linspace(lo[1], hi[1], ny)
    X, Y = np.meshgrid(x, y)
    return x, y, (X + 1j * Y).ravel()


def field_values(flow: Flow, kind: str, pts: Any, shape: tuple[int, int]) -> Any:
    """The lab field to draw: speed or pressure (2-D) or the lab velocity (complex 2-D) for
    streamlines. Inside the body the colour fields take the value at the nearest boundary node
    (so that smooth shading does not bleed white into the fluid; the body is drawn over them);
    the velocity is NaN there (no streamlines)."""
    if kind == "pressure":
        val = flow.pressure(pts)
        edge = flow.boundary_pressure()
    else:
        v = flow.velocity(pts)
        if kind != "speed":
            return v.reshape(shape)
        val = np.abs(v)
        edge = np.abs(flow.boundary_velocity())
    bad = ~np.isfinite(val)
    if np.any(bad):
        b = flow.boundary("lab")
        near = np.argmin(np.abs(pts[bad][:, None] - b[None, :]), axis=1)
        val = val.copy()
        val[bad] = edge[near]
    return val.reshape(shape)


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
    target: ArrayLike | None = None,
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
        Around an articulated chain (``interaction=True``) the same three, from
        :func:`swimrs.fluid.fluid_velocity` and :func:`swimrs.fluid.pressure`.
    model : swimrs.Swimmer, optional
        Default: ``traj.model``, where the trajectory records its model.
    grid : int
        Field points across the frame (16 to 256).
    target : (3,) float array, optional
        A pose ``(d1, d2, theta)`` to draw (a cross and its heading), such as the target of
        a plan (:func:`swimrs.design.plan`).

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

    from matplotlib import animation as mpl_animation

    if not isinstance(path, (str, os.PathLike)):
        raise _arrays.InputError(f"path must be a file name, got {_arrays.describe(path)}")
    out = Path(path)
    suffix = out.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise _arrays.InputError(f"path={str(path)!r} must end in .gif or .mp4")
    rate = _ranges.integer(fps, "fps")
    if suffix == ".mp4" and not mpl_animation.writers.is_available("ffmpeg"):
        raise _arrays.InputError("writing .mp4 needs ffmpeg, which is not installed; use .gif")
    fig, anim = build(traj, shape, frames, rate, trail, fluid, model, grid, target)
    writer: Any = gif_writer(rate) if suffix == ".gif" else mpl_animation.FFMpegWriter(fps=rate)
    return save_atomic(fig, anim, out, writer)


def save_atomic(fig: Figure, anim: Any, out: Path, writer: Any) -> Path:
    """Writes ``anim`` to ``out`` beside it under another name, then renames it (no partial
    file is left), and closes ``fig``; an unwritable path raises ``InputError``."""
    import matplotlib.pyplot as plt

    tmp = out.with_name(f".{out.name}.partial{out.suffix}")
    try:
        anim.save(str(tmp), writer=writer, dpi=DPI)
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
    target: ArrayLike | None = None,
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
    rate = _ranges.integer(fps, "fps")
    anim: FuncAnimation = build(traj, shape, frames, rate, trail, fluid, model, grid, target)[1]
    return anim


def build(
    traj: Trajectory,
    shape: Shape | None,
    frames: int,
    rate: int,
    trail: bool,
    fluid: str | None,
    model: Any,
    grid: int,
    target: ArrayLike | None = None,
) -> tuple[Any, Any]:
    """The figure and the ``FuncAnimation`` of :func:`animate` (inputs checked here)."""
    import matplotlib.pyplot as plt
    from matplotlib import animation as mpl_animation

    kind = field_kind(fluid)
    if model is None:  # the model that simulated the trajectory, where it says so
        model = getattr(traj, "model", None)
    if kind is not None and model is None:
        raise _arrays.InputError(
            f"fluid={kind!r} needs model= (the swimrs.Swimmer that simulated the trajectory)"
        )
    if shape is None and model is not None:
        # a chain draws all its links (ChainSwimmer.outline_shape)
        shape = getattr(model, "outline_shape", None) or getattr(model, "shape", None)
    chain = hasattr(model, "outline_shape")
    if kind is not None and chain:
        if not getattr(model, "interaction", False):
            raise _arrays.InputError(
                f"fluid={kind!r}: isolated links (interaction=False) have no one fluid to draw; "
                "use a Swimmer with interaction=True"
            )
    if not isinstance(shape, Shape):
        raise _arrays.InputError(
            f"shape must be the swimmer's shape family (model.shape), got {_arrays.describe(shape)}"
        )
    if not all(hasattr(traj, a) for a in ("t", "pose", "shape")):
        raise _arrays.InputError(f"traj must be a Trajectory, got {_arrays.describe(traj)}")
    if len(traj.t) < 2:
        raise _arrays.InputError("the trajectory needs at least two output times to animate")
    nf = _ranges.integer(frames, "frames")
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
    goal = None
    if target is not None:
        goal = _arrays.finite(_arrays.real_array(target, "target", (1,)), "target")
        if goal.shape != (3,):
            raise _arrays.InputError(
                f"target must be a pose (d1, d2, theta), got shape {goal.shape}"
            )
    d = traj.pose[:, :2]
    reach = max(float(np.nanmax(np.abs(b))) for b in outline)
    # with the fluid, room for the flow around the body (2.5 body sizes)
    margin = 2.5 if kind is not None else 1.15
    held = d if goal is None else np.vstack([d, goal[None, :2]])
    lo, hi = held.min(axis=0) - margin * reach, held.max(axis=0) + margin * reach
    fig, ax = plt.subplots(figsize=(5.8 if kind in ("speed", "pressure") else 5, 5))
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("$d_1$")
    ax.set_ylabel("$d_2$")
    fields = None
    if kind is not None:
        ng = _ranges.integer(grid, "grid")
        gx, gy, pts = field_grid(lo, hi, ng)
        size = (len(gy), len(gx))
        if chain:
            fields = chain_frames(model, traj, idx, kind, pts, size)
        else:
            fields = flow_frames(model, traj, idx, kind, pts, size)
        if kind in ("speed", "pressure"):
            vals = np.array([f[0] for f in fields])
            if kind == "pressure":
                lim = float(np.nanpercentile(np.abs(vals), 99)) or 1.0
                norm_kw: dict[str, Any] = {"cmap": "RdBu_r", "vmin": -lim, "vmax": lim}
            else:
                norm_kw = {"cmap": "magma", "vmin": 0.0, "vmax": float(np.nanpercentile(vals, 99))}
            mesh = ax.pcolormesh(gx, gy, vals[0], shading="gouraud", **norm_kw)
            fig.colorbar(mesh, ax=ax, label=LABELS[kind])
        stream: list[Any] = []
    fills: list[Any] = []
    if kind is not None:
        from matplotlib.patches import Polygon

        # one patch per closed piece of the outline (a chain's links are separated by NaN)
        for _ in pieces(outline[0]):
            fills.append(Polygon(np.zeros((3, 2)), closed=True, color="0.85", zorder=3))
            ax.add_patch(fills[-1])
    if goal is not None:
        tip = goal[:2] + 0.3 * reach * np.array([np.cos(goal[2]), np.sin(goal[2])])
        ax.plot(*goal[:2], "x", color="crimson", ms=10, mew=2, zorder=6, label="target")
        ax.plot([goal[0], tip[0]], [goal[1], tip[1]], "--", color="crimson", lw=1.4, zorder=6)
        ax.legend(loc="upper right", fontsize=8)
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
        for fill, piece in zip(fills, pieces(w), strict=False):
            fill.set_xy(np.column_stack([piece.real, piece.imag]))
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


def pieces(w: Any) -> list[Any]:
    """The closed pieces of an outline: the runs of finite points between NaN separators."""
    finite = np.isfinite(w)
    edges = np.flatnonzero(np.diff(np.r_[0, finite.astype(int), 0]))
    return [w[a:b] for a, b in zip(edges[::2], edges[1::2], strict=True) if b - a >= 3]


def fill_inside(val: Any, passes: int = 200) -> Any:
    """A 2-D field with its NaN cells (inside the bodies) filled from their finite
    neighbours, pass by pass, so that smooth shading does not bleed into the fluid; the
    bodies are drawn over them."""
    out = np.array(val, dtype=float)
    for _ in range(passes):
        bad = ~np.isfinite(out)
        if not bad.any():
            break
        pad = np.pad(out, 1, constant_values=np.nan)
        near = np.stack([pad[:-2, 1:-1], pad[2:, 1:-1], pad[1:-1, :-2], pad[1:-1, 2:]])
        count = np.isfinite(near).sum(0)
        total = np.where(np.isfinite(near), near, 0.0).sum(0)
        grow = bad & (count > 0)
        out[grow] = total[grow] / count[grow]
    return out


def chain_frames(
    model: Any, traj: Trajectory, idx: Any, kind: str, pts: Any, shape: tuple[int, int]
) -> list[tuple[Any, Any]]:
    """Per frame: the speed or the pressure (or None) and the lab velocity on the grid around
    an interacting chain (:meth:`swimrs.ChainSwimmer.fluid_velocity` and
    :meth:`swimrs.ChainSwimmer.fluid_pressure`, all frames in one call each)."""
    times = traj.t[idx]
    vel = np.asarray(model.fluid_velocity(traj, times, pts, "lab"))
    p = np.asarray(model.fluid_pressure(traj, times, pts, "lab")) if kind == "pressure" else None
    out = []
    for f, v in enumerate(vel):
        grid = v.reshape(shape)
        val = None
        if kind == "speed":
            val = fill_inside(np.abs(grid))
        elif p is not None:
            val = fill_inside(p[f].reshape(shape))
        out.append((val, grid))
    return out


def flow_frames(
    model: Any, traj: Trajectory, idx: Any, kind: str, pts: Any, shape: tuple[int, int]
) -> list[tuple[Any, Any]]:
    """Per frame: the coloured field (or None) and the lab velocity on the grid, from the
    model's flow at each frame's time (:meth:`swimrs.Model.flow`)."""

    out = []
    for k in idx:
        f = model.flow(traj, float(traj.t[k]))
        vel = field_values(f, "streamlines", pts, shape)
        val = None
        if kind in ("speed", "pressure"):
            val = field_values(f, kind, pts, shape)
        out.append((val, vel))
    return out
