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
from typing import Any

import numpy as np
import sympy as sp
from numpy.typing import NDArray

from . import _arrays
from ._progress import progress_bar
from ._symbolic import SymbolicSystem, lie_bracket_sympy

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
IMPULSES = ("zero", "free")
ALGEBRAS = ("strong", "controls")


def _strong(algebra: str) -> bool:
    if algebra not in ALGEBRAS:
        raise _arrays.InputError(f"algebra={algebra!r} must be one of {ALGEBRAS}")
    return algebra == "strong"


def _impulse(impulse: str) -> bool:
    if impulse not in IMPULSES:
        raise _arrays.InputError(f"impulse={impulse!r} must be one of {IMPULSES}")
    return impulse == "free"


def state_names(n: int, impulse: str = "free") -> list[str]:
    """Names of the state coordinates: ``d1 d2 theta [p1 p2 p3] s1..sn``."""
    rigid = ["d1", "d2", "theta"] + (["p1", "p2", "p3"] if _impulse(impulse) else [])
    return rigid + [f"s{i + 1}" for i in range(n)]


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
    cached = sysm.__dict__.get("_invariant_gradients")
    if cached is not None:
        return cached
    q = sp.Matrix(sysm.states)
    out = {}
    for name, expr in sysm.invariants.items():
        grad = sp.lambdify([list(sysm.states)], sp.Matrix([expr]).jacobian(q), "numpy")
        out[name] = lambda x, g=grad: np.asarray(g(x), dtype=float).ravel()
    sysm.__dict__["_invariant_gradients"] = out
    return out


def system(model: Any, impulse: str = "free") -> _System:
    """The compiled control system of ``model`` (:class:`swimrs.Swimmer`,
    :class:`swimrs.paper.ClosedFormModel` or :class:`SymbolicSystem`)."""
    from .paper import ClosedFormModel
    from .swimmer import Swimmer

    if isinstance(model, SymbolicSystem):
        names = [str(s) for s in model.states]
        fn = (["f"] if model.has_drift else []) + [f"g{i + 1}" for i in range(model.n_controls)]
        return _System(model.core(), names, fn, _symbolic_invariants(model))
    free = _impulse(impulse)
    if isinstance(model, ClosedFormModel):
        sysm = model.control_system(impulse)
        core, n = sysm.core(), model.n_params
        # the printed impulse rows are not those of Ham_reconstr: nothing is known conserved
        inv = _spatial_impulse_gradients() if free and not model.printed else {}
    elif isinstance(model, Swimmer):
        from . import _core

        core, n = _core.ControlSystem.from_swimmer(model._core, free), model.n_params
        inv = _spatial_impulse_gradients() if free else {}
    else:
        raise _arrays.InputError(
            f"model must be a Swimmer, a paper.ClosedFormModel or a control.SymbolicSystem, "
            f"got {type(model).__name__}"
        )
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
    model: Any, q: Any, impulse: str = "free"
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
    """
    sysm = system(model, impulse)
    vals, _ = sysm.core.fields(_state(sysm, q))
    drift = sysm.core.drift
    f = vals[0] if drift else np.zeros(vals.shape[1])
    return f, np.ascontiguousarray(vals[int(drift) :].T)


def jacobians(model: Any, q: Any, impulse: str = "free") -> NDArray[np.float64]:
    """Exact Jacobians ``D X`` of the fields at ``q``, ``(n_fields, dim, dim)`` (drift first)."""
    sysm = system(model, impulse)
    return sysm.core.fields(_state(sysm, q))[1]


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
    ``(a, b)`` (``[entry a, entry b]``), the word last, shared sub-words once."""
    text = word.replace(" ", "")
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


def lie_bracket_words_sympy(
    fields: dict[str, sp.Matrix], states: Any, words: list[str]
) -> dict[str, sp.Matrix]:
    """Exact brackets of any words over named sympy fields (``{"f": ..., "g1": ...}``), with
    shared sub-words computed once."""
    names = list(fields)
    out: dict[str, sp.Matrix] = {}
    for word in words:
        vals: list[sp.Matrix] = []
        for a, b in parse_word(word, names):
            vals.append(fields[names[b]] if a < 0 else lie_bracket_sympy(vals[a], vals[b], states))
        out[word] = vals[-1]
    return out


def lie_bracket(model: Any, q: Any, word: str, impulse: str = "free") -> NDArray[np.float64]:
    """The value at ``q`` of any bracket word over the fields, e.g. ``"[[g1,g2],[g1,g3]]"`` or
    ``"[f,[g1,g2]]"``, with exact Jacobians; ``(dim,)``."""
    sysm = system(model, impulse)
    entries = parse_word(str(word), sysm.field_names)
    return sysm.core.word_values(_state(sysm, q), entries)[-1]


def lie_brackets(
    model: Any, q: Any, depth: int = 1, impulse: str = "free", algebra: str = "strong"
) -> dict[str, NDArray[np.float64]]:
    """Every bracket word of depth ``<= depth`` at ``q``, by name (``"g1"``, ``"[g1,g2]"``,
    ``"[f,[g1,g2]]"``), each a ``(dim,)`` array; exact Jacobians (see the module notes).
    ``algebra="controls"`` leaves the drift out (the Lie algebra of ``g_1..g_n`` alone, the
    object of theorem drift_not_zero)."""
    sysm = system(model, impulse)
    d, strong = _depth(depth, sysm), _strong(algebra)
    vals = sysm.core.brackets(_state(sysm, q), d, strong)
    names, _ = _word_names(sysm, d, strong)
    return dict(zip(names, vals, strict=True))


