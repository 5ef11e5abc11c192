"""Controllability of the swimmer (the paper's Section 4): control vector fields, Lie brackets,
rank tests at a state and Monte Carlo rank scans.

The equations of motion (Ham_reconstr) are a control-affine system (eq. sist_non_lin_affine)
``q' = f(q) + sum_i g_i(q) u_i`` with controls ``u = s'``:

- ``impulse="free"``: state ``q = (d1, d2, theta, p1, p2, p3, s)`` of dimension ``6 + n``; the
  drift ``f`` is the motion at ``s' = 0`` (``xi = M_r^-1 p``), ``g_i`` the motion at
  ``s' = e_i`` without the drift (``xi = -A_i``). Ranks are those of the strong accessibility
  algebra (definition sad): ``g_j`` and every bracket ``[X_k, [..., [X_1, g_j]]]`` with
  ``X`` in ``{f, g_1..g_n}``.
- ``impulse="zero"``: the invariant set ``p = 0``; state ``(d1, d2, theta, s)`` of dimension
  ``3 + n``, driftless (eq. control_eq2), ranks of ``Lie{g_i}``.

Depth ``d`` takes every right-nested bracket of at most ``d + 1`` fields (depth 1 is the paper's
6 x 6 test). Brackets ``[X, Y] = DY X - DX Y`` are computed in Rust with exact Jacobians: the
fields are evaluated on truncated Taylor polynomials (for the full swimmer, from the exact
shape derivatives of ``A`` and ``M_r^-1``), so no finite differences enter. The sympy brackets
of :class:`SymbolicSystem` and of :class:`swimrs.paper.ClosedFormModel` are exact.

**Rank tolerance.** The bracket columns are scaled to unit length (a bracket of depth ``k``
carries ``eps^(2k+2)`` and the units of the state; the rank must not depend on them); columns
shorter than ``1e-12`` times the longest count as zero; the rank is the number of singular
values above ``tol * sigma_max``, default ``tol = 1e-8`` (the full model's fields carry
discretisation errors near ``1e-12``; a rank decision closer than that is not a decision).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray

from . import _arrays, _files
from ._progress import progress_bar
from ._symbolic import SymbolicSystem, lie_bracket_sympy
from .model import Model, impulse_free

if TYPE_CHECKING:
    import pandas

#: What the control functions take: a swimmer model or a symbolic control-affine system.
ControlModel = Model | SymbolicSystem

__all__ = [
    "LieRank",
    "ScanResult",
    "SymbolicSystem",
    "jacobians",
    "lie_bracket",
    "lie_bracket_sympy",
    "lie_bracket_words_sympy",
    "lie_brackets",
    "lie_brackets_sympy",
    "lie_rank",
    "lie_ranks",
    "parse_word",
    "rank_scan",
    "state_names",
    "system",
    "vector_fields",
]

DEFAULT_TOL = 1e-8
ALGEBRAS = ("strong", "controls")


#: Most shape parameters a control system may have (the shape families have at most 128).
MAX_PARAMS = 10_000
#: Deepest nesting of a bracket word :func:`parse_word` reads (models stop far earlier).
MAX_NESTING = 32


def _strong(algebra: str) -> bool:
    return _arrays.choice(algebra, "algebra", ALGEBRAS) == "strong"


def state_names(n: int, impulse: str = "free") -> list[str]:
    """Names of the state coordinates: ``d1 d2 theta [p1 p2 p3] s1..sn`` (``0 <= n <= 10000``).

    Example
    -------
    >>> from swimrs import control
    >>> control.state_names(3, impulse='free')
    ['d1', 'd2', 'theta', 'p1', 'p2', 'p3', 's1', 's2', 's3']
    >>> control.state_names(3, impulse='zero')
    ['d1', 'd2', 'theta', 's1', 's2', 's3']
    """
    k = _arrays.integer(n, "n", 0, MAX_PARAMS)
    rigid = ["d1", "d2", "theta"] + (["p1", "p2", "p3"] if impulse_free(impulse) else [])
    return rigid + [f"s{i + 1}" for i in range(k)]


@dataclass
class _System:
    core: Any
    names: list[str]
    field_names: list[str]
    invariants: dict[str, Any]  # name -> gradient(q) -> (dim,)


def _spatial_impulse_gradients() -> dict[str, Any]:
    """Gradients of the spatial impulse ``R(theta)(p1, p2)`` and angular impulse
    ``p3 + d x R(theta)(p1, p2)``, conserved by every field of Ham_reconstr."""

    def parts(q: NDArray[np.float64]) -> tuple[float, ...]:
        d1, d2, th, p1, p2 = q[:5]
        c, s = np.cos(th), np.sin(th)
        return d1, d2, c, s, c * p1 - s * p2, s * p1 + c * p2

    def gx(q: NDArray[np.float64]) -> NDArray[np.float64]:
        _, _, c, s, _, py = parts(q)
        g = np.zeros_like(q)
        g[2:5] = -py, c, -s
        return g

    def gy(q: NDArray[np.float64]) -> NDArray[np.float64]:
        _, _, c, s, px, _ = parts(q)
        g = np.zeros_like(q)
        g[2:5] = px, s, c
        return g

    def gl(q: NDArray[np.float64]) -> NDArray[np.float64]:
        d1, d2, c, s, px, py = parts(q)
        g = np.zeros_like(q)
        g[:6] = py, -px, d1 * px + d2 * py, d1 * s - d2 * c, d1 * c + d2 * s, 1.0
        return g

    return {"P_x": gx, "P_y": gy, "L": gl}


def _symbolic_invariants(sysm: SymbolicSystem) -> dict[str, Any]:
    """Numeric gradients of the declared invariants (lambdified once per system)."""
    cached: dict[str, Any] | None = sysm.__dict__.get("_invariant_gradients")
    if cached is not None:
        return cached
    q = sp.Matrix(sysm.states)
    out = {}
    for name, expr in sysm.invariants.items():
        grad = sp.lambdify([list(sysm.states)], sp.Matrix([expr]).jacobian(q), "numpy")
        out[name] = lambda x, g=grad: np.asarray(g(x), dtype=float).ravel()
    sysm.__dict__["_invariant_gradients"] = out
    return out


def system(model: ControlModel, impulse: str = "free") -> _System:
    """The compiled control system of ``model`` (a :class:`swimrs.model.Model`: a
    :class:`swimrs.Swimmer` or :class:`swimrs.paper.ClosedFormModel`; or a
    :class:`SymbolicSystem`).

    Example
    -------
    >>> from swimrs import control, paper
    >>> cf = paper.ClosedFormModel()
    >>> sysm = control.system(cf, impulse='free')
    >>> sysm.names, sysm.field_names
    (['d1', 'd2', 'theta', 'p1', 'p2', 'p3', 's1', 's2', 's3'], ['f', 'g1', 'g2', 'g3'])
    """
    if isinstance(model, SymbolicSystem):
        names = [str(s) for s in model.states]
        fn = (["f"] if model.has_drift else []) + [f"g{i + 1}" for i in range(model.n_controls)]
        return _System(model.core(), names, fn, _symbolic_invariants(model))
    free = impulse_free(impulse)
    if not isinstance(model, Model):
        raise _arrays.InputError(
            f"model must be a Swimmer, a paper.ClosedFormModel or a control.SymbolicSystem, "
            f"got {type(model).__name__}"
        )
    core, conserving = model.control_core(free)
    n = model.n_params
    inv = _spatial_impulse_gradients() if free and conserving else {}
    fn = (["f"] if free else []) + [f"g{i + 1}" for i in range(n)]
    return _System(core, state_names(n, impulse), fn, inv)


def _state(sysm: _System, q: Any) -> NDArray[np.float64]:
    a = _arrays.real_array(q, "q", (1,))
    if a.shape[0] != len(sysm.names):
        raise _arrays.InputError(
            f"q must have {len(sysm.names)} entries ({' '.join(sysm.names)}), got {a.shape[0]}"
        )
    return a


def _depth(depth: Any, sysm: _System) -> int:
    d = _arrays.integer(depth, "depth")
    if not 1 <= d <= sysm.core.max_depth:
        raise _arrays.InputError(
            f"depth={d} is out of range: 1 <= depth <= {sysm.core.max_depth} for this model"
        )
    return d


def _tol(tol: Any) -> float:
    t = DEFAULT_TOL if tol is None else _arrays.real(tol, "tol")
    if not 0 < t < 1:
        raise _arrays.InputError(f"tol={t} is out of range: 0 < tol < 1")
    return t


def vector_fields(
    model: ControlModel, q: ArrayLike, impulse: str = "free"
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Drift and control fields at the state ``q``.

    Parameters
    ----------
    model : Swimmer, paper.ClosedFormModel or SymbolicSystem
    q : (dim,) float array
        ``(d1, d2, theta, p1, p2, p3, s)`` for ``impulse="free"`` (dim ``6 + n``),
        ``(d1, d2, theta, s)`` for ``"zero"`` (dim ``3 + n``).
    impulse : {"free", "zero"}

    Returns
    -------
    f : (dim,) float array
        The drift (zeros for a driftless system).
    G : (dim, n) float array
        Column ``i`` is ``g_i(q)``.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import control, paper
    >>> cf = paper.ClosedFormModel()
    >>> q = np.array([0.1, -0.2, 0.4, 0.5, 0.2, -0.3, 0.3, 0.1, -0.2])  # (d1, d2, theta, p, s)
    >>> f, G = control.vector_fields(cf, q, impulse='free')
    >>> f.shape, G.shape
    ((9,), (9, 3))
    """
    sysm = system(model, impulse)
    vals, _ = sysm.core.fields(_state(sysm, q))
    drift = sysm.core.drift
    f = vals[0] if drift else np.zeros(vals.shape[1])
    return f, np.ascontiguousarray(vals[int(drift) :].T)


