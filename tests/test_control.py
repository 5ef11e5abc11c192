"""Controllability: brackets against independent sources (sympy, finite motions, textbook
systems, conservation laws), ranks, scans and their determinism, bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

import swimrs
from conftest import ALLOWED, EXTREME, absurd_params, assert_refused, extreme_params
from swimrs import control, paper
from swimrs.control import SymbolicSystem

RNG = np.random.default_rng(5)


@pytest.fixture(scope="module")
def closed():
    return paper.ClosedFormModel()


@pytest.fixture(scope="module")
def conformal():
    return swimrs.Swimmer(swimrs.ConformalShape(2), mass=1.3, fluid_density=0.8)


@pytest.fixture(scope="module")
def radial():
    return swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1), solver="bie", n_boundary=64)


def state(n, impulse, scale=0.1):
    rigid = RNG.uniform(-1, 1, 6 if impulse == "free" else 3)
    return np.r_[rigid, RNG.uniform(-scale, scale, n)]


def test_jacobi_identity_holds_for_every_model(closed, conformal, radial):
    for model, scale in ((closed, 1.0), (conformal, 0.1), (radial, 1.0)):
        for impulse in ("zero", "free"):
            q = state(model.n_params, impulse, scale)
            b = control.lie_brackets(model, q, depth=2, impulse=impulse)
            big = max(np.abs(v).max() for v in b.values())
            jac = b["[g1,[g2,g3]]"] - b["[g2,[g1,g3]]"] + b["[g3,[g1,g2]]"]
            assert np.abs(jac).max() < 1e-9 * big
            if impulse == "free":
                jf = b["[f,[g1,g2]]"] - b["[g1,[f,g2]]"] + b["[g2,[f,g1]]"]
                assert np.abs(jf).max() < 1e-9 * big


def test_brackets_are_antisymmetric(closed):
    sysm = closed.control_system("free")
    swapped = SymbolicSystem(sysm.states, sysm.controls[::-1], drift=sysm.drift)
    for _ in range(5):
        q = state(3, "free", 1.0)
        a = control.lie_brackets(sysm, q, depth=1)
        b = control.lie_brackets(swapped, q, depth=1)
        # swapped g1, g3 = g3, g1: [g1,g3] swapped is [g3,g1]; [g1,g2] swapped is [g3,g2]
        assert np.allclose(b["[g1,g3]"], -a["[g1,g3]"], rtol=0, atol=1e-15)
        assert np.allclose(b["[g1,g2]"], -a["[g2,g3]"], rtol=0, atol=1e-15)
        assert np.allclose(b["[f,g1]"], a["[f,g3]"], rtol=0, atol=1e-15)


def test_numeric_brackets_of_the_closed_form_equal_its_sympy_brackets(closed):
    exact = control.lie_brackets_sympy(closed, depth=2, impulse="free")
    sysm = closed.control_system("free", symbolic=True)
    subs = {paper.M: closed.mass, paper.rho: closed.fluid_density, paper.eps: closed.eps}
    funcs = {k: sp.lambdify([sysm.states], v.subs(subs), "numpy") for k, v in exact.items()}
    for _ in range(4):
        q = state(3, "free", 1.5)
        num = control.lie_brackets(closed, q, depth=2, impulse="free")
        assert set(num) == set(exact)
        for k, v in num.items():
            ref = np.asarray(funcs[k](q), dtype=float).ravel()
            assert np.abs(v - ref).max() <= 1e-10 * max(1.0, np.abs(ref).max()), k


def _flow(model, impulse, q, column, sign, h):
    def rhs(_t, x):
        f, g = control.vector_fields(model, x, impulse)
        return sign * g[:, column]

    return solve_ivp(rhs, (0, h), q, rtol=1e-13, atol=1e-15, method="DOP853").y[:, -1]


@pytest.mark.parametrize("which", ["closed", "conformal"])
def test_finite_motion_along_a_commutator_is_the_bracket(which, closed, conformal):
    model = closed if which == "closed" else conformal
    q0 = state(model.n_params, "zero", 0.5 if which == "closed" else 0.05)
    br = control.lie_brackets(model, q0, depth=1, impulse="zero")["[g1,g2]"]
    hs = np.array([0.2, 0.1, 0.05])
    res = []
    for h in hs:
        q = q0
        for col, sign in ((0, 1), (1, 1), (0, -1), (1, -1)):
            q = _flow(model, "zero", q, col, sign, h)
        res.append(np.linalg.norm(q - q0 - h**2 * br))
    slope = np.polyfit(np.log(hs), np.log(res), 1)[0]
    assert slope > 2.7, (slope, res)
    assert res[-1] < 0.1 * hs[-1] ** 2 * np.linalg.norm(br)


def unicycle():
    x, y, th = sp.symbols("x y theta")
    return SymbolicSystem([x, y, th], [[sp.cos(th), sp.sin(th), 0], [0, 0, 1]])


def test_unicycle_has_rank_three_at_depth_one():
    r = control.lie_rank(unicycle(), [0.3, -1.0, 0.7], depth=1)
    assert r.rank == 3 and r.full
    assert r.spanning_words == ["g1", "g2", "[g1,g2]"]
    b = control.lie_brackets(unicycle(), [0, 0, 0.7], depth=1)["[g1,g2]"]
    assert np.allclose(b, [np.sin(0.7), -np.cos(0.7), 0], atol=1e-15)


def test_chained_form_needs_depth_three():
    x = sp.symbols("x1:6")
    g1 = [1, 0, x[1], x[2], x[3]]
    g2 = [0, 1, 0, 0, 0]
    sysm = SymbolicSystem(x, [g1, g2])
    q = RNG.uniform(-1, 1, 5)
    ranks = [control.lie_rank(sysm, q, depth=d).rank for d in (1, 2, 3)]
    assert ranks == [3, 4, 5]


def test_a_conserved_quantity_costs_one_rank_everywhere_and_is_named():
    x, y, z = sp.symbols("x y z")
    # rotations about the x and y axes preserve |q|^2
    sysm = SymbolicSystem(
        [x, y, z], [[0, -z, y], [z, 0, -x]], invariants={"r2": x**2 + y**2 + z**2}
    )
    for _ in range(20):
        r = control.lie_rank(sysm, RNG.uniform(-2, 2, 3), depth=3)
        assert r.rank == 2 and r.deficiency == 1
        assert r.conserved == ["r2"]
        assert "r2" in r.explanation


def test_free_impulse_rank_is_dim_minus_three_by_conservation(closed, conformal):
    for model in (closed, conformal):
        q = state(model.n_params, "free", 0.1)
        r = control.lie_rank(model, q, depth=2, impulse="free")
        assert r.rank == r.dim - 3
        assert sorted(r.conserved) == ["L", "P_x", "P_y"]
        # the printed closed form breaks the conservation laws and reaches rank 9
    printed = paper.ClosedFormModel(printed=True)
    r = control.lie_rank(printed, state(3, "free", 1.0), depth=2, impulse="free")
    assert r.rank == 9 and r.conserved == []


def test_vector_fields_are_the_equations_of_motion(conformal):
    # f + G u is the motion's right-hand side: compare with a one-step change of the simulation
    q = state(conformal.n_params, "free", 0.05)
    f, g = control.vector_fields(conformal, q, "free")
    assert f.shape == (10,) and g.shape == (10, 4)
    assert np.allclose(g[6:], np.eye(4))
    mr, n, _ = conformal.mass_matrices(q[6:])
    xi = np.linalg.solve(mr, q[3:6])
    c, s = np.cos(q[2]), np.sin(q[2])
    assert np.allclose(f[:3], [c * xi[0] - s * xi[1], s * xi[0] + c * xi[1], xi[2]], atol=1e-13)
    a = conformal.connection(q[6:])
    assert np.allclose(g[2], -a[2], atol=1e-13)
    jac = control.jacobians(conformal, q, "free")
    h = 1e-6
    for k in (2, 3, 7):
        e = np.zeros(10)
        e[k] = h
        fd = control.vector_fields(conformal, q + e)[1] - control.vector_fields(conformal, q - e)[1]
        assert np.abs(fd / (2 * h) - jac[1:, :, k].T).max() < 1e-7


def _box(dim, theta=True):
    lo, hi = -np.ones(dim), np.ones(dim)
    if theta:
        lo[2], hi[2] = -np.pi, np.pi
    return lo, hi


def test_scan_is_deterministic_across_chunks(closed):
    lo, hi = _box(6)
    a = control.rank_scan(closed, 5000, lo, hi, depth=1, seed=3, progress=False)
    core = control.system(closed, "zero").core
    parts = [core.scan(1, lo, hi, 3, s, c, 1e-8) for s, c in ((0, 1234), (1234, 3766))]
    joined = np.concatenate(parts)
    assert np.array_equal(a.states, joined[:, :6])
    assert np.array_equal(a.singular_values, joined[:, 7:])
    b = control.rank_scan(closed, 5000, lo, hi, depth=1, seed=4, progress=False)
    assert not np.array_equal(a.states, b.states)
    assert np.all((a.states >= lo) & (a.states <= hi))
    assert a.histogram == {6: 5000}
    assert a.most_singular(3).shape == (3, 6)


@pytest.mark.slow
def test_scan_is_identical_with_one_thread(closed, tmp_path):
    import subprocess
    import sys

    lo, hi = _box(9)
    a = control.rank_scan(closed, 3000, lo, hi, depth=2, impulse="free", seed=9, progress=False)
    code = (
        "import numpy as np; from swimrs import control, paper;"
        f"lo=np.array({lo.tolist()}); hi=np.array({hi.tolist()});"
        "r=control.rank_scan(paper.ClosedFormModel(), 3000, lo, hi, depth=2, impulse='free',"
        f" seed=9, progress=False); np.save({str(tmp_path / 'one.npy')!r}, r.singular_values)"
    )
    env = {**__import__("os").environ, "RAYON_NUM_THREADS": "1"}
    subprocess.run([sys.executable, "-c", code], check=True, env=env)
    assert np.array_equal(np.load(tmp_path / "one.npy"), a.singular_values)


@pytest.mark.slow
def test_scan_on_a_dask_cluster_is_identical(closed, conformal):
    distributed = pytest.importorskip("distributed")
    lo, hi = _box(6)
    ref = control.rank_scan(closed, 4000, lo, hi, depth=1, seed=11, progress=False)
    lo7, hi7 = _box(7)
    lo7[3:], hi7[3:] = -0.1, 0.1
    ref_full = control.rank_scan(conformal, 60, lo7, hi7, depth=2, seed=2, progress=False)
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        got = control.rank_scan(
            closed, 4000, lo, hi, depth=1, seed=11, client=client, chunk=900, progress=False
        )
        got_full = control.rank_scan(
            conformal, 60, lo7, hi7, depth=2, seed=2, client=client, chunk=25, progress=False
        )
    assert np.array_equal(got.states, ref.states)
    assert np.array_equal(got.singular_values, ref.singular_values)
    assert np.array_equal(got_full.singular_values, ref_full.singular_values)


def test_scan_summary_and_files(closed, tmp_path):
    import json

    lo, hi = _box(6)
    res = control.rank_scan(closed, 500, lo, hi, depth=1, progress=False)
    res.save(str(tmp_path / "scan.npz"))
    data = np.load(tmp_path / "scan.npz")
    assert np.array_equal(data["ranks"], res.ranks)
    summary = json.loads((tmp_path / "scan.json").read_text())
    assert summary["rank_histogram"] == {"6": 500}
    assert summary["most_singular"][0]["ratio"] == pytest.approx(res.ratio.min())


def test_bad_input_is_a_swimrs_error(closed, radial):
    lo, hi = _box(6)
    bad = [
        lambda: control.rank_scan(closed, 10, hi, lo),
        lambda: control.rank_scan(closed, 0, lo, hi),
        lambda: control.rank_scan(closed, -3, lo, hi),
        lambda: control.rank_scan(closed, 10, lo, hi, depth=0),
        lambda: control.rank_scan(closed, 10, lo[:4], hi),
        lambda: control.rank_scan(closed, 10, lo, hi, impulse="sometimes"),
        lambda: control.lie_rank(closed, np.zeros(6), depth=0),
        lambda: control.lie_rank(closed, np.zeros(6), impulse="none"),
        lambda: control.lie_rank(closed, np.zeros(6), tol=2.0),
        lambda: control.lie_rank(closed, np.zeros(6), algebra="weak"),
        lambda: control.lie_rank(closed, np.zeros(5)),
        lambda: control.lie_rank(closed, [0, 0, 0, np.nan, 0, 0]),
        # shapes outside the admissible set (radius 1 + 0.1 * 30 cos 2 sigma < 0)
        lambda: control.lie_rank(closed, [0, 0, 0, 30.0, 0, 0]),
        lambda: control.lie_rank(radial, [0, 0, 0, 30.0, 0, 0], depth=1),
        lambda: control.rank_scan(radial, 5, [0, 0, 0, 25, 0, 0], [0, 0, 0, 30, 0, 0], depth=1),
        lambda: control.lie_rank(radial, np.zeros(6), depth=8),
        lambda: control.vector_fields("a swimmer", np.zeros(6)),
        lambda: SymbolicSystem(sp.symbols("x y"), [[sp.Symbol("k"), 0]]).core(),
    ]
    for f in bad:
        with pytest.raises(swimrs.SwimrsError) as e:
            f()
        assert isinstance(e.value, ValueError)


def test_admissibility_errors_name_the_state(closed):
    with pytest.raises(swimrs.ShapeError, match="admissible"):
        control.rank_scan(closed, 4, [0, 0, 0, 29, 0, 0], [0, 0, 0, 30, 0, 0], depth=1)


def test_batched_ranks_equal_single_ranks_and_find_the_singular_circle(closed):
    # the derived closed form's first brackets degenerate on s2^2 + s3^2 = M / (2 pi eps^2 rho)
    radius = np.sqrt(closed.mass / (2 * np.pi * closed.eps**2 * closed.fluid_density))
    s2 = np.linspace(radius - 0.5, radius + 0.5, 1001)
    states = np.zeros((len(s2), 6))
    states[:, 2], states[:, 3], states[:, 4] = 0.4, 0.5, s2
    ranks, sv = control.lie_ranks(closed, states, depth=1)
    ratio = sv[:, -1] / sv[:, 0]
    assert abs(s2[np.argmin(ratio)] - radius) <= 1e-3
    for k in (0, 500, 1000):
        one = control.lie_rank(closed, states[k], depth=1)
        assert ranks[k] == one.rank and np.array_equal(sv[k], one.singular_values)
    on = np.r_[0.0, 0.0, 0.4, 0.5, radius * np.cos(0.7), radius * np.sin(0.7)]
    assert control.lie_rank(closed, on, depth=1).rank == 5
    assert control.lie_rank(closed, on, depth=2).rank == 6
    with pytest.raises(swimrs.InputError):
        control.lie_ranks(closed, np.zeros((3, 5)))


def test_any_bracket_word(closed, conformal):
    q = state(3, "free", 1.0)
    b = control.lie_brackets(closed, q, depth=2)
    # antisymmetry through words, and right-nested words agree with the general evaluation
    assert np.array_equal(control.lie_bracket(closed, q, "[g2,g1]"), -b["[g1,g2]"])
    assert np.allclose(
        control.lie_bracket(closed, q, "[g1,[g2,g3]]"), b["[g1,[g2,g3]]"], rtol=0, atol=1e-15
    )
    assert not np.any(control.lie_bracket(closed, q, "[[g1,g2],[g1,g2]]"))
    # a word that is not right-nested, against sympy
    word = "[[g1,g2],[f,g3]]"
    sysm = closed.control_system("free", symbolic=True)
    fields = dict(zip(["f", "g1", "g2", "g3"], sysm.fields, strict=True))

    def exact(w):
        return control.lie_bracket_words_sympy(fields, sysm.states, [w])[w]

    subs = {paper.M: closed.mass, paper.rho: closed.fluid_density, paper.eps: closed.eps}
    scale = max(np.abs(v).max() for v in b.values())
    nonzero = 0
    for word in ("[[g1,g2],[f,g3]]", "[[f,g1],[g2,g3]]", "[[f,g2],[f,g3]]", "[[g1,g3],[f,g1]]"):
        ref = sp.lambdify([sysm.states], exact(word).subs(subs), "numpy")(q)
        ref = np.asarray(ref, dtype=float).ravel()
        got = control.lie_bracket(closed, q, word)
        assert np.abs(got - ref).max() <= 1e-10 * max(np.abs(ref).max(), scale), word
        nonzero += np.abs(ref).max() > 1e-6 * scale
    assert nonzero >= 2
    # the full model: Jacobi identity in the form [[g1,g2],g3] + [[g2,g3],g1] + [[g3,g1],g2] = 0
    qc = state(4, "free", 0.1)
    terms = [
        control.lie_bracket(conformal, qc, w)
        for w in ("[[g1,g2],g3]", "[[g2,g3],g1]", "[[g3,g1],g2]")
    ]
    assert np.abs(sum(terms)).max() < 1e-9 * max(np.abs(t).max() for t in terms)
    ab = control.lie_bracket(conformal, qc, "[[f,g1],g2]")
    ba = control.lie_bracket(conformal, qc, "[g2,[f,g1]]")
    assert np.abs(ab + ba).max() <= 1e-9 * np.abs(ab).max()
    too_deep = "[g1,[g2,[g1,[g2,[g1,[g2,[g1,[g2,g3]]]]]]]]"  # depth 9 > 7
    for bad in ("[g1,g9]", "[g1,g2", "g1]", "[g1;g2]", too_deep):
        with pytest.raises(swimrs.InputError):
            control.lie_bracket(conformal, qc, bad)


BOX = (-0.5 * np.ones(6), 0.5 * np.ones(6))


def test_scan_of_too_many_states_points_to_the_summary(closed):
    with pytest.raises(swimrs.InputError, match='keep="summary"'):
        control.rank_scan(closed, 10**10, *BOX, depth=1, progress=False)


def test_summary_scan_agrees_with_the_full_scan(closed, tmp_path):
    full = control.rank_scan(closed, 50_000, *BOX, depth=1, seed=5, progress=False)
    summ = control.rank_scan(
        closed,
        50_000,
        *BOX,
        depth=1,
        seed=5,
        progress=False,
        keep="summary",
        chunk=7_000,
        most_singular=20,
        stream=tmp_path / "rows",
    )
    assert summ.histogram == full.histogram
    exact = full.quantiles()
    width = 10 ** (0.5 / control.RATIO_BINS_PER_DECADE)
    for q, v in summ.quantiles().items():
        assert exact[q] / width <= v <= exact[q] * width, (q, v, exact[q])
    assert summ.quantiles()[0.0] == exact[0.0] and summ.quantiles()[1.0] == exact[1.0]
    np.testing.assert_array_equal(summ.most_singular(20), full.most_singular(20))
    # the streamed chunks are the full scan's rows, bit for bit
    rows = np.concatenate([np.load(f)["rows"] for f in summ.files])
    assert len(summ.files) == 8
    np.testing.assert_array_equal(rows[:, :6], full.states)
    np.testing.assert_array_equal(rows[:, 6], full.ranks)
    saved = json.loads(summ.save(tmp_path / "summary").read_text())
    assert saved["rank_histogram"] == {str(k): v for k, v in full.histogram.items()}
    assert len(saved["most_singular"]) == 20


def test_summary_finds_the_singular_circle(closed):
    # the closed form's rank drops on a circle of shape space: the summary keeps those states
    lo = np.array([-1, -1, -np.pi, -3, -3, -3.0])
    summ = control.rank_scan(
        closed, 20_000, lo, -lo, depth=1, seed=1, progress=False, keep="summary"
    )
    full = control.rank_scan(closed, 20_000, lo, -lo, depth=1, seed=1, progress=False)
    assert summ.histogram == full.histogram
    np.testing.assert_array_equal(summ.most_singular(10), full.most_singular(10))


def test_full_scan_saves_atomically_with_a_path(closed, tmp_path):
    res = control.rank_scan(closed, 100, *BOX, depth=1, progress=False)
    path = res.save(tmp_path / "scan")
    assert path.name == "scan.npz" and (tmp_path / "scan.json").exists()
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []
    with np.load(path) as d:
        np.testing.assert_array_equal(d["ranks"], res.ranks)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        (dict(keep="some"), "keep='some' must be one of"),
        (dict(keep=np.zeros(2)), "keep=array"),
        (dict(impulse=np.zeros(2)), "impulse=array"),
        (dict(algebra=3), "algebra=3"),
        (dict(most_singular=-1), "most_singular=-1 must be between 0"),
        (dict(chunk=0), "chunk=0 must be between 1"),
        (dict(seed=2**64), "seed=18446744073709551616 must be between 0"),
    ],
)
def test_scan_options_are_checked(closed, kwargs, match):
    with pytest.raises(swimrs.InputError, match=match):
        control.rank_scan(closed, 10, *BOX, depth=1, progress=False, **kwargs)


def test_scan_counts_are_checked(closed):
    for n in (0, -1, 2**63, 2**64):
        with pytest.raises(swimrs.InputError, match=f"n={n} must be between 1 and"):
            control.rank_scan(closed, n, *BOX, depth=1, progress=False)


def test_deeply_nested_words_are_refused(closed):
    word = "[g1," * 2000 + "g2" + "]" * 2000
    with pytest.raises(swimrs.InputError, match="nests 2000 deep, above the limit of 32"):
        control.lie_bracket(closed, np.zeros(9), word)
    with pytest.raises(swimrs.InputError, match="word must be a string"):
        control.parse_word(5, ["g1"])


def test_state_names_bounds_its_count():
    assert control.state_names(2, "zero") == ["d1", "d2", "theta", "s1", "s2"]
    with pytest.raises(swimrs.InputError, match="n=10000000000 must be between 0 and 10000"):
        control.state_names(10**10)


CLOSED_FORM_BOX = """
model = paper.ClosedFormModel()
lo, hi = -np.ones(6), np.ones(6)
"""

ABSURD = {
    "rank_scan_1e10_states": CLOSED_FORM_BOX + "control.rank_scan(model, 10**10, lo, hi)",
    "rank_scan_2_63_states": CLOSED_FORM_BOX + "control.rank_scan(model, 2**63 - 1, lo, hi)",
    "rank_scan_1e10_states_swimmer": """
        sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
        control.rank_scan(sw, 10**10, -0.1 * np.ones(6), 0.1 * np.ones(6), depth=1)
    """,
    "lie_ranks_huge_depth_batch": CLOSED_FORM_BOX
    + "control.lie_ranks(model, np.zeros((1, 6)), depth=2**40)",
}


@pytest.mark.subprocess
@pytest.mark.parametrize("name", absurd_params(ABSURD))
def test_absurd_request_is_refused(name: str) -> None:
    assert_refused(ABSURD[name])


EXTREME_CASES = {
    "state_names n": "control.state_names(v)",
    "lie_rank depth": "control.lie_rank(SW, Q, depth=v)",
    "lie_brackets depth": "control.lie_brackets(SW, np.zeros(8), depth=v)",
    "lie_ranks depth": "control.lie_ranks(SW, Q[None], depth=v, progress=False)",
    "rank_scan n": "control.rank_scan(SW, v, -0.1 * np.ones(5), 0.1 * np.ones(5), depth=1, "
    "progress=False)",
    "rank_scan chunk": "control.rank_scan(SW, 10, -0.1 * np.ones(5), 0.1 * np.ones(5), depth=1, "
    "progress=False, chunk=v)",
    "rank_scan seed": "control.rank_scan(SW, 10, -0.1 * np.ones(5), 0.1 * np.ones(5), depth=1, "
    "progress=False, seed=v)",
    "ScanResult.most_singular k": "SCAN.most_singular(v)",
    "ScanResult.summary k": "SCAN.summary(v)",
}


@pytest.mark.subprocess
@pytest.mark.parametrize("case", extreme_params(EXTREME_CASES, {"rank_scan n"}))
def test_extreme_integers(case: str, extreme_sweeps: dict[str, dict[str, str]]) -> None:
    bad = {v: o for v, o in extreme_sweeps[case].items() if o not in ALLOWED}
    assert not bad, f"{case}: {bad}"
    assert len(extreme_sweeps[case]) == len(EXTREME)


def test_rank_zero_states_have_ratio_zero_in_every_view(tmp_path):
    x, y = sp.symbols("x y")
    zero = SymbolicSystem([x, y], [[0 * x, 0 * y]])
    res = control.rank_scan(zero, 50, [-1, -1], [1, 1], depth=1, progress=False)
    assert (res.ranks == 0).all()
    q = res.quantiles()
    assert all(v == 0.0 for v in q.values()), q
    summ = control.rank_scan(zero, 50, [-1, -1], [1, 1], depth=1, progress=False, keep="summary")
    assert summ.quantiles() == q
    res.save(tmp_path / "zero.npz")
    for f in tmp_path.iterdir():
        if f.suffix == ".json":
            json.loads(f.read_text())
    json.dumps(res.summary(), allow_nan=False)
