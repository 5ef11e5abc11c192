"""Brackets of any depth on the full swimmer (issue 22): the shape jets of the exterior solve
feed the same jet machinery as the closed form, so depth 3 and beyond are exact. Checked against
finite differences of the lower brackets, against the derived closed form in the small-eps
limit, and by the rank at depth 3."""

import numpy as np
import pytest

import swimrs
from swimrs import control
from swimrs.paper import ClosedFormModel

Q = np.array([0.0, 0.0, 0.3, 0.02, -0.01, 0.005, 0.6, -0.4, 0.9])  # (d, theta, p, s)


@pytest.fixture(scope="module")
def full():
    return swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1), mass=1.0, fluid_density=1.0)


def _directional(sw, word, q, v, h=1e-5):
    """Central difference of the field `word` along `v`."""
    b = lambda x: control.lie_bracket(sw, x, word)  # noqa: E731
    return (b(q + h * v) - b(q - h * v)) / (2 * h)


@pytest.mark.parametrize(
    "x, y", [("[g1,g2]", "[f,g3]"), ("g1", "[g2,[g1,g3]]"), ("[f,g1]", "[g2,g3]")]
)
def test_depth_three_brackets_are_the_derivatives_of_the_lower_ones(full, x, y):
    # [X, Y] = DY X - DX Y, the Jacobians by central differences of the lower brackets (their
    # own exactness is checked at depth <= 2 elsewhere); step 1e-5: error ~1e-10 relative
    word = f"[{x},{y}]"
    got = control.lie_bracket(full, Q, word)
    X, Y = control.lie_bracket(full, Q, x), control.lie_bracket(full, Q, y)
    fd = _directional(full, y, Q, X) - _directional(full, x, Q, Y)
    scale = np.abs(got).max()
    assert scale > 1e-8
    assert np.abs(got - fd).max() < 1e-7 * scale, (got, fd)


def test_depth_four_runs_and_the_depth_limit_names_the_range(full):
    w = control.lie_bracket(full, Q, "[g1,[g2,[g1,[g2,g3]]]]")
    assert np.all(np.isfinite(w)) and np.abs(w).max() > 0
    with pytest.raises(swimrs.InputError, match="1 <= depth <= 7"):
        control.lie_rank(full, Q, depth=8, impulse="free")


def test_full_and_closed_form_agree_in_the_small_eps_limit_where_the_expansion_reaches():
    # the closed form keeps the connection to the orders its derivation carries: its fields and
    # first brackets tend to the full model's with a relative error O(eps) (measured: g1 0.4 %
    # and [g1,g2] 1.0 % at eps = 0.01, halving with eps). Deeper brackets of the translation
    # start at eps^4, beyond that truncation: [g1,[g2,g3]] of the full model is 5.0 times the
    # closed form's as eps -> 0 (4.97, 5.00, 5.00 at eps = 0.02, 0.01, 0.005 in d1), and its
    # rotation (eps^4 in the full model) is identically zero in the closed form. Found with the
    # full model's depth-3 brackets; reported in the paper findings.
    qz = np.array([0.0, 0.0, 0.3, 0.6, -0.4, 0.9])
    rel = {"g1": [], "[g1,g2]": []}
    ratio = []
    for eps in (0.02, 0.01, 0.005):
        sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(eps), mass=1.0, fluid_density=1.0)
        cf = ClosedFormModel(mass=1.0, fluid_density=1.0, eps=eps)
        for w in rel:
            a = control.lie_bracket(sw, qz, w, impulse="zero")[:2]
            b = control.lie_bracket(cf, qz, w, impulse="zero")[:2]
            rel[w].append(np.abs(a - b).max() / np.abs(b).max())
        a = control.lie_bracket(sw, qz, "[g1,[g2,g3]]", impulse="zero")
        b = control.lie_bracket(cf, qz, "[g1,[g2,g3]]", impulse="zero")
        ratio.append(a[0] / b[0])
        assert b[2] == 0.0 and abs(a[2]) > 10 * eps**5
    for w, r in rel.items():
        slopes = np.log2(np.array(r[:-1]) / np.array(r[1:]))
        assert np.all((slopes > 0.7) & (slopes < 1.3)), (w, r)
    assert np.all(np.abs(np.array(ratio) - 5.0) < 0.15), ratio


def test_the_rank_at_depth_three(full):
    # zero impulse: the six directions of (d, theta, s) are spanned at every depth, the
    # smallest singular value of the unit columns well above the threshold; free impulse: the
    # rank stays 6 of 9 at depth 3, bounded by the three conserved components of the spatial
    # impulse (the body-frame impulse is fixed by them and the pose), the trailing three
    # singular values at rounding
    qz = np.r_[Q[:3], Q[6:]]
    for depth in (1, 2, 3):
        r = control.lie_rank(full, qz, depth=depth)
        assert r.rank == 6 and r.singular_values[-1] > 0.5
    r = control.lie_rank(full, Q, depth=3, impulse="free")
    assert r.rank == 6
    assert r.singular_values[5] > 0.5 and r.singular_values[6] < 1e-14
