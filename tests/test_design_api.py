"""The design functions' run-time interface: ``callback=`` (SciPy's convention, checked against
independent evaluations of what it reports), ``StopIteration`` ending a run with the best
result so far, ``progress=`` drawing a bar, and the explicit signatures."""

from __future__ import annotations

import inspect
import warnings

import numpy as np
import pytest

import swimrs
from swimrs import _progress, control, design, gaits, paper

TARGET = (0.01, -0.005, 0.01)


@pytest.fixture(scope="module")
def cf() -> paper.ClosedFormModel:
    return paper.ClosedFormModel()


def test_optimize_gait_callback_reports_what_an_independent_evaluation_finds(cf):
    seen = []
    opt = design.optimize_gait(cf, "x", order=2, margin=0.3, callback=seen.append)
    assert [r.nit for r in seen] == list(range(1, len(seen) + 1))
    assert {r.order for r in seen} == {1, 2}  # the continuation 1, 2
    for r in seen[:: max(1, len(seen) // 6)] + [seen[-1]]:
        eta, _ = design.gait_efficiency(cf, r.gait, "x")
        assert eta == pytest.approx(r.efficiency, rel=1e-9, abs=1e-15)
        assert r.fun == -r.efficiency  # SciPy's sign: what SLSQP minimises
        np.testing.assert_array_equal(r.x, design.fourier_coefficients(r.gait))
    # the last iterate is the optimum returned (up to the projection onto the constraint)
    assert opt.efficiency == pytest.approx(seen[-1].efficiency, rel=1e-8)
    assert not opt.stopped
    # SLSQP's iterates climb: the optimum beats the first iterate of each order
    first = {r.order: r.efficiency for r in reversed(seen)}
    assert opt.efficiency > max(first.values())


def test_optimize_gait_stop_iteration_returns_the_best_so_far(cf):
    calls = []

    def enough(r):
        calls.append(r.efficiency)
        if r.efficiency > 0.01:
            raise StopIteration

    opt = design.optimize_gait(cf, "x", order=2, margin=0.3, callback=enough)
    full = design.optimize_gait(cf, "x", order=2, margin=0.3)
    assert opt.stopped and not full.stopped
    assert calls[-1] > 0.01 and all(c <= 0.01 for c in calls[:-1])  # stopped at once
    assert len(calls) < 20
    # the best point evaluated so far: at least the iterate that stopped, below the optimum
    assert calls[-1] * (1 - 1e-9) <= opt.efficiency < full.efficiency
    eta, _ = design.gait_efficiency(cf, opt.gait, "x")
    assert eta == pytest.approx(opt.efficiency, rel=1e-12)
    assert "stopped by the callback" in opt.message


def test_optimize_gait_stops_every_start(cf):
    starts = []

    def stop(r):
        starts.append(r.start)
        raise StopIteration

    opt = design.optimize_gait(cf, "x", order=1, margin=0.3, n_starts=3, callback=stop)
    assert starts == [0] and len(opt.starts) == 1 and opt.stopped


def test_plan_callback_newton_residuals_decrease_and_match_the_simulation(cf):
    seen = []
    p = design.plan(cf, TARGET, order=2, callback=seen.append)
    assert not p.stopped
    newton = [r for r in seen if r.stage == "newton"]
    assert newton and {r.stage for r in seen} == {"newton", "minimise"}
    by_order: dict[int, list[float]] = {}
    for r in newton:
        by_order.setdefault(r.order, []).append(r.fun)
    for values in by_order.values():
        assert all(b < a for a, b in zip(values, values[1:], strict=False))
    # the residual a Newton step reports is the pose error of simulating its stroke
    r = newton[0]
    traj = cf.simulate(r.gait, 2 * np.pi, rtol=1e-12, atol=1e-14, method="dop853")
    assert np.linalg.norm(traj.pose[-1] - TARGET) == pytest.approx(r.fun, rel=1e-3, abs=1e-12)
    # in the minimisation fun is the cost, whose last value is the plan's
    assert [r for r in seen if r.stage == "minimise"][-1].fun == pytest.approx(p.cost, rel=1e-6)


def test_plan_stop_in_the_minimisation_keeps_the_stroke_on_the_target(cf):
    def stop(r):
        if r.stage == "minimise":
            raise StopIteration

    p = design.plan(cf, TARGET, order=2, callback=stop)
    full = design.plan(cf, TARGET, order=2)
    assert p.stopped and p.error < 1e-9
    assert p.gait.cos.shape[0] == 1  # stopped in the first order of the continuation
    assert p.cost >= full.cost * (1 - 1e-9)
    assert "stopped by the callback" in p.message


def test_plan_stop_in_the_first_newton_step_returns_the_iterate_and_warns(cf):
    def stop(r):
        raise StopIteration

    with pytest.warns(swimrs.SwimrsWarning, match="target missed"):
        p = design.plan(cf, TARGET, order=1, callback=stop)
    assert p.stopped and 0 < p.error < 1e-3


def test_plan_callback_on_a_symbolic_system():
    import sympy as sp

    x, y, th = sp.symbols("x y theta")
    unicycle = control.SymbolicSystem([x, y, th], [[sp.cos(th), sp.sin(th), 0], [0, 0, 1]])
    seen = []
    p = design.plan(
        unicycle, (0.1, 0.2, 0.0), t_end=1.0, order=3, optimize=False, callback=seen.append
    )
    assert seen and seen[-1].nit == len(seen)
    assert p.error < 1e-8


@pytest.mark.parametrize("show", [True, None])
def test_progress_draws_a_bar_on_stderr(cf, capsys, show, monkeypatch):
    monkeypatch.setattr(_progress, "interactive", lambda: True)
    monkeypatch.setattr("swimrs.design.monitor.QUIET_SECONDS", 0.0)
    design.plan(cf, TARGET, order=1, optimize=False, progress=show)
    err = capsys.readouterr().err
    assert "plan:" in err and "order 1, newton" in err
    design.optimize_gait(cf, "x", order=1, margin=0.3, maxiter=5, progress=show)
    err = capsys.readouterr().err
    assert "optimize_gait:" in err and "5it" in err and "efficiency" in err


def test_progress_is_quiet_when_nobody_watches(cf, capsys, monkeypatch):
    monkeypatch.setattr(_progress, "interactive", lambda: False)
    design.plan(cf, TARGET, order=1, optimize=False)
    design.optimize_gait(cf, "x", order=1, margin=0.3, maxiter=5, progress=False)
    assert capsys.readouterr().err == ""


def test_callback_and_progress_are_refused_where_they_cannot_run(cf):
    from concurrent.futures import ThreadPoolExecutor

    with pytest.raises(swimrs.InputError, match="callback must be callable"):
        design.plan(cf, TARGET, callback=3)
    with ThreadPoolExecutor(2) as pool:
        with pytest.raises(swimrs.InputError, match="not with a client"):
            design.optimize_gait(cf, "x", order=1, client=pool, callback=print)


def test_signatures_are_explicit_and_keep_their_order():
    for fn in (design.plan, design.optimize_gait, design.gait_efficiency):
        kinds = {p.kind for p in inspect.signature(fn).parameters.values()}
        assert inspect.Parameter.VAR_KEYWORD not in kinds, fn.__name__
    names = list(inspect.signature(design.optimize_gait).parameters)
    assert names[:13] == [
        "model", "direction", "cost", "order", "period", "impulse", "start", "bounds",
        "n_starts", "client", "margin", "seed", "maxiter",
    ]  # fmt: skip
    assert names[-2:] == ["progress", "callback"]
    assert list(inspect.signature(design.plan).parameters)[-2:] == ["progress", "callback"]


def test_design_functions_complete_a_circle_without_n_params(cf):
    short, full = gaits.Circle((0, 1), 1.0), gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
    a, ga = design.gait_efficiency(cf, short, "x")
    b, gb = design.gait_efficiency(cf, full, "x")
    assert a == b and np.array_equal(ga, gb)
    na, ja = design.net_motion_gradient(cf, short)
    nb, jb = design.net_motion_gradient(cf, full)
    assert np.array_equal(na, nb) and np.array_equal(ja, jb)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        opt = design.optimize_gait(cf, "x", order=1, margin=0.3, maxiter=3, start=short)
    assert opt.gait.n_params == 3
