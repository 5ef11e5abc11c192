"""Every error path: a swimrs exception (a ValueError) whose message names the bad value."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs

MB = swimrs.RadialShape.mason_burdick(0.1)
CF = swimrs.ConformalShape(2)
CIRCLE = np.exp(2j * np.pi * np.arange(32) / 32)


def test_hierarchy():
    for cls in (swimrs.ShapeError, swimrs.SolverError, swimrs.InputError, swimrs.IntegrationError):
        assert issubclass(cls, swimrs.SwimrsError)
    assert issubclass(swimrs.SwimrsError, ValueError)


@pytest.mark.parametrize(
    "make,cls,match",
    [
        (lambda: swimrs.ConformalShape(0), swimrs.InputError, "m=0 must be between 1 and 64"),
        (lambda: swimrs.ConformalShape(65), swimrs.InputError, "m=65"),
        (lambda: swimrs.ConformalShape(1.5), swimrs.InputError, "m must be an integer"),
        (lambda: swimrs.ConformalShape(True), swimrs.InputError, "m must be an integer"),
        (lambda: swimrs.RadialShape([("tan", 2)], 0.1), swimrs.InputError, '"tan"'),
        (lambda: swimrs.RadialShape([("sin", 0)], 0.1), swimrs.InputError, r"\(sin, 0\)"),
        (lambda: swimrs.RadialShape([("cos", -1)], 0.1), swimrs.InputError, "k=-1"),
        (lambda: swimrs.RadialShape([("cos", 2)] * 2, 0.1), swimrs.InputError, "twice"),
        (lambda: swimrs.RadialShape([], 0.1), swimrs.InputError, "1..=256 modes"),
        (lambda: swimrs.RadialShape([("cos", 2)], 0.0), swimrs.InputError, "eps=0"),
        (lambda: swimrs.RadialShape([("cos", 2)], float("nan")), swimrs.InputError, "eps=NaN"),
        (lambda: swimrs.RadialShape([3], 0.1), swimrs.InputError, "pairs"),
        (lambda: swimrs.CurveShape(CIRCLE[:5]), swimrs.InputError, "got 5"),
        (lambda: swimrs.CurveShape(np.r_[CIRCLE[:-1], np.nan]), swimrs.InputError, "point 31"),
        (lambda: swimrs.CurveShape(np.ones(20, complex)), swimrs.ShapeError, "no area"),
        (lambda: swimrs.CurveShape(np.ones((20, 3))), swimrs.InputError, r"\(N, 2\)"),
        (lambda: swimrs.CurveShape("abc"), swimrs.InputError, "dtype"),
    ],
)
def test_bad_shape_construction(make, cls, match):
    with pytest.raises(cls, match=match):
        make()


def test_self_intersecting_curve():
    t = 2 * np.pi * np.arange(64) / 64
    bowtie = np.cos(t) + 1j * np.sin(2 * t) * 0.5 + 0.3 * np.cos(2 * t)
    with pytest.raises(swimrs.ShapeError, match="crosses itself|no area"):
        swimrs.CurveShape(bowtie)


@pytest.mark.parametrize(
    "s,cls,match",
    [
        ([0.1, 0.2], swimrs.InputError, "3 entries per shape, got shape \\(2,\\)"),
        ([0.1, np.nan, 0.0], swimrs.InputError, "entry 1 is NaN"),
        ([0.1, np.inf, 0.0], swimrs.InputError, "entry 1 is inf"),
        ([[[0.0, 0.0, 0.0]]], swimrs.InputError, "1 or 2 dimension"),
        ([1j, 0, 0], swimrs.InputError, "complex"),
        (["a", "b", "c"], swimrs.InputError, "real numbers"),
        ([20.0, 0.0, 0.0], swimrs.ShapeError, "min F = -1 must"),
    ],
)
def test_bad_radial_parameters(s, cls, match):
    calls = [MB.validate, MB.area, MB.centroid, MB.boundary]
    if cls is not swimrs.ShapeError:  # min_radius measures, it does not judge
        calls.append(MB.min_radius)
    for call in calls:
        with pytest.raises(cls, match=match):
            call(s)
    with pytest.raises(cls, match=match):
        swimrs.Swimmer(MB).mass_matrices(s)


def test_inadmissible_conformal_names_the_norm():
    with pytest.raises(swimrs.ShapeError, match=r"T-norm .* = 1\.2.* must be < 1"):
        swimrs.Swimmer(CF).connection([0.0, 0.0, 0.6, 0.0])
    assert CF.t_norm([0.0, 0.0, 0.6, 0.0]) == pytest.approx(1.2)
    assert not CF.is_admissible([0.0, 0.0, 0.6, 0.0]) and CF.is_admissible([0, 0, 0.1, 0])
    with pytest.raises(swimrs.InputError, match="conformal family only"):
        MB._core.t_norm(np.zeros(3))
    with pytest.raises(swimrs.InputError, match="radial family only"):
        CF._core.min_radius(np.zeros(4))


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
