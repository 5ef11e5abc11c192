"""Checks every figure of the package passes (tests/test_plotting_visual.py): its artist tree
(titled, labelled, non-empty panels; nothing outside the figure; titles in words, with no
dict reprs and no negative zeros; mapped colours explained by a colour bar) and its rendered
image (no blank panel)."""

from __future__ import annotations

import re

import numpy as np

#: A number written as a negative zero: "-0", "-0.000", "-0.000e+00" (not "-0.79").
NEGATIVE_ZERO = re.compile(r"(?<![\w.])-0(?:\.0*)?(?:e[+-]?\d+)?(?![\d.])")
#: Math text, whose braces are LaTeX groups, not reprs.
MATH = re.compile(r"\$[^$]*\$")
#: Pixels of an axes' edge left out of its blank-panel check (the frame and the ticks).
EDGE = 4
#: Least standard deviation of an axes' grey levels (0..1) in a panel that shows something.
MIN_STD = 0.02


def panels(fig):
    """The axes of a figure that draw data (colour bars left out, insets included)."""
    out = []
    for ax in fig.axes:
        if ax.get_label() == "<colorbar>":
            continue
        out.append(ax)
        out.extend(ax.child_axes)
    return out


def colorbars(fig):
    return [ax for ax in fig.axes if ax.get_label() == "<colorbar>"]


def texts(fig):
    """The visible, non-empty words of the figure: titles, axis labels, texts, legends."""
    found = list(fig.texts)
    for ax in fig.axes + [c for a in fig.axes for c in a.child_axes]:
        found += [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label]
        found += list(ax.texts)
        if ax.get_legend() is not None:
            found += list(ax.get_legend().get_texts())
    return [t for t in found if t.get_visible() and t.get_text().strip()]


def word_problems(text: str) -> list[str]:
    """What is wrong with a title or label: braces outside math text (a repr), a negative
    zero, a raw identifier (``euclidean_energy``)."""
    plain = MATH.sub("", text)
    found = []
    if "{" in plain or "}" in plain:
        found.append(f"braces outside math text in {text!r}")
    if NEGATIVE_ZERO.search(text):
        found.append(f"a negative zero in {text!r}")
    if re.search(r"\b[a-z]+_[a-z]+\b", plain):
        found.append(f"a raw identifier in {text!r}")
    return found


def has_data(ax) -> bool:
    """Whether the axes draws something: a line with points, a collection, an image, a patch
    or a text of its own."""
    lines = [ln for ln in ax.lines if len(np.atleast_1d(ln.get_xdata()))]
    return bool(lines or ax.collections or ax.images or ax.patches or ax.texts)


def agg(fig):
    """The figure's canvas, an Agg one (a figure closed in pyplot keeps a bare canvas, which
    prints, as Jupyter does, but does not draw)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    return fig.canvas


def check_artists(fig) -> None:
    """The artist-tree checks; raises AssertionError with every problem found."""
    agg(fig).draw()
    renderer = fig.canvas.get_renderer()
    box = fig.bbox
    problems = []
    for ax in panels(fig):
        name = ax.get_title() or ax.get_xlabel() or repr(ax)
        if not (ax.get_title() or (ax.get_xlabel() and ax.get_ylabel())):
            problems.append(f"an axes without a title or axis labels: {name!r}")
        if not has_data(ax):
            problems.append(f"an axes without data: {name!r}")
    for ax in fig.axes + [c for a in fig.axes for c in a.child_axes]:
        tight = ax.get_tightbbox(renderer)
        if tight is not None and not _inside(tight, box):
            problems.append(f"an axes reaches outside the figure: {ax.get_title()!r} {tight}")
    for t in texts(fig):
        ext = t.get_window_extent(renderer)
        if not _inside(ext, box):
            problems.append(f"a text outside the figure: {t.get_text()!r}")
    for ax in panels(fig):
        for text in (ax.get_title(), ax.get_xlabel(), ax.get_ylabel()):
            problems.extend(word_problems(text))
    suptitle = getattr(fig, "_suptitle", None)
    if suptitle is not None:
        problems.extend(word_problems(suptitle.get_text()))
    if _mapped(fig) and not colorbars(fig):
        problems.append("colours mapped from data without a colour bar")
    assert not problems, "\n".join(problems)


def _inside(ext, box, slack: float = 1.0) -> bool:
    return (
        ext.x0 >= box.x0 - slack
        and ext.y0 >= box.y0 - slack
        and ext.x1 <= box.x1 + slack
        and ext.y1 <= box.y1 + slack
    )


def _mapped(fig) -> bool:
    """Whether some collection colours its elements by data (a non-constant array)."""
    for ax in panels(fig):
        for c in ax.collections:
            a = c.get_array()
            if a is None:
                continue
            a = np.ma.masked_invalid(np.ma.asarray(a, dtype=float)).compressed()
            if a.size > 1 and np.ptp(a) > 1e-9 * np.abs(a).max():  # not constant to rounding
                return True
    return False


def image(fig):
    """The figure rendered by Agg: a ``(h, w)`` grey-level array in 0..1."""
    agg(fig).draw()
    rgba = np.asarray(fig.canvas.buffer_rgba(), dtype=float)[..., :3] / 255
    return rgba.mean(axis=2)


def blank_panels(fig) -> list[str]:
    """The panels whose pixels (inside the frame) are all but uniform."""
    grey = image(fig)
    h = grey.shape[0]
    blank = []
    for ax in panels(fig):
        b = ax.bbox
        rows = slice(int(h - b.y1) + EDGE, int(h - b.y0) - EDGE)
        cols = slice(int(b.x0) + EDGE, int(b.x1) - EDGE)
        region = grey[rows, cols]
        if region.size == 0 or region.std() < MIN_STD:
            blank.append(ax.get_title() or ax.get_xlabel() or repr(ax))
    return blank


def check_figure(fig) -> None:
    """Both checks: the artist tree and no blank panel."""
    check_artists(fig)
    blank = blank_panels(fig)
    assert not blank, f"blank panels: {blank}"
