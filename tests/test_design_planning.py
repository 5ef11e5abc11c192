"""Point-to-point planning: plans are re-simulated independently and must land
on their targets; the optimiser's minimum is checked against closed forms (unicycle and chained
form) and first-order optimality; the conserved impulse fixes the final impulse; bad requests
raise and say why."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
import sympy as sp

import swimrs
from swimrs import control, design, gaits, paper
from swimrs.design import planning

#: Pure translations forward and sideways, a pure rotation, two mixed (times the model's scale).
TARGETS = [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 2.0), (1.0, -0.5, 1.0), (-1.0, 0.5, 0.0)]
IMPULSE = (0.2, 0.1, 0.05)


def closed_form():
    return paper.ClosedFormModel()


def conformal():
    return swimrs.Swimmer(swimrs.ConformalShape(2))


def radial():
    return swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))


def _drift(model, impulse, t_end=2 * np.pi):
    """Where holding the rest shape carries the swimmer (an independent simulation)."""
    n = model.n_params
    hold = gaits.Fourier(t_end, np.zeros(n), np.zeros((1, n)), np.zeros((1, n)))
    return model.simulate(hold, t_end, impulse=impulse, rtol=1e-12, atol=1e-14).pose[-1]


def _check_plan(p, target, rest, tol):
    assert p.error <= tol, (target, p.error)
    # the re-simulation is an independent integration of the same stroke
    assert np.abs(p.trajectory.pose[-1] - target).max() <= tol
    s0, _ = p.gait(0.0)
    s1, _ = p.gait(p.t_end)
    np.testing.assert_allclose(s0, rest, atol=1e-14)
    np.testing.assert_allclose(s1, rest, atol=1e-12)
    assert np.all(np.isfinite(p.history)) and p.cost > 0


@pytest.mark.parametrize("make, scale", [(closed_form, 0.01), (conformal, 0.05)])
def test_plans_reach_five_targets_within_1e_8(make, scale):
    m = make()
    for tgt in TARGETS:
        target = scale * np.array(tgt)
        p = design.plan(m, target, optimize=False)
        _check_plan(p, target, np.zeros(m.n_params), 1e-8)


@pytest.mark.slow
def test_radial_full_model_plans_reach_their_targets():
    """The radial model's mass matrices are held to 1e-12 relative (solver_tol); the plans are
    tested at 1e-9 (measured: 1e-13 against the re-simulation)."""
    m = radial()
    for tgt in TARGETS:
        target = 0.01 * np.array(tgt)
        p = design.plan(m, target, order=2, optimize=False)
        _check_plan(p, target, np.zeros(3), 1e-9)


@pytest.mark.parametrize("make, scale", [(closed_form, 0.01), (conformal, 0.05)])
def test_plans_with_initial_impulse_account_for_the_drift(make, scale):
    m = make()
    drift = _drift(m, IMPULSE)
    assert np.abs(drift).max() > 0.1  # the impulse alone carries the swimmer far
    for tgt in TARGETS:
        target = drift + scale * np.array(tgt)
        p = design.plan(m, target, impulse=IMPULSE, optimize=False)
        _check_plan(p, target, np.zeros(m.n_params), 1e-8)
        np.testing.assert_allclose(p.drift, drift, atol=1e-9)
        # conservation of the spatial and angular impulse fixes the final impulse
        forced = planning.conserved_final_impulse(np.zeros(3), np.array(IMPULSE), target)
        np.testing.assert_allclose(p.final_impulse, forced, atol=1e-9)


@pytest.mark.slow
def test_radial_plan_with_initial_impulse():
    m = radial()
    target = _drift(m, IMPULSE) + np.array([0.01, -0.005, 0.01])
    p = design.plan(m, target, impulse=IMPULSE, order=2, optimize=False)
    _check_plan(p, target, np.zeros(3), 1e-9)


def test_a_plan_from_a_moved_start_and_rest_shape():
    m = closed_form()
    start = np.array([0.5, -0.2, 0.7])
    rest = np.array([0.2, -0.1, 0.05])
    target = start + np.array([0.01, 0.004, -0.01])
    p = design.plan(m, target, start=start, rest_shape=rest, optimize=False)
    _check_plan(p, target, rest, 1e-8)
    np.testing.assert_allclose(p.trajectory.pose[0], start, atol=0)


@pytest.mark.parametrize(
    "make, scale", [(closed_form, 0.01), pytest.param(conformal, 0.05, marks=pytest.mark.slow)]
)
def test_minimised_cost_is_a_constrained_minimum(make, scale):
    m = make()
    target = scale * np.array([1.0, -0.5, 1.0])
    raw = design.plan(m, target, optimize=False)
    best = design.plan(m, target)
    _check_plan(best, target, np.zeros(m.n_params), 1e-8)
    assert best.cost < raw.cost
    # first-order optimality: the cost's gradient is normal to the target set
    assert best.optimality < 1e-3 < raw.optimality
    assert best.cost_kind == ("energy" if make is conformal else "euclidean_energy")


@pytest.mark.slow
def test_cost_falls_with_the_order():
    """Strokes of order 1 are strokes of order 4: the optimum can only improve."""
    m = conformal()
    costs = [
        design.plan(m, (0.05, 0.0, 0.0), cost="euclidean_energy", order=k).cost for k in (1, 2)
    ]
    assert costs[1] <= costs[0] * (1 + 1e-9)


def test_bounds_are_respected():
    m = closed_form()
    free = design.plan(m, (0.01, 0.0, 0.0), optimize=False)
    s = free.trajectory.shape
    lim = 0.6 * np.abs(s).max()
    bounds = [(-lim, lim)] * 3
    p = design.plan(m, (0.01, 0.0, 0.0), bounds=bounds)
    _check_plan(p, np.array([0.01, 0.0, 0.0]), np.zeros(3), 1e-8)
    s, _ = p.gait(np.linspace(0, p.t_end, 2001))
    assert np.abs(s).max() <= lim + 1e-3 * 2 * lim


# ---- textbook systems ------------------------------------------------------------------------

x, y, th = sp.symbols("x y theta")
UNICYCLE = control.SymbolicSystem([x, y, th], [[sp.cos(th), sp.sin(th), 0], [0, 0, 1]])
x1, x2, x3 = sp.symbols("x1 x2 x3")
CHAINED = control.SymbolicSystem([x1, x2, x3], [[1, 0, x2], [0, 1, 0]])


@pytest.mark.slow
@pytest.mark.parametrize(
    "system, targets",
    [
        (UNICYCLE, [(1, 0, 0), (0, 1, 0), (0, 0, np.pi / 2), (1, 1, np.pi / 2), (-1, 0.5, 0.3)]),
        (CHAINED, [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1), (-0.5, 0.2, -0.7)]),
    ],
    ids=["unicycle", "chained"],
)
def test_textbook_systems_reach_their_targets(system, targets):
    for tgt in targets:
        p = design.plan(system, tgt, t_end=1.0, order=3, optimize=False)
        assert p.error <= 1e-8, (tgt, p.error)


@pytest.mark.parametrize(
    "system, target, cost",
    [
        (UNICYCLE, (1, 0, 0), 1.0),  # u1 = 1: a straight run
        # u2 = pi / 2: a turn on the spot
        pytest.param(UNICYCLE, (0, 0, np.pi / 2), np.pi**2 / 4, marks=pytest.mark.slow),
        pytest.param(CHAINED, (0, 1, 0), 1.0, marks=pytest.mark.slow),  # u2 = 1
        # x3 = oint x2 dx1: the shortest closed curve of area 1 is a circle, L^2 = 4 pi,
        # energy L^2 / T at constant speed (the Heisenberg group's sub-Riemannian sphere)
        pytest.param(CHAINED, (0, 0, 1), 4 * np.pi, marks=pytest.mark.slow),
    ],
    ids=["straight", "turn", "x2", "area"],
)
def test_minimum_energy_controls_match_closed_forms(system, target, cost):
    p = design.plan(system, target, t_end=1.0, order=3)
    assert p.error <= 1e-8
    assert p.cost == pytest.approx(cost, rel=1e-7)


# ---- bad requests ----------------------------------------------------------------------------


def test_an_incompatible_final_impulse_is_refused_with_the_reason():
    m = closed_form()
    target = _drift(m, IMPULSE) + np.array([0.01, 0.0, 0.0])
    with pytest.raises(swimrs.InputError, match="conserved spatial impulse.*cannot come to rest"):
        design.plan(m, target, impulse=IMPULSE, final_impulse=(0, 0, 0))
    forced = planning.conserved_final_impulse(np.zeros(3), np.array(IMPULSE), target)
    with pytest.raises(swimrs.InputError, match="conserved angular impulse"):
        design.plan(m, target, impulse=IMPULSE, final_impulse=forced + [0, 0, 0.1])
    p = design.plan(m, target, impulse=IMPULSE, final_impulse=forced, optimize=False)
    np.testing.assert_allclose(p.final_impulse, forced, atol=1e-9)


def test_an_invariant_makes_a_target_unreachable():
    a, b = sp.symbols("a b")
    rotation = control.SymbolicSystem([a, b], [[-b, a]], invariants={"radius^2": a**2 + b**2})
    with pytest.raises(swimrs.InputError, match="invariant 'radius\\^2'"):
        design.plan(rotation, (2.0, 0.0), start=(1.0, 0.0))


def test_bad_plan_requests():
    m = closed_form()
    bad = [
        ({"t_end": 0.0}, "t_end"),
        ({"target": (0.01, 0.0)}, "target must have 3"),
        ({"target": (np.nan, 0.0, 0.0)}, "target"),
        ({"rest_shape": (9.0, 0.0, 0.0)}, "rest_shape"),
        ({"bounds": [(0.1, -0.1)] * 3}, "lower bound must be below"),
        ({"bounds": [(0.1, 0.2)] * 3}, "rest_shape"),
        ({"bounds": [(0.1, 0.2)]}, "3 \\(lo_i, hi_i\\) pairs"),
        ({"cost": "energy"}, "spectral"),
        ({"cost": "length"}, "cost"),
        ({"order": 0}, "order"),
        ({"margin": 1.0}, "margin"),
    ]
    for kwargs, match in bad:
        args = {"target": (0.01, 0.0, 0.0)} | kwargs
        with pytest.raises(swimrs.InputError, match=match):
            design.plan(m, **args)
    with pytest.raises(swimrs.SolverError, match="out of reach"):
        design.plan(m, (5.0, 0.0, 0.0), order=1)
    with pytest.raises(swimrs.InputError, match="printed"):
        design.plan(paper.ClosedFormModel(printed=True), (0.01, 0.0, 0.0))


# ---- optimize_gait: bounds and a client -------------------------------------------------------


def test_optimize_gait_on_a_client_equals_the_serial_run():
    m = closed_form()
    serial = design.optimize_gait(m, "x", order=1, n_starts=3, maxiter=40)
    with ThreadPoolExecutor(2) as pool:
        parallel = design.optimize_gait(m, "x", order=1, n_starts=3, maxiter=40, client=pool)
    assert parallel.starts == serial.starts
    np.testing.assert_array_equal(
        design.fourier_coefficients(parallel.gait), design.fourier_coefficients(serial.gait)
    )
    with pytest.raises(swimrs.InputError, match="submit"):
        design.optimize_gait(m, "x", order=1, client=object())


def test_optimize_gait_respects_bounds():
    m = closed_form()
    free = design.optimize_gait(m, "x", order=1, maxiter=60)
    s, _ = free.gait(np.linspace(0, free.gait.period, 1001))
    lim = 0.5 * np.abs(s).max()
    boxed = design.optimize_gait(m, "x", order=1, maxiter=60, bounds=[(-lim, lim)] * 3)
    s, _ = boxed.gait(np.linspace(0, boxed.gait.period, 1001))
    assert np.abs(s).max() <= lim + 1e-3 * 2 * lim
    assert boxed.efficiency <= free.efficiency * (1 + 1e-9)


def test_review_findings_raise_swimrs_errors():
    """Inputs a review found that ended in raw exceptions, NaN or a hang."""
    cf = closed_form()
    conf = conformal()
    # a stroke that does not move has no efficiency
    still = gaits.Fourier(2 * np.pi, np.zeros(3), np.zeros((1, 3)), np.zeros((1, 3)))
    with pytest.raises(swimrs.InputError, match="does not move"):
        design.gait_efficiency(cf, still)
    # the rest shape on a bound on every side leaves no admissible stroke
    with pytest.raises(swimrs.SolverError, match="only the rest shape"):
        design.optimize_gait(cf, order=1, bounds=[(0, 0.5), (0, 0.5), (-0.5, 0)], maxiter=2)
    # the target is the start: nothing to do, optimality 0 (not NaN)
    p = design.plan(conf, (0.0, 0.0, 0.0), order=1)
    assert p.cost == 0.0 and p.optimality == 0.0 and p.error == 0.0
    # infinite bounds mean no bound; ragged pairs and NaN are refused by name
    p = design.plan(cf, (0.01, 0.0, 0.0), bounds=[(-np.inf, np.inf)] * 3, optimize=False)
    assert p.error <= 1e-8
    with pytest.raises(swimrs.InputError, match="bounds"):
        design.plan(cf, (0.01, 0.0, 0.0), bounds=[([0], 1)] * 3)
    with pytest.raises(swimrs.InputError, match="NaN"):
        design.plan(cf, (0.01, 0.0, 0.0), bounds=[(np.nan, 1)] * 3)
    # a one-sided bound at the rest shape: the loops go to the allowed side
    p = design.plan(cf, (0.01, 0.0, 0.0), bounds=[(0, None), (None, None), (None, None)])
    assert p.error <= 1e-8
    s, _ = p.gait(np.linspace(0, p.t_end, 2001))
    assert s[:, 0].min() >= -1e-3
    # at a corner of the bounds no loop fits in a coordinate plane: said so
    with pytest.raises(swimrs.SolverError, match="corner of the bounds"):
        design.plan(cf, (0.01, 0.0, 0.0), bounds=[(0, None)] * 3)
    # a SymbolicSystem outside the domain of its expressions, and swimmer-only options
    a, b = sp.symbols("a b")
    root = control.SymbolicSystem([a, b], [[sp.sqrt(a), 0], [0, 1]])
    with pytest.raises(swimrs.InputError, match="not finite"):
        design.plan(root, (1.0, 1.0), start=(-1.0, 0.0), maxiter=2)
    with pytest.raises(swimrs.InputError, match="rest shape"):
        design.plan(UNICYCLE, (1, 0, 0), impulse=(0.1, 0, 0))
    # plots refuse what they cannot draw
    from swimrs import plotting

    opt = design.GaitOptimum(still, 0.0, np.zeros(3), 1.0, 0.0, np.zeros(0), True, "", [])
    with pytest.raises(swimrs.InputError, match="plane"):
        plotting.plot_gait_optimum(cf, opt, plane=(0, 7))
    sym = design.plan(UNICYCLE, (1, 0, 0), t_end=1.0, order=1, optimize=False)
    with pytest.raises(swimrs.InputError, match="SymbolicSystem"):
        plotting.plot_plan(sym, cf.shape)
    # simulate_many on a client checks the whole ensemble as the call without one does
    with ThreadPoolExecutor(1) as pool:
        with pytest.raises(swimrs.InputError, match="gaits must be"):
            cf.simulate_many(5, 1.0, client=pool)
        with pytest.raises(swimrs.InputError, match="impulses"):
            cf.simulate_many([still] * 4, 1.0, impulses=(0.1, 0, 0), client=pool)


def test_a_plan_whose_resimulation_misses_tol_says_so():
    """From a start at 1e10 the re-simulated final pose cannot be within tol=1e-11 (the float64
    rounding of the pose alone is 2e-6): the plan is returned, its message and a warning say
    "missed", never "reached"."""
    m = closed_form()
    start = np.array([1e10, 0.0, 0.0])
    with pytest.warns(swimrs.SwimrsWarning, match="target missed"):
        p = design.plan(
            m, start + np.array([0.01, 0.0, 0.0]), start=start, tol=1e-11, optimize=False
        )
    assert p.error > 1e-11
    assert p.message.startswith("target missed") and "float64 rounding" in p.message


def test_planning_message_compares_the_error_with_tol():
    assert planning.reached_message(1e-12, 1e-11, 0.0, np.zeros(3), np.ones(3)).startswith(
        "target reached"
    )
    with pytest.warns(swimrs.SwimrsWarning):
        msg = planning.reached_message(2e-11, 1e-11, 5e-12, np.zeros(3), np.ones(3))
    assert "2.00e-11 from the target, above tol=1.0e-11" in msg


def test_a_complex_invariant_is_an_input_error():
    a, b = sp.symbols("a b")
    odd = control.SymbolicSystem([a, b], [[-b, a]], invariants={"c": sp.I * a + b})
    with pytest.raises(swimrs.InputError, match="invariant 'c' .* is not a real number"):
        design.plan(odd, (0.5, 0.5), start=(1.0, 0.0), t_end=1.0, order=1, optimize=False)
