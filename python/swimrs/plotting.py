"""Figures (matplotlib): the path with body outlines, the stroke in shape space, the invariants.

Every function returns the matplotlib ``Figure`` and draws into ``ax`` when one is given.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .shapes import Shape
from .trajectory import Trajectory


def _axes(ax: Any, **fig_kw: Any) -> tuple[Any, Any]:
    if ax is None:
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(**fig_kw)
        return fig, ax
    return ax.figure, ax


def plot_path(
    traj: Trajectory, shape: Shape, ax: Any = None, outlines: int = 10, title: str | None = None
) -> Any:
    """The path of the body frame's origin coloured by time, with the body drawn at
    ``outlines`` instants (fixed frame)."""
    from matplotlib.collections import LineCollection

    fig, ax = _axes(ax, figsize=(6.5, 5))
    d = traj.pose[:, :2]
    t = traj.t
    seg = np.stack([d[:-1], d[1:]], axis=1)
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
    fig.colorbar(lc, ax=ax, label="t")
    ax.set_title(title or "path of the body frame and body outlines")
    ax.legend(loc="best", fontsize=8)
    return fig


def plot_stroke(traj: Trajectory, dims: tuple[int, int] = (0, 1), ax: Any = None) -> Any:
    """The stroke in the plane ``dims`` of shape space, coloured by time."""
    fig, ax = _axes(ax, figsize=(4.5, 4.5))
    s = traj.shape
    sc = ax.scatter(s[:, dims[0]], s[:, dims[1]], c=traj.t, s=6, cmap="viridis")
    ax.plot(s[:, dims[0]], s[:, dims[1]], color="0.6", lw=0.6, zorder=0)
    ax.set_xlabel(f"$s_{dims[0] + 1}$")
    ax.set_ylabel(f"$s_{dims[1] + 1}$")
    ax.set_aspect("equal", adjustable="datalim")
    fig.colorbar(sc, ax=ax, label="t")
    ax.set_title("stroke in shape space")
    return fig


def plot_invariants(traj: Trajectory, ax: Any = None) -> Any:
    """Body-frame impulse and the drift of the spatial and angular impulses versus time."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.5, 5), sharex=True)
    else:
        fig, a1, a2 = ax[0].figure, ax[0], ax[1]
    for i in range(3):
        a1.plot(traj.t, traj.impulse[:, i], label=f"$p_{i + 1}$")
    a1.set_ylabel("body-frame impulse")
    a1.legend(fontsize=8)
    sp, ang = traj.spatial_impulse, traj.angular_impulse
    drift_sp = np.linalg.norm(sp - sp[0], axis=1)
    drift_ang = np.abs(ang - ang[0])
    tiny = np.finfo(float).tiny
    a2.semilogy(traj.t, np.maximum(drift_sp, tiny), label="|spatial impulse drift|")
    a2.semilogy(traj.t, np.maximum(drift_ang, tiny), label="|angular impulse drift|")
    a2.set_xlabel("t")
    a2.set_ylabel("drift")
    a2.legend(fontsize=8)
    a1.set_title("impulse and conservation")
    return fig