def jacobians(model: ControlModel, q: ArrayLike, impulse: str = "free") -> NDArray[np.float64]:
    """Exact Jacobians ``D X`` of the fields at ``q``, ``(n_fields, dim, dim)`` (drift first).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import control, paper
    >>> cf = paper.ClosedFormModel()
    >>> q = np.array([0.1, -0.2, 0.4, 0.5, 0.2, -0.3, 0.3, 0.1, -0.2])  # (d1, d2, theta, p, s)
    >>> control.jacobians(cf, q).shape  # drift and three controls, each 9 x 9
    (4, 9, 9)
    """
    sysm = system(model, impulse)
    return np.asarray(sysm.core.fields(_state(sysm, q))[1], dtype=np.float64)


def _word_names(sysm: _System, depth: int, strong: bool = True) -> tuple[list[str], list[int]]:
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
    return np.asarray(sysm.core.word_values(_state(sysm, q), entries)[-1], dtype=np.float64)


def lie_brackets(
    model: ControlModel,
    q: ArrayLike,
    depth: int = 1,
    impulse: str = "free",
    algebra: str = "strong",
) -> dict[str, NDArray[np.float64]]:
    """Every bracket word of depth ``<= depth`` at ``q``, by name (``"g1"``, ``"[g1,g2]"``,
    ``"[f,[g1,g2]]"``), each a ``(dim,)`` array; exact Jacobians (see the module notes).
    ``algebra="controls"`` leaves the drift out (the Lie algebra of ``g_1..g_n`` alone, the
    object of theorem drift_not_zero).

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
    d, strong = _depth(depth, sysm), _strong(algebra)
    vals = sysm.core.brackets(_state(sysm, q), d, strong)
    names, _ = _word_names(sysm, d, strong)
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
    from .paper import ClosedFormModel

    if isinstance(model, ClosedFormModel):
        sysm = model.control_system(impulse, symbolic=True)
    elif isinstance(model, SymbolicSystem):
        sysm = model
    else:
        raise _arrays.InputError("symbolic brackets need a ClosedFormModel or a SymbolicSystem")
    d = _arrays.integer(depth, "depth")
    if d < 1:
        raise _arrays.InputError(f"depth={d} must be >= 1")
    left = 1 if sysm.has_drift and not _strong(algebra) else 0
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


def _explain(sysm: _System, q: NDArray[np.float64], null: NDArray[np.float64]) -> list[str]:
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
    """Dimension of the bracket distribution at ``q`` (the Lie algebra rank condition,
    proposition driftless_controllability; the strong accessibility rank condition with
    ``impulse="free"``).

    Parameters
    ----------
    model : Swimmer, paper.ClosedFormModel or SymbolicSystem
    q : (dim,) float array
        State (see :func:`vector_fields`).
    depth : int
        Brackets of up to ``depth + 1`` fields; ``>= 1`` (the full swimmer: ``<= 2``).
    impulse : {"zero", "free"}
        Ignored for a :class:`SymbolicSystem`.
    tol : float, optional
        Relative singular-value threshold on the unit-column matrix (default ``1e-8``).
    algebra : {"strong", "controls"}
        With a drift: ``"strong"`` (default) includes brackets with ``f``; ``"controls"`` is the
        Lie algebra of ``g_1..g_n`` alone (theorem drift_not_zero).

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
    d, t, strong = _depth(depth, sysm), _tol(tol), _strong(algebra)
    x = _state(sysm, q)
    rank, sv, span, norms, vals = sysm.core.rank(x, d, t, strong)
    names, _ = _word_names(sysm, d, strong)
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
    d, t, strong = _depth(depth, sysm), _tol(tol), _strong(algebra)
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