def lie_brackets_sympy(
    model: Any, depth: int = 1, impulse: str = "free", algebra: str = "strong"
) -> dict[str, sp.Matrix]:
    """The same words as :func:`lie_brackets`, exactly in sympy (a :class:`SymbolicSystem`, or
    a :class:`swimrs.paper.ClosedFormModel` with ``M``, ``rho``, ``eps`` as symbols)."""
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
    """The rank of the bracket distribution at a state (see :func:`lie_rank`)."""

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
    model: Any,
    q: Any,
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
    model: Any,
    states: Any,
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
    """A Monte Carlo rank scan (see :func:`rank_scan`)."""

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
        """Quantiles of ``sigma_min / sigma_max``."""
        return {q: float(np.quantile(self.ratio, q)) for q in qs}

    def most_singular(self, k: int = 10) -> NDArray[np.float64]:
        """The ``k`` states with the smallest ``sigma_min / sigma_max``, ``(k, dim)``."""
        return self.states[np.argsort(self.ratio, kind="stable")[:k]]

    def summary(self, k: int = 5) -> dict[str, Any]:
        """A JSON-ready summary: histogram, quantiles, most singular states."""
        order = np.argsort(self.ratio, kind="stable")[:k]
        return {
            "n": int(len(self.ranks)),
            "dim": self.dim,
            "depth": self.depth,
            "impulse": self.impulse,
            "algebra": self.algebra,
            "seed": self.seed,
            "tol": self.tol,
            "state": self.names,
            "low": self.low.tolist(),
            "high": self.high.tolist(),
            "rank_histogram": {str(a): b for a, b in self.histogram.items()},
            "ratio_quantiles": {str(a): b for a, b in self.quantiles().items()},
            "most_singular": [
                {"state": self.states[i].tolist(), "ratio": float(self.ratio[i])} for i in order
            ],
        }

    def save(self, path: str) -> None:
        """Writes ``path`` (.npz: states, ranks, singular values, box) and ``path`` with
        ``.json`` (the :meth:`summary`)."""
        base = path[:-4] if path.endswith(".npz") else path
        np.savez(
            base + ".npz",
            states=self.states,
            ranks=self.ranks,
            singular_values=self.singular_values,
            low=self.low,
            high=self.high,
        )
        with open(base + ".json", "w") as fh:
            json.dump(self.summary(), fh, indent=2)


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
    return system(model, impulse).core.scan(depth, low, high, seed, start, count, tol, None, strong)


def rank_scan(
    model: Any,
    n: int,
    low: Any,
    high: Any,
    depth: int = 2,
    impulse: str = "zero",
    seed: int = 0,
    client: Any = None,
    progress: bool | None = True,
    tol: float | None = None,
    chunk: int = 100_000,
    algebra: str = "strong",
) -> ScanResult:
    """Ranks at ``n`` states drawn uniformly in the box ``[low, high]``.

    Parameters
    ----------
    model : Swimmer, paper.ClosedFormModel or SymbolicSystem
    n : int
        Number of states, ``>= 1``.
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

    Returns
    -------
    ScanResult
        ``states (n, dim)``, ``ranks (n,)``, ``singular_values (n, dim)``, with ``histogram``,
        ``quantiles()`` of ``sigma_min / sigma_max`` and ``most_singular()`` states.
    """
    sysm = system(model, impulse)
    count = _arrays.integer(n, "n")
    if count <= 0:
        raise _arrays.InputError(f"n={count} must be >= 1")
    d, t, strong = _depth(depth, sysm), _tol(tol), _strong(algebra)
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
    s = _arrays.integer(seed, "seed")
    if not 0 <= s < 2**64:
        raise _arrays.InputError(f"seed={s} must be in [0, 2**64)")
    size = max(1, _arrays.integer(chunk, "chunk"))
    bar, update = progress_bar(count, progress, count >= 10_000, "rank scan", "state")
    try:
        if client is None:
            rows = sysm.core.scan(d, lo, hi, s, 0, count, t, update, strong)
        else:
            futures = [
                client.submit(
                    _scan_chunk,
                    model,
                    impulse,
                    d,
                    lo,
                    hi,
                    s,
                    a,
                    min(size, count - a),
                    t,
                    strong,
                    pure=False,
                )
                for a in range(0, count, size)
            ]
            parts = []
            for f in futures:
                parts.append(f.result())
                if update is not None:
                    update(sum(len(p) for p in parts), count)
            rows = np.concatenate(parts)
    finally:
        if bar is not None:
            bar.close()
    return ScanResult(
        states=rows[:, :dim],  # views of the one output array (no second pass over memory)
        ranks=rows[:, dim].astype(np.int64),
        singular_values=rows[:, dim + 1 :],
        dim=dim,
        depth=d,
        impulse=impulse,
        algebra=algebra,
        seed=s,
        tol=t,
        low=lo,
        high=hi,
        names=sysm.names,
    )
