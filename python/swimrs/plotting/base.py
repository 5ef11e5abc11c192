"""What every figure of :mod:`swimrs.plotting` starts from: its axes and its figure."""

from __future__ import annotations

from typing import Any

# matplotlib loads with swimrs.plotting (pyplot, which picks a backend, on the first figure):
# the modules that defer their import of plotting do so for this
from matplotlib.figure import Figure

from .._arrays import InputError, describe


def check_axes(ax: Any, count: int = 1) -> Any:
    """``ax`` itself when it is ``None``, a matplotlib ``Axes`` (``count == 1``) or a sequence
    of ``count`` of them; anything else is a :class:`swimrs.InputError` naming it."""
    from matplotlib.axes import Axes

    if ax is None:
        return ax
    if count == 1 and isinstance(ax, Axes):
        return ax
    if count > 1 and isinstance(ax, (list, tuple)) and len(ax) == count:
        if all(isinstance(a, Axes) for a in ax):
            return ax
    want = "a matplotlib Axes" if count == 1 else f"a sequence of {count} matplotlib Axes"
    raise InputError(f"ax must be None or {want}, got {describe(ax)}")


def new_axes(ax: Any, **fig_kw: Any) -> tuple[Figure, Any]:
    ax = check_axes(ax)
    if ax is None:
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(**fig_kw)
        return fig, ax
    return figure_of(ax), ax


def figure_of(ax: Any) -> Figure:
    """The top-level figure of an axes."""
    fig = ax.get_figure(root=True) if hasattr(ax, "get_figure") else ax.figure
    out: Figure = fig
    return out