@dataclass
class ScanResult:
    """A Monte Carlo rank scan (see :func:`rank_scan`).

    Example
    -------
    >>> from swimrs import control, paper
    >>> cf = paper.ClosedFormModel()
    >>> res = control.rank_scan(cf, 100, low=[-1] * 6, high=[1] * 6, depth=1, impulse='zero',
    ...                        seed=0, progress=False)
    >>> res.histogram
    {6: 100}
    >>> res.states.shape, res.singular_values.shape
    ((100, 6), (100, 6))
    """

    states: NDArray[np.float64]
    ranks: NDArray[np.int64]
    singular_values: NDArray[np.float64]
    dim: int
    depth: int
    impulse: str
    algebra: str
    seed: int
    tol: float
    low: NDArray[np.float64]
    high: NDArray[np.float64]
    names: list[str]

    @property
    def ratio(self) -> NDArray[np.float64]:
        """``sigma_min / sigma_max`` per state, ``(n,)``."""
        return self.singular_values[:, -1] / self.singular_values[:, 0]

    @property
    def histogram(self) -> dict[int, int]:
        """Number of states of each rank."""
        r, c = np.unique(self.ranks, return_counts=True)
        return {int(a): int(b) for a, b in zip(r, c, strict=True)}

    def quantiles(self, qs: tuple[float, ...] = (0.0, 0.01, 0.5, 0.99, 1.0)) -> dict[float, float]:
        """Quantiles of ``sigma_min / sigma_max``, each ``q`` in ``[0, 1]``."""
        return {q: float(np.quantile(self.ratio, _quantile(q))) for q in _quantile_list(qs)}

    def most_singular(self, k: int = 10) -> NDArray[np.float64]:
        """The ``k`` states with the smallest ``sigma_min / sigma_max``, ``(k, dim)``."""
        kk = _arrays.integer(k, "k", 0)
        return self.states[np.argsort(self.ratio, kind="stable")[:kk]]

    def summary(self, k: int = 5) -> dict[str, object]:
        """A JSON-ready summary: histogram, quantiles, most singular states."""
        order = np.argsort(self.ratio, kind="stable")[: _arrays.integer(k, "k", 0)]
        return _summary(self, len(self.ranks), self.states[order], self.ratio[order])

    def to_pandas(self) -> pandas.DataFrame:
        """The scan as a ``pandas.DataFrame``: one row per state, the state's coordinates
        (columns named as :attr:`names`), ``rank``, ``ratio`` (``sigma_min / sigma_max``) and
        the singular values ``sv1..``. Needs pandas (``pip install pandas``).

        Example
        -------
        >>> from swimrs import control, paper
        >>> res = control.rank_scan(paper.ClosedFormModel(), 20, low=[-1] * 6, high=[1] * 6,
        ...                         depth=1, impulse="zero", seed=0, progress=False)
        >>> df = res.to_pandas()
        >>> df.shape, int(df["rank"].min())
        ((20, 14), 6)
        """
        pd = _pandas("ScanResult.to_pandas")
        data: dict[str, Any] = {n: self.states[:, i] for i, n in enumerate(self.names)}
        data["rank"] = self.ranks
        data["ratio"] = self.ratio
        for k in range(self.singular_values.shape[1]):
            data[f"sv{k + 1}"] = self.singular_values[:, k]
        return pd.DataFrame(data)

    def save(self, path: str | Path) -> Path:
        """Writes ``path`` (``.npz``, suffix added when missing: states, ranks, singular
        values, box) and the same path with ``.json`` (the :meth:`summary`), each atomically;
        returns the ``.npz`` path."""
        target = _files.npz_path(path, "ScanResult.save")

        def npz(fh: Any) -> None:
            np.savez(
                fh,
                states=self.states,
                ranks=self.ranks,
                singular_values=self.singular_values,
                low=self.low,
                high=self.high,
            )

        _files.write_atomic(target, npz)
        _write_json(target.with_suffix(".json"), self.summary())
        return target


