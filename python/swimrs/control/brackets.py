"""Lie brackets of the control fields and the rank of the bracket distribution at a state
(see :mod:`swimrs.control` for the rank tolerance)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray

from .. import _arrays
from .._progress import progress_bar
from ..model import Model
from .fields import MAX_NESTING, System, check_depth, check_state, check_tol, strong_algebra, system
from .symbolic import SymbolicSystem, lie_bracket_sympy

if TYPE_CHECKING:
    pass

#: What the control functions take: a swimmer model or a symbolic control-affine system.
ControlModel = Model | SymbolicSystem


def word_names(sysm: System, depth: int, strong: bool = True) -> tuple[list[str], list[int]]:
    words, level = sysm.core.words(depth, strong)
    names: list[str] = []
    for left, right in words:
        if left < 0:
            names.append(sysm.field_names[right])
        else:
            names.append(f"[{sysm.field_names[left]},{names[right]}]")
    return names, level


def parse_word(word: str, names: list[str]) -> list[tuple[int, int]]:
    """A bracket word such as ``"[[g1,g2],[f,g3]]"`` as a list of entries ``(-1, field)`` or
    ``(a, b)`` (``[entry a, entry b]``), the word last, shared sub-words once; words nest at most
    :data:`MAX_NESTING` deep.

    Example
    -------
    >>> from swimrs import control
    >>> control.parse_word('[g1,[f,g2]]', ['f', 'g1', 'g2'])
    [(-1, 1), (-1, 0), (-1, 2), (1, 2), (0, 3)]
    """
    if not isinstance(word, str):
        raise _arrays.InputError(f"word must be a string such as '[g1,g2]', got {word!r}")
    if not isinstance(names, (list, tuple)) or not all(isinstance(x, str) for x in names):
        raise _arrays.InputError(f"names must be a list of field names, got {names!r}")
    names = list(names)
    text = word.replace(" ", "")
    deepest = max(_running_depth(text), default=0)
    if deepest > MAX_NESTING:
        raise _arrays.InputError(
            f"bracket word nests {deepest} deep, above the limit of {MAX_NESTING} "
            "(no model has exact derivatives that deep)"
        )
    entries: list[tuple[int, int]] = []
    index: dict[str, int] = {}
    pos = 0

    def fail(why: str) -> _arrays.InputError:
        return _arrays.InputError(
            f"bad bracket word {word!r} ({why}); words are field names {names} or [word,word]"
        )

    def parse() -> tuple[int, str]:
        nonlocal pos
        if text.startswith("[", pos):
            pos += 1
            a, sa = parse()
            if not text.startswith(",", pos):
                raise fail(f"',' expected at {pos}")
            pos += 1
            b, sb = parse()
            if not text.startswith("]", pos):
                raise fail(f"']' expected at {pos}")
            pos += 1
            key, entry = f"[{sa},{sb}]", (a, b)
        else:
            end = pos
            while end < len(text) and text[end] not in "[],":
                end += 1
            key = text[pos:end]
            if key not in names:
                raise fail(f"unknown field {key!r}")
            pos, entry = end, (-1, names.index(key))
        if key not in index:
            index[key] = len(entries)
            entries.append(entry)
        return index[key], key

    parse()
    if pos != len(text):
        raise fail(f"unexpected text at {pos}")
    return entries


def _running_depth(text: str) -> list[int]:
    """The bracket nesting depth after each character of ``text``."""
    out, d = [], 0
    for c in text:
        d += (c == "[") - (c == "]")
        out.append(d)
    return out


def lie_bracket_words_sympy(
    fields: dict[str, sp.Matrix], states: list[sp.Symbol], words: list[str]
) -> dict[str, sp.Matrix]:
    """Exact brackets of any words over named sympy fields (``{"f": ..., "g1": ...}``), with
    shared sub-words computed once.

    Example
    -------
    >>> import sympy as sp
    >>> from swimrs import control
    >>> x, y, th = sp.symbols('x y theta')
    >>> fields = {'g1': sp.Matrix([sp.cos(th), sp.sin(th), 0]), 'g2': sp.Matrix([0, 0, 1])}
    >>> out = control.lie_bracket_words_sympy(fields, [x, y, th], ['[g1,g2]'])
    >>> out['[g1,g2]'].T
    Matrix([[sin(theta), -cos(theta), 0]])
    """
    names = list(fields)
    out: dict[str, sp.Matrix] = {}
    for word in words:
        vals: list[sp.Matrix] = []
        for a, b in parse_word(word, names):
            vals.append(fields[names[b]] if a < 0 else lie_bracket_sympy(vals[a], vals[b], states))
        out[word] = vals[-1]
    return out


def lie_bracket(
    model: ControlModel, q: ArrayLike, word: str, impulse: str = "free"
) -> NDArray[np.float64]:
    """The value at ``q`` of any bracket word over the fields, e.g. ``"[[g1,g2],[g1,g3]]"`` or
    ``"[f,[g1,g2]]"``, with exact Jacobians; ``(dim,)``.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import control, paper
    >>> cf = paper.ClosedFormModel()
    >>> q = np.array([0.1, -0.2, 0.4, 0.5, 0.2, -0.3, 0.3, 0.1, -0.2])  # (d1, d2, theta, p, s)
    >>> v = control.lie_bracket(cf, q, '[g1,g2]')
    >>> v.shape
    (9,)
    >>> bool(np.allclose(v, -control.lie_bracket(cf, q, '[g2,g1]')))
    True
    """
    sysm = system(model, impulse)
    entries = parse_word(word, sysm.field_names)
    return np.asarray(sysm.core.word_values(check_state(sysm, q), entries)[-1], dtype=np.float64)


def lie_brackets(
    model: ControlModel,
    q: ArrayLike,
    depth: int = 1,
    impulse: str = "free",
    algebra: str = "strong",
) -> dict[str, NDArray[np.float64]]:
    r"""Every bracket word of depth ``<= depth`` at ``q``, by name (``"g1"``, ``"[g1,g2]"``,
    ``"[f,[g1,g2]]"``), each a ``(dim,)`` array; exact Jacobians (see the module notes).
    ``algebra="controls"`` leaves the drift out (the Lie algebra of :math:`g_1, \dots, g_n`
    alone, the object of theorem drift_not_zero).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import control, paper
    >>> cf = paper.ClosedFormModel()
    >>> q = np.array([0.1, -0.2, 0.4, 0.5, 0.2, -0.3, 0.3, 0.1, -0.2])  # (d1, d2, theta, p, s)
    >>> b = control.lie_brackets(cf, np.r_[q[:3], q[6:]], depth=1, impulse='zero')
    >>> list(b)
    ['g1', 'g2', 'g3', '[g1,g2]', '[g1,g3]', '[g2,g3]']
    """
    sysm = system(model, impulse)
    d, strong = check_depth(depth, sysm), strong_algebra(algebra)
    vals = sysm.core.brackets(check_state(sysm, q), d, strong)
    names, _ = word_names(sysm, d, strong)
    return dict(zip(names, vals, strict=True))


def lie_brackets_sympy(
    model: ControlModel, depth: int = 1, impulse: str = "free", algebra: str = "strong"
) -> dict[str, sp.Matrix]:
    """The same words as :func:`lie_brackets`, exactly in sympy (a :class:`SymbolicSystem`, or
    a :class:`swimrs.paper.ClosedFormModel` with ``M``, ``rho``, ``eps`` as symbols).

    Example
    -------
    >>> from swimrs import control, paper
    >>> b = control.lie_brackets_sympy(paper.ClosedFormModel(), depth=1, impulse='zero')
    >>> list(b)
    ['g1', 'g2', 'g3', '[g1,g2]', '[g1,g3]', '[g2,g3]']
    >>> b['g1'].shape
    (6, 1)
    """
    if isinstance(model, SymbolicSystem):
        sysm = model
    elif isinstance(model, Model) and callable(getattr(model, "control_system", None)):
        # a model with exact symbolic fields (the paper's closed form)
        exact: Any = model
        sysm = exact.control_system(impulse, symbolic=True)
    else:
        raise _arrays.InputError("symbolic brackets need a ClosedFormModel or a SymbolicSystem")
    d = _arrays.integer(depth, "depth")
    if d < 1:
        raise _arrays.InputError(f"depth={d} must be >= 1")
    left = 1 if sysm.has_drift and not strong_algebra(algebra) else 0
    fields = sysm.fields
    fn = (["f"] if sysm.has_drift else []) + [f"g{i + 1}" for i in range(sysm.n_controls)]
    out: dict[str, sp.Matrix] = {}
    level = [(fn[k], fields[k]) for k in range(int(sysm.has_drift), len(fields))]
    out.update(level)
    first = int(sysm.has_drift)
    for lev in range(1, d + 1):
        nxt = []
        for wname, w in level:
            for x in range(left, len(fields)):
                if lev == 1 and x >= first and fn.index(wname) <= x:
                    continue
                name = f"[{fn[x]},{wname}]"
                nxt.append((name, lie_bracket_sympy(fields[x], w, sysm.states)))
        out.update(nxt)
        level = nxt
    return out


@dataclass
class LieRank:
    """The rank of the bracket distribution at a state (see :func:`lie_rank`).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import control, paper
    >>> cf = paper.ClosedFormModel()
    >>> q = np.array([0.1, -0.2, 0.4, 0.5, 0.2, -0.3, 0.3, 0.1, -0.2])  # (d1, d2, theta, p, s)
    >>> r = control.lie_rank(cf, q, depth=2, impulse='free')
    >>> r.rank, r.dim, r.conserved
    (6, 9, ['P_x', 'P_y', 'L'])
    """

    rank: int
    dim: int
    depth: int
    impulse: str
    algebra: str
    singular_values: NDArray[np.float64]
    tol: float
    spanning_words: list[str]
    words: list[str]
    column_norms: NDArray[np.float64]
    annihilator: NDArray[np.float64]
    conserved: list[str] = field(default_factory=list)
    explanation: str = ""

    @property
    def full(self) -> bool:
        """Whether the rank condition holds (rank = dim)."""
        return self.rank == self.dim

    @property
    def deficiency(self) -> int:
        """``dim - rank``."""
        return self.dim - self.rank


def _explain(sysm: System, q: NDArray[np.float64], null: NDArray[np.float64]) -> list[str]:
    """Known invariants whose gradients lie in the annihilator ``null`` (columns)."""
    found = []
    for name, grad in sysm.invariants.items():
        g = grad(q)
        n = np.linalg.norm(g)
        if n == 0:
            continue
        g = g / n
        resid = g - null @ (null.T @ g) if null.size else g
        if np.linalg.norm(resid) < 1e-6:
            found.append(name)
    return found


def lie_rank(
    model: ControlModel,
    q: ArrayLike,
    depth: int = 2,
    impulse: str = "zero",
    tol: float | None = None,
    algebra: str = "strong",
) -> LieRank:
    r"""Dimension of the bracket distribution at ``q`` (the Lie algebra rank condition,
    proposition driftless_controllability; the strong accessibility rank condition with
    ``impulse="free"``).

    Parameters
    ----------
    model : Swimmer, paper.ClosedFormModel or SymbolicSystem
    q : (dim,) float array
        State (see :func:`vector_fields`).
    depth : int
        Brackets of up to ``depth + 1`` fields; ``1 <= depth <= 7``.
    impulse : {"zero", "free"}
        Ignored for a :class:`SymbolicSystem`.
    tol : float, optional
        Relative singular-value threshold on the unit-column matrix (default ``1e-8``).
    algebra : {"strong", "controls"}
        With a drift: ``"strong"`` (default) includes brackets with ``f``; ``"controls"`` is the
        Lie algebra of :math:`g_1, \dots, g_n` alone (theorem drift_not_zero).

    Returns
    -------
    LieRank
        ``rank``, ``singular_values`` (dim, descending), the ``tol`` used, ``spanning_words``
        (a greedy spanning subset, in word order), ``annihilator`` (dim, dim - rank; the
        directions no bracket reaches), ``conserved`` (known invariants whose gradients
        annihilate every bracket) and an ``explanation`` of any deficiency.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import control, paper
    >>> cf = paper.ClosedFormModel()
    >>> q = np.array([0.1, -0.2, 0.4, 0.5, 0.2, -0.3, 0.3, 0.1, -0.2])  # (d1, d2, theta, p, s)
    >>> r = control.lie_rank(cf, np.r_[q[:3], q[6:]], depth=1, impulse='zero')
    >>> r.rank, r.dim
    (6, 6)
    """
    sysm = system(model, impulse)
    d, t, strong = check_depth(depth, sysm), check_tol(tol), strong_algebra(algebra)
    x = check_state(sysm, q)
    rank, sv, span, norms, vals = sysm.core.rank(x, d, t, strong)
    names, _ = word_names(sysm, d, strong)
    norms = np.asarray(norms)
    keep = norms > 1e-12 * norms.max() if norms.max() > 0 else norms > 0
    dim = len(sysm.names)
    if keep.any():
        u, _, _ = np.linalg.svd((vals[keep] / norms[keep, None]).T)
        null = u[:, rank:]
    else:
        null = np.eye(dim)
    conserved = _explain(sysm, x, null) if rank < dim else []
    if rank == dim:
        why = "full rank"
    elif conserved and len(conserved) == dim - rank:
        why = (
            f"rank {rank} = {dim} - {dim - rank}: the gradients of the conserved "
            f"{', '.join(conserved)} annihilate every bracket, so every motion stays on their "
            "common level set"
        )
    elif conserved:
        why = (
            f"rank {rank}: {', '.join(conserved)} are conserved and account for "
            f"{len(conserved)} of the {dim - rank} missing directions"
        )
    else:
        why = (
            f"rank {rank} < {dim}; no known conserved quantity explains it (a singular state, "
            "too small a depth, or an invariant the model does not declare)"
        )
    return LieRank(
        rank=int(rank),
        dim=dim,
        depth=d,
        impulse=impulse,
        algebra=algebra,
        singular_values=np.asarray(sv),
        tol=t,
        spanning_words=[names[i] for i in span],
        words=names,
        column_norms=norms,
        annihilator=null,
        conserved=conserved,
        explanation=why,
    )


def lie_ranks(
    model: ControlModel,
    states: ArrayLike,
    depth: int = 2,
    impulse: str = "zero",
    tol: float | None = None,
    algebra: str = "strong",
    progress: bool | None = None,
) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Ranks at many given states (a batch of :func:`lie_rank`, in Rust, GIL released).

    Parameters
    ----------
    states : (k, dim) float array
    depth, impulse, tol, algebra
        As in :func:`lie_rank`.

    Returns
    -------
    ranks : (k,) int array
    singular_values : (k, dim) float array
        Of the unit-column bracket matrix, descending.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import control, paper
    >>> cf = paper.ClosedFormModel()
    >>> q = np.array([0.1, -0.2, 0.4, 0.5, 0.2, -0.3, 0.3, 0.1, -0.2])  # (d1, d2, theta, p, s)
    >>> states = np.tile(np.r_[q[:3], q[6:]], (4, 1))
    >>> ranks, sv = control.lie_ranks(cf, states, depth=1, impulse='zero', progress=False)
    >>> ranks.tolist(), sv.shape
    ([6, 6, 6, 6], (4, 6))
    """
    sysm = system(model, impulse)
    d, t, strong = check_depth(depth, sysm), check_tol(tol), strong_algebra(algebra)
    q = _arrays.real_array(states, "states", (2,))
    dim = len(sysm.names)
    if q.shape[1] != dim:
        raise _arrays.InputError(f"states must have {dim} columns, got shape {q.shape}")
    bar, update = progress_bar(len(q), progress, len(q) >= 10_000, "ranks", "state")
    try:
        rows = sysm.core.ranks(q, d, t, update, strong)
    finally:
        if bar is not None:
            bar.close()
    return rows[:, dim].astype(np.int64), rows[:, dim + 1 :].copy()
