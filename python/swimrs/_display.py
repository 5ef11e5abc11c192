"""How results show in a terminal and a notebook: one concise line for ``__repr__``
(:func:`repr_line`) and a small HTML table for Jupyter's ``_repr_html_`` (:func:`summary_html`),
both built from ``(name, value)`` rows whose values :func:`short` renders compactly — an array
as its shape and a few numbers, never its whole contents.

Usage, for a result class::

    def _rows(self):
        return [("error", self.error), ("gait", self.gait)]

    def __repr__(self):
        return repr_line("Plan", self._rows())

    def _repr_html_(self):
        return summary_html("Plan", [(k, short(v)) for k, v in self._rows()])
"""

from __future__ import annotations

import html
from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["MAX_REPR", "repr_line", "short", "summary_html"]

#: Longest ``__repr__`` :func:`repr_line` returns (longer ones are cut with ``...``).
MAX_REPR = 240
#: Entries an array shows in full (a longer one shows its shape and its first few entries).
FULL_ENTRIES = 6
#: Entries a long array shows after its shape.
HEAD_ENTRIES = 3


def _number(x: Any) -> str:
    if isinstance(x, (bool, np.bool_)):
        return str(bool(x))
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if isinstance(x, (complex, np.complexfloating)):
        z = complex(x)
        return f"{z.real:.6g}{z.imag:+.6g}j"
    return f"{float(x):.6g}"


def short(value: Any, limit: int = 60) -> str:
    """A compact rendering of ``value`` for a summary.

    Numbers to six significant digits; a numeric array (or list, tuple) of at most
    :data:`FULL_ENTRIES` entries in full, ``[0.01, -0.005, 0.01]``, a longer one as its shape
    and its first entries, ``(201, 3) array [0, 0, 0, ...]``; strings as they are; anything
    else as its ``repr``; every result cut to ``limit`` characters.

    Parameters
    ----------
    value : object
    limit : int
        Longest result (at least 4).

    Returns
    -------
    str

    Example
    -------
    >>> import numpy as np
    >>> from swimrs._display import short
    >>> short(np.pi), short([1.0, 2.5]), short(np.zeros((201, 3)))
    ('3.14159', '[1, 2.5]', '(201, 3) array [0, 0, 0, ...]')
    """
    if value is None or isinstance(value, str):
        text = str(value)
    elif isinstance(value, (bool, int, float, complex, np.number, np.bool_)):
        text = _number(value)
    elif isinstance(value, (np.ndarray, list, tuple)):
        text = _array(value)
    else:
        text = repr(value)
    return text if len(text) <= limit else text[: max(limit, 4) - 3] + "..."


def _array(value: Any) -> str:
    try:
        a = np.asarray(value)
    except (ValueError, TypeError):
        return repr(value)
    if a.dtype.kind not in "biufc":
        return repr(value)
    if a.size <= FULL_ENTRIES and a.ndim <= 1:
        return "[" + ", ".join(_number(x) for x in a.ravel()) + "]"
    shape = "(" + ", ".join(str(k) for k in a.shape) + ("," if a.ndim == 1 else "") + ")"
    head = ", ".join(_number(x) for x in a.ravel()[:HEAD_ENTRIES])
    more = ", ..." if a.size > HEAD_ENTRIES else ""
    return f"{shape} array [{head}{more}]"


def repr_line(name: str, rows: Sequence[tuple[str, Any]], limit: int = MAX_REPR) -> str:
    """``name(key=value, ...)`` on one line, each value through :func:`short`, cut to
    ``limit`` characters.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs._display import repr_line
    >>> repr_line("Plan", [("error", 1e-12), ("history", np.ones(50))])
    'Plan(error=1e-12, history=(50,) array [1, 1, 1, ...])'
    """
    text = f"{name}(" + ", ".join(f"{k}={short(v)}" for k, v in rows) + ")"
    return text if len(text) <= limit else text[: limit - 4] + "...)"


def summary_html(title: str, rows: Sequence[tuple[str, str]]) -> str:
    """A small HTML table for Jupyter: ``title`` in bold, then one row per ``(name, value)``
    pair; every text is HTML-escaped (values are strings: render them with :func:`short`).

    Example
    -------
    >>> from swimrs._display import summary_html
    >>> print(summary_html("Plan", [("error", "<1e-9")]))
    <table><caption style="text-align:left"><b>Plan</b></caption>
    <tr><th style="text-align:left">error</th><td style="text-align:left">&lt;1e-9</td></tr>
    </table>
    """
    cells = "".join(
        f'<tr><th style="text-align:left">{html.escape(str(k))}</th>'
        f'<td style="text-align:left">{html.escape(str(v))}</td></tr>\n'
        for k, v in rows
    )
    head = f'<table><caption style="text-align:left"><b>{html.escape(title)}</b></caption>\n'
    return head + cells + "</table>"
