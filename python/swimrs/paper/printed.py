"""The formulas of the paper's Section 4 and Appendix exactly as printed, as sympy data.

These are the *claims* :mod:`swimrs.paper.report` checks — never inputs to a computation of the
package. State order ``(d1, d2, theta, [p1, p2, p3,] s1, s2, s3)``; ``R(theta)`` acts on
``(x, y, omega)`` as a rotation of ``(x, y)``. The fields carry the printed ``eps^2`` on every
row (the Appendix brackets are computed with that reading: they scale as ``eps^4``, ``eps^6``).
One typographic repair: the drift determinant's ``... - mu s_3) + + p_2 (...`` is read with a
single ``+``. ``mu`` stays a symbol (:data:`MU`); :data:`MU_VALUE` is ``2 pi rho / (M + pi rho)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import sympy as sp

from .closed_form import M, eps, rho

TH = sp.Symbol("theta", real=True)
D = sp.symbols("d1:3", real=True)
P = sp.symbols("p1:4", real=True)
S = sp.symbols("s1:4", real=True)
V = sp.symbols("Minv_p1:4", real=True)
#: the paper's shorthand, kept as a symbol; substitute MU_VALUE to compare with derived fields
MU = sp.Symbol("mu", positive=True)
MU_VALUE = 2 * sp.pi * rho / (M + sp.pi * rho)


def _rot(x: sp.Expr, y: sp.Expr, w: sp.Expr) -> list[sp.Expr]:
    c, s = sp.cos(TH), sp.sin(TH)
    return [c * x - s * y, s * x + c * y, w]


def _fields(with_p: bool) -> dict[str, sp.Matrix]:
    s1, s2, s3 = S
    p1, p2, _ = P
    mu, k = MU, 2 * sp.pi * rho / M
    rows = {
        "g1": (_rot(-(1 - mu) * s2, -(1 - mu) * s3, 0), [0, 0, -(1 - mu) * (s3 * p1 + s2 * p2)]),
        "g2": (_rot(-s1, 0, k * s3), [k * s3 * p2, -k * s3 * p1, s1 * p2]),
        "g3": (_rot(0, -s1, -k * s2), [-k * s2 * p2, k * s2 * p1, -s1 * p2]),
    }
    out = {}
    for i, (name, (rigid, imp)) in enumerate(rows.items()):
        shape = [int(j == i) for j in range(3)]
        out[name] = eps**2 * sp.Matrix(rigid + (imp if with_p else []) + shape)
    return out


def _drift() -> sp.Matrix:
    """control_eq_p2's drift, :math:`V = M_r^{-1} p` left as symbols."""
    v1, v2, v3 = V
    p1, p2, _ = P
    return sp.Matrix(_rot(v1, v2, v3) + [v3 * p2, v3 * p1, v2 * p1 - v1 * p2, 0, 0, 0])


def _vec(scale: sp.Expr, entries: list[sp.Expr], n_zero: int) -> sp.Matrix:
    return scale * sp.Matrix(entries + [0] * n_zero)


def _brackets_p0() -> dict[str, sp.Matrix]:
    s1, s2, s3 = S
    c, s = sp.cos(TH), sp.sin(TH)
    mu = MU
    e4 = eps**4
    return {
        "[g1,g2]": _vec(
            e4,
            [
                (
                    2 * sp.pi * s2 * s3 * (mu - 1) * rho * s
                    - c * (M * mu - 2 * sp.pi * s3**2 * (mu - 1) * rho)
                )
                / M,
                (
                    s * (2 * sp.pi * s3**2 * (mu - 1) * rho - M * mu)
                    - 2 * sp.pi * s2 * s3 * (mu - 1) * rho * c
                )
                / M,
            ],
            4,
        ),
        "[g1,g3]": _vec(
            e4,
            [
                (
                    s * (M * mu - 2 * sp.pi * s2**2 * (mu - 1) * rho)
                    - 2 * sp.pi * s2 * s3 * (mu - 1) * rho * c
                )
                / M,
                -(
                    c * (M * mu - 2 * sp.pi * s2**2 * (mu - 1) * rho)
                    + 2 * sp.pi * s2 * s3 * (mu - 1) * rho * s
                )
                / M,
            ],
            4,
        ),
        "[g2,g3]": _vec(
            e4,
            [
                2 * sp.pi * s1 * rho * (s2 * s + s3 * c) / M,
                2 * sp.pi * s1 * rho * (s3 * s - s2 * c) / M,
                -4 * sp.pi * rho / M,
            ],
            3,
        ),
    }


