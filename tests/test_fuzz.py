"""Random arrays into every public function: only results or swimrs exceptions come back."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import swimrs

SPECIAL = st.sampled_from([np.nan, np.inf, -np.inf, 1e300, -1e300, 0.0, 1e-300, 0.5, -0.3])
values = st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=64), SPECIAL)
arrays = hnp.arrays(
    dtype=st.sampled_from([np.float64, np.int64, np.complex128, np.bool_]),
    shape=hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=5),
    elements=None,
    fill=st.nothing(),
).flatmap(
    lambda a: hnp.arrays(
        dtype=a.dtype,
        shape=a.shape,
        elements=values if a.dtype == np.float64 else None,
    )
)
anything = st.one_of(arrays, st.lists(values, max_size=6), values, st.text(max_size=3), st.none())

SHAPES = [
    swimrs.ConformalShape(2),
    swimrs.ConformalShape(1, normalize_area=True),
    swimrs.RadialShape.mason_burdick(0.1),
]
SWIMMERS = [swimrs.Swimmer(sh) for sh in SHAPES] + [
    swimrs.Swimmer(SHAPES[0], solver="bie", n_boundary=32, body="transported")
]


def _finite(out) -> None:
    for a in out if isinstance(out, tuple) else (out,):
        a = np.asarray(a)
        if a.dtype.kind in "fc":
            assert np.all(np.isfinite(a)), a


def _call(f, *args) -> None:
    try:
        out = f(*args)
    except swimrs.SwimrsError:
        return
    if out is not None and f.__name__ != "potential":
        _finite(out)


@settings(max_examples=300, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.sampled_from(range(len(SHAPES))), anything)
def test_shape_methods(i, s):
    sh = SHAPES[i]
    for f in (sh.validate, sh.area, sh.centroid, sh.boundary, sh.is_admissible):
        _call(f, s)


@settings(max_examples=300, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.sampled_from(range(len(SWIMMERS))), anything, anything, anything)
def test_swimmer_methods(i, s, u, p):
    sw = SWIMMERS[i]
    for f in (sw.mass_matrices, sw.connection, sw.fluid_flux):
        _call(f, s)
    _call(sw.boundary_potential, s, u)
    _call(sw.potential, s, u, p)


@settings(max_examples=200, deadline=None, suppress_health_check=list(HealthCheck))
@given(anything, anything, anything)
def test_constructors_and_added_mass(a, b, c):
    _call(swimrs.added_mass, a)
    _call(swimrs.added_mass, a, b)
    _call(swimrs.CurveShape, a)
    _call(swimrs.ConformalShape, a, b)
    _call(swimrs.RadialShape, a, b)
    for sh in SHAPES:
        _call(lambda *x, sh=sh: swimrs.Swimmer(sh, *x), a, b, c)


@settings(max_examples=100, deadline=None, suppress_health_check=list(HealthCheck))
@given(hnp.arrays(np.float64, st.integers(8, 40), elements=values))
def test_curves_from_random_reals(x):
    with np.errstate(invalid="ignore"):
        pts = x + 1j * np.roll(x, 3)
    _call(swimrs.added_mass, pts)
    _call(lambda q: swimrs.Swimmer(swimrs.CurveShape(q)).mass_matrices(), pts)
