"""The certified local model (a Chebyshev box of the rigid rows, ``Swimmer.local_model``) that
serves the stroke sensitivities of the full model: checked against the differentiated exterior
solve it replaces, over random admissible strokes (a hypothesis property), and never used where
it was not certified."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import swimrs
from swimrs import design, gaits


def stroke(seed: int, amplitude: float, harmonics: int = 1) -> gaits.Fourier:
    rng = np.random.default_rng(seed)
    return gaits.Fourier(
        2 * np.pi,
        rng.normal(size=3) * 0.1,
        rng.normal(size=(harmonics, 3)) * amplitude,
        rng.normal(size=(harmonics, 3)) * amplitude,
    )


@settings(max_examples=3, deadline=None, suppress_health_check=list(HealthCheck))
@given(seed=st.integers(0, 2**16), amplitude=st.floats(0.05, 0.5))
def test_the_box_model_agrees_with_the_exterior_solve_over_random_strokes(
    seed: int, amplitude: float
) -> None:
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    g = stroke(seed, amplitude)
    net_l, jac_l = design.net_motion_gradient(sw, g, rtol=1e-10, atol=1e-12)
    box = sw.local_model
    assert box is not None and "method" in box, box
    assert box["estimate"] <= box["tol"]
    theta = design.fourier_coefficients(g)
    # the stroke lies in the certified box
    s = np.array([g(t)[0] for t in np.linspace(0, g.period, 64)])
    assert np.all(s >= np.array(box["lo"])) and np.all(s <= np.array(box["hi"]))
    net_d, jac_d = design.net_motion_gradient(sw, g, rtol=1e-10, atol=1e-12, local=False)
    # the two right-hand sides differ by at most solver_tol (1e-12) relative: the integrations
    # at rtol 1e-10 then agree to well below it
    assert np.abs(net_l - net_d).max() <= 1e-10 * max(1.0, np.abs(net_d).max())
    assert np.abs(jac_l - jac_d).max() <= 1e-9 * np.abs(jac_d).max(), theta


def test_a_stroke_outside_the_cached_box_gets_a_new_box_and_a_family_without_one_none() -> None:
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    design.net_motion_gradient(sw, stroke(1, 0.1), rtol=1e-10, atol=1e-12)
    first = sw.local_model
    assert first is not None and "degrees" in first
    # a stroke twice as far out does not fit in the first box: a new one is built around it
    far = gaits.Fourier(
        2 * np.pi, np.array([2.5, 0.0, 0.0]), np.full((1, 3), 0.2), np.zeros((1, 3))
    )
    design.net_motion_gradient(sw, far, rtol=1e-10, atol=1e-12)
    second = sw.local_model
    assert second["lo"] != first["lo"] and second["lo"][0] > first["hi"][0] - 1.0
    # a family without a box model (conformal): the box is marked failed and the model along
    # the stroke serves it, within the solver's tolerance of the solve at every step
    cf = swimrs.Swimmer(swimrs.ConformalShape(1))
    g = gaits.Fourier(2 * np.pi, np.zeros(2), np.array([[0.2, 0.0]]), np.array([[0.0, 0.2]]))
    net_c, jac_c = design.net_motion_gradient(cf, g)
    assert "failed" in cf.local_model and cf.local_model["last_path"] == "along_stroke"
    net_direct, jac_direct = design.net_motion_gradient(cf, g, local=False)
    assert np.abs(net_c - net_direct).max() <= 1e-12 * np.abs(net_direct).max()
    assert np.abs(jac_c - jac_direct).max() <= 1e-11 * np.abs(jac_direct).max()


@pytest.mark.parametrize("local", [True, False])
def test_the_gradient_with_and_without_the_model_matches_finite_differences(local: bool) -> None:
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    g = stroke(7, 0.3)
    _, jac = design.net_motion_gradient(sw, g, local=local)
    theta = design.fourier_coefficients(g)
    j, h = 4, 1e-5
    e = np.zeros_like(theta)
    e[j] = h

    def net(v: np.ndarray) -> np.ndarray:
        mean, cos, sin = v[:3], v[3:6].reshape(1, 3), v[6:].reshape(1, 3)
        return sw.holonomy(gaits.Fourier(g.period, mean, cos, sin), rtol=1e-12)

    fd = (net(theta + e) - net(theta - e)) / (2 * h)
    assert np.abs(jac[:, j] - fd).max() < 1e-7 * np.abs(jac).max()


def test_where_no_box_serves_the_rows_come_from_a_model_along_the_stroke() -> None:
    # four parameters: no box model (at most three); the rows and their shape derivatives are
    # interpolated in time along the one stroke, from error-controlled solves
    shape = swimrs.RadialShape([("cos", 2), ("cos", 3), ("sin", 3), ("sin", 2)], 0.1)
    sw = swimrs.Swimmer(shape)
    rng = np.random.default_rng(5)
    g = gaits.Fourier(
        2 * np.pi,
        rng.normal(size=4) * 0.1,
        rng.normal(size=(1, 4)) * 0.5,
        rng.normal(size=(1, 4)) * 0.5,
    )
    net_a, jac_a = design.net_motion_gradient(sw, g, rtol=1e-10, atol=1e-12)
    info = sw.local_model
    assert "failed" in info and info["last_path"] == "along_stroke", info
    assert 32 <= info["last_size"] <= 512
    net_d, jac_d = design.net_motion_gradient(sw, g, rtol=1e-10, atol=1e-12, local=False)
    assert sw.local_model["last_path"] == "along_stroke"  # the record of the last local run
    assert np.abs(net_a - net_d).max() <= 1e-11 * max(1.0, np.abs(net_d).max())
    assert np.abs(jac_a - jac_d).max() <= 1e-10 * np.abs(jac_d).max()