def _summary(
    scan: ScanResult | ScanSummary, n: int, states: NDArray[np.float64], ratios: Any
) -> dict[str, Any]:
    """The JSON-ready summary of a scan: its settings, rank histogram, ratio quantiles and the
    given most singular ``states`` with their ``ratios``."""
    return {
        "n": int(n),
        "dim": scan.dim,
        "depth": scan.depth,
        "impulse": scan.impulse,
        "algebra": scan.algebra,
        "seed": scan.seed,
        "tol": scan.tol,
        "state": scan.names,
        "low": scan.low.tolist(),
        "high": scan.high.tolist(),
        "rank_histogram": {str(a): b for a, b in scan.histogram.items()},
        "ratio_quantiles": {str(a): b for a, b in scan.quantiles().items()},
        "most_singular": [
            {"state": q.tolist(), "ratio": float(r)} for q, r in zip(states, ratios, strict=True)
        ],
    }


def _pandas(what: str) -> Any:
    try:
        import pandas
    except ImportError:
        raise ModuleNotFoundError(f"{what} needs pandas: pip install pandas") from None
    return pandas


def _quantile_list(qs: Any) -> list[float]:
    try:
        return list(qs)
    except TypeError:
        raise _arrays.InputError(
            f"qs must be a sequence of quantiles in [0, 1], got {qs!r}"
        ) from None


