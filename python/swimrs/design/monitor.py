"""Watching a design run: the ``progress=`` bar and the ``callback=`` of
:func:`~swimrs.design.plan` and :func:`~swimrs.design.optimize_gait`.

The callback follows SciPy's :func:`scipy.optimize.minimize` convention: after each iteration
it is called with one :class:`scipy.optimize.OptimizeResult` (``x`` the present unknowns,
``fun`` the present objective, plus the fields the design function documents), and raising
``StopIteration`` in it ends the run early: the function then returns the best result reached so
far, marked ``stopped=True``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from .. import _arrays
from .._progress import progress_bar

#: Seconds before a bar appears when ``progress=None`` (quick runs stay silent).
QUIET_SECONDS = 2.0


class Halt(Exception):
    """Raised out of a SciPy minimiser when the callback asked to stop."""


class Monitor:
    """The bar and the callback of one design run (use it as a context manager: the bar is
    closed on the way out).

    Parameters
    ----------
    progress : bool or None
        A tqdm bar over iterations (``None``: on a terminal or in a Jupyter kernel, after
        :data:`QUIET_SECONDS`).
    callback : callable or None
        ``callback(intermediate_result)``, see the module notes.
    desc : str
        The bar's label.
    """

    def __init__(self, progress: bool | None, callback: Any, desc: str) -> None:
        if callback is not None and not callable(callback):
            raise _arrays.InputError(
                f"callback must be callable (or None), got {_arrays.describe(callback)}"
            )
        self.callback: Callable[[Any], object] | None = callback
        self.bar, _ = progress_bar(None, progress, True, desc, "it", quiet_delay=QUIET_SECONDS)
        self.nit = 0
        self.stopped = False

    @property
    def active(self) -> bool:
        """Whether anyone listens (a bar or a callback)."""
        return self.bar is not None or self.callback is not None

    def report(self, note: str, **fields: Any) -> bool:
        """One iteration done: advance the bar (``note`` as its postfix) and call the callback
        with ``OptimizeResult(nit=..., **fields)``; ``True`` once it raised ``StopIteration``."""
        self.nit += 1
        if self.bar is not None:
            self.bar.set_postfix_str(note, refresh=False)
            self.bar.update(1)
        if self.callback is not None and not self.stopped:
            from scipy.optimize import OptimizeResult

            try:
                self.callback(OptimizeResult(nit=self.nit, **fields))
            except StopIteration:
                self.stopped = True
        return self.stopped

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None

    def __enter__(self) -> Monitor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
