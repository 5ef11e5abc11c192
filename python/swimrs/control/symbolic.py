"""Symbolic control systems: sympy vector fields, their exact brackets, and their compilation to
the Rust tape that evaluates them (with exact derivatives, on jets) at millions of states."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import sympy as sp

from .. import _core
from .._arrays import InputError


def lie_bracket_sympy(x: sp.Matrix, y: sp.Matrix, states: Sequence[sp.Symbol]) -> sp.Matrix:
    r"""The Lie bracket :math:`[X, Y] = DY\,X - DX\,Y`, exactly (the paper's convention, via
    :math:`\mathrm{ad}_f g = [f, g]`).

    Example
    -------
    >>> import sympy as sp
    >>> from swimrs import control
    >>> x, y, th = sp.symbols('x y theta')
    >>> f = sp.Matrix([sp.cos(th), sp.sin(th), 0]); g = sp.Matrix([0, 0, 1])
    >>> control.lie_bracket_sympy(f, g, [x, y, th]).T
    Matrix([[sin(theta), -cos(theta), 0]])
    """
    q = sp.Matrix(list(states))
    return y.jacobian(q) * x - x.jacobian(q) * y


class SymbolicSystem:
    r"""A control-affine system :math:`\dot q = f(q) + \sum_i g_i(q)\, u_i` given by sympy
    expressions.

    Parameters
    ----------
    states : sequence of sympy symbols
        The state coordinates ``q`` (dimension ``dim``).
    controls : sequence of sympy matrices or sequences, each of ``dim`` expressions
        The control fields :math:`g_1, \dots, g_n`.
    drift : sympy matrix or sequence, optional
        The drift ``f``; ``None`` for a driftless system.
    invariants : dict of str to sympy expression, optional
        Functions the user expects the flow to conserve; :func:`swimrs.control.lie_rank` tests
        whether their gradients annihilate every bracket and reports those that explain a rank
        deficiency.
    shape, shape_offset : optional
        A shape family (``swimrs.shapes.Shape``) whose admissible set the coordinates
        ``q[shape_offset:shape_offset + n]`` must respect (checked at every state).
    parameters : sequence of sympy symbols
        Symbols allowed besides the states (symbolic brackets only; a system with parameters
        cannot be compiled — substitute numbers first).

    Example
    -------
    >>> import sympy as sp
    >>> from swimrs import control
    >>> x, y, th = sp.symbols('x y theta')
    >>> unicycle = control.SymbolicSystem([x, y, th], [[sp.cos(th), sp.sin(th), 0], [0, 0, 1]])
    >>> control.lie_rank(unicycle, [0.0, 0.0, 0.3], depth=1).rank
    3
    """

    def __init__(
        self,
        states: Sequence[sp.Symbol],
        controls: Sequence[Any],
        drift: Any = None,
        invariants: dict[str, sp.Expr] | None = None,
        shape: Any = None,
        shape_offset: int = 0,
        parameters: Sequence[sp.Symbol] = (),
    ) -> None:
        self.states = tuple(states)
        if not all(isinstance(s, sp.Symbol) for s in self.states):
            raise InputError("states must be sympy symbols")
        dim = len(self.states)
        fields = [] if drift is None else [drift]
        fields += list(controls)
        self.fields = [sp.Matrix(list(f)) for f in fields]
        for k, f in enumerate(self.fields):
            if f.shape != (dim, 1):
                raise InputError(
                    f"field {k} has {f.shape[0]} components; the state has {dim} coordinates"
                )
            extra = f.free_symbols - set(self.states) - set(parameters)
            if extra:
                raise InputError(
                    f"field {k} depends on {sorted(map(str, extra))}, which are not states; "
                    "substitute numbers for every parameter"
                )
        if len(self.fields) < 1 + (drift is not None):
            raise InputError("the system needs at least one control field")
        self.has_drift = drift is not None
        self.invariants = dict(invariants or {})
        self.shape = shape
        self.shape_offset = int(shape_offset)
        self.parameters = tuple(parameters)
        self._compiled: Any = None

    @property
    def dim(self) -> int:
        """State dimension."""
        return len(self.states)

    @property
    def n_controls(self) -> int:
        """Number of control fields."""
        return len(self.fields) - self.has_drift

    @property
    def drift(self) -> sp.Matrix | None:
        """The drift ``f`` (``None`` if driftless)."""
        return self.fields[0] if self.has_drift else None

    @property
    def controls(self) -> list[sp.Matrix]:
        """The control fields ``g_i``."""
        return self.fields[self.has_drift :]

    def core(self) -> Any:
        """The compiled Rust system (cached)."""
        if self._compiled is None:
            used = set().union(*(f.free_symbols for f in self.fields)) & set(self.parameters)
            if used:
                raise InputError(
                    f"the fields still contain the parameters {sorted(map(str, used))}; "
                    "substitute numbers before evaluating them"
                )
            ops, outs = compile_tape(self.fields, self.states)
            self._compiled = _core.ControlSystem.from_tape(
                ops,
                self.dim,
                outs,
                self.has_drift,
                None if self.shape is None else self.shape._core,
                self.shape_offset,
            )
        return self._compiled

    def __getstate__(self) -> dict[str, Any]:
        d = dict(self.__dict__)
        d["_compiled"] = None
        d.pop("_invariant_gradients", None)  # lambdified functions do not pickle
        return d


def compile_tape(
    fields: Sequence[sp.Matrix], states: Sequence[sp.Symbol]
) -> tuple[list[tuple[str, int, int, float]], list[list[int | None]]]:
    """A straight-line program for the fields (common subexpressions shared): operations
    ``(code, a, b, c)`` and, per field and component, a register or ``None`` for zero."""
    flat = [e for f in fields for e in f]
    repl, reduced = sp.cse(flat)
    index = {s: k for k, s in enumerate(states)}
    ops: list[tuple[str, int, int, float]] = []
    cache: dict[sp.Expr, int] = {}

    def push(code: str, a: int = 0, b: int = 0, c: float = 0.0) -> int:
        ops.append((code, a, b, c))
        return len(ops) - 1

    def fold(code: str, regs: list[int]) -> int:
        r = regs[0]
        for x in regs[1:]:
            r = push(code, r, x)
        return r

    def emit(e: sp.Expr) -> int:
        if e in cache:
            return cache[e]
        if e.is_Symbol:
            if e not in index:
                raise InputError(f"the fields use the symbol {e}, which is not a state")
            r = push("var", index[e])
        elif e.is_number:
            v = complex(sp.N(e))
            if v.imag != 0:
                raise InputError(f"the fields contain the complex constant {e}")
            r = push("const", 0, 0, v.real)
        elif e.is_Add:
            r = fold("add", [emit(a) for a in e.args])
        elif e.is_Mul:
            num = [a for a in e.args if not (a.is_Pow and a.exp.is_number and a.exp < 0)]
            den = [a.base ** (-a.exp) for a in e.args if a not in num]
            r = fold("mul", [emit(a) for a in num]) if num else push("const", 0, 0, 1.0)
            if den:
                r = push("div", r, fold("mul", [emit(a) for a in den]))
        elif e.is_Pow:
            if e.exp == -1:
                r = push("div", push("const", 0, 0, 1.0), emit(e.base))
            elif e.exp.is_number:
                r = push("pow", emit(e.base), 0, float(e.exp))
            else:  # a^b = exp(b ln a)
                r = emit(sp.exp(e.exp * sp.log(e.base)))
        elif isinstance(e, (sp.sin, sp.cos, sp.exp, sp.log)):
            code = {sp.sin: "sin", sp.cos: "cos", sp.exp: "exp", sp.log: "ln"}[type(e)]
            r = push(code, emit(e.args[0]))
        else:
            raise InputError(
                f"cannot compile {e} ({type(e).__name__}); the fields may use +, *, /, powers, "
                "sin, cos, exp and log"
            )
        cache[e] = r
        return r

    for sym, expr in repl:
        cache[sym] = emit(expr)
    regs = [None if e == 0 else emit(e) for e in reduced]
    dim = len(states)
    return ops, [regs[k * dim : (k + 1) * dim] for k in range(len(fields))]