def _quantile(q: Any) -> float:
    return _arrays.real(q, "quantile", 0.0, 1.0)


def _write_json(path: Path, data: dict[str, Any]) -> None:
    def write(fh: Any) -> None:
        fh.write(json.dumps(data, indent=2).encode())

    _files.write_atomic(path, write)


#: Bins per decade of the histogram of ``log10(sigma_min / sigma_max)`` behind the quantiles of
#: a summary scan, over ``[RATIO_FLOOR, 1]``.
RATIO_BINS_PER_DECADE = 1000
#: Smallest ratio the summary histogram resolves (smaller ratios, and zeros, fall in its first
#: bin; the exact minimum is kept apart).
RATIO_FLOOR = 1e-20


@dataclass
class ScanSummary:
    """A rank scan kept as a summary (``rank_scan(..., keep="summary")``): the rank histogram,
    the distribution of ``sigma_min / sigma_max`` as a histogram of its logarithm (quantiles to
    ``1 / RATIO_BINS_PER_DECADE`` of a decade; minimum and maximum exact) and the ``k`` most
    singular states, in memory independent of the number of states."""

    n: int
    dim: int
    depth: int
    impulse: str
    algebra: str
    seed: int
    tol: float
    low: NDArray[np.float64]
    high: NDArray[np.float64]
    names: list[str]
    rank_counts: NDArray[np.int64]
    ratio_counts: NDArray[np.int64]
    ratio_min: float
    ratio_max: float
    singular_states: NDArray[np.float64]
    singular_ratios: NDArray[np.float64]
    files: list[Path] = field(default_factory=list)

    @property
    def histogram(self) -> dict[int, int]:
        """Number of states of each rank."""
        return {int(r): int(c) for r, c in enumerate(self.rank_counts) if c}

    def quantiles(self, qs: tuple[float, ...] = (0.0, 0.01, 0.5, 0.99, 1.0)) -> dict[float, float]:
        """Quantiles of ``sigma_min / sigma_max`` from the histogram: the geometric middle of
        the bin holding each quantile (within a factor ``10**(0.5 / RATIO_BINS_PER_DECADE)``,
        0.12 %, of the exact quantile, for ratios above ``RATIO_FLOOR``); 0 and 1 give the exact
        minimum and maximum."""
        cum = np.cumsum(self.ratio_counts)
        edges = _ratio_edges()
        out = {}
        for q in _quantile_list(qs):
            x = _quantile(q)
            if x == 0.0:
                out[q] = self.ratio_min
            elif x == 1.0:
                out[q] = self.ratio_max
            else:
                b = int(np.searchsorted(cum, x * self.n, side="left"))
                mid = np.sqrt(edges[b] * edges[b + 1])
                out[q] = float(min(max(mid, self.ratio_min), self.ratio_max))
        return out

    def most_singular(self, k: int = 10) -> NDArray[np.float64]:
        """The ``k`` kept states with the smallest ``sigma_min / sigma_max``, ``(k, dim)``."""
        kk = _arrays.integer(k, "k", 0, len(self.singular_states))
        return self.singular_states[:kk]

    def summary(self, k: int = 5) -> dict[str, object]:
        """A JSON-ready summary, with the keys of :meth:`ScanResult.summary`."""
        kk = _arrays.integer(k, "k", 0)
        return _summary(self, self.n, self.singular_states[:kk], self.singular_ratios[:kk])

    def save(self, path: str | Path) -> Path:
        """Writes the :meth:`summary` (with every kept state) as JSON, atomically."""
        try:
            target = Path(path)
        except TypeError:
            raise _arrays.InputError(f"path must be a str or a path, got {path!r}") from None
        if target.suffix != ".json":
            target = target.with_name(target.name + ".json")
        _write_json(target, self.summary(len(self.singular_states)))
        return target


