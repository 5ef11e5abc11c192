"""The full swimmer's strokes with the rigid rows tabulated along a Fourier stroke
(``Trajectory.solver_info["method"] == "along_stroke"``): checked against the same stroke
given as a callable, which solves the exterior problem at every right-hand side, over random
admissible strokes (a hypothesis property), with and without impulse; ensembles equal their
serial runs bitwise; where the tabulation does not apply the solve serves, and says so."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import swimrs
from swimrs import gaits, paper


def stroke(seed: int, amplitude: float, harmonics: int) -> gaits.Fourier:
    rng = np.random.default_rng(seed)
    return gaits.Fourier(
        2.0,
        rng.normal(size=3) * 0.1,
        rng.normal(size=(harmonics, 3)) * amplitude,
        rng.normal(size=(harmonics, 3)) * amplitude,
    )


def as_callable(g: gaits.Fourier):  # type: ignore[no-untyped-def]
    def f(t: float) -> tuple[list[float], list[float]]:
        s, ds = g(np.array([t]))
        return list(s[0]), list(ds[0])

    return f


@settings(max_examples=4, deadline=None, suppress_health_check=list(HealthCheck))
@given(
    seed=st.integers(0, 2**16),
    amplitude=st.floats(0.1, 1.0),
    harmonics=st.integers(1, 3),
    impulse=st.sampled_from([(0.0, 0.0, 0.0), (0.2, -0.1, 0.05)]),
)
def test_the_tabulated_stroke_agrees_with_the_solve_at_every_step(
    seed: int, amplitude: float, harmonics: int, impulse: tuple[float, float, float]
) -> None:
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    g = stroke(seed, amplitude, harmonics)
    kw = dict(impulse=impulse, rtol=1e-11, atol=1e-13, method="dop853", t_eval=[g.period])
    tab = sw.simulate(g, g.period, **kw)
    info = tab.solver_info
    # tabulated, or (where 256 samples do not certify the interpolant: the samples' noise
    # summed over the top of the band) solved at every step; never uncertified
    assert info is not None and info["method"] in ("along_stroke", "solve"), info
    if info["method"] == "along_stroke":
        assert info["estimate"] <= info["tol"] == sw.solver_tol
        assert 16 <= info["samples"] <= 256
    direct = sw.simulate(as_callable(g), g.period, **kw)
    assert direct.solver_info == {"method": "solve"}
    # the two right-hand sides differ by at most solver_tol (1e-12) relative; the integrations
    # at rtol 1e-11 agree to about that
    scale = max(1.0, np.abs(direct.state[-1]).max())
    assert np.abs(tab.state[-1] - direct.state[-1]).max() <= 2e-10 * scale
    # the spatial impulse is conserved by the tabulated run as by any
    assert max(tab.invariant_drift().values()) <= 1e-10
    # the notebook summary says where the mass matrices came from
    if info["method"] == "along_stroke":
        assert f"along_stroke ({info['samples']} samples" in tab._repr_html_()
    assert 'mass matrices</th><td style="text-align:left">solve</td>' in direct._repr_html_()


def test_ensembles_equal_their_serial_runs_bitwise_and_report_their_path() -> None:
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    gs = [stroke(k, 0.5, 1 + k % 2) for k in range(3)]
    many = sw.simulate_many(gs, 2.0, rtol=1e-10, atol=1e-12)
    for g, tr in zip(gs, many, strict=True):
        one = sw.simulate(g, 2.0, rtol=1e-10, atol=1e-12)
        assert np.array_equal(one.state, tr.state)
        assert one.solver_info == tr.solver_info
        assert tr.solver_info is not None and tr.solver_info["method"] == "along_stroke"


def test_short_runs_samples_and_the_closed_form_are_not_tabulated() -> None:
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    g = stroke(7, 0.5, 1)
    assert sw.simulate(g, 0.4 * g.period).solver_info == {"method": "solve"}
    t = np.linspace(0, 2.0, 9)
    s, _ = g(t)
    s[-1] = s[0]
    sampled = gaits.Samples(t, s, kind="periodic")
    assert sw.simulate(sampled, 2.0).solver_info == {"method": "solve"}
    cf = paper.ClosedFormModel()
    assert cf.simulate(g, 2.0).solver_info == {"method": "closed_form"}


def test_a_stroke_through_an_inadmissible_shape_still_raises_where_it_gets_there() -> None:
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    # amplitude 12 in s1: r = 1 + 0.1 s1 cos 2phi is negative near t = 0
    wild = gaits.Fourier(2.0, np.zeros(3), np.array([[12.0, 0.0, 0.0]]), np.zeros((1, 3)))
    with pytest.raises(ValueError, match="admissible|r\\(|radius") as e:
        sw.simulate(wild, 2.0)
    assert isinstance(e.value, swimrs.SwimrsError)
