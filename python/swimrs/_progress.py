"""The one tqdm helper behind every progress bar (batches, ensembles, long simulations, the
design functions' iterations).

Where a bar goes: in a Jupyter kernel a notebook widget when ipywidgets is installed, else
tqdm's plain text bar (which the notebook shows as cell output; tqdm.auto would warn
"IProgress not found" instead); elsewhere the text bar on standard error. ``progress=None``
shows it on a terminal or in a Jupyter kernel.
"""

from __future__ import annotations

import importlib.util
import sys
from collections.abc import Callable
from typing import Any, TypeVar

from . import _arrays

R = TypeVar("R")


def in_notebook() -> bool:
    """Whether this process is a Jupyter kernel (IPython's kernel shell is running; IPython
    is never imported here)."""
    ipython = sys.modules.get("IPython")
    get = getattr(ipython, "get_ipython", None)
    shell = get() if callable(get) else None
    return shell is not None and getattr(shell, "kernel", None) is not None


def has_widgets() -> bool:
    """Whether ipywidgets, which tqdm's notebook bar draws with, can be imported."""
    return importlib.util.find_spec("ipywidgets") is not None


def interactive() -> bool:
    """Whether someone watches: standard error is a terminal, or this is a Jupyter kernel."""
    isatty = getattr(sys.stderr, "isatty", None)
    return bool(callable(isatty) and isatty()) or in_notebook()


def bar_class() -> Any:
    """tqdm's notebook bar in a Jupyter kernel with ipywidgets, its plain bar otherwise."""
    if in_notebook() and has_widgets():
        from tqdm.notebook import tqdm as notebook_bar

        return notebook_bar
    from tqdm.std import tqdm as text_bar

    return text_bar


def progress_bar(
    total: float | None,
    progress: bool | None,
    auto: bool,
    desc: str,
    unit: str,
    quiet_delay: float = 0.0,
) -> tuple[Any, Callable[[Any, Any], None] | None]:
    """A tqdm bar and the callback ``(done, total)`` the core calls, or ``(None, None)``.

    ``progress=None`` shows the bar when ``auto`` holds and :func:`interactive` does, after
    ``quiet_delay`` seconds (short work stays quiet); ``progress=True`` shows it at once;
    ``total=None`` counts without an end (iterations of an optimiser).
    """
    asked = _arrays.boolean(progress, "progress", allow_none=True)
    show = auto and interactive() if asked is None else asked
    if not show:
        return None, None
    delay = quiet_delay if asked is None else 0.0
    bar = bar_class()(total=total, desc=desc, unit=unit, delay=delay)

    def update(done: Any, _total: Any) -> None:
        bar.update(done - bar.n)

    return bar, update


def with_progress(
    work: Callable[[Callable[[Any, Any], None] | None], R],
    total: int,
    progress: bool | None,
    auto: bool,
    desc: str,
    unit: str = "shape",
) -> R:
    """``work(callback)`` under the bar of :func:`progress_bar`, closed however it ends."""
    bar, cb = progress_bar(total, progress, auto, desc, unit)
    try:
        return work(cb)
    finally:
        if bar is not None:
            bar.close()
