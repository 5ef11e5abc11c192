"""Bad input to the simulation API: swimrs exceptions with useful messages."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import gaits, paper

T = 2 * np.pi
SW = swimrs.Swimmer(swimrs.ConformalShape(1))
G = gaits.Circle((0, 1), 0.1, T, 2)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"t_end": 0.0}, "t_end=0"),
        ({"t_end": -1.0}, "t_end=-1"),
        ({"t_end": np.inf}, "t_end=inf"),
        ({"rtol": 0.0}, "rtol=0"),
        ({"rtol": -1e-3}, "rtol=-0.001"),
        ({"atol": -1.0}, "atol=-1"),
        ({"method": "euler"}, '"euler"'),
        ({"max_steps": 0}, "max_steps=0"),
        ({"step": -0.1}, "step=-0.1"),
        ({"impulse": (1.0, np.nan, 0.0)}, "entry 4 is NaN"),
        ({"impulse": (1.0, 0.0)}, "3 entries"),
        ({"pose": "here"}, "real numbers"),
        ({"t_eval": [0.0, 2.0, 1.0]}, "output time 2"),
        ({"t_eval": [np.nan]}, "output time 0"),
    ],
)
def test_bad_simulation_options(kwargs, match):
    args = {"t_end": 1.0, **kwargs}
    with pytest.raises(swimrs.SwimrsError, match=match):
        SW.simulate(G, **args)


def test_bad_gaits():
    with pytest.raises(swimrs.InputError, match="gait has 3 shape parameters, the model 2"):
        SW.simulate(gaits.Circle((0, 1), 0.1, T, 3), 1.0)
    with pytest.raises(swimrs.InputError, match="plane=\\(0, 0\\)"):
        gaits.Circle((0, 0), 0.1, T, 2)
    with pytest.raises(swimrs.InputError, match="plane=\\(0, 5\\)"):
        gaits.Circle((0, 5), 0.1, T, 2)
    with pytest.raises(swimrs.InputError, match="radii=\\(0.0, 0.0\\)"):
        gaits.Circle((0, 1), 0.0, T, 2)
    with pytest.raises(swimrs.InputError, match="period=0"):
        gaits.Circle((0, 1), 0.1, 0.0, 2)
    with pytest.raises(swimrs.InputError, match="gait samples must be finite"):
        gaits.Samples([0, 1, 2], [[0, 0], [np.nan, 0], [0, 0]])
    with pytest.raises(swimrs.InputError, match="increase strictly"):
        gaits.Samples([0, 1, 1], np.zeros((3, 2)))
    with pytest.raises(swimrs.InputError, match="one row per time"):
        gaits.Samples([0, 1, 2], np.zeros((4, 2)))
    with pytest.raises(swimrs.InputError, match="last equal to the first"):
        gaits.Samples([0, 1, 2], [[0, 0], [1, 0], [0.5, 0]], kind="periodic")
    with pytest.raises(swimrs.InputError, match='"spline"'):
        gaits.Samples([0, 1, 2], np.zeros((3, 2)), kind="spline")
    with pytest.raises(swimrs.InputError, match="must be a swimrs gait or a callable"):
        SW.simulate(42, 1.0)


def test_bad_callable_gait_reports_its_output():
    with pytest.raises(swimrs.SwimrsError, match="two sequences of 2 numbers"):
        SW.simulate(lambda t: 3.0, 1.0)
    with pytest.raises(swimrs.SwimrsError, match="finite"):
        SW.simulate(lambda t: ([0.0, 0.0], [np.nan, 0.0]), 1.0)


def test_samples_gaits_run_and_agree_with_the_circle():
    t = np.linspace(0, T, 401)
    s, _ = G(t)
    spline = gaits.Samples(t, s, kind="periodic")
    a = SW.simulate(G, T).net_motion()[0]
    b = SW.simulate(spline, T).net_motion()[0]
    np.testing.assert_allclose(b, a, atol=1e-8 * np.abs(a).max() + 1e-14)


def test_bad_closed_form_options():
    with pytest.raises(swimrs.InputError, match="mass=0"):
        paper.ClosedFormModel(mass=0.0)
    with pytest.raises(swimrs.InputError, match="wavenumber >= 2"):
        paper.ClosedFormModel(modes=[("cos", 1)])
    with pytest.raises(swimrs.InputError, match="Mason-Burdick modes only"):
        paper.ClosedFormModel(modes=[("cos", 2)], printed=True)
    with pytest.raises(swimrs.InputError, match="ensembles need Rust gaits"):
        SW.simulate_many([lambda t: ([0, 0], [0, 0])], 1.0)
    with pytest.raises(swimrs.InputError, match="one entry per item"):
        SW.simulate_many([G, G], 1.0, impulses=[(0, 0, 0)] * 3)
