"""The control-affine form of a model (eq. (4.2), sist_non_lin_affine): the state, the compiled
fields, their Jacobians and the invariants they conserve."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray

from .. import _arrays, _ranges
from ..model import Model, impulse_free
from .symbolic import SymbolicSystem

if TYPE_CHECKING:
    pass

#: What the control functions take: a swimmer model or a symbolic control-affine system.
ControlModel = Model | SymbolicSystem


DEFAULT_TOL = 1e-8
ALGEBRAS = ("strong", "controls")


#: Most shape parameters a control system may have (the shape families have at most 128).
MAX_PARAMS = int(_ranges.RANGES["n_params"].high or 0)
#: Deepest nesting of a bracket word :func:`parse_word` reads (models stop far earlier).
MAX_NESTING = 32


def strong_algebra(algebra: str) -> bool:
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
    k = _ranges.integer(n, "n_params", "n")
    rigid = ["d1", "d2", "theta"] + (["p1", "p2", "p3"] if impulse_free(impulse) else [])
    return rigid + [f"s{i + 1}" for i in range(k)]


@dataclass
class System:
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


def system(model: ControlModel, impulse: str = "free") -> System:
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
        return System(model.core(), names, fn, _symbolic_invariants(model))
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
    return System(core, state_names(n, impulse), fn, inv)


def check_state(sysm: System, q: Any) -> NDArray[np.float64]:
    a = _arrays.real_array(q, "q", (1,))
    if a.shape[0] != len(sysm.names):
        raise _arrays.InputError(
            f"q must have {len(sysm.names)} entries ({' '.join(sysm.names)}), got {a.shape[0]}"
        )
    return a


def check_depth(depth: Any, sysm: System) -> int:
    d = _arrays.integer(depth, "depth")
    if not 1 <= d <= sysm.core.max_depth:
        raise _arrays.InputError(
            f"depth={d} is out of range: 1 <= depth <= {sysm.core.max_depth} for this model"
        )
    return d


def check_tol(tol: Any) -> float:
    return DEFAULT_TOL if tol is None else _ranges.real(tol, "tol.rank")


def vector_fields(
    model: ControlModel, q: ArrayLike, impulse: str = "free"
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    r"""Drift and control fields at the state ``q``.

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
        Column ``i`` is :math:`g_i(q)`.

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
    vals, _ = sysm.core.fields(check_state(sysm, q))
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
    return np.asarray(sysm.core.fields(check_state(sysm, q))[1], dtype=np.float64)