def _brackets_p() -> dict[str, sp.Matrix]:
    s1, s2, s3 = S
    p1, p2, _ = P
    c, s = sp.cos(TH), sp.sin(TH)
    mu, pi = MU, sp.pi
    e4, e6 = eps**4, eps**6
    b0 = _brackets_p0()

    def rigid(name: str) -> list[sp.Expr]:
        return [e / e4 for e in b0[name][:3]]

    return {
        "[g1,g2]": _vec(
            e4,
            rigid("[g1,g2]")
            + [0, 0, (2 * pi * s3 * (mu - 1) * rho * (p1 * s2 - p2 * s3) - M * p2 * (mu - 2)) / M],
            3,
        ),
        "[g1,g3]": _vec(
            e4,
            rigid("[g1,g3]")
            + [
                0,
                0,
                2 * pi * s2 * (mu - 1) * rho * (p1 * s2 + p2 * s3) / M
                - M * (p1 * (mu - 1) + p2) / M,
            ],
            3,
        ),
        "[g2,g3]": _vec(
            e4,
            rigid("[g2,g3]")
            + [
                -4 * pi * rho * (M * p2 - 2 * pi * p1 * s2 * s3 * rho) / M**2,
                -8 * pi**2 * p2 * s2 * s3 * rho**2 / M**2,
                2 * pi * p1 * s1 * rho * (s2 + s3) / M,
            ],
            3,
        ),
        "[g1,[g2,g3]]": _vec(
            e6,
            [
                -2 * pi * (2 * mu - 3) * rho * (s2 * s + s3 * c) / M,
                2 * pi * (2 * mu - 3) * rho * (s2 * c - s3 * s) / M,
                0,
                0,
                0,
                2
                * pi
                * rho
                * (
                    M * (p1 * (s2 + s3) + 2 * p2 * s3 * (mu - 1))
                    + 4 * pi * s2 * s3 * (mu - 1) * rho * (p2 * s2 - p1 * s3)
                )
                / M**2,
            ],
            3,
        ),
        "[g2,[g2,g3]]": _vec(
            e6,
            [
                2
                * pi
                * s1
                * rho
                * (s * (3 * M - 2 * pi * s3**2 * rho) + 2 * pi * s2 * s3 * rho * c)
                / M**2,
                2 * pi * s1 * rho * (2 * pi * s3 * rho * (s2 * s + s3 * c) - 3 * M * c) / M**2,
                0,
                16 * pi**2 * s3 * rho**2 * (M * p1 + 2 * pi * p2 * s2 * s3 * rho) / M**3,
                -16 * pi**2 * s3 * rho**2 * (M * p2 - 2 * pi * p1 * s2 * s3 * rho) / M**3,
                2 * pi * s1 * rho * (M * p1 + 2 * pi * p2 * s3 * rho * (3 * s2 + s3)) / M**2,
            ],
            3,
        ),
        "[g3,[g2,g3]]": _vec(
            e6,
            [
                2
                * pi
                * s1
                * rho
                * (c * (3 * M - 2 * pi * s2**2 * rho) + 2 * pi * s2 * s3 * rho * s)
                / M**2,
                2 * pi * s1 * rho * (3 * M * s - 2 * pi * s2 * rho * (s2 * s + s3 * c)) / M**2,
                0,
                16 * pi**2 * s2 * rho**2 * (M * p1 - 2 * pi * p2 * s2 * s3 * rho) / M**3,
                -16 * pi**2 * s2 * rho**2 * (M * p2 - 2 * pi * p1 * s2 * s3 * rho) / M**3,
                2 * pi * s1 * rho * (M * p1 - 2 * pi * p2 * s2 * rho * (s2 + 3 * s3)) / M**2,
            ],
            3,
        ),
    }


def _det_p0() -> sp.Expr:
    s2, s3 = S[1], S[2]
    mu = MU
    return (
        4
        * sp.pi
        * mu
        * rho
        * eps**18
        * (mu * M - 2 * sp.pi * (mu - 1) * rho * (s2**2 + s3**2))
        / M**2
    )


def _det_drift() -> sp.Expr:
    s2, s3 = S[1], S[2]
    p1, p2, _ = P
    mu, pi = MU, sp.pi
    big = (
        M**2
        * (
            p1 * ((2 * (mu - 3) * mu + 3) * s2 - mu * s3)
            + p2 * ((2 * mu - 3) * s2 + ((9 - 4 * mu) * mu - 6) * s3)
        )
        - 2
        * pi
        * (mu - 1)
        * M
        * rho
        * (
            2 * mu * p1 * s2 * (s2**2 - 2 * s3**2)
            - p1 * (s2 + s3) * (4 * s2**2 - 3 * s2 * s3 + s3**2)
            - p2 * s3 * (-2 * mu * s2**2 + s2**2 + s3**2)
        )
        + 8 * pi**2 * (mu - 1) ** 2 * rho**2 * s2 * s3 * (s2**2 + s3**2) * (p2 * s2 - p1 * s3)
    )
    return (
        8192
        / M**10
        * pi**7
        * mu
        * p2
        * rho**7
        * s2**2
        * s3**2
        * eps**36
        * (M * p2 - 2 * pi * p1 * rho * s2 * s3)
        * big
    )


@dataclass
class PrintedPaper:
    """Everything Section 4 and the Appendix print; replace any entry to test the report."""

    fields_p0: dict[str, sp.Matrix] = field(default_factory=lambda: _fields(False))
    fields_p: dict[str, sp.Matrix] = field(default_factory=lambda: _fields(True))
    drift_p: sp.Matrix = field(default_factory=lambda: _drift())
    brackets_p0: dict[str, sp.Matrix] = field(default_factory=_brackets_p0)
    brackets_p: dict[str, sp.Matrix] = field(default_factory=_brackets_p)
    det_p0: sp.Expr = field(default_factory=_det_p0)
    det_p0_words: tuple[str, ...] = ("g1", "g2", "g3", "[g1,g2]", "[g2,g3]", "[g1,g3]")
    det_p0_zero_set: str = "s2 = s3 = 0"
    det_drift: sp.Expr = field(default_factory=_det_drift)
    det_drift_words: tuple[str, ...] = (
        "g1",
        "g2",
        "g3",
        "[g1,g2]",
        "[g1,g3]",
        "[g2,g3]",
        "[g1,[g2,g3]]",
        "[g2,[g2,g3]]",
        "[g3,[g2,g3]]",
    )
    claimed_rank_p0: int = 6
    claimed_rank_p: int = 9

    def with_(self, **changes: Any) -> PrintedPaper:
        """A copy with some entries replaced."""
        return replace(self, **changes)
