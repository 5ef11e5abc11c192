"""Gaits (``swimrs.gaits``): construction, evaluation, callables; refused input names the
argument, the value and the admissible range."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from conftest import ALLOWED, BIG, EXTREME, absurd_params, assert_refused, extreme_params
from swimrs import gaits

T = 2 * np.pi
SW = swimrs.Swimmer(swimrs.ConformalShape(1))
G = gaits.Circle((0, 1), 0.1, T, 2)


def test_bad_gaits():
    with pytest.raises(swimrs.InputError, match="gait has 3 shape parameters, the model 2"):
        SW.simulate(gaits.Circle((0, 1), 0.1, T, 3), 1.0)
    with pytest.raises(swimrs.InputError, match="plane=\\(0, 0\\)"):
        gaits.Circle((0, 0), 0.1, T, 2)
    with pytest.raises(swimrs.InputError, match="plane=\\(0, 5\\)"):
        gaits.Circle((0, 5), 0.1, T, 2)
    with pytest.raises(swimrs.InputError, match=r"radius=0.0 must be finite and in \(0, 1e\+100\]"):
        gaits.Circle((0, 1), 0.0, T, 2)
    with pytest.raises(swimrs.InputError, match=r"radii\[1\]=-1.0 must be finite and in \(0,"):
        gaits.Ellipse((0, 1), (1.0, -1.0), T, 2)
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


def test_non_finite_gaits_are_refused():
    with pytest.raises(swimrs.InputError, match=r"bound of \|s\| of parameter 0 is inf"):
        gaits.Fourier(1.0, np.zeros(2), np.full((2, 2), 1e308), np.zeros((2, 2)))
    with pytest.raises(swimrs.InputError, match=r"period=1e-100.*\|s'\|.*parameter 1 is inf"):
        gaits.Fourier(1e-100, np.zeros(2), [[0.0, 1e250]], [[0.0, 0.0]])
    with pytest.raises(swimrs.InputError, match=r"mean must be finite, but entry 0 is NaN"):
        gaits.Fourier(1.0, [np.nan, 0.0], np.zeros((1, 2)), np.zeros((1, 2)))
    with pytest.raises(swimrs.InputError, match=r"cubic spline is not finite .* 1e-300 apart"):
        gaits.Samples(np.arange(4) * 1e-300, np.random.default_rng(0).random((4, 3)))
    s, ds = gaits.Fourier(1e-100, np.zeros(1), [[1.0]], [[0.0]])(0.25e-100)
    assert np.isfinite(s).all() and np.isfinite(ds).all()  # the edge of the range still works


def test_complex_callable_is_refused_without_a_numpy_warning():
    f = gaits.FunctionGait(lambda t: (np.array([1j, 0.0]), np.zeros(2)), 2)
    with _no_warnings(), pytest.raises(swimrs.InputError, match=r"t=0.0: .*complex128.*not real"):
        f(0.0)
    with _no_warnings(), pytest.raises(swimrs.SwimrsError, match="complex128"):
        SW.simulate(lambda t: (np.array([0.1j, 0.0]), np.zeros(2)), 1.0)


class _no_warnings:
    def __enter__(self):
        import warnings

        self._w = warnings.catch_warnings()
        self._w.__enter__()
        warnings.simplefilter("error")

    def __exit__(self, *exc):
        return self._w.__exit__(*exc)


def _raises_after(t0, exc=ZeroDivisionError):
    def f(t):
        if t > t0:
            raise exc("raised by the user's gait")
        # the four real parameters of ConformalShape(2): a circle in the plane of c_1
        c, s = np.cos(t), np.sin(t)
        return [0.1 * c, 0.1 * s, 0.0, 0.0], [-0.1 * s, 0.1 * c, 0.0, 0.0]

    return f


@pytest.mark.parametrize("t0", [0.5, -1.0])  # mid-run (called by the core), at t=0 (by Python)
def test_callable_gait_exception_propagates_unchanged(t0):
    with pytest.raises(ZeroDivisionError) as e:
        swimrs.Swimmer(swimrs.ConformalShape(2)).simulate(_raises_after(t0), 2.0)
    assert type(e.value) is ZeroDivisionError
    assert str(e.value) == "raised by the user's gait"


def test_callable_gait_keyboard_interrupt_propagates():
    with pytest.raises(KeyboardInterrupt):
        swimrs.Swimmer(swimrs.ConformalShape(2)).simulate(
            _raises_after(0.5, KeyboardInterrupt), 2.0
        )
    with pytest.raises(KeyboardInterrupt):
        gaits.FunctionGait(_raises_after(-1.0, KeyboardInterrupt), 4)(0.0)


@pytest.mark.parametrize(
    "out,match",
    [
        (np.nan, r"t=0.0: must return two sequences of 2 numbers \(s, s'\), got NaN"),
        (([0.0], [0.0, 1.0]), r"t=0.0: s has shape \(1,\), not 2 entries"),
        (([0.0, 1.0], "ab"), r"t=0.0: s' has dtype <U2, not real numbers"),
        (([0.0, np.inf], [0.0, 1.0]), r"t=0.0: s\[1\] is inf; the stroke must stay finite"),
        (([0.0, 0.0], [np.nan, 1.0]), r"t=0.0: s'\[0\] is NaN"),
    ],
)
def test_malformed_callable_result_is_an_input_error(out, match):
    with pytest.raises(swimrs.InputError, match=match):
        gaits.FunctionGait(lambda t: out, 2)(0.0)
    with pytest.raises(swimrs.InputError, match="the gait callable at t="):
        SW.simulate(lambda t: out, 1.0)


@pytest.mark.parametrize("v", BIG)
@pytest.mark.parametrize(
    "call,name,rng",
    [
        (lambda v: gaits.Circle((0, 1), 0.1, T, v), "n_params", "between 2 and 10000"),
        (lambda v: gaits.FunctionGait(lambda t: ([], []), v), "n_params", "between 0 and 10000"),
    ],
)
def test_huge_integers_name_the_argument_and_range(call, name, rng, v):
    with pytest.raises(swimrs.InputError) as e:
        call(v)
    assert f"{name}={v} must be {rng}" in str(e.value)


def test_negative_sizes_and_bad_indices():
    with pytest.raises(swimrs.InputError, match=r"n_params=-5 must be between 0 and 10000"):
        gaits.FunctionGait(lambda t: ([], []), -5)
    with pytest.raises(swimrs.InputError, match=r"plane=\(0, 9223372036854775808\)"):
        gaits.Circle((0, 2**63), 0.1, T, 3)


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: gaits.Circle((0, 1), 0.1, 5e-324, 2), r"period=5e-324 must be finite and between"),
        (
            lambda: gaits.Circle((0, 1), 1e300, T, 2),
            r"radius=1e\+300 must be finite and in \(0, 1e\+100\]",
        ),
        (lambda: gaits.Circle((0, 1), 0.1, T, 2, phase=np.inf), r"phase=inf must be finite"),
        (lambda: gaits.FunctionGait(lambda t: ([0], [0]), 1, period=0.0), r"period=0.0 must be"),
    ],
)
def test_reals_out_of_range(call, match):
    with pytest.raises(swimrs.InputError, match=match):
        call()


def test_wrong_types_name_the_argument():
    with pytest.raises(swimrs.InputError, match="n_params must be an integer"):
        gaits.as_gait(G, np.arange(3))


ABSURD = {
    "circle_1e10_params": "gaits.Circle((0, 1), 0.1, 2 * np.pi, n_params=10**10)",
}


@pytest.mark.subprocess
@pytest.mark.parametrize("name", absurd_params(ABSURD))
def test_absurd_request_is_refused(name: str) -> None:
    assert_refused(ABSURD[name])


EXTREME_CASES = {
    "Circle n_params": "gaits.Circle((0, 1), 0.1, 2 * np.pi, v)",
    "Ellipse n_params": "gaits.Ellipse((0, 1), (0.1, 0.2), 2 * np.pi, v)",
    "Circle plane index": "gaits.Circle((0, v), 0.1, 2 * np.pi, 3)",
    "FunctionGait n_params": "gaits.FunctionGait(lambda t: ([0.0], [0.0]), v)(0.0)",
}


@pytest.mark.subprocess
@pytest.mark.parametrize("case", extreme_params(EXTREME_CASES, set()))
def test_extreme_integers(case: str, extreme_sweeps: dict[str, dict[str, str]]) -> None:
    bad = {v: o for v, o in extreme_sweeps[case].items() if o not in ALLOWED}
    assert not bad, f"{case}: {bad}"
    assert len(extreme_sweeps[case]) == len(EXTREME)


# ---- circles and ellipses without period and n_params -----------------------------------------


def test_circle_defaults_are_the_full_call():
    short, full = gaits.Circle((0, 2), 0.3), gaits.Circle((0, 2), 0.3, 2 * np.pi, 3)
    assert short.period == 2 * np.pi and short.inferred_n and not full.inferred_n
    assert short.n_params == 3  # the fewest the plane needs
    t = np.linspace(0, 7, 29)
    np.testing.assert_array_equal(short(t)[0], full(t)[0])
    np.testing.assert_array_equal(short.acceleration(t), full.acceleration(t))


def test_a_model_completes_a_circle_to_its_n():
    sw = swimrs.Swimmer(swimrs.ConformalShape(2))  # n = 4
    short = gaits.Circle((1, 2), 0.05, phase=0.3)
    full = gaits.Circle((1, 2), 0.05, 2 * np.pi, 4, phase=0.3)
    a, b = sw.simulate(short, 2.0), sw.simulate(full, 2.0)
    np.testing.assert_array_equal(a.pose, b.pose)
    assert a.shape.shape[1] == 4 and np.all(a.shape[:, [0, 3]] == 0)
    done = gaits.as_gait(short, 4)
    assert type(done) is gaits.Circle and done.n_params == 4 and done.phase == 0.3
    assert gaits.as_gait(gaits.Ellipse((0, 1), (0.1, 0.2)), 5).n_params == 5


def test_positional_calls_and_explicit_sizes_are_unchanged():
    g = gaits.Circle((0, 1), 0.1, 1.0, 3, [0.1, 0.0, 0.0], 0.5)
    assert (g.period, g.n_params, g.inferred_n) == (1.0, 3, False)
    with pytest.raises(swimrs.InputError, match="gait has 3 shape parameters, the model 2"):
        gaits.as_gait(g, 2)
    with pytest.raises(swimrs.InputError, match="cannot be resized"):
        g.with_n_params(5)
    centred = gaits.Ellipse((0, 1), (0.1, 0.2), center=[0.0, 0.0, 0.5])
    assert centred.n_params == 3 and not centred.inferred_n  # n from the center
    with pytest.raises(swimrs.InputError, match="the model has 3"):
        gaits.as_gait(gaits.Circle((0, 4), 0.1), 3)
    with pytest.raises(swimrs.InputError, match=r"plane=\(0, 9223372036854775808\)"):
        gaits.Circle((0, 2**63), 0.1)


def test_an_inferred_circle_pickles_as_one():
    import pickle

    g = pickle.loads(pickle.dumps(gaits.Circle((0, 1), 0.2)))
    assert g.inferred_n and gaits.as_gait(g, 3).n_params == 3


def test_circle_repr_stays_short():
    assert repr(gaits.Circle((0, 1), 0.5)) == "Circle(plane=(0, 1), radius=0.5, period=%r)" % (
        2 * np.pi
    )
