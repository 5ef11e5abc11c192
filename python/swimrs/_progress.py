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
from typing import Any

from . import _arrays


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
    delay: float = 0.0,
) -> tuple[Any, Callable[[Any, Any], None] | None]:
    """A tqdm bar and the callback ``(done, total)`` the core calls, or ``(None, None)``.

    ``progress=None`` shows the bar when ``auto`` holds and :func:`interactive` does;
    ``total=None`` counts without an end (iterations of an optimiser).
    """
    show = _arrays.boolean(progress, "progress", allow_none=True)
    if show is None:
        show = auto and interactive()
    if not show:
        return None, None
    bar = bar_class()(total=total, desc=desc, unit=unit, delay=delay)

    def update(done: Any, _total: Any) -> None:
        bar.update(done - bar.n)

    return bar, update