def _ratio_edges() -> NDArray[np.float64]:
    decades = int(round(-np.log10(RATIO_FLOOR)))
    return np.logspace(-decades, 0, decades * RATIO_BINS_PER_DECADE + 1)


class _Summarizer:
    """Accumulates scan rows ``(state, rank, singular values)`` chunk by chunk."""

    def __init__(self, dim: int, keep: int) -> None:
        self.dim, self.keep = dim, keep
        self.ranks = np.zeros(dim + 1, dtype=np.int64)
        self.edges = _ratio_edges()
        self.counts = np.zeros(len(self.edges) - 1, dtype=np.int64)
        self.lo, self.hi = np.inf, -np.inf
        self.states = np.zeros((0, dim))
        self.ratios = np.zeros(0)

    def add(self, rows: NDArray[np.float64]) -> None:
        d = self.dim
        self.ranks += np.bincount(rows[:, d].astype(np.int64), minlength=d + 1)[: d + 1]
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(rows[:, d + 1] > 0, rows[:, -1] / rows[:, d + 1], 0.0)
        self.lo, self.hi = min(self.lo, float(ratio.min())), max(self.hi, float(ratio.max()))
        clipped = np.clip(ratio, self.edges[0], 1.0)
        self.counts += np.histogram(clipped, bins=self.edges)[0]
        states = np.concatenate([self.states, rows[:, :d]])
        ratios = np.concatenate([self.ratios, ratio])
        best = np.argsort(ratios, kind="stable")[: self.keep]
        self.states, self.ratios = states[best], ratios[best]


def _scan_chunk(
    model: Any,
    impulse: str,
    depth: int,
    low: Any,
    high: Any,
    seed: int,
    start: int,
    count: int,
    tol: float,
    strong: bool,
) -> NDArray[np.float64]:
    """One chunk of a scan (run on a Dask worker)."""
    return np.asarray(
        system(model, impulse).core.scan(depth, low, high, seed, start, count, tol, None, strong),
        dtype=np.float64,
    )


