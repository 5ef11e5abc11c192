"""The fluid around the swimmer: the field against its closed forms and a second
method, the pressure against the classics, and the paper's reinterpretation — along every
motion, the pressure force and torque equal the rate of change of the body's own momentum."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import fluid, gaits

T = 2 * np.pi
RHO = 1.3


def _circle_model():
    return swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=RHO)


# -- classics ------------------------------------------------------------------------------


def test_pressure_on_an_accelerating_rotating_circle_is_the_closed_form():
    # p - p_inf = rho a A.n + rho |U|^2 (1 - 4 sin^2(theta - arg U)) / 2 on the unit circle,
    # A the frame's acceleration in body components; the rotation of a circle moves no fluid
    xi, xid = np.array([0.7, -0.4, 0.9]), np.array([0.3, 1.1, -0.5])
    f = fluid.Flow(_circle_model(), [0.0, 0.0], xi=xi, xi_dot=xid, pose=(0.2, -0.1, 0.6))
    x = f.boundary("body")
    u = complex(xi[0], xi[1])
    a = complex(xid[0] - xi[2] * xi[1], xid[1] + xi[2] * xi[0])
    th = np.angle(x)
    exact = RHO * (
        np.real(np.conj(a) * np.exp(1j * th))
        + 0.5 * abs(u) ** 2 * (1 - 4 * np.sin(th - np.angle(u)) ** 2)
    )
    p = f.boundary_pressure()
    assert np.max(np.abs(p - exact)) < 1e-12 * np.max(np.abs(exact))
    # F = -m_a a in the lab, no torque
    fx, fy, tq = f.force()
    want = np.exp(0.6j) * (-RHO * np.pi * a)
    assert abs(complex(fx, fy) - want) < 1e-12 * abs(want)
    assert abs(tq) < 1e-13
    assert f.error_estimate < 1e-12


@pytest.mark.parametrize("c", [0.3, 0.5])
def test_ellipse_force_and_munk_moment(c):
    a, b = 1 + c, 1 - c  # phi = z + c/z: semi-axes a (x), b (y)
    sw = _circle_model()
    ux, uy = 0.8, 0.5
    # steady translation: no force (d'Alembert), the Munk moment -(m_y - m_x) U_x U_y
    fx, fy, tq = fluid.Flow(sw, [c, 0.0], xi=(ux, uy, 0.0)).force()
    munk = -RHO * np.pi * (a * a - b * b) * ux * uy
    assert abs(fx) + abs(fy) < 1e-13
    assert abs(tq - munk) < 1e-12 * abs(munk)
    # accelerating from rest: F = -m_a a, torque = -m_theta theta''
    ax, ay, al = 0.8, 0.5, 0.3
    fx, fy, tq = fluid.Flow(sw, [c, 0.0], xi_dot=(ax, ay, al)).force()
    assert abs(fx + RHO * np.pi * b * b * ax) < 1e-12
    assert abs(fy + RHO * np.pi * a * a * ay) < 1e-12
    assert abs(tq + RHO * np.pi * (a * a - b * b) ** 2 / 8 * al) < 1e-12


def test_a_rotated_ellipse_force_matches_the_impulse_formula_on_a_smooth_curve():
    # the static curve path (Nyström, no Laurent series): the ellipse of PotentialFlow.jl's
    # force test (a = 0.5, b = 0.1, rotated pi/4), accelerating and rotating at once
    t = 2 * np.pi * np.arange(256) / 256
    pts = np.exp(1j * np.pi / 4) * (0.5 * np.cos(t) + 0.1j * np.sin(t))
    sw = swimrs.Swimmer(swimrs.CurveShape(pts), mass=1.0, fluid_density=1.0)
    ma = swimrs.added_mass(pts, fluid_density=1.0)
    xi, xid = np.array([0.4, -0.3, 0.0]), np.array([0.2, 0.5, 0.0])
    fx, fy, tq = fluid.Flow(sw, [], xi=xi, xi_dot=xid).force()
    # Kirchhoff: F = -(M_a xi' + omega x P), T = -(M_a xi')_3 - U x P, P = M_a xi
    p = ma @ xi
    want = -(ma @ xid)
    want[2] -= xi[0] * p[1] - xi[1] * p[0]
    assert np.allclose([fx, fy, tq], want, rtol=0, atol=1e-10 * np.abs(want).max())


# -- the field ------------------------------------------------------------------------------


def _deforming_flow():
    sw = swimrs.Swimmer(swimrs.ConformalShape(m=2), mass=1.0, fluid_density=1.0)
    s = np.array([0.15, -0.05, 0.08, 0.04])
    return fluid.Flow(
        sw,
        s,
        [0.3, 0.2, -0.4, 0.1],
        [0.1, -0.2, 0.3, 0.05],
        xi=(0.3, -0.2, 0.5),
        xi_dot=(0.1, 0.2, -0.3),
        pose=(0.4, 0.1, 0.7),
    )


def _normals(f):
    # the nodes are equispaced in the boundary parameter: the tangent is their FFT derivative
    xb = f.boundary("body")
    k = np.fft.fftfreq(len(xb), 1.0 / len(xb))
    k[len(xb) // 2] = 0.0
    dx = np.fft.ifft(1j * k * np.fft.fft(xb))
    return xb, -1j * dx / np.abs(dx)


def _node_velocity(f, shape):
    """Velocity of the boundary nodes in the body frame: the rigid motion ``xi`` plus the
    deformation, a central difference of ``shape.boundary`` along ``s_dot``."""
    k, xb = f.kinematics, f.boundary("body")
    ub = complex(k.xi[0], k.xi[1]) + 1j * k.xi[2] * xb
    if k.s.size:
        h = 1e-5
        ds = h * k.s_dot
        ub = ub + (shape.boundary(k.s + ds, len(xb)) - shape.boundary(k.s - ds, len(xb))) / (2 * h)
    return ub


@pytest.mark.parametrize("d", [1e-1, 1e-2, 1e-3, 1e-4])
def test_close_evaluation_agrees_with_the_laurent_series(d):
    f = _deforming_flow()
    xb, nrm = _normals(f)
    pts = xb[::5] + d * nrm[::5]
    for what in ("velocity", "potential", "stream_function"):
        c = getattr(f, what)(pts, "body")
        ref = getattr(f, what)(pts, "body", method="laurent")
        scale = np.max(np.abs(ref))
        assert np.max(np.abs(c - ref)) < 1e-10 * scale, (what, d)


def test_velocity_meets_the_neumann_condition_and_the_boundary_values():
    f = _deforming_flow()
    xb, nrm = _normals(f)
    ub = _node_velocity(f, swimrs.ConformalShape(m=2))
    for d in (1e-6, 1e-7):
        v = f.velocity(xb + d * nrm, "body")
        normal = np.real(np.conj(v) * nrm)
        assert np.max(np.abs(normal - np.real(np.conj(ub) * nrm))) < 50 * d
        assert np.max(np.abs(v - f.boundary_velocity("body"))) < 50 * d


def test_potential_is_harmonic_and_matches_the_nystrom_representation():
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(eps=0.2), mass=1.0)
    s, sd = np.array([0.4, -0.3, 0.2]), np.array([0.5, 0.2, -0.3])
    f = fluid.Flow(sw, s, sd, xi=(0.2, 0.1, -0.3))
    pts = np.array([2.0 + 0.5j, -1.5 + 1j, 0.3 - 1.8j])
    lap = []
    for h in (2e-3, 1e-3):
        phi = lambda z: f.potential(z, "body")  # noqa: E731
        lap.append(
            (phi(pts + h) + phi(pts - h) + phi(pts + 1j * h) + phi(pts - 1j * h) - 4 * phi(pts))
            / h**2
        )
    # the 5-point Laplacian is O(h^2) truncation only: it falls four-fold when h halves
    assert np.all(np.abs(lap[1]) < 1e-5)
    assert np.all(np.abs(lap[1]) < 0.3 * np.abs(lap[0]) + 1e-9)
    # a second method for a rigid velocity: the Green representation of the plain Nyström
    # solve on 256 nodes
    rigid = fluid.Flow(sw, s, xi=(0.2, 0.1, -0.3))
    fine = swimrs.Swimmer(sw.shape, mass=1.0, n_boundary=256)
    ref = fine.potential(s, np.concatenate([[0.2, 0.1, -0.3], np.zeros(3)]), pts, method="green")
    assert np.max(np.abs(rigid.potential(pts, "body") - ref)) < 1e-11
    assert np.isnan(f.velocity([0.1 + 0.1j], "body")[0])


def test_field_pressure_tends_to_the_boundary_pressure():
    f = _deforming_flow()
    xb, nrm = _normals(f)
    lab = f.boundary("lab")
    dirn = np.exp(0.7j) * nrm
    p1 = f.pressure(lab + 1e-6 * dirn)
    p2 = f.pressure(lab + 2e-6 * dirn)
    # p(d) = p_b + d dp/dn + O(d^2): Richardson's 2 p(d) - p(2d) -> p_b
    pb = f.boundary_pressure()
    assert np.max(np.abs(2 * p1 - p2 - pb)) < 1e-8 * np.max(np.abs(pb))


def _traj(sw, gait, impulse, times, h):
    ks = np.arange(-4, 5)
    teval = np.sort(np.concatenate([times + k * h for k in ks]))
    return sw.simulate(
        gait, t_end=float(teval[-1]) + 0.1, impulse=impulse, rtol=1e-13, atol=1e-15, t_eval=teval
    )


def _rate(tr, values, times, h):
    # eighth-order central difference on the stencil t + k h
    c = np.array([1 / 280, -4 / 105, 1 / 5, -4 / 5, 0, 4 / 5, -1 / 5, 4 / 105, -1 / 280])
    out = []
    for t0 in times:
        idx = [int(np.argmin(np.abs(tr.t - (t0 + k * h)))) for k in range(-4, 5)]
        out.append(c @ values[idx] / h)
    return np.array(out)


def test_field_pressure_is_bernoulli_with_the_time_derivative_of_the_potential():
    # an independent d_t phi: the lab potential at fixed lab points, differenced in time
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(eps=0.2), mass=1.0)
    g = gaits.Circle(plane=(0, 1), radius=1.0, period=T, n_params=3)
    times, h = np.array([1.3]), 0.01
    tr = _traj(sw, g, (0.2, -0.1, 0.05), times, h)
    pts = np.array([2.2 + 0.3j, -0.4 - 1.9j, 1.3 + 1.4j])
    phi = np.array([sw.fluid_potential(tr, t, pts) for t in tr.t])
    dphi = _rate(tr, phi, times, h)[0]
    u = sw.fluid_velocity(tr, times[0], pts)
    p = sw.pressure(tr, times[0], pts)
    bern = -sw.fluid_density * (dphi + 0.5 * np.abs(u) ** 2)
    assert np.max(np.abs(p - bern)) < 1e-8 * np.max(np.abs(p))


# -- the paper's reinterpretation -----------------------------------------------------------


def _body_momentum(sw, tr):
    body = swimrs.Swimmer(sw.shape, mass=sw.mass, fluid_density=0.0, body=sw.body)
    out = []
    for i in range(len(tr.t)):
        s, sd, p = tr.shape[i], tr.shape_velocity[i], tr.impulse[i]
        mr, n, _ = sw.mass_matrices(s)  # the impulse rows (M_r, N) of body plus fluid
        xi = np.linalg.solve(mr, p - n @ sd)
        m = np.hstack(body.mass_matrices(s)[:2]) @ np.concatenate([xi, sd])
        lin = np.exp(1j * tr.pose[i, 2]) * complex(m[0], m[1])
        out.append([lin.real, lin.imag, m[2]])
    return np.array(out)


CASES = [
    ("conformal", "paper", (0, 2), (0.0, 0.0, 0.0)),
    ("conformal", "paper", (0, 2), (0.3, -0.2, 0.1)),
    ("conformal", "transported", (0, 1), (0.3, -0.2, 0.1)),
    ("radial", "paper", (0, 1), (0.0, 0.0, 0.0)),
    ("radial", "paper", (0, 2), (0.3, -0.2, 0.1)),
]


@pytest.mark.parametrize(("family", "body", "plane", "impulse"), CASES)
def test_pressure_force_is_the_rate_of_change_of_the_body_momentum(family, body, plane, impulse):
    if family == "conformal":
        sw = swimrs.Swimmer(swimrs.ConformalShape(m=2), mass=1.0, fluid_density=1.0, body=body)
        g = gaits.Circle(plane=plane, radius=0.1, period=T, n_params=4)
    else:
        sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(eps=0.2), mass=1.0)
        g = gaits.Circle(plane=plane, radius=1.0, period=T, n_params=3)
    times, h = np.array([0.5, 1.7, 3.1, 4.4]), 0.02
    tr = _traj(sw, g, impulse, times, h)
    force = sw.hydrodynamic_force(tr, times)
    rate = _rate(tr, _body_momentum(sw, tr), times, h)
    assert np.max(np.abs(force - rate)) < 1e-8 * np.max(np.abs(rate))


@pytest.mark.parametrize("fraction", [1.0, 0.35])
def test_net_force_over_a_stroke_is_the_change_of_body_momentum(fraction):
    # over the closed stroke (zero impulse) both vanish; over part of it they do not
    sw = swimrs.Swimmer(swimrs.ConformalShape(m=2), mass=1.0, fluid_density=1.0)
    g = gaits.Circle(plane=(0, 2), radius=0.1, period=T, n_params=4)
    t1 = fraction * T
    x, w = np.polynomial.legendre.leggauss(48)  # Gauss-Legendre over [0, t1]
    tq = (x + 1) * t1 / 2
    tr = sw.simulate(g, t_end=t1, rtol=1e-13, atol=1e-15, t_eval=np.concatenate([[0], tq, [t1]]))
    f = sw.hydrodynamic_force(tr, tq)
    total = (w * t1 / 2) @ f
    mom = _body_momentum(sw, tr)
    change = mom[-1] - mom[0]
    assert np.max(np.abs(total - change)) < 1e-9 * np.max(np.abs(f))
    if fraction < 1:
        assert np.max(np.abs(change)) > 1e-3 * np.max(np.abs(f))


# -- input handling ---------------------------------------------------------------------------


def test_bad_times_and_models_are_refused_clearly():
    sw = _circle_model()
    tr = sw.simulate(gaits.Circle((0, 1), 0.1, T, 2), 1.0)
    with pytest.raises(swimrs.InputError, match="outside the trajectory's span"):
        sw.hydrodynamic_force(tr, 1.123456)
    with pytest.raises(swimrs.InputError, match="not an output time .* no dense output"):
        sw.hydrodynamic_force(swimrs.Trajectory(tr.t, tr.state, tr.shape_velocity), 0.123456)
    tr.gait = None
    with pytest.raises(swimrs.InputError, match="gait="):
        sw.hydrodynamic_force(tr, tr.t[1])
    with pytest.raises(swimrs.InputError, match="closed-form"):
        fluid.Flow(swimrs.paper.ClosedFormModel(), [0, 0, 0])
    with pytest.raises(swimrs.InputError, match="frame"):
        fluid.Flow(sw, [0, 0]).velocity([2.0 + 0j], frame="world")
    sq = swimrs.CurveShape.polygon([1 + 1j, -1 + 1j, -1 - 1j, 1 - 1j])
    with pytest.raises(swimrs.SwimrsError, match="corner"):
        fluid.Flow(swimrs.Swimmer(sq), [])


def test_a_c_shaped_body_whose_centroid_is_in_the_fluid():
    # the body frame's origin (the centroid) lies outside this crescent: the Cauchy integrals
    # take another interior reference point, and the field still matches Green's representation
    t = 2 * np.pi * np.arange(256) / 256
    sh = swimrs.CurveShape((1 + 0.25 * np.sin(t)) * np.exp(2j * np.cos(t)))
    sw = swimrs.Swimmer(sh, mass=1.0, fluid_density=1.0)
    xi = (0.3, 0.2, 0.1)
    f = fluid.Flow(sw, [], xi=xi)
    xb = f.boundary("body")
    winding = np.sum(np.angle(np.roll(xb, -1) / xb)) / (2 * np.pi)
    assert abs(winding) < 1e-9  # the boundary does not wind around the origin
    pts = np.array([3 + 1j, -2 - 2j, 0j])  # the origin is a point of the fluid here
    ref = sw.potential([], list(xi), pts, method="green")
    assert np.max(np.abs(f.potential(pts, "body") - ref)) < 1e-11
    xb, nrm = _normals(f)
    ub = _node_velocity(f, sh)
    err = []
    for d in (1e-5, 1e-6):
        v = f.velocity(xb[::17] + d * nrm[::17], "body")
        err.append(np.max(np.abs(np.real(np.conj(v - ub[::17]) * nrm[::17]))))
    assert err[1] < 0.2 * err[0]  # the normal velocity tends to the Neumann data like d


@pytest.mark.parametrize(("n", "used"), [(16, 16), (20, 24), (50, 56)])
def test_small_fixed_node_counts_have_an_estimate(n, used):
    # the one node-count rule of every boundary discretisation: 16..8192, rounded up to 8
    f = fluid.Flow(_circle_model(), [0.1, 0.0], xi=(1.0, 0.0, 0.0), n_boundary=n)
    assert f.n == used and np.isfinite(f.error_estimate)
    assert f.solver_info["n"] == used and f.solver_info["estimate"] == f.error_estimate


def test_fixed_node_counts_follow_the_swimmers_rule():
    sw = _circle_model()
    for n in (8, 10**5):
        with pytest.raises(swimrs.InputError, match=f"n_boundary={n} must be between 16 and 8192"):
            fluid.Flow(sw, [0.1, 0.0], xi=(1.0, 0.0, 0.0), n_boundary=n)
        with pytest.raises(swimrs.InputError, match=f"n_boundary={n} must be between 16 and 8192"):
            swimrs.Swimmer(sw.shape, n_boundary=n)


@pytest.mark.parametrize("n_boundary", [None, 64])
def test_an_overflowing_motion_is_refused_not_nan(n_boundary):
    sw = swimrs.Swimmer(swimrs.ConformalShape(1))
    with pytest.raises(swimrs.SolverError, match="not finite"):
        fluid.Flow(sw, [0.0, 0.0], xi=(1e160, 0, 0), n_boundary=n_boundary)


@pytest.mark.parametrize("index", [3, -4, 10**20, 1.5, "0"])
def test_kinematics_index_out_of_range_is_an_input_error(index):
    sw = swimrs.Swimmer(swimrs.ConformalShape(1))
    tr = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0, t_eval=[0.0, 0.5, 1.0])
    with pytest.raises(swimrs.InputError, match="index"):
        fluid.kinematics(sw, tr, index)


def test_the_output_limit_is_counted_before_the_fluid_works():
    sw = swimrs.Swimmer(swimrs.ConformalShape(1))
    tr = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0, t_eval=[0.0, 0.5, 1.0])
    old = swimrs.output_limit()
    pts = 3.0 + np.arange(200_000) * 1e-6 + 0j
    many = np.linspace(0.0, 1.0, 100_001)
    long = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0, t_eval=many)
    try:
        swimrs.set_output_limit(2**20)
        with pytest.raises(swimrs.InputError, match="200000 points .* output limit"):
            fluid.fluid_velocity(sw, tr, [0.0, 0.5], pts)
        with pytest.raises(swimrs.InputError, match="output limit"):
            fluid.Flow(sw, [0.0, 0.0], xi=(1, 0, 0)).velocity(pts)
        with pytest.raises(swimrs.InputError, match="boundary points .* output limit"):
            sw.shape.boundary([0.0, 0.0], n=2**20)
        with pytest.raises(swimrs.InputError, match="100001 times .* output limit"):
            fluid.hydrodynamic_force(sw, long, many)
    finally:
        swimrs.set_output_limit(old)
