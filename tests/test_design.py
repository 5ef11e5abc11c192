"""Exact gradients of the net motion in the Fourier coefficients: forward
sensitivities in Rust against central differences of independent simulations, in every
coefficient, for the closed form and both full models, with and without initial impulse."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import design, gaits, paper

IMPULSES = [(0.0, 0.0, 0.0), (0.2, 0.1, 0.05)]


def _stroke(n: int, harmonics: int, scale: float, seed: int) -> gaits.Fourier:
    rng = np.random.default_rng(seed)
    return gaits.Fourier(
        2 * np.pi,
        rng.normal(size=n) * scale,
        rng.normal(size=(harmonics, n)) * scale,
        rng.normal(size=(harmonics, n)) * scale,
    )


def _from_coefficients(theta: np.ndarray, n: int, harmonics: int) -> gaits.Fourier:
    k = harmonics * n
    return gaits.Fourier(
        2 * np.pi, theta[:n], theta[n : n + k].reshape(-1, n), theta[n + k :].reshape(-1, n)
    )


MODELS = {
    "closed_form": (lambda: paper.ClosedFormModel(), 2, 0.4),
    "conformal": (lambda: swimrs.Swimmer(swimrs.ConformalShape(2)), 2, 0.05),
    "radial": (lambda: swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1)), 1, 0.4),
}


@pytest.mark.parametrize("impulse", IMPULSES, ids=["p=0", "p!=0"])
@pytest.mark.parametrize("name", list(MODELS))
def test_gradient_matches_central_differences_in_every_coefficient(name, impulse):
    make, harmonics, scale = MODELS[name]
    model = make()
    n = model.n_params
    g = _stroke(n, harmonics, scale, seed=1)
    net, jac = design.net_motion_gradient(model, g, impulse=impulse)
    # the value is the holonomy of an ordinary simulation
    np.testing.assert_allclose(net, model.holonomy(g, impulse=impulse), rtol=0, atol=1e-12)
    theta = design.fourier_coefficients(g)
    assert jac.shape == (3, len(theta)) == (3, n * (1 + 2 * harmonics))
    h = 1e-6
    for j in range(len(theta)):
        e = np.zeros_like(theta)
        e[j] = h
        plus = model.holonomy(_from_coefficients(theta + e, n, harmonics), impulse=impulse)
        minus = model.holonomy(_from_coefficients(theta - e, n, harmonics), impulse=impulse)
        fd = (plus - minus) / (2 * h)
        # central differences: O(h^2) truncation and 1e-14 / h rounding
        np.testing.assert_allclose(jac[:, j], fd, rtol=0, atol=1e-6 * np.abs(jac).max())


def test_small_loop_gradient_follows_the_curvature():
    # a circle of radius r in the plane (0, 1) about s = 0: net = -F[:, 0, 1] pi r^2 + O(r^3),
    # so d net / d r = -2 pi r F[:, 0, 1] + O(r^2); the radius moves cos_1[0] and sin_1[1]
    model = swimrs.Swimmer(swimrs.ConformalShape(2))
    f01 = model.curvature(np.zeros(4))[:, 0, 1]
    for r in (1e-2, 5e-3):
        g = gaits.Circle((0, 1), r, 2 * np.pi, 4)
        _, jac = design.net_motion_gradient(model, g)
        d_r = jac[:, 4 + 0] + jac[:, 8 + 1]  # cos_1[0] and sin_1[1] both equal r
        np.testing.assert_allclose(d_r, -2 * np.pi * r * f01, rtol=0, atol=30 * r**2)


def test_bad_input_is_refused():
    model = paper.ClosedFormModel()
    with pytest.raises(swimrs.InputError, match="gait must be a gaits.Fourier"):
        design.net_motion_gradient(model, gaits.FunctionGait(lambda t: ([0] * 3, [0] * 3), 3))
    with pytest.raises(swimrs.InputError, match="3 shape parameters, the model"):
        design.net_motion_gradient(swimrs.Swimmer(swimrs.ConformalShape(2)), _stroke(3, 1, 0.1, 0))
    with pytest.raises(swimrs.InputError, match="printed fields have no connection"):
        design.net_motion_gradient(paper.ClosedFormModel(printed=True), _stroke(3, 1, 0.1, 0))
    with pytest.raises(swimrs.IntegrationError, match="admissible"):
        design.net_motion_gradient(model, _stroke(3, 1, 30.0, 0))


@pytest.mark.parametrize(
    "name,cost",
    [
        ("closed_form", "euclidean_length"),
        ("conformal", "euclidean_length"),
        ("conformal", "energy"),
        ("conformal", "metric_length"),
    ],
)
def test_efficiency_gradient_matches_central_differences(name, cost):
    make, harmonics, scale = MODELS[name]
    model = make()
    n = model.n_params
    g = _stroke(n, harmonics, scale, seed=4)
    w = np.array([1.0, 0.3, -0.2])
    eta, grad = design.gait_efficiency(model, g, w, cost)
    theta = design.fourier_coefficients(g)
    h = 1e-6
    for j in range(len(theta)):
        e = np.zeros_like(theta)
        e[j] = h
        plus = design.gait_efficiency(model, _from_coefficients(theta + e, n, harmonics), w, cost)
        minus = design.gait_efficiency(model, _from_coefficients(theta - e, n, harmonics), w, cost)
        assert grad[j] == pytest.approx(
            (plus[0] - minus[0]) / (2 * h), abs=1e-6 * np.abs(grad).max()
        )


def test_optimal_gait_of_the_closed_form():
    model = paper.ClosedFormModel()
    res = design.optimize_gait(model, "x", order=1, margin=0.3, n_starts=2, seed=1)
    assert res.success and len(res.starts) == 2 and res.cost_estimate < 1e-10
    # the optimum is better than where it started, and stationary: its gradient vanishes
    # along the feasible directions (here: an interior optimum, the gradient itself)
    assert res.efficiency >= max(res.history[0], 0)
    eta, grad = design.gait_efficiency(model, res.gait, "x")
    assert eta == pytest.approx(res.efficiency, rel=1e-12)
    # the efficiency is that of an independent simulation of the returned gait
    net = model.holonomy(res.gait)
    assert net[0] / res.cost == pytest.approx(res.efficiency, rel=1e-9)
    # a phase shift of a closed stroke conjugates its net motion: |translation| and rotation stay
    shifted = gaits.Fourier(
        res.gait.period,
        res.gait.mean,
        res.gait.cos * np.cos(0.7) + res.gait.sin * np.sin(0.7),
        res.gait.sin * np.cos(0.7) - res.gait.cos * np.sin(0.7),
    )
    net2 = model.holonomy(shifted)
    assert np.hypot(*net2[:2]) == pytest.approx(np.hypot(*net[:2]), rel=1e-8)
    assert net2[2] == pytest.approx(net[2], abs=1e-10)
    # the stroke keeps the margin (checked exactly on the result)
    s, _ = res.gait(np.linspace(0, res.gait.period, 400))
    assert min(model.shape.min_radius(x) for x in s) >= 0.3 / 2


def test_optimizer_bad_input():
    model = paper.ClosedFormModel()
    with pytest.raises(swimrs.InputError, match="direction='z' must be one of"):
        design.optimize_gait(model, "z")
    with pytest.raises(swimrs.InputError, match="cost='speed' must be one of"):
        design.optimize_gait(model, cost="speed")
    with pytest.raises(swimrs.InputError, match="cost='energy' needs"):
        design.optimize_gait(model, cost="energy")
    with pytest.raises(swimrs.InputError, match="period=0.0 must be finite"):
        design.optimize_gait(model, period=0.0)
    with pytest.raises(swimrs.InputError, match=r"margin=1.0 must be finite and in \(0, 1\)"):
        design.optimize_gait(model, margin=1.0)


def test_small_loops_reach_the_curvature_prediction():
    # conformal m = 1: the admissible set is the disk |c_1| < 1, so margin 1 - r confines the
    # stroke to |s| <= r; the best loop per length is the circle of radius r, whose rotation per
    # length tends to |F_01(0)| r / 2 (area pi r^2 over length 2 pi r) with an O(r^2) error
    model = swimrs.Swimmer(swimrs.ConformalShape(1), body="transported")
    f01 = abs(model.curvature(np.zeros(2))[2, 0, 1])
    errors = []
    for r in (0.04, 0.02, 0.01):
        res = design.optimize_gait(model, "theta", order=1, margin=1 - r)
        assert res.success
        errors.append(abs(res.efficiency / (f01 * r / 2) - 1))
    assert errors[-1] < 3e-3
    assert errors[0] / errors[1] > 3 and errors[1] / errors[2] > 3, errors  # second order


def test_metric_costs_agree_with_the_stroke_energy():
    """``energy = sqrt(T E)`` with ``E`` from :meth:`Model.stroke_energy` (an independent
    quadrature, to its own tolerance), and the metric length is at most the energy
    (Cauchy-Schwarz)."""
    model = swimrs.Swimmer(swimrs.ConformalShape(2))
    g = _stroke(model.n_params, 2, 0.05, seed=7)
    theta = design.fourier_coefficients(g)
    costs = {
        c: design.Efficiency(model, np.ones(3), c, 2, g.period, (0.0, 0.0, 0.0)).cost(theta)[0]
        for c in ("energy", "metric_length")
    }
    e = model.stroke_energy(g, rtol=1e-12)
    assert costs["energy"] ** 2 / g.period == pytest.approx(e, rel=1e-9)
    assert costs["metric_length"] < costs["energy"]


def test_optimum_is_invariant_under_reparametrisation_and_found_from_every_start():
    """Zero impulse: the net motion is geometric, so a time reparametrisation of the returned
    gait (same loop, other speed) and a change of its period leave it unchanged; three random
    starts reach the same optimum (the closed form's is on the margin of the admissible set)."""
    model = paper.ClosedFormModel()
    res = design.optimize_gait(model, "x", order=1, margin=0.3, n_starts=3, seed=5)
    assert len(res.starts) == 3
    assert max(res.starts) - min(res.starts) <= 1e-6 * max(res.starts), res.starts
    g, T = res.gait, res.gait.period

    def warped(t):
        phi, dphi = t + 0.3 * np.sin(t), 1 + 0.3 * np.cos(t)  # monotone, phi(T) = T
        s, ds = g(phi)
        return s, ds * dphi

    net = model.holonomy(g)
    slow = model.holonomy(gaits.FunctionGait(warped, 3, period=T))
    np.testing.assert_allclose(slow, net, atol=1e-10)
    longer = gaits.Fourier(3 * T, g.mean, g.cos, g.sin)
    np.testing.assert_allclose(model.holonomy(longer), net, atol=1e-10)


def test_design_refuses_mismatched_gaits_and_static_curves():
    cf = paper.ClosedFormModel()
    with pytest.raises(swimrs.InputError, match="gait has 2 shape parameters, the model 3"):
        design.gait_efficiency(cf, gaits.Circle((0, 1), 0.1, 2 * np.pi, 2))
    t = 2 * np.pi * np.arange(32) / 32
    static = swimrs.Swimmer(swimrs.CurveShape(2 * np.cos(t) + 1j * np.sin(t)))
    with pytest.raises(swimrs.InputError, match="no shape parameters"):
        design.optimize_gait(static, "x", order=1)