def rank_scan(
    model: ControlModel,
    n: int,
    low: ArrayLike,
    high: ArrayLike,
    depth: int = 2,
    impulse: str = "zero",
    seed: int = 0,
    client: object = None,
    progress: bool | None = True,
    tol: float | None = None,
    chunk: int = 100_000,
    algebra: str = "strong",
    keep: str = "all",
    most_singular: int = 10,
    stream: str | Path | None = None,
) -> ScanResult | ScanSummary:
    """Ranks at ``n`` states drawn uniformly in the box ``[low, high]``.

    Parameters
    ----------
    model : Swimmer, paper.ClosedFormModel or SymbolicSystem
    n : int
        Number of states, ``1 <= n < 2**63``.
    low, high : (dim,) float arrays
        The box, ``low <= high`` (equal entries fix a coordinate).
    depth, impulse, tol, algebra
        As in :func:`lie_rank`.
    seed : int
        State ``i`` depends only on ``(seed, i)``: results are bit-identical for any thread
        count, any chunking and on a Dask cluster.
    client : dask.distributed.Client, optional
        Split the scan into chunks of ``chunk`` states run on the cluster's workers.
    progress : bool or None
        A tqdm bar (``None``: only on a terminal).
    chunk : int
        States per chunk (``1 <= chunk <= 10**7``): per Dask task, per summary step.
    keep : {"all", "summary"}
        ``"all"`` keeps every state (``n * (2 dim + 1)`` floats, refused above the output limit
        of :func:`swimrs.set_output_limit`); ``"summary"`` keeps the rank histogram, the
        distribution of ``sigma_min / sigma_max`` and the ``most_singular`` states, in memory
        independent of ``n`` (a scan of 10**10 states runs in constant memory).
    most_singular : int
        States with the smallest ratio a summary keeps (``0..10**6``).
    stream : str or path, optional
        A directory: every chunk's rows ``(state, rank, singular values)`` are also written
        there as ``rows_<first state>.npz`` (atomically), whatever ``keep``.

    Returns
    -------
    ScanResult
        ``keep="all"``: ``states (n, dim)``, ``ranks (n,)``, ``singular_values (n, dim)``, with
        ``histogram``, ``quantiles()`` of ``sigma_min / sigma_max`` and ``most_singular()``.
    ScanSummary
        ``keep="summary"``: the same ``histogram``, ``quantiles()``, ``most_singular()``,
        ``summary()`` and ``save()``, and ``files`` (the streamed chunks).

    Example
    -------
    >>> from swimrs import control, paper
    >>> cf = paper.ClosedFormModel()
    >>> res = control.rank_scan(cf, 1000, low=[-1, -1, -3, -2, -2, -2], high=[1, 1, 3, 2, 2, 2],
    ...                        depth=1, impulse='zero', seed=0, progress=False)
    >>> res.histogram
    {6: 1000}
    """
    sysm = system(model, impulse)
    count = _arrays.integer(n, "n", 1, 2**63 - 1)
    d, t, strong = _depth(depth, sysm), _tol(tol), _strong(algebra)
    summary = _arrays.choice(keep, "keep", ("all", "summary")) == "summary"
    n_keep = _arrays.integer(most_singular, "most_singular", 0, 10**6)
    dim = len(sysm.names)
    lo = _arrays.real_array(low, "low", (1,))
    hi = _arrays.real_array(high, "high", (1,))
    for name, a in (("low", lo), ("high", hi)):
        if a.shape[0] != dim:
            raise _arrays.InputError(f"{name} must have {dim} entries, got {a.shape[0]}")
    bad = np.flatnonzero(lo > hi)
    if bad.size:
        k = int(bad[0])
        raise _arrays.InputError(f"low[{k}]={lo[k]} > high[{k}]={hi[k]}: the box needs low <= high")
    s = _arrays.integer(seed, "seed", 0, 2**64 - 1)
    size = _arrays.integer(chunk, "chunk", 1, 10**7)
    out_dir = _stream_dir(stream)
    if client is not None and not callable(getattr(client, "submit", None)):
        raise _arrays.InputError(
            f"client must be a dask.distributed.Client (or None), got {_arrays.describe(client)}"
        )
    if not summary:
        # refused before any work when the rows do not fit under the output limit
        try:
            _arrays.check_output(count * (2 * dim + 1), f"a rank scan of {count} states")
        except _arrays.InputError as e:
            raise _arrays.InputError(
                f'{e}; keep="summary" scans any number of states in constant memory'
            ) from None
    bar, update = progress_bar(count, progress, count >= 10_000, "rank scan", "state")
    acc = _Summarizer(dim, n_keep) if summary else None
    parts: list[NDArray[np.float64]] = []
    files: list[Path] = []

    def take(first: int, rows: NDArray[np.float64]) -> None:
        if out_dir is not None:
            files.append(_write_rows(out_dir, first, rows))
        if acc is not None:
            acc.add(rows)
        else:
            parts.append(rows)

    try:
        if client is None and not summary and out_dir is None:
            take(0, sysm.core.scan(d, lo, hi, s, 0, count, t, update, strong))
        elif client is None:
            for first in range(0, count, size):
                m = min(size, count - first)
                take(first, sysm.core.scan(d, lo, hi, s, first, m, t, None, strong))
                if update is not None:
                    update(first + m, count)
        else:
            _scan_on_cluster(client, model, impulse, d, lo, hi, s, t, strong, count, size, take)
            if update is not None:
                update(count, count)
    finally:
        if bar is not None:
            bar.close()
    meta = dict(dim=dim, depth=d, impulse=impulse, algebra=algebra, seed=s, tol=t, low=lo, high=hi)
    if acc is not None:
        return ScanSummary(
            n=count,
            names=sysm.names,
            rank_counts=acc.ranks,
            ratio_counts=acc.counts,
            ratio_min=acc.lo,
            ratio_max=acc.hi,
            singular_states=acc.states,
            singular_ratios=acc.ratios,
            files=files,
            **meta,  # type: ignore[arg-type]
        )
    rows = parts[0] if len(parts) == 1 else np.concatenate(parts)
    return ScanResult(
        states=rows[:, :dim],  # views of the one output array (no second pass over memory)
        ranks=rows[:, dim].astype(np.int64),
        singular_values=rows[:, dim + 1 :],
        names=sysm.names,
        **meta,  # type: ignore[arg-type]
    )


