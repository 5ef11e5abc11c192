"""Articulated chains: the isolated-link model against Lamb's coefficients assembled here, the
interaction's far-apart limit, the scallop theorem, impulse conservation, clear errors."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import swimrs
from swimrs import gaits

RHO = 1.2


def lamb_chain_form(
    s: np.ndarray, n_links: int, length: float, aspect: float, sep: float, mass: float
) -> np.ndarray:
    """The full (3 + n)^2 form of GSP's ellipse chain with isolated links, written from Lamb's
    added masses (``rho pi b^2``, ``rho pi a^2``, ``rho pi (a^2 - b^2)^2 / 8`` in the link's axes
    about its centre) and the links' masses and inertias, the kinematics differentiated by the
    complex step (exact to rounding)."""
    a, b = length / 2, aspect * length / 2
    tip = a + sep / 2
    n = n_links - 1
    m_k = mass / n_links

    def poses(s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        # link frames in link 0's frame, then the centre-of-mass, mean-angle frame
        th = np.concatenate([[0.0], np.cumsum(s)]).astype(s.dtype)
        x = [np.zeros(2, dtype=s.dtype)]
        for k in range(n):
            e0 = np.array([np.cos(th[k]), np.sin(th[k])])
            e1 = np.array([np.cos(th[k + 1]), np.sin(th[k + 1])])
            x.append(x[k] + tip * e0 + tip * e1)
        xs = np.array(x)
        r, tr = xs.mean(0), th.mean()
        rot = np.array([[np.cos(tr), np.sin(tr)], [-np.sin(tr), np.cos(tr)]])
        return (xs - r) @ rot.T, th - tr, np.array([tr])

    s = np.asarray(s, dtype=float)
    c, phi, _ = poses(s)
    dc = np.zeros((n_links, 2, n))
    dphi = np.zeros((n_links, n))
    for j in range(n):
        h = 1e-30
        sc = s.astype(complex)
        sc[j] += 1j * h
        cc, pc, _ = poses(sc)
        dc[:, :, j] = cc.imag / h
        dphi[:, j] = pc.imag / h
    d = 3 + n
    out = np.zeros((d, d))
    fluid = RHO * np.pi * np.array([b**2, a**2, (a**2 - b**2) ** 2 / 8])
    body = np.array([m_k, m_k, m_k * (a**2 + b**2) / 4])
    for k in range(n_links):
        # (U_x, U_y, Omega) of link k's centre per unit (v_x, v_y, omega, s')
        jac = np.zeros((3, d))
        jac[0, 0] = jac[1, 1] = jac[2, 2] = 1.0
        jac[0, 2], jac[1, 2] = -c[k, 1], c[k, 0]
        jac[:2, 3:] = dc[k]
        jac[2, 3:] = dphi[k]
        rot = np.array([[np.cos(phi[k]), np.sin(phi[k])], [-np.sin(phi[k]), np.cos(phi[k])]])
        local = jac.copy()
        local[:2] = rot @ jac[:2]
        out += local.T @ np.diag(fluid) @ local + jac.T @ np.diag(body) @ jac
    return out


def full_form(sw: swimrs.ChainSwimmer, s: np.ndarray) -> np.ndarray:
    mr, nn, md = sw.mass_matrices(s)
    return np.block([[mr, nn], [nn.T, md]])


@pytest.mark.parametrize("n_links", [2, 3, 5])
def test_isolated_links_equal_lambs_matrices(n_links: int) -> None:
    chain = swimrs.ChainShape.ellipses(n_links, length=1.0, aspect=0.1, separation=0.1)
    sw = swimrs.Swimmer(chain, mass=2.0, fluid_density=RHO, interaction=False)
    rng = np.random.default_rng(n_links)
    for _ in range(3):
        s = rng.uniform(-1.0, 1.0, n_links - 1)
        got, want = full_form(sw, s), lamb_chain_form(s, n_links, 1.0, 0.1, 0.1, 2.0)
        assert np.abs(got - want).max() < 1e-13 * np.abs(want).max(), (s, got - want)


def test_the_interaction_vanishes_as_the_links_move_apart() -> None:
    s = np.array([0.5, -0.4])
    diffs = []
    for sep in (0.5, 2.0, 8.0):
        chain = swimrs.ChainShape.ellipses(3, aspect=0.2, separation=sep)
        on = swimrs.Swimmer(chain, fluid_density=RHO, interaction=True).links_added_mass(s)
        off = swimrs.Swimmer(chain, fluid_density=RHO, interaction=False).links_added_mass(s)
        diffs.append(np.abs(on - off).max() / np.abs(off).max())
    assert diffs[0] > diffs[1] > diffs[2]
    # the coupling of two links a distance d apart decays like d^-2
    assert diffs[2] < 0.01 and diffs[1] / diffs[2] > 8, diffs


@pytest.mark.parametrize("interaction", [False, pytest.param(True, marks=pytest.mark.slow)])
def test_a_two_link_chain_returns_to_its_start_after_every_stroke(interaction: bool) -> None:
    # the scallop theorem: one shape variable, zero impulse, any periodic stroke
    sw = swimrs.Swimmer(
        swimrs.ChainShape.ellipses(2, aspect=0.15, separation=0.2),
        fluid_density=RHO,
        interaction=interaction,
    )
    g = gaits.Fourier(2 * np.pi, mean=[0.3], cos=[[0.6], [0.2]], sin=[[0.1], [-0.3]])
    tr = sw.simulate(g, 2 * np.pi, rtol=1e-12, atol=1e-14)
    assert np.abs(tr.pose[-1]).max() < 1e-12, tr.pose[-1]
    assert np.abs(tr.pose).max() > 1e-3  # it did move within the stroke


def test_a_three_link_chain_swims_and_conserves_its_impulse() -> None:
    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=False)
    g = gaits.Circle((0, 1), 0.6, 2 * np.pi, 2)
    net = sw.holonomy(g)
    assert abs(net[0]) > 1e-3  # a loop in the joint angles swims
    tr = sw.simulate(g, 2 * np.pi, impulse=(0.05, -0.02, 0.01), rtol=1e-11, atol=1e-13)
    drift = tr.invariant_drift()
    assert drift["spatial_impulse"] < 1e-9 and drift["angular_impulse"] < 1e-9, drift


def test_chains_refuse_bad_input_clearly() -> None:
    chain = swimrs.ChainShape.ellipses(3, separation=0.1)
    with pytest.raises(swimrs.ShapeError, match="links 0 and 1"):
        swimrs.Swimmer(chain, margin=0.05).connection([2.5, 0.0])
    with pytest.raises(swimrs.ShapeError, match="the links overlap.*link 0"):
        swimrs.Swimmer(chain).connection([3.1, 0.0])
    with pytest.raises(swimrs.InputError, match="frame"):
        swimrs.Swimmer(chain, frame=3)
    with pytest.raises(swimrs.InputError, match="n_links"):
        swimrs.ChainShape.ellipses(1)
    with pytest.raises(swimrs.InputError, match="order=3 must be between 1 and 2"):
        swimrs.Swimmer(chain).connection_derivatives([0.1, 0.2], order=3)


def test_the_interaction_changes_the_net_motion_of_a_stroke_but_not_its_symmetry() -> None:
    # GSP's three-link swimmer, one loop in the joint angles: the links' interaction through
    # the fluid changes the net displacement; both models keep the net rotation zero (the loop is
    # symmetric under the chain's reversal), and far-apart links recover the isolated model
    g = gaits.Circle((0, 1), 0.6, 2 * np.pi, 2)
    nets = {}
    for inter in (False, True):
        sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=inter)
        nets[inter] = sw.holonomy(g, rtol=1e-10, atol=1e-12)
    assert abs(nets[True][2]) < 1e-9 and abs(nets[False][2]) < 1e-9
    rel = abs(nets[True][0] - nets[False][0]) / abs(nets[False][0])
    assert 0.02 < rel < 0.5, nets


@pytest.mark.parametrize("interaction", [False, True])
def test_mass_matrix_derivatives_agree_with_differences(interaction: bool) -> None:
    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=interaction)
    s = np.array([0.4, -0.3])
    dm = sw.mass_matrix_derivatives(s)
    da = sw.connection_derivatives(s)
    for q in range(2):
        h = 1e-3
        e = np.zeros(2)
        e[q] = h
        # fourth-order central differences: error about h^4 f^(5) ~ 1e-12
        fd = -full_form(sw, s + 2 * e) + 8 * full_form(sw, s + e)
        fd -= 8 * full_form(sw, s - e) - full_form(sw, s - 2 * e)
        fd /= 12 * h
        assert np.abs(fd - dm[q]).max() < 1e-10 * np.abs(dm[q]).max()
        c = [sw.connection(s + k * e) for k in (-2, -1, 1, 2)]
        fa = (c[0] - 8 * c[1] + 8 * c[2] - c[3]) / (12 * h)
        assert np.abs(fa - da[q]).max() < 1e-10 * np.abs(da[q]).max()
    # the curvature from them: F_01 = d_0 A_1 - d_1 A_0 - [A_0, A_1]
    a, f = sw.connection(s), sw.curvature(s)
    br = np.array(
        [-a[2, 0] * a[1, 1] + a[2, 1] * a[1, 0], a[2, 0] * a[0, 1] - a[2, 1] * a[0, 0], 0.0]
    )
    assert np.allclose(f[:, 0, 1], da[0][:, 1] - da[1][:, 0] - br, rtol=0, atol=1e-14)
    assert np.allclose(f[:, 1, 0], -f[:, 0, 1], rtol=0, atol=1e-15)


def test_small_loops_of_a_three_link_chain_obey_the_curvature_law() -> None:
    # net motion = exp(-F area) + O(r^3) about the loop's start; with the third-order term
    # (the curvature's derivative, from the second derivatives of A) the remainder is O(r^4)
    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=False)
    s0 = np.array([0.4, -0.3])
    radii = np.array([0.2, 0.1, 0.05])
    rem2, rem3 = [], []
    for r in radii:
        c = s0.copy()
        c[0] -= r
        g = gaits.Circle((0, 1), r, 2 * np.pi, 2, center=c)
        net = sw.holonomy(g, rtol=1e-12, atol=1e-15)
        rem2.append(np.abs(net - sw.geometric_phase(g, order=2)).max())
        rem3.append(np.abs(net - sw.geometric_phase(g, order=3)).max())
    slope2 = np.polyfit(np.log(radii), np.log(rem2), 1)[0]
    slope3 = np.polyfit(np.log(radii), np.log(rem3), 1)[0]
    # measured 2026-12-25: 2.92 and 4.11
    assert 2.7 < slope2 < 3.3, (slope2, rem2)
    assert 3.7 < slope3 < 4.4, (slope3, rem3)


@pytest.mark.parametrize("interaction", [False, True])
def test_chain_brackets_at_depth_one_and_the_rank(interaction: bool) -> None:
    from swimrs import control

    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=interaction)
    s = np.array([0.4, -0.3])
    q = np.r_[0.1, -0.2, 0.3, s]  # (d1, d2, theta, s): the impulse-free system
    # [g1, g2] against differences of the fields along each other
    a = sw.connection(s)
    da = sw.connection_derivatives(s)
    br = control.lie_bracket(sw, q, "[g1,g2]", impulse="zero")
    c, sn = np.cos(q[2]), np.sin(q[2])
    rot = np.array([[c, -sn, 0], [sn, c, 0], [0, 0, 1]])

    def g(i: int, qq: np.ndarray, xi: np.ndarray) -> np.ndarray:
        cc, ss = np.cos(qq[2]), np.sin(qq[2])
        r = np.array([[cc, -ss, 0], [ss, cc, 0], [0, 0, 1]])
        out = np.zeros(5)
        out[:3] = r @ (-xi)
        out[3 + i] = 1.0
        return out

    # the bracket [g1, g2] = Dg2 g1 - Dg1 g2; g_i depends on theta (through R) and s (through A)
    def jac(i: int) -> np.ndarray:
        j = np.zeros((5, 5))
        xi = a[:, i]
        j[:3, 2] = rot @ np.array([[0, -1, 0], [1, 0, 0], [0, 0, 0]]) @ (-xi)
        for m in range(2):
            j[:3, 3 + m] = rot @ (-da[m][:, i])
        return j

    want = jac(1) @ g(0, q, a[:, 0]) - jac(0) @ g(1, q, a[:, 1])
    assert np.allclose(br, want, rtol=0, atol=1e-12 * np.abs(want).max())
    r = control.lie_rank(sw, q, depth=1, impulse="zero")
    assert r.rank == 3  # g1, g2, [g1, g2] on (d, theta, s): rank 3 of 5 at depth 1
    # depth 2 (the second derivatives of A) spans the whole state: controllable
    assert control.lie_rank(sw, q, depth=2, impulse="zero").rank == 5
    box = ([-1, -1, -3, -1, -1], [1, 1, 3, 1, 1])
    scan = control.rank_scan(sw, 5, *box, depth=2, impulse="zero", progress=False)
    assert isinstance(scan, control.ScanResult) and scan.ranks.min() == 5
    with pytest.raises(swimrs.InputError, match="depth|order"):
        control.lie_rank(sw, q, depth=3, impulse="zero")


@pytest.mark.parametrize("interaction", [False, True])
def test_chain_second_derivatives_equal_differences_of_the_first(interaction: bool) -> None:
    # the exact d2A (kinematics to third order, the many-body solve differentiated twice)
    # against fourth-order differences of the exact dA, and d2 of the full form likewise
    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=interaction)
    s, h = np.array([0.4, -0.3]), 1e-3
    d2a = sw.connection_derivatives(s, order=2)
    d2m = sw.mass_matrix_derivatives(s, order=2)
    assert np.array_equal(d2a[0, 1], d2a[1, 0]) and np.array_equal(d2m[0, 1], d2m[1, 0])
    for q in range(2):
        e = np.zeros(2)
        e[q] = h
        c = [sw.connection_derivatives(s + k * e) for k in (-2, -1, 1, 2)]
        m = [sw.mass_matrix_derivatives(s + k * e) for k in (-2, -1, 1, 2)]
        fa = (c[0] - 8 * c[1] + 8 * c[2] - c[3]) / (12 * h)
        fm = (m[0] - 8 * m[1] + 8 * m[2] - m[3]) / (12 * h)
        # measured 2026-12-25: 3e-12 relative at most
        assert np.abs(fa - d2a[:, q]).max() < 1e-10 * np.abs(d2a).max()
        assert np.abs(fm - d2m[:, q]).max() < 1e-10 * np.abs(d2m).max()
    with pytest.raises(swimrs.InputError, match="order"):
        sw.connection_derivatives(s, order=3)


def test_a_depth_two_chain_bracket_equals_differences_of_the_depth_one_fields() -> None:
    # [g1, [g1, g2]] = D[g1, g2] g1 - Dg1 [g1, g2], the Jacobians by differences of the exact
    # depth-1 fields (interacting links, zero impulse)
    from swimrs import control

    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=True)
    q = np.r_[0.1, -0.2, 0.3, 0.4, -0.3]

    def g1(x: np.ndarray) -> np.ndarray:
        return np.asarray(control.lie_bracket(sw, x, "g1", impulse="zero"))

    def b12(x: np.ndarray) -> np.ndarray:
        return np.asarray(control.lie_bracket(sw, x, "[g1,g2]", impulse="zero"))

    def along(f: Any, x: np.ndarray, v: np.ndarray, h: float = 1e-3) -> np.ndarray:
        return (-f(x + 2 * h * v) + 8 * f(x + h * v) - 8 * f(x - h * v) + f(x - 2 * h * v)) / (
            12 * h
        )

    want = along(b12, q, g1(q)) - along(g1, q, b12(q))
    got = control.lie_bracket(sw, q, "[g1,[g1,g2]]", impulse="zero")
    # measured 2026-12-25: 3e-12 relative
    assert np.abs(got - want).max() < 1e-9 * np.abs(want).max()


def test_the_stroke_tabulated_along_its_period_equals_the_solve_per_step() -> None:
    # a Fourier gait tabulates the rows along the stroke; the same stroke as a callable solves
    # at every right-hand side: two paths, one answer
    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=False)
    g = gaits.Circle((0, 1), 0.6, 2 * np.pi, 2)
    tab = sw.simulate(g, 2 * np.pi, impulse=(0.02, 0.0, 0.01), rtol=1e-11, atol=1e-13)
    assert tab.solver_info["method"] == "along_stroke"
    f = gaits.FunctionGait(lambda t: (g(t)[0], g(t)[1]), 2, period=2 * np.pi)
    solve = sw.simulate(f, 2 * np.pi, impulse=(0.02, 0.0, 0.01), rtol=1e-11, atol=1e-13)
    assert solve.solver_info["method"] == "solve"
    assert np.abs(tab.pose[-1] - solve.pose[-1]).max() < 1e-10


def test_the_interacting_chain_equals_an_independent_numpy_nystrom_assembly() -> None:
    # benches/bench_bodies.py's baseline: kinematics by the complex step, the links' added mass
    # by a dense NumPy Nystrom solve at 256 nodes per link (Kress's splitting), F^T M F + body
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benches"))
    import bench_bodies

    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=1.0, interaction=True)
    for s in (np.array([0.3, -0.2]), np.array([-1.1, 0.7])):
        want = bench_bodies.chain_form(s, 256)
        got = full_form(sw, s)
        assert np.abs(got - want).max() < 1e-12 * np.abs(want).max()


@pytest.mark.parametrize("interaction", [False, True])
def test_the_net_motion_gradient_of_a_chain_stroke_agrees_with_differences(
    interaction: bool,
) -> None:
    from swimrs import design

    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=interaction)
    g = gaits.Fourier(2 * np.pi, mean=[0.1, -0.1], cos=[[0.5, 0.0]], sin=[[0.0, 0.5]])
    net, jac = design.net_motion_gradient(sw, g)
    assert np.allclose(net, sw.holonomy(g), rtol=0, atol=1e-10)
    h = 1e-4
    for col in (0, 2, 5):  # a mean, a cosine and a sine coefficient
        theta = design.fourier_coefficients(g)
        nets = []
        for k in (-1, 1):
            th = theta.copy()
            th[col] += k * h
            gk = gaits.Fourier(2 * np.pi, th[:2], th[2:4].reshape(1, 2), th[4:].reshape(1, 2))
            nets.append(sw.holonomy(gk, rtol=1e-12, atol=1e-14))
        fd = (nets[1] - nets[0]) / (2 * h)
        assert np.abs(fd - jac[:, col]).max() < 1e-7, (col, fd, jac[:, col])


@pytest.mark.parametrize("interaction", [False, True])
def test_the_gradient_along_the_stroke_equals_the_gradient_solving_at_every_step(
    interaction: bool,
) -> None:
    # two paths of the stroke sensitivities: the chain's rows and their exact derivatives
    # interpolated in time along the stroke (local=True), and the solve at every right-hand side
    from swimrs import design

    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=interaction)
    g = gaits.Fourier(2 * np.pi, mean=[0.1, -0.1], cos=[[0.4, 0.0]], sin=[[0.0, 0.4]])
    net, jac = design.net_motion_gradient(sw, g, local=True, rtol=1e-11, atol=1e-13)
    if not interaction:  # the solve per step costs minutes with interaction
        net0, jac0 = design.net_motion_gradient(sw, g, local=False, rtol=1e-11, atol=1e-13)
        assert np.abs(net - net0).max() < 1e-10
        assert np.abs(jac - jac0).max() < 1e-9
    # and against the simulated stroke (tabulated by the dynamics' own path)
    assert np.abs(net - sw.holonomy(g, rtol=1e-12, atol=1e-14)).max() < 1e-10


def test_a_chain_path_and_animation_draw_every_link(tmp_path) -> None:  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    from swimrs import plotting

    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=False)
    tr = sw.simulate(
        gaits.Circle((0, 1), 0.6, 2 * np.pi, 2), 4 * np.pi, t_eval=np.linspace(0, 4 * np.pi, 40)
    )
    out = sw.outline(tr.shape[0], 32)
    assert out.shape == (3 * 34,) and np.isnan(out[33]) and np.isnan(out[-1])
    at, angle = sw.poses(tr.shape[0])
    assert np.allclose(out[:32].mean(), at[0], atol=1e-12)  # link 0 about its centre
    fig = plotting.plot_path(tr)
    lines = [ln for ln in fig.axes[0].lines if np.isnan(ln.get_xdata().astype(float)).sum() == 3]
    assert lines  # each outline drawn holds the three links, separated by nan
    tr.animate(tmp_path / "chain.gif", frames=4)
    assert (tmp_path / "chain.gif").stat().st_size > 1000
    with pytest.raises(swimrs.InputError, match="interaction=True"):
        tr.animate(tmp_path / "x.gif", fluid="speed", frames=2)


def test_an_interacting_chain_animates_with_the_fluid_between_its_links(tmp_path) -> None:  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    from PIL import Image

    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=True)
    tr = sw.simulate(gaits.Circle((0, 1), 0.6, 2 * np.pi, 2), 1.0, t_eval=[0.0, 0.5, 1.0])
    out = tr.animate(tmp_path / "f.gif", frames=3, fluid="speed", grid=24)
    with Image.open(out) as im:
        assert im.n_frames == 3
    out = tr.animate(tmp_path / "p.gif", frames=2, fluid="pressure", grid=16)
    with Image.open(out) as im:
        assert im.n_frames == 2


@pytest.mark.parametrize("interaction", [False, True])
def test_batches_equal_single_calls_bitwise(interaction: bool) -> None:
    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=interaction)
    s = np.random.default_rng(5).uniform(-1.0, 1.0, (6, 2))
    mr, nn, md = sw.mass_matrices(s)
    a = sw.connection(s)
    for k in range(len(s)):
        one = sw.mass_matrices(s[k])
        assert np.array_equal(mr[k], one[0]) and np.array_equal(nn[k], one[1])
        assert np.array_equal(md[k], one[2]) and np.array_equal(a[k], sw.connection(s[k]))


@pytest.mark.parametrize("interaction", [False, True])
@pytest.mark.parametrize("frame", ["centre", 0])
def test_the_pressure_force_equals_the_rate_of_the_links_momentum(interaction, frame) -> None:
    # the pressure on every link (unsteady Bernoulli, the exact rate of the many-body potential)
    # against the Kirchhoff equations' body acceleration through the links' own momentum: two
    # routes that share only the boundary solve's potentials; with impulse, so the chain also
    # coasts, and in a link's frame the torque carries the moving origin's v_O x P
    sw = swimrs.Swimmer(
        swimrs.ChainShape.ellipses(3),
        fluid_density=RHO,
        interaction=interaction,
        frame=frame,
    )
    g = gaits.Circle((0, 1), 0.5, 2 * np.pi, 2, center=(0.2, -0.1))
    tr = sw.simulate(g, 2.0, impulse=(0.05, -0.02, 0.01), t_eval=[0.4, 1.3], rtol=1e-10)
    got = sw.hydrodynamic_force(tr, tr.t, tol=1e-10)
    want = swimrs.fluid.body_momentum_rate(sw, tr, tr.t)
    links = sw.link_forces(tr, tr.t, tol=1e-10)
    scale = np.abs(links).max()
    assert scale > 1e-2  # the links feel forces well above the net
    assert np.abs(got - want).max() < 1e-11 * scale, (got, want)
    # the per-link forces sum to the total (body frame turned to the lab)
    theta = tr.pose[:, 2]
    total = links.sum(axis=1)
    lab = (total[:, 0] + 1j * total[:, 1]) * np.exp(1j * theta)
    assert np.abs(lab - (got[:, 0] + 1j * got[:, 1])).max() < 1e-14 * scale
    assert np.abs(total[:, 2] - got[:, 2]).max() < 1e-14 * scale


def test_the_pressure_on_a_link_at_rest_in_a_fluid_at_rest_vanishes_and_bad_input_is_refused():
    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(2), fluid_density=RHO, interaction=True)
    g = gaits.Fourier(2 * np.pi, mean=[0.3], cos=[[0.0]], sin=[[0.0]])
    tr = sw.simulate(g, 1.0, t_eval=[0.5])
    assert np.abs(sw.link_forces(tr, 0.5)).max() < 1e-13
    with pytest.raises(swimrs.InputError, match="tol"):
        sw.hydrodynamic_force(tr, 0.5, tol=2.0)
    with pytest.raises(swimrs.InputError, match="chain"):
        swimrs.fluid.link_forces(swimrs.Swimmer(swimrs.ConformalShape(1)), tr, 0.5)


def test_an_optimal_chain_gait_stays_in_the_default_box_and_its_efficiency_checks() -> None:
    from swimrs import design

    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), interaction=False)
    best = design.optimize_gait(sw, "x", order=1, maxiter=100, progress=False)
    assert best.success
    s = best.gait(np.linspace(0, best.gait.period, 4096))[0]
    assert np.abs(s).max() <= np.pi / 2 * (1 + 1e-3)  # the default box, to BOX_TOLERANCE
    eta, _ = design.gait_efficiency(sw, best.gait)
    assert abs(eta - best.efficiency) < 1e-10
    # a small loop in the middle of the box moves the chain less per unit length
    small = gaits.Fourier(2 * np.pi, mean=[0, 0], cos=[[0.3, 0]], sin=[[0, 0.3]])
    assert design.gait_efficiency(sw, small)[0] < best.efficiency


def test_check_shape_names_the_links_that_overlap() -> None:
    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), interaction=False, margin=0.02)
    sw.check_shape([0.5, -0.5])
    with pytest.raises(swimrs.ShapeError, match="link"):
        sw.check_shape([2.6, 2.6])


@pytest.mark.slow
def test_the_field_around_an_interacting_chain_meets_every_links_normal_velocity() -> None:
    # the sum of one Cauchy integral per link, evaluated a hair outside each link (the boundary
    # limit extrapolated), against the normal velocity of the link's material points by central
    # differences in time of their lab positions along the trajectory (an independent route: no
    # potential involved; it fails unless every link's integral carries the others' flow)
    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=True)
    g = gaits.Circle((0, 1), 0.5, 2 * np.pi, 2, center=(0.2, -0.1))
    tr = sw.simulate(g, 1.0, impulse=(0.05, 0.0, 0.01), rtol=1e-12, atol=1e-14, dense_output=True)
    t0, h, delta = 0.6, 1e-4, 1e-7

    def lab_points(t: float, k: int, local: np.ndarray) -> np.ndarray:
        q = tr(np.array([t]))[0]
        at, angle = sw.poses(q[6:8])
        return complex(q[0], q[1]) + np.exp(1j * q[2]) * (at[k] + np.exp(1j * angle[k]) * local)

    for k, link in enumerate(sw.shape.links):
        z = np.asarray(link.boundary(None, 64))  # the link in its own frame
        dz = np.fft.ifft(1j * np.fft.fftfreq(64, 1 / 64) * np.fft.fft(z))
        q = tr(np.array([t0]))[0]
        _, angle = sw.poses(q[6:8])
        n_lab = np.exp(1j * (q[2] + angle[k])) * (-1j * dz / np.abs(dz))
        x = lab_points(t0, k, z)
        ub = (lab_points(t0 + h, k, z) - lab_points(t0 - h, k, z)) / (2 * h)
        # the boundary limit by Richardson's extrapolation from delta and 2 delta off the link
        v = [sw.fluid_velocity(tr, t0, x + f * delta * n_lab) for f in (1, 2)]
        got = np.real(np.conj(n_lab) * (2 * v[0] - v[1]))
        want = np.real(np.conj(n_lab) * ub)
        assert np.abs(got - want).max() < 1e-8 * np.abs(ub).max(), (k, np.abs(got - want).max())
    # inside a link: NaN; isolated links have no one field
    assert np.isnan(sw.fluid_velocity(tr, t0, [lab_points(t0, 1, np.array([0j]))[0]])[0])
    off = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), interaction=False)
    with pytest.raises(swimrs.InputError, match="isolated"):
        off.fluid_velocity(off.simulate(g, 1.0, t_eval=[0.5]), 0.5, [5.0 + 0j])


def test_chains_of_links_that_are_not_ellipses() -> None:
    # an egg-shaped and a peanut-shaped link: the scallop theorem for the two-link chain with
    # and without interaction, and the exact second derivatives of a three-link chain of them
    # against differences of the exact first ones
    t = 2 * np.pi * np.arange(64) / 64
    egg = swimrs.CurveShape(
        0.5 * np.cos(t) + 0.04 * np.cos(2 * t) + 1j * (0.08 * np.sin(t) + 0.02 * np.sin(2 * t))
    )
    pea = swimrs.CurveShape(0.45 * np.cos(t) + 1j * (0.1 - 0.04 * np.cos(2 * t)) * np.sin(t))
    two = swimrs.ChainShape([egg, pea], [(-0.56, 0.56), (-0.5, 0.5)])
    g = gaits.Fourier(2 * np.pi, mean=[0.3], cos=[[0.6], [0.2]], sin=[[0.1], [-0.3]])
    for interaction in (False, True):
        sw = swimrs.Swimmer(two, fluid_density=RHO, interaction=interaction)
        tr = sw.simulate(g, 2 * np.pi, rtol=1e-12, atol=1e-14)
        # measured 2026-12-25: 3e-15 and 2e-15
        assert np.abs(tr.pose[-1]).max() < 1e-12, tr.pose[-1]
        assert np.abs(tr.pose).max() > 1e-2
    three = swimrs.ChainShape([egg, pea, egg], [(-0.56, 0.56), (-0.5, 0.5), (-0.56, 0.56)])
    sw = swimrs.Swimmer(three, fluid_density=RHO, interaction=True)
    s, h = np.array([0.4, -0.3]), 1e-3
    d2 = sw.connection_derivatives(s, order=2)
    for q in range(2):
        e = np.zeros(2)
        e[q] = h
        c = [sw.connection_derivatives(s + k * e) for k in (-2, -1, 1, 2)]
        fd = (c[0] - 8 * c[1] + 8 * c[2] - c[3]) / (12 * h)
        # measured 2026-12-25: 2.1e-12 and 1.4e-12 relative
        assert np.abs(fd - d2[:, q]).max() < 1e-10 * np.abs(d2).max()


def test_the_flow_around_an_interacting_chain_obeys_its_own_calculus() -> None:
    # potential and stream function against the velocity (fourth-order differences in space),
    # and the pressure's d phi / dt at fixed lab points against differences in time of the
    # potential along the dense output: three independent checks of one Cauchy-sum field
    from swimrs import fluid

    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=True)
    g = gaits.Circle((0, 1), 0.6, 2 * np.pi, 2)
    tr = sw.simulate(
        g, 1.0, t_eval=[0.0, 0.5, 1.0], impulse=(0.02, -0.01, 0.01), rtol=1e-12, atol=1e-14
    )
    pts = np.array([1.3 + 0.6j, -0.4 - 0.5j, 0.2 + 0.35j, 2.5 - 1.0j])
    u = fluid.fluid_velocity(sw, tr, 0.5, pts)
    p = fluid.pressure(sw, tr, 0.5, pts)
    h = 1e-3
    steps = np.array([-2.0, -1.0, 1.0, 2.0])
    weights = np.array([1.0, -8.0, 8.0, -1.0]) / (12 * h)
    phi_t = weights @ fluid.fluid_potential(sw, tr, 0.5 + h * steps, pts)
    want = -p / RHO - 0.5 * np.abs(u) ** 2  # Bernoulli, p = 0 at infinity
    # measured 2026-12-25: 2.3e-11 relative
    assert np.abs(phi_t - want).max() < 1e-9 * np.abs(want).max()
    for f, grad in (
        (fluid.fluid_potential, lambda fx, fy: fx + 1j * fy),  # u + i v = phi_x + i phi_y
        (fluid.stream_function, lambda fx, fy: fy - 1j * fx),  # u = psi_y, v = -psi_x
    ):
        fx = sum(w * f(sw, tr, 0.5, pts + k * h) for k, w in zip(steps, weights, strict=True))
        fy = sum(w * f(sw, tr, 0.5, pts + 1j * k * h) for k, w in zip(steps, weights, strict=True))
        assert np.abs(grad(fx, fy) - u).max() < 1e-9 * np.abs(u).max()
    # inside a link: NaN; the lab and body frames agree on a scalar
    inside = sw.poses(tr.shape[1])[0][1]
    d1, d2, th = tr.pose[1]
    lab = complex(d1, d2) + np.exp(1j * th) * inside
    assert np.isnan(fluid.pressure(sw, tr, 0.5, [lab])[0])
    body = (pts - complex(d1, d2)) / np.exp(1j * th)
    assert np.allclose(fluid.pressure(sw, tr, 0.5, body, frame="body"), p, rtol=0, atol=1e-14)
    with pytest.raises(swimrs.InputError, match="link_forces"):
        fluid.pressure(sw, tr, 0.5)


def test_the_flow_on_a_link_takes_the_boundary_values() -> None:
    # a point on a link's curve: velocity, potential and pressure are the boundary values, the
    # limits of the values just outside; the stream function (whose constant on each link is
    # not computed) is NaN there
    from swimrs import fluid

    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=RHO, interaction=True)
    tr = sw.simulate(gaits.Circle((0, 1), 0.6, 2 * np.pi, 2), 1.0, t_eval=[0.0, 0.5, 1.0])
    s = tr.shape[1]
    y = sw.boundaries(s, 64)[2][5]  # body frame, on link 2
    at, angle = sw.poses(s)
    # the outward normal of the ellipse at y, in the body frame
    local = (y - at[2]) * np.exp(-1j * angle[2])
    a, b = 0.5, 0.05
    n = (local.real / a**2 + 1j * local.imag / b**2) * np.exp(1j * angle[2])
    n /= abs(n)
    pts = np.array([y, y + 1e-7 * n])
    u = fluid.fluid_velocity(sw, tr, 0.5, pts, frame="body")
    phi = fluid.fluid_potential(sw, tr, 0.5, pts, frame="body")
    p = fluid.pressure(sw, tr, 0.5, pts, frame="body")
    psi = fluid.stream_function(sw, tr, 0.5, pts, frame="body")
    for v in (u, phi, p):
        assert np.all(np.isfinite(v)) and abs(v[0] - v[1]) < 1e-5 * np.abs(v).max()
    assert np.isnan(psi[0]) and np.isfinite(psi[1])
