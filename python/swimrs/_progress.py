"""The one tqdm helper behind every progress bar (batches, ensembles, long simulations)."""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any

from . import _arrays


def progress_bar(
    total: float, progress: bool | None, auto: bool, desc: str, unit: str, delay: float = 0.0
) -> tuple[Any, Callable[[Any, Any], None] | None]:
    """A tqdm bar and the callback ``(done, total)`` the core calls, or ``(None, None)``.

    ``progress=None`` shows the bar when ``auto`` holds and standard error is a terminal.
    """
    show = _arrays.boolean(progress, "progress", allow_none=True)
    if show is None:
        show = auto and sys.stderr.isatty()
    if not show:
        return None, None
    from tqdm.auto import tqdm

    bar = tqdm(total=total, desc=desc, unit=unit, delay=delay)

    def update(done: Any, _total: Any) -> None:
        bar.update(done - bar.n)

    return bar, update
