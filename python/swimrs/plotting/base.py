"""What every figure of :mod:`swimrs.plotting` starts from: its axes and its figure, and the
words its titles are made of (the model, the stroke, the impulse, numbers without ``-0``)."""

from __future__ import annotations

import re
from typing import Any

import numpy as np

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


def check_instance(x: Any, cls: type, name: str) -> Any:
    """``x`` if it is a ``cls``, else ``InputError`` naming ``name`` and what it got."""
    if not isinstance(x, cls):
        raise InputError(f"{name} must be a {cls.__name__}, got {describe(x)}")
    return x


def check_title(title: Any) -> str | None:
    """A figure's title: a str or None."""
    if title is not None and not isinstance(title, str):
        raise InputError(f"title must be a str or None, got {describe(title)}")
    return title


def inline_backend() -> bool:
    """Whether pyplot draws into a Jupyter kernel's output (the inline backend)."""
    import matplotlib

    return "inline" in matplotlib.get_backend().lower()


def subplots(*args: Any, **kw: Any) -> tuple[Figure, Any]:
    """``plt.subplots`` for every figure of the package. Under Jupyter's inline backend the
    figure is taken out of pyplot's registry: the inline backend shows every registered figure
    at the end of a cell, and IPython shows the returned figure, so a plotting call as a cell's
    last expression would show it twice. Elsewhere (scripts, ``plt.show()``, sphinx-gallery)
    the figure stays registered."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(*args, **kw)
    if inline_backend():
        plt.close(fig)
    return fig, ax


def new_axes(ax: Any, **fig_kw: Any) -> tuple[Figure, Any]:
    """``ax`` and its figure, or a new figure with one axes (:func:`subplots`, laid out so
    that every label stays inside it)."""
    ax = check_axes(ax)
    if ax is None:
        return subplots(**{"constrained_layout": True, **fig_kw})
    return figure_of(ax), ax


def figure_of(ax: Any) -> Figure:
    """The top-level figure of an axes."""
    fig = ax.get_figure(root=True) if hasattr(ax, "get_figure") else ax.figure
    out: Figure = fig
    return out


def num(v: float, scale: float = 0.0, digits: int = 3) -> str:
    """``v`` to ``digits`` significant digits for a title: 0 (never ``-0``) when it is zero or
    rounding beside ``scale`` (below ``1e-12 scale``)."""
    v = float(v)
    if v == 0 or abs(v) < 1e-12 * abs(scale):
        return "0"
    return f"{v:.{digits}g}"


def triple(v: Any, digits: int = 3) -> str:
    """``(a, b, c)`` for a title, rounding beside the largest entry written as 0."""
    v = np.asarray(v, dtype=float)
    scale = float(np.abs(v).max()) if v.size else 0.0
    return "(" + ", ".join(num(x, scale, digits) for x in v) + ")"


def model_words(model: Any) -> str:
    """The model in words: its ``label`` (``"the full model"``), and whether it keeps the
    paper's printed fields."""
    label = str(getattr(model, "label", type(model).__name__))
    if getattr(model, "printed", False):
        label += " (printed fields)"
    return label


def plane_words(plane: Any) -> str:
    """A plane of shape space in math text: ``(s_1, s_2)``."""
    i, j = (int(k) for k in plane)
    return f"$(s_{i + 1}, s_{j + 1})$"


def stroke_words(gait: Any) -> str:
    """The stroke in words: a circle or ellipse with its plane and radius, a Fourier stroke
    with its number of harmonics, or its period."""
    if gait is None:
        return "a stroke"
    plane = getattr(gait, "plane", None)
    radii = getattr(gait, "radii", None)
    if plane is not None and radii is not None:
        a, b = radii
        if a == b:
            return f"circular stroke of radius {num(a)} in {plane_words(plane)}"
        return f"elliptic stroke, semi-axes {num(a)} and {num(b)}, in {plane_words(plane)}"
    cos = getattr(gait, "cos", None)
    if cos is not None:
        return f"Fourier stroke of {len(cos)} harmonic{'s' if len(cos) != 1 else ''}"
    return type(gait).__name__


def impulse_words(p: Any) -> str:
    """The initial impulse in words: zero, or its body-frame components."""
    p = np.asarray(p, dtype=float)
    if not np.any(p):
        return "zero initial impulse"
    return f"initial impulse $p(0)$ = {triple(p)}"


#: Characters (as read, math markup left out) of a line of a title's words.
LINE = 52


def _shown(text: str) -> int:
    """The characters of ``text`` a reader sees: math markup (``$``, ``\\``, braces, ``_``,
    ``^``) left out."""
    return len(re.sub(r"[$\\{}_^]", "", text))


def lines(parts: Any) -> str:
    """Phrases joined by ", ", broken into lines of at most :data:`LINE` characters read, so
    that a title fits above a panel of the package's figures."""
    out: list[str] = []
    for part in parts:
        if out and _shown(out[-1]) + 2 + _shown(part) <= LINE:
            out[-1] += ", " + part
        else:
            out.append(part)
    return "\n".join(out)


def run_words(traj: Any, with_model: bool = True, first: str | None = None) -> str:
    """What a trajectory is, in words: its model (when it knows it and ``with_model``), its
    stroke (when it knows it) and its initial impulse, after ``first`` (a heading or the
    model's name), in lines that fit a title."""
    parts = [] if first is None else [first]
    model = getattr(traj, "model", None)
    if model is not None and with_model:
        parts.append(model_words(model))
    gait = getattr(traj, "gait", None)
    if gait is not None:
        parts.append(stroke_words(gait))
    parts.append(impulse_words(traj.impulse[0]))
    return lines(parts)
