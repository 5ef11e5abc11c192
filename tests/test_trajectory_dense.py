"""Trajectories evaluated at any time: the dense output of each integrator against a tight
re-integration, events against analytic crossing times, and the fluid between output times
against the same instant made an output time."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import fluid, gaits, paper

T = 2 * np.pi
CF = paper.ClosedFormModel()
STROKE = gaits.Circle((0, 1), 1.0, T, 3)
IMPULSE = (0.3, -0.1, 0.05)


@pytest.fixture(scope="module")
def times():
    return np.sort(np.random.default_rng(7).uniform(0.0, 2 * T, 40))


@pytest.fixture(scope="module")
def reference(times):
    """The states at random times from a run 1000 times tighter than the ones checked."""
    return CF.simulate(STROKE, 2 * T, impulse=IMPULSE, t_eval=times, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize(
    ("method", "options", "bound"),
    [
        # adaptive runs at rtol 1e-10: the interpolant is as good as the steps
        ("dopri5", {}, 5e-9),
        # (only the ends as output times: DOP853's steps land on output times)
        ("dop853", {"dense_output": True, "t_eval": [0.0, 2 * T]}, 5e-9),
        # RK4 at h = 0.01: Hermite's O(h^4) error, 1e-8 times the fourth derivative's size
        ("rk4", {"step": 0.01}, 1e-7),
    ],
)
def test_dense_output_matches_a_tight_reintegration(method, options, bound, times, reference):
    tr = CF.simulate(STROKE, 2 * T, impulse=IMPULSE, method=method, **options)
    err = np.abs(tr(times) - reference.state).max()
    assert err < bound
    # and it is no better than the run: a looser run's interpolant is visibly worse
    if method != "rk4":
        loose = CF.simulate(STROKE, 2 * T, impulse=IMPULSE, method=method, rtol=1e-5, **options)
        assert np.abs(loose(times) - reference.state).max() > 10 * err


def test_rk4_interpolant_converges_at_fourth_order(times, reference):
    errs = []
    for h in (0.04, 0.02):
        tr = CF.simulate(STROKE, 2 * T, impulse=IMPULSE, method="rk4", step=h)
        errs.append(np.abs(tr(times) - reference.state).max())
    assert 3.6 < np.log2(errs[0] / errs[1]) < 5.0


def test_dense_output_reproduces_output_times_and_refuses_outside_the_span():
    tr = CF.simulate(STROKE, T, impulse=IMPULSE)
    assert np.abs(tr(tr.t) - tr.state).max() < 1e-13
    assert tr(float(tr.t[3])).shape == (9,)
    with pytest.raises(swimrs.InputError, match=r"outside the trajectory's span \[0, 6.28"):
        tr(T + 0.1)
    with pytest.raises(swimrs.InputError, match="dense_output=True"):
        CF.simulate(STROKE, 1.0, method="dop853")(0.5)


def test_dense_output_survives_save_and_load(tmp_path):
    tr = CF.simulate(STROKE, 1.0, impulse=IMPULSE)
    back = swimrs.Trajectory.load(tr.save(tmp_path / "run"))
    x = np.linspace(0, 1, 13)
    assert np.array_equal(back(x), tr(x))


def test_dop853_dense_output_costs_three_evaluations_per_step():
    a = CF.simulate(STROKE, T, method="dop853", t_eval=[0.0, T])
    b = CF.simulate(STROKE, T, method="dop853", t_eval=[0.0, T], dense_output=True)
    assert a.stats["steps"] == b.stats["steps"]
    assert b.stats["evaluations"] - a.stats["evaluations"] == 3 * a.stats["steps"]
    assert np.array_equal(a.state[-1], b.state[-1])  # the steps themselves are unchanged


def test_a_terminal_event_ends_the_run_at_the_analytic_crossing():
    # the shape coordinate s1 = cos t falls through 1/2 at t = pi/3
    def falls(t, y):
        return y[6] - 0.5

    falls.terminal = True
    tr = CF.simulate(STROKE, T, events=falls)
    assert tr.status == 1
    assert abs(tr.t[-1] - np.pi / 3) < 1e-9
    assert abs(tr.shape[-1, 0] - 0.5) < 1e-12  # the last row is the event's state
    assert len(tr.t) == 1 + int(np.ceil((np.pi / 3) / (T / 100)))
    assert np.allclose(tr.y_events[0][0], tr.state[-1], rtol=0, atol=1e-14)


def test_event_direction_and_counts_follow_scipy():
    def g(t, y):
        return y[6] - 0.5

    g.direction = 1.0  # rising through 1/2: t = 5 pi/3 (+ 2 pi k)
    tr = CF.simulate(STROKE, 2 * T, events=[g])
    assert tr.status == 0 and tr.t[-1] == 2 * T
    assert np.allclose(tr.t_events[0], [5 * np.pi / 3, 5 * np.pi / 3 + T], atol=1e-9)

    def both(t, y):
        return y[6] - 0.5

    both.terminal = 3  # stop at the third zero: pi/3, 5pi/3, pi/3 + 2pi
    tr = CF.simulate(STROKE, 3 * T, events=both)
    assert tr.status == 1 and abs(tr.t[-1] - (np.pi / 3 + T)) < 1e-9
    assert len(tr.t_events[0]) == 3


def test_an_event_on_the_pose_of_a_coasting_circle():
    # a rigid unit circle (s = 0 held) with impulse p1: d1 = p1 t / (m + pi rho); it reaches
    # d1 = 0.05 at t = 0.05 (m + pi rho) / p1
    sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    hold = gaits.Fourier(T, [0.0, 0.0], np.zeros((1, 2)), np.zeros((1, 2)))

    def arrives(t, y):
        return y[0] - 0.05

    arrives.terminal = True
    p1 = 0.2
    tr = sw.simulate(hold, 2.0, impulse=(p1, 0.0, 0.0), events=arrives)
    assert tr.status == 1
    assert abs(tr.t[-1] - 0.05 * (1.0 + np.pi) / p1) < 1e-9


def test_bad_events_are_refused():
    with pytest.raises(swimrs.InputError, match="event 0 must be callable"):
        CF.simulate(STROKE, 1.0, events=[3.0])

    def g(t, y):
        return y[0]

    g.terminal = -1
    with pytest.raises(swimrs.InputError, match="terminal"):
        CF.simulate(STROKE, 1.0, events=g)

    def nan(t, y):
        return float("nan")

    with pytest.raises(swimrs.InputError, match="finite"):
        CF.simulate(STROKE, 1.0, events=nan)

    def boom(t, y):
        if t > 0.5:
            raise RuntimeError("from the event")
        return 1.0

    with pytest.raises(RuntimeError, match="from the event"):
        CF.simulate(STROKE, 1.0, events=boom)


def test_net_motion_of_a_run_shorter_than_a_period_is_refused():
    tr = CF.simulate(STROKE, 0.5 * T)
    with pytest.raises(swimrs.InputError, match="less than one period"):
        tr.net_motion()


def test_the_fluid_between_output_times_equals_that_instant_made_an_output_time():
    sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    g = gaits.Circle((0, 1), 0.1, T, 2)
    t_star = 0.3137
    coarse = sw.simulate(g, 1.0, impulse=(0.2, 0.0, 0.0), t_eval=[0.0, 0.5, 1.0])
    fine = sw.simulate(g, 1.0, impulse=(0.2, 0.0, 0.0), t_eval=[0.0, t_star, 0.5, 1.0])
    # Dormand-Prince fills output times from its dense output: the same steps, the same state
    assert coarse.stats == fine.stats
    a, b = sw.hydrodynamic_force(coarse, t_star), sw.hydrodynamic_force(fine, t_star)
    assert np.abs(a - b).max() <= 1e-13 * (1 + np.abs(b).max())
    pts = [2.0 + 0.5j, -1.5 - 1.0j]
    va = fluid.fluid_velocity(sw, coarse, [t_star, 0.7], pts)
    vb = fluid.fluid_velocity(sw, fine, t_star, pts)
    assert np.abs(va[0] - vb).max() <= 1e-13
    # the force along the motion equals the body's momentum rate at any time, not only outputs
    ts = np.array([0.11, 0.77])
    assert np.allclose(
        sw.hydrodynamic_force(coarse, ts), fluid.body_momentum_rate(sw, coarse, ts), atol=1e-10
    )
    # with no time: every output time
    assert sw.hydrodynamic_force(coarse).shape == (3, 3)


def test_a_trajectory_summarises_itself_in_a_line_and_a_table():
    tr = CF.simulate(STROKE, 2 * T, impulse=(0.1, 0.0, 0.0))
    line = repr(tr)
    assert line.startswith("Trajectory(times=201, t=[0, 12.5664], n=3, model=ClosedFormModel")
    assert len(line) <= 240 and "\n" not in line
    html = tr._repr_html_()
    net = tr.net_motion()[-1]
    assert f"[{net[0]:.6g}, 0, 0]" in html  # the last period's net motion, as computed
    assert "invariant drift" in html and "degree 4 polynomials" in html
    assert f'<td style="text-align:left">{tr.stats["evaluations"]}</td>' in html
    ended = CF.simulate(STROKE, T, events=_falls_terminal())
    assert "a terminal event at t=1.0472" in ended._repr_html_()


def _falls_terminal():
    def falls(t, y):
        return y[6] - 0.5

    falls.terminal = True
    return falls