def _stream_dir(stream: Any) -> Path | None:
    if stream is None:
        return None
    try:
        p = Path(stream)
    except TypeError:
        raise _arrays.InputError(f"stream must be a directory path, got {stream!r}") from None
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise _arrays.InputError(f"stream={str(p)!r} is not a usable directory: {e}") from None
    return p


def _write_rows(directory: Path, first: int, rows: NDArray[np.float64]) -> Path:
    path = directory / f"rows_{first:019d}.npz"
    _files.write_atomic(path, lambda fh: np.savez(fh, first=first, rows=rows))
    return path


#: Chunks in flight at once on a cluster (results are taken in order as they complete).
CLUSTER_WINDOW = 16


def _scan_on_cluster(
    client: Any,
    model: Any,
    impulse: str,
    d: int,
    lo: NDArray[np.float64],
    hi: NDArray[np.float64],
    s: int,
    t: float,
    strong: bool,
    count: int,
    size: int,
    take: Any,
) -> None:
    """Chunks of the scan on Dask workers, at most :data:`CLUSTER_WINDOW` in flight, results
    taken in the order of their first state."""
    starts = iter(range(0, count, size))
    pending: list[tuple[int, Any]] = []

    def submit() -> bool:
        first = next(starts, None)
        if first is None:
            return False
        m = min(size, count - first)
        args = (model, impulse, d, lo, hi, s, first, m, t, strong)
        pending.append((first, client.submit(_scan_chunk, *args, pure=False)))
        return True

    while len(pending) < CLUSTER_WINDOW and submit():
        pass
    while pending:
        first, fut = pending.pop(0)
        take(first, fut.result())
        submit()
