"""Figures of the fluid: a snapshot of the flow around
the body, the forces from the pressure beside the body's momentum rate, and the per-frame fields
of the animations."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _arrays, _ranges
from .. import fluid as _fluid
from .._animation import FIELDS as FIELDS
from .._animation import LABELS, field_grid, field_kind, field_values
from .base import check_axes, figure_of, model_words, num, run_words, subplots

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from numpy.typing import ArrayLike

    from ..model import Model
    from ..trajectory import Trajectory


def _outline(flow: _fluid.Flow) -> Any:
    b = flow.boundary("lab")
    return np.append(b, b[0])


def plot_flow(
    model: Model,
    traj: Trajectory,
    t: float,
    fluid: str = "pressure",
    ax: Axes | None = None,
    n: int = 120,
    reach: float = 2.5,
) -> Figure:
    """The flow around the body at time ``t`` of ``traj``: the pressure (or the speed) in
    colour with a labelled colour bar, the lab streamlines over it, and the body.

    Parameters
    ----------
    model : swimrs.Swimmer
    traj : Trajectory
        Simulated by ``model``; ``t`` one of its times.
    fluid : {"pressure", "speed", "streamlines"}
    n : int
        Grid points across (20 to 400).
    reach : float
        Half-width of the window in body sizes (1.2 to 20).

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use('Agg')
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import gaits, plotting
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(1))
    >>> tr = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0, impulse=(0.2, 0, 0),
    ...                  t_eval=[0.0, 0.5, 1.0])
    >>> fig = plotting.plot_flow(sw, tr, 0.5, n=24)
    >>> fig.axes[0].get_xlabel()
    '$d_1$'
    """
    kind = field_kind(fluid)
    nn = _ranges.integer(n, "n.field")
    rc = _ranges.real(reach, "reach")
    f = _fluid.flow(model, traj, t)
    b = f.boundary("lab")
    c = complex(*f.kinematics.pose[:2])
    size = float(np.max(np.abs(b - c)))
    lo = np.array([c.real, c.imag]) - rc * size
    hi = np.array([c.real, c.imag]) + rc * size
    x, y, pts = field_grid(lo, hi, nn)
    shape = (len(y), len(x))
    fig: Any
    ax = check_axes(ax)
    if ax is None:
        fig, ax = subplots(figsize=(6.5, 5.5), constrained_layout=True)
    else:
        fig = figure_of(ax)
    vel = field_values(f, "streamlines", pts, shape)
    if kind in ("pressure", "speed"):
        val = field_values(f, kind, pts, shape)
        if kind == "pressure":
            lim = float(np.nanpercentile(np.abs(val), 99)) or 1.0
            im = ax.pcolormesh(x, y, val, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="gouraud")
        else:
            top = float(np.nanpercentile(val, 99)) or 1.0
            im = ax.pcolormesh(x, y, val, cmap="magma", vmin=0, vmax=top, shading="gouraud")
        fig.colorbar(im, ax=ax, label=LABELS[kind])
    ax.streamplot(x, y, vel.real, vel.imag, color="0.15", linewidth=0.6, density=1.2, arrowsize=0.7)
    w = _outline(f)
    ax.fill(w.real, w.imag, color="0.85", zorder=3)
    ax.plot(w.real, w.imag, color="k", lw=1.2, zorder=4)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    # the fixed (lab) frame, in which the body frame's origin is at d = (d1, d2)
    ax.set_xlabel("$d_1$")
    ax.set_ylabel("$d_2$")
    fx, fy, tq = f.force()
    sc = max(abs(fx), abs(fy), abs(tq))
    what = kind if kind in ("pressure", "speed") else "streamlines"
    ax.set_title(
        f"{what} of the fluid around {model_words(model)} at $t$ = {num(t)} (fixed frame)\n"
        f"force of the fluid $F$ = ({num(fx, sc)}, {num(fy, sc)}), torque {num(tq, sc)}",
        fontsize=9,
    )
    out: Figure = fig
    return out


def plot_forces(
    model: Model, traj: Trajectory, times: ArrayLike | None = None, ax: Axes | None = None
) -> Figure:
    """The paper's reinterpretation, seen: the force and torque of the fluid from the pressure
    integrated over the body (lines) beside the rate of change of the body's own momentum
    from the equations of motion (markers), and their difference on a log scale.

    ``times`` are times of ``traj`` (default: up to 60 of its output times).

    Example
    -------
    >>> import matplotlib
    >>> matplotlib.use('Agg')
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import gaits, plotting
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(1))
    >>> tr = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0, impulse=(0.2, 0, 0),
    ...                  t_eval=[0.0, 0.5, 1.0])
    >>> fig = plotting.plot_forces(sw, tr)
    >>> fig.axes[1].get_yscale()
    'log'
    """
    tt = (
        traj.t
        if times is None
        else np.atleast_1d(_arrays.finite(_arrays.real_array(times, "times", (0, 1)), "times"))
    )
    if times is None and len(tt) > 60:
        tt = tt[np.linspace(0, len(tt) - 1, 60).round().astype(int)]
    force = np.atleast_2d(_fluid.hydrodynamic_force(model, traj, tt))
    rate = np.atleast_2d(_fluid.body_momentum_rate(model, traj, tt))
    ax = check_axes(ax)
    if ax is None:
        fig, (a1, a2) = subplots(
            2,
            1,
            figsize=(6.5, 5.5),
            sharex=True,
            gridspec_kw={"height_ratios": [2, 1]},
            constrained_layout=True,
        )
    else:
        fig, a1 = figure_of(ax), ax
        a2 = a1.twinx()
    names = ("$F_x$", "$F_y$", r"$\tau$")
    for k in range(3):
        a1.plot(tt, force[:, k], color=f"C{k}", lw=1.4, label=f"{names[k]} (pressure)")
        a1.plot(tt, rate[:, k], "o", color=f"C{k}", ms=3, mfc="none")
    a1.plot([], [], "o", color="0.3", ms=3, mfc="none", label="body momentum rate")
    a1.set_ylabel("force, torque")
    a1.legend(fontsize=7, ncol=2)
    a1.set_title(
        "pressure force = rate of change of the body's momentum\n"
        + run_words(traj, with_model=False, first=model_words(model)),
        fontsize=9,
    )
    scale = max(float(np.abs(rate).max()), 1e-300)
    diff = np.abs(force - rate).max(axis=1) / scale
    a2.semilogy(tt, np.maximum(diff, 1e-17), color="k", lw=1.0)
    a2.set_ylabel("relative difference")
    a2.set_xlabel("$t$")
    a2.set_ylim(1e-17, max(1e-6, float(diff.max()) * 10))
    return fig
