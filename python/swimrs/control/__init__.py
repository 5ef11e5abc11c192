r"""Controllability of the swimmer (the paper's Section 4): control vector fields, Lie brackets,
rank tests at a state and Monte Carlo rank scans: the fields (:mod:`.fields`), brackets and ranks
(:mod:`.brackets`), scans (:mod:`.scan`, on a cluster :mod:`.cluster`, results :mod:`.results`)
and exact sympy systems (:mod:`.symbolic`).

The equations of motion (Ham_reconstr) are a control-affine system (equation (4.2),
sist_non_lin_affine)

.. math::

   \dot q = f(q) + \sum_i g_i(q)\, u_i, \qquad u = \dot s:

- ``impulse="free"``: state :math:`q = (d_1, d_2, \theta, p_1, p_2, p_3, s)` of dimension
  :math:`6 + n`; the drift :math:`f` is the motion at :math:`\dot s = 0`
  (:math:`\xi = M_r^{-1} p`), :math:`g_i` the motion at :math:`\dot s = e_i` without the drift
  (:math:`\xi = -A_i`). Ranks are those of the strong accessibility algebra (definition sad):
  :math:`g_j` and every bracket :math:`[X_k, [\dots, [X_1, g_j]]]` with
  :math:`X \in \{f, g_1, \dots, g_n\}`.
- ``impulse="zero"``: the invariant set :math:`p = 0`; state :math:`(d_1, d_2, \theta, s)` of
  dimension :math:`3 + n`, driftless (equation (4.9), control_eq2), ranks of
  :math:`\mathrm{Lie}\{g_i\}`.

Depth :math:`d` takes every right-nested bracket of at most :math:`d + 1` fields (depth 1 is the
paper's 6 × 6 test). Brackets :math:`[X, Y] = DY\, X - DX\, Y` are computed in Rust with exact
Jacobians: the fields are evaluated on truncated Taylor polynomials (for the full swimmer, from
the exact shape derivatives of :math:`A` and :math:`M_r^{-1}`), so no finite differences enter.
The sympy brackets of :class:`SymbolicSystem` and of :class:`swimrs.paper.ClosedFormModel` are
exact.

**Rank tolerance.** The bracket columns are scaled to unit length (a bracket of depth :math:`k`
carries :math:`\varepsilon^{2k+2}` and the units of the state; the rank must not depend on
them); columns shorter than :math:`10^{-12}` times the longest count as zero; the rank is the
number of singular values above :math:`\mathrm{tol} \cdot \sigma_\mathrm{max}`, default
``tol = 1e-8`` (the full model's fields carry discretisation errors near :math:`10^{-12}`; a rank
decision closer than that is not a decision).
"""

from __future__ import annotations

from .brackets import (
    LieRank,
    lie_bracket,
    lie_bracket_words_sympy,
    lie_brackets,
    lie_brackets_sympy,
    lie_rank,
    lie_ranks,
    parse_word,
)
from .cluster import CLUSTER_WINDOW as CLUSTER_WINDOW
from .fields import ALGEBRAS as ALGEBRAS
from .fields import DEFAULT_TOL as DEFAULT_TOL
from .fields import MAX_NESTING as MAX_NESTING
from .fields import MAX_PARAMS as MAX_PARAMS
from .fields import ControlModel as ControlModel
from .fields import jacobians, state_names, system, vector_fields
from .results import RATIO_BINS_PER_DECADE as RATIO_BINS_PER_DECADE
from .results import RATIO_FLOOR as RATIO_FLOOR
from .results import Scan as Scan
from .results import ScanResult
from .results import ScanSummary as ScanSummary
from .scan import rank_scan
from .symbolic import SymbolicSystem, lie_bracket_sympy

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
