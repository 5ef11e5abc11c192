"""The swimmer (``swimrs.swimmer``): its options, its arguments and ``added_mass``; every bad
argument a swimrs error that names the value."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from conftest import ALLOWED, BIG, EXTREME, absurd_params, assert_refused, extreme_params

MB = swimrs.RadialShape.mason_burdick(0.1)
CF = swimrs.ConformalShape(2)
CIRCLE = np.exp(2j * np.pi * np.arange(32) / 32)
#: a one-mode conformal swimmer
SW1 = swimrs.Swimmer(swimrs.ConformalShape(1))


@pytest.mark.parametrize(
    "kwargs,cls,match",
    [
        ({"mass": 0.0}, swimrs.InputError, "mass=0"),
        ({"mass": -1.0}, swimrs.InputError, "mass=-1"),
        ({"mass": float("inf")}, swimrs.InputError, "mass=inf"),
        ({"fluid_density": -0.1}, swimrs.InputError, "fluid_density=-0.1"),
        ({"body": "rigid"}, swimrs.InputError, '"rigid"'),
        ({"body": "transported"}, swimrs.InputError, "conformal family only"),
        ({"solver": "fmm"}, swimrs.InputError, '"fmm"'),
        ({"solver": "spectral"}, swimrs.InputError, "conformal family only"),
        ({"n_boundary": 8}, swimrs.InputError, "n_boundary=8"),
        ({"n_boundary": -3}, swimrs.InputError, "n_boundary=-3"),
        ({"n_boundary": 10**6}, swimrs.InputError, "n_boundary=1000000"),
        ({"n_boundary": 64.0}, swimrs.InputError, "n_boundary must be an integer"),
        ({"monopole": "keep"}, swimrs.InputError, '"keep"'),
        ({"mass": "heavy"}, swimrs.InputError, "mass must be a real number"),
    ],
)
def test_bad_swimmer_options(kwargs, cls, match):
    with pytest.raises(cls, match=match):
        swimrs.Swimmer(MB, **kwargs)


def test_bad_swimmer_arguments():
    with pytest.raises(swimrs.InputError, match="shape must be"):
        swimrs.Swimmer("circle")
    sw = swimrs.Swimmer(CF)
    with pytest.raises(swimrs.InputError, match="velocity .* 7 entries, got 3"):
        sw.potential(np.zeros(4), [1, 0, 0], [2.0 + 0j])
    with pytest.raises(swimrs.InputError, match="entry 2 is NaN"):
        sw.boundary_potential(np.zeros(4), [1, 0, np.nan, 0, 0, 0, 0])
    with pytest.raises(swimrs.InputError, match="field point must be finite"):
        sw.potential(np.zeros(4), np.zeros(7), [complex(np.nan, 0)])
    with pytest.raises(swimrs.InputError, match="points must be complex"):
        sw.potential(np.zeros(4), np.zeros(7), [1.0, 2.0])
    with pytest.raises(swimrs.InputError, match="one shape"):
        sw.fluid_flux(np.zeros((2, 4)))
    with pytest.raises(swimrs.InputError, match="n=2 must be between 3"):
        CF.boundary(np.zeros(4), n=2)
    with pytest.raises(swimrs.InputError, match="n must be an integer"):
        CF.boundary(np.zeros(4), n=10.5)


def test_bad_added_mass_arguments():
    with pytest.raises(swimrs.InputError, match="fluid_density=-1"):
        swimrs.added_mass(CIRCLE, fluid_density=-1.0)
    with pytest.raises(swimrs.InputError, match="got 3"):
        swimrs.added_mass(CIRCLE[:3])
    with pytest.raises(swimrs.InputError, match="n_boundary=4"):
        swimrs.added_mass(CIRCLE, n_boundary=4)
    with pytest.raises(swimrs.InputError, match="shape \\(32, 3\\)"):
        swimrs.added_mass(np.zeros((32, 3)))


def test_static_curve_takes_no_parameters():
    sw = swimrs.Swimmer(swimrs.CurveShape(CIRCLE))
    with pytest.raises(swimrs.InputError, match="0 entries per shape"):
        sw.mass_matrices([0.1])


@pytest.mark.parametrize("v", BIG)
@pytest.mark.parametrize(
    "call,name,rng",
    [
        (lambda v: swimrs.Swimmer(MB, n_boundary=v), "n_boundary", "between 16 and 8192"),
        (lambda v: swimrs.Swimmer(MB, max_boundary=v), "max_boundary", "between 16 and 8192"),
        (
            lambda v: swimrs.added_mass(np.exp(2j * np.pi * np.arange(32) / 32), n_boundary=v),
            "n_boundary",
            "between 16 and 8192",
        ),
        (lambda v: SW1.solver_info(np.zeros(2), order=v), "order", "between 0 and 7"),
        (lambda v: SW1.connection_derivatives(np.zeros(2), order=v), "order", "between 1 and 7"),
    ],
)
def test_huge_integers_name_the_argument_and_range(call, name, rng, v):
    with pytest.raises(swimrs.InputError) as e:
        call(v)
    assert f"{name}={v} must be {rng}" in str(e.value)


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: swimrs.Swimmer(MB, mass=5e-324), r"mass=5e-324 must be finite and between 1e-100"),
        (lambda: swimrs.Swimmer(MB, mass=1e300), r"mass=1e\+300 must be .* 1e\+100"),
        (lambda: swimrs.Swimmer(MB, fluid_density=5e-324), r"fluid_density=5e-324 must be 0 or"),
        (lambda: swimrs.Swimmer(MB, fluid_density=np.nan), r"fluid_density=NaN"),
    ],
)
def test_reals_out_of_range(call, match):
    with pytest.raises(swimrs.InputError, match=match):
        call()


@pytest.mark.parametrize(
    "call,name",
    [
        (lambda: SW1.mass_matrices(np.zeros((2, 2)), progress=0), "progress"),
        (
            lambda: swimrs.added_mass(np.exp(2j * np.pi * np.arange(32) / 32), return_info="y"),
            "return_info",
        ),
    ],
)
def test_options_must_be_bools(call, name):
    with pytest.raises(swimrs.InputError, match=f"{name} must be True(, False or None| or False)"):
        call()


ABSURD = {
    "connection_derivatives_order2_m64": """
        sw = swimrs.Swimmer(swimrs.ConformalShape(m=64))
        sw.connection_derivatives(np.zeros((3000, 128)), order=2)
    """,
    "curvature_m64_batch": """
        sw = swimrs.Swimmer(swimrs.ConformalShape(m=64))
        sw.curvature(np.zeros((200000, 128)))
    """,
    "swimmer_huge_n_boundary": """
        sw = swimrs.Swimmer(swimrs.ConformalShape(2), solver="bie", n_boundary=2**40)
        sw.mass_matrices(np.zeros(4))
    """,
}


@pytest.mark.subprocess
@pytest.mark.parametrize("name", absurd_params(ABSURD))
def test_absurd_request_is_refused(name: str) -> None:
    assert_refused(ABSURD[name])


EXTREME_CASES = {
    "Swimmer n_boundary": "swimrs.Swimmer(C1, solver='bie', n_boundary=v).mass_matrices([0, 0])",
    "Swimmer max_boundary": "swimrs.Swimmer(MB, max_boundary=v).mass_matrices([0.1, 0, 0])",
    "added_mass n_boundary": "swimrs.added_mass(CIRCLE, n_boundary=v)",
    "added_mass max_boundary": "swimrs.added_mass(CIRCLE, max_boundary=v)",
    "connection_derivatives order": "SW.connection_derivatives(np.zeros(2), order=v)",
    "solver_info order": "SW_MB.solver_info(np.zeros(3), order=v)",
}


@pytest.mark.subprocess
@pytest.mark.parametrize(
    "case",
    extreme_params(EXTREME_CASES, {"Swimmer n_boundary", "connection_derivatives order"}),
)
def test_extreme_integers(case: str, extreme_sweeps: dict[str, dict[str, str]]) -> None:
    bad = {v: o for v, o in extreme_sweeps[case].items() if o not in ALLOWED}
    assert not bad, f"{case}: {bad}"
    assert len(extreme_sweeps[case]) == len(EXTREME)
