"""Hostile input into every public function and method: only results or swimrs errors come back.

Each target is a public callable with valid values for its parameters (from the strategies of
:mod:`swimrs.testing`); its parameters come from ``inspect.signature`` (``**kwargs`` of the
simulations expand to the keywords of the shared driver). A call replaces up to two parameters
by hostile values: NaN, infinities, huge, tiny, negative and zero numbers, integers beyond 64
bits, strings, ``None``, wrong objects, empty, ragged and 3-D arrays, valid values with one
entry spoilt. The outcome must be a result whose numbers are finite (``Swimmer.potential``
marks points inside the body with NaN, as documented), a :class:`swimrs.SwimrsError`, a
``TypeError`` whose message names a spoilt parameter, or the exception a hostile callable
raised itself, unchanged.

Size-like integers (``n``, ``order``, ``max_steps``, ...) get only hostile values that cannot
allocate here (negative, zero, beyond 64 bits): the large ones run in child processes
(tests/test_extreme_ints.py, tests/test_absurd_sizes.py).

Counts scale with the hypothesis profile (tests/conftest.py, ``SWIMRS_FUZZ_PROFILE``).
"""

from __future__ import annotations

import atexit
import collections
import concurrent.futures
import contextlib
import dataclasses
import functools
import inspect
import json
import os
import tempfile
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import swimrs
from swimrs import _simulate as T
from swimrs import (
    analysis,
    control,
    design,
    fluid,
    gauge,
    geometry,
    paper,
    phases,
    spatial,
    testing,
)
from swimrs import gaits as G

#: Examples per target in the loaded profile (cheap targets take more, see ``Target.weight``).
BASE = settings.default.max_examples


class Boom(Exception):
    """Raised by hostile callables: it must come out unchanged (or as a swimrs error)."""


def _boom(*_: Any) -> Any:
    raise Boom("hostile callable")


SPECIAL_FLOATS = [
    np.nan,
    np.inf,
    -np.inf,
    1e300,
    -1e300,
    1e308,
    0.0,
    -0.0,
    5e-324,
    -5e-324,
    1e-300,
    -1.0,
    -0.5,
]
#: Integers that do not allocate when they reach a size.
SAFE_INTS = [0, -1, -(2**31), -(2**63), 2**63, 2**64, 2**64 + 1, 10**30, -(10**30)]
BIG_INTS = [2**31, 2**63 - 1, 10**10]
WRONG = [
    None,
    "",
    "abc",
    "1.0",
    object(),
    {},
    {"a": 1},
    set(),
    1 + 2j,
    b"x",
    True,
    [],
    [[]],
    [[1.0, 2.0], [3.0]],
    [None, 1.0],
    ["a", "b", "c"],
    np.zeros((2, 2, 2)),
    np.zeros((0, 3)),
    np.array([]),
    np.array(["a", "b"]),
    np.array([1 + 1j, 2.0]),
    np.full(3, np.nan),
    np.full((2, 3), np.inf),
    np.arange(6, dtype=np.int64),
    np.ones(4, dtype=bool),
    _boom,
    lambda *a: np.nan,
    lambda *a: (np.full(3, np.nan), np.zeros(3)),
    lambda *a: (np.ones(3) * 1j, np.zeros(3)),
    lambda *a: ([0.0], [0.0, 1.0]),
]

numbers = st.sampled_from(SPECIAL_FLOATS + SAFE_INTS)
random_arrays = hnp.arrays(
    dtype=st.sampled_from([np.float64, np.int64, np.complex128, np.bool_]),
    shape=hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=5),
    elements=None,
).map(lambda a: np.where(np.isfinite(a), a, np.nan) if a.dtype.kind == "c" else a)
float_arrays = hnp.arrays(
    np.float64,
    hnp.array_shapes(min_dims=1, max_dims=2, min_side=0, max_side=6),
    elements=st.one_of(st.sampled_from(SPECIAL_FLOATS), st.floats(-10, 10)),
)
hostile_any = st.one_of(numbers, st.sampled_from(WRONG), random_arrays, float_arrays)


def _spoil(value: Any) -> st.SearchStrategy[Any]:
    """A valid value with one entry made non-finite, huge, or one entry added or dropped."""
    a = np.asarray(value) if isinstance(value, (list, tuple, np.ndarray)) else None
    if a is None or a.dtype.kind not in "fiu" or a.size == 0:
        return hostile_any

    def spoil(args: tuple[int, float, int]) -> Any:
        i, bad, how = args
        b = np.array(a, dtype=float)
        flat = b.reshape(-1)
        if how == 0:
            flat[i % flat.size] = bad
            return b
        if how == 1:
            return np.append(b.reshape(-1), 0.0) if b.ndim == 1 else b[:, :-1]
        return b[:-1]

    return st.tuples(
        st.integers(0, 64), st.sampled_from([np.nan, np.inf, -np.inf, 1e300]), st.integers(0, 2)
    ).map(spoil)


SIZE_NAMES = {
    "n",
    "m",
    "k",
    "order",
    "depth",
    "max_steps",
    "chunk",
    "n_boundary",
    "max_boundary",
    "n_params",
    "panels",
    "nodes",
    "seed",
}
hostile_size = st.one_of(
    st.sampled_from(SAFE_INTS + [np.nan, np.inf, 1.5, -0.5, 1e300]), st.sampled_from(WRONG)
)


def hostile_for(name: str, valid: st.SearchStrategy[Any] | None) -> st.SearchStrategy[Any]:
    if name in SIZE_NAMES:
        return hostile_size
    if valid is None:
        return hostile_any
    return st.one_of(hostile_any, valid.flatmap(_spoil))


def _finite(x: Any, path: str = "result", depth: int = 0) -> None:
    """Every number reachable from the result is finite."""
    if depth > 6 or x is None or isinstance(x, (str, bytes, bool)):
        return
    if isinstance(x, (int, np.integer)):
        return
    if isinstance(x, (float, complex, np.floating, np.complexfloating)):
        assert np.isfinite(x), f"{path} = {x}"
        return
    if isinstance(x, np.ndarray):
        if x.dtype.kind in "fc":
            assert np.all(np.isfinite(x)), f"{path} has non-finite entries: {x}"
        return
    if isinstance(x, (list, tuple)):
        for i, v in enumerate(x[:50]):
            _finite(v, f"{path}[{i}]", depth + 1)
        return
    if isinstance(x, dict):
        for k, v in x.items():
            if k == "strip" and v == np.inf:
                continue  # solver_info: a disk's parametrisation is analytic in every strip
            _finite(v, f"{path}[{k!r}]", depth + 1)
        return
    if dataclasses.is_dataclass(x):
        for f in dataclasses.fields(x):
            _finite(getattr(x, f.name), f"{path}.{f.name}", depth + 1)
        return
    if isinstance(x, swimrs.Trajectory):
        for a in ("t", "state", "shape_velocity", "phases"):
            _finite(getattr(x, a), f"{path}.{a}", depth + 1)
        return
    if isinstance(x, G.Gait):
        period = x.period if x.period is not None and np.isfinite(x.period) else 1.0
        try:
            values = x(np.array([0.0, 0.37 * period, period]))
        except (swimrs.SwimrsError, Boom):
            if isinstance(x, G.FunctionGait):
                return  # a callable is only called when evaluated: its errors come then
            raise
        _finite(values, f"{path}(t)", depth + 1)


@dataclasses.dataclass
class Target:
    """A public callable, valid values of (some of) its parameters, and what to check."""

    name: str
    fn: Callable[..., Any]
    valid: dict[str, st.SearchStrategy[Any]] = dataclasses.field(default_factory=dict)
    params: list[str] | None = None
    nan_ok: bool = False
    weight: float = 1.0
    then: Callable[[Any], Any] | None = None  # follow-up on the result (same rules)
    hostile: dict[str, st.SearchStrategy[Any]] = dataclasses.field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.params is None:
            self.params = signature_params(self.fn)


def signature_params(fn: Callable[..., Any]) -> list[str]:
    out = []
    for p in inspect.signature(fn).parameters.values():
        if p.name == "self" or p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
            continue
        out.append(p.name)
    return out


def defaults(fn: Callable[..., Any]) -> dict[str, Any]:
    try:
        sig = inspect.signature(fn)
    except (TypeError, ValueError):
        return {}
    return {p.name: p.default for p in sig.parameters.values() if p.default is not p.empty}


#: Outcomes by class (``result``, the swimrs exception's name, ``TypeError``, ``callable``),
#: written as JSON to ``$SWIMRS_FUZZ_TALLY`` at exit when set (the README's reliability figures).
TALLY: collections.Counter[str] = collections.Counter()
if os.environ.get("SWIMRS_FUZZ_TALLY"):
    atexit.register(
        lambda: Path(os.environ["SWIMRS_FUZZ_TALLY"]).write_text(json.dumps(dict(TALLY)))
    )


def outcome(fn: Callable[..., Any], kwargs: dict[str, Any], spoilt: set[str], nan_ok: bool) -> Any:
    """Call and judge: returns the result, or None when an allowed error came out."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            out = fn(**kwargs)
    except swimrs.SwimrsError as e:
        TALLY[type(e).__name__] += 1
        return None
    except Boom:
        TALLY["callable's own exception"] += 1
        return None
    except TypeError as e:
        if not any(p in str(e) for p in spoilt):
            TALLY["failure"] += 1
            raise AssertionError(
                f"TypeError that names none of the spoilt parameters {sorted(spoilt)}: {e}"
            ) from e
        TALLY["TypeError naming the argument"] += 1
        return None
    except BaseException:
        TALLY["failure"] += 1
        raise
    if not nan_ok:
        _finite(out)
    TALLY["result"] += 1
    return out


@st.composite
def calls(draw: Any, target: Target) -> tuple[dict[str, Any], set[str]]:
    assert target.params is not None
    dflt = defaults(target.fn)
    n_bad = draw(st.integers(0, min(2, len(target.params))))
    order = draw(st.permutations(target.params)) if target.params else []
    spoilt = set(order[:n_bad])
    kwargs: dict[str, Any] = {}
    for p in target.params:
        valid = target.valid.get(p)
        if p in spoilt:
            kwargs[p] = draw(target.hostile[p] if p in target.hostile else hostile_for(p, valid))
        elif valid is not None:
            kwargs[p] = draw(valid)
        elif p not in dflt:
            spoilt.add(p)
            kwargs[p] = draw(hostile_for(p, None))
    return kwargs, spoilt


# ---- the models and their valid inputs ----------------------------------------------------

CONFORMAL = swimrs.ConformalShape(2)
CONFORMAL_AREA = swimrs.ConformalShape(1, normalize_area=True)
MB = swimrs.RadialShape.mason_burdick(0.1)
SQUARE = swimrs.CurveShape.polygon([0, 1, 1 + 1j, 1j])
SHAPES = {"conformal": CONFORMAL, "conformal_area": CONFORMAL_AREA, "radial": MB}

SW_CONF = swimrs.Swimmer(CONFORMAL)
SW_CONF1 = swimrs.Swimmer(swimrs.ConformalShape(1))
SW_MB = swimrs.Swimmer(MB)
SW_BIE = swimrs.Swimmer(CONFORMAL, solver="bie", n_boundary=32, body="transported")
SW_CURVE = swimrs.Swimmer(swimrs.CurveShape(np.exp(2j * np.pi * np.arange(32) / 32)))
SWIMMERS = {"conformal": SW_CONF, "radial": SW_MB, "bie": SW_BIE}
CFM = paper.ClosedFormModel()
CONTROL_MODELS = {"closed_form": CFM, "conformal1": SW_CONF1, "radial": SW_MB}

TWO_PI = 2 * np.pi
small = st.floats(-0.5, 0.5)


def vec(k: int, lo: float = -0.5, hi: float = 0.5) -> st.SearchStrategy[np.ndarray]:
    return st.lists(st.floats(lo, hi), min_size=k, max_size=k).map(np.array)


def params_of(shape: swimrs.Shape, margin: float = 0.3) -> st.SearchStrategy[np.ndarray]:
    return testing.admissible_params(shape, margin=margin)


def batch_of(shape: swimrs.Shape) -> st.SearchStrategy[np.ndarray]:
    return st.lists(params_of(shape), min_size=1, max_size=3).map(np.array)


def one_or_batch(shape: swimrs.Shape) -> st.SearchStrategy[np.ndarray]:
    return st.one_of(params_of(shape), batch_of(shape))


def gaits_of(model: Any) -> st.SearchStrategy[G.Gait]:
    return testing.gaits(model.n_params, shape=model.shape, max_radius=0.2, margin=0.3)


def tiny_t_eval(t_end: float = TWO_PI) -> st.SearchStrategy[np.ndarray]:
    return st.lists(st.floats(0.0, t_end), min_size=1, max_size=5).map(
        lambda x: np.unique(np.r_[x, t_end])
    )


def sim_valid(model: Any) -> dict[str, st.SearchStrategy[Any]]:
    """Valid values of the keywords of the simulation drivers (short, bounded runs)."""
    return {
        "gait": gaits_of(model),
        "gaits": st.lists(gaits_of(model), min_size=1, max_size=2),
        "t_end": st.sampled_from([0.5, 1.0, TWO_PI]),
        "impulse": vec(3, -0.2, 0.2),
        "pose": vec(3),
        "impulses": st.just([(0.0, 0.0, 0.0)]),
        "poses": st.just([(0.1, 0.0, 0.2)]),
        "rtol": st.sampled_from([1e-6, 1e-8]),
        "atol": st.sampled_from([1e-8, 1e-10]),
        "method": st.sampled_from(["dopri5", "dop853", "rk4"]),
        "max_steps": st.just(20_000),
        "step": st.just(0.05),
        "fixed_step": st.booleans(),
        "progress": st.just(False),
        "phases": st.booleans(),
        "order": st.sampled_from([2, 3]),
        "printed": st.booleans(),
    }


def _kw(fn: Callable[..., Any], driver: Callable[..., Any], skip: int = 2) -> list[str]:
    """Parameters of a method that forwards ``**kwargs`` to a driver: its own, then the
    driver's keywords (the driver's first ``skip`` parameters are the model's, not the user's)."""
    own = signature_params(fn)
    rest = [p for p in signature_params(driver)[skip:] if p not in own]
    return own + rest


TARGETS: list[Target] = []


def add(*targets: Target) -> None:
    TARGETS.extend(targets)


# shapes
for key, sh in SHAPES.items():
    v = {"s": params_of(sh), "n": st.integers(3, 64)}
    for meth in ("validate", "is_admissible", "boundary", "area", "centroid"):
        add(Target(f"{key}.{meth}", getattr(sh, meth), v, weight=2))
for key, sh in (("conformal", CONFORMAL), ("conformal_area", CONFORMAL_AREA)):
    add(Target(f"{key}.t_norm", sh.t_norm, {"s": params_of(sh)}, weight=2))
    add(Target(f"{key}.coefficients", sh.coefficients, {"s": params_of(sh)}, weight=2))
add(
    Target("radial.min_radius", MB.min_radius, {"s": params_of(MB)}, weight=2),
    Target("curve.boundary", SQUARE.boundary, {"n": st.integers(3, 64)}, weight=2),
    Target("curve.area", SQUARE.area),
    Target(
        "ConformalShape.from_mason_burdick",
        swimrs.ConformalShape.from_mason_burdick,
        {"s": vec(3), "eps": st.floats(0.01, 0.3)},
        weight=2,
    ),
    Target("RadialShape.mason_burdick", swimrs.RadialShape.mason_burdick, {"eps": small}),
    Target(
        "ConformalShape",
        swimrs.ConformalShape,
        {"m": st.integers(1, 8), "normalize_area": st.booleans()},
        weight=2,
    ),
    Target(
        "RadialShape",
        swimrs.RadialShape,
        {
            "modes": st.lists(
                st.tuples(st.sampled_from(["cos", "sin"]), st.integers(1, 6)),
                min_size=1,
                max_size=4,
                unique=True,
            ),
            "eps": st.floats(0.01, 0.5),
        },
        weight=2,
    ),
    Target(
        "CurveShape",
        swimrs.CurveShape,
        {"points": st.integers(8, 40).map(lambda n: np.exp(2j * np.pi * np.arange(n) / n))},
    ),
    Target(
        "CurveShape.polygon",
        swimrs.CurveShape.polygon,
        {"vertices": st.just(np.array([0, 2, 2 + 1j, 1j]))},
    ),
    Target(
        "added_mass",
        swimrs.added_mass,
        {
            "shape_or_points": st.integers(8, 40).map(
                lambda n: np.exp(2j * np.pi * np.arange(n) / n)
            ),
            "return_info": st.booleans(),
        },
    ),
)

# swimmers
SW_METHODS = (
    "mass_matrices",
    "connection",
    "connection_derivatives",
    "curvature",
    "fluid_flux",
    "solver_info",
    "boundary_potential",
    "potential",
)
for key, sw in SWIMMERS.items():
    n = sw.n_params
    v = {
        "s": one_or_batch(sw.shape),
        "velocity": vec(3 + n),
        "points": st.lists(st.complex_numbers(max_magnitude=3.0), min_size=1, max_size=5).map(
            np.array
        ),
        "progress": st.just(False),
    }
    for meth in SW_METHODS:
        vv = dict(v)
        if meth in ("fluid_flux", "solver_info", "boundary_potential", "potential"):
            vv["s"] = params_of(sw.shape)
        vv["order"] = st.sampled_from([0, 1, 2] if meth == "solver_info" else [1, 2])
        add(Target(f"Swimmer[{key}].{meth}", getattr(sw, meth), vv, nan_ok=meth == "potential"))
add(Target("Swimmer[curve].mass_matrices", SW_CURVE.mass_matrices, {"progress": st.just(False)}))
add(
    Target("Swimmer[radial].control_core", SW_MB.control_core, {"free": st.booleans()}),
    Target("ClosedFormModel.control_core", CFM.control_core, {"free": st.booleans()}),
    Target(
        "Swimmer[conformal].shape_metric",
        SW_CONF.shape_metric,
        {
            "s": one_or_batch(CONFORMAL),
            "order": st.sampled_from([0, 1]),
            "progress": st.just(False),
        },
    ),
    Target("Swimmer[radial].shape_metric", SW_MB.shape_metric, {"s": params_of(MB)}),
    Target("Swimmer[conformal].stroke_energy", SW_CONF.stroke_energy, {"gait": gaits_of(SW_CONF)}),
    Target("ClosedFormModel.shape_metric", CFM.shape_metric, {"s": params_of(CFM.shape)}),
    Target(
        "design.net_motion_gradient[closed_form]",
        design.net_motion_gradient,
        {"model": st.just(CFM), "gait": gaits_of(CFM), "impulse": vec(3)},
    ),
    Target("design.fourier_coefficients", design.fourier_coefficients, {"gait": gaits_of(CFM)}),
    Target(
        "design.gait_efficiency[closed_form]",
        design.gait_efficiency,
        {"model": st.just(CFM), "gait": gaits_of(CFM), "direction": vec(3)},
    ),
    Target(
        "design.optimize_gait[closed_form]",
        design.optimize_gait,
        {
            "model": st.just(CFM),
            "order": st.just(1),
            "maxiter": st.just(2),
            "margin": st.just(0.3),
        },
        weight=0.5,
    ),
    Target(
        "design.plan[closed_form]",
        design.plan,
        {
            "model": st.just(CFM),
            "target": st.lists(st.floats(-0.005, 0.005), min_size=3, max_size=3),
            "order": st.just(1),
            "optimize": st.just(False),
            "maxiter": st.just(8),
            "margin": st.just(0.3),
        },
        weight=0.5,
    ),
)

for key, model in (("conformal", SW_CONF), ("radial", SW_MB), ("closed_form", CFM)):
    sv = sim_valid(model)
    name = "Swimmer" if isinstance(model, swimrs.Swimmer) else "ClosedFormModel"
    w = 0.5 if key == "radial" else 1.0
    add(
        Target(
            f"{name}[{key}].simulate",
            model.simulate,
            sv,
            params=_kw(model.simulate, T.simulate),
            weight=w,
        ),
        Target(
            f"{name}[{key}].simulate_many",
            model.simulate_many,
            sv,
            params=_kw(model.simulate_many, T.simulate_many),
            weight=w,
        ),
        Target(
            f"{name}[{key}].holonomy",
            model.holonomy,
            sv,
            params=signature_params(model.holonomy),
            weight=w,
        ),
        Target(
            f"{name}[{key}].phases",
            model.phases,
            sv,
            params=signature_params(model.phases),
            weight=w,
        ),
    )
add(
    Target("Swimmer[conformal].geometric_phase", SW_CONF.geometric_phase, sim_valid(SW_CONF)),
    Target(
        "Swimmer",
        swimrs.Swimmer,
        {
            "shape": st.sampled_from([CONFORMAL, MB]),
            "mass": st.floats(0.1, 10),
            "fluid_density": st.floats(0, 10),
            "body": st.sampled_from(["paper", "transported"]),
            "solver": st.sampled_from(["auto", "bie"]),
            "n_boundary": st.sampled_from([None, 32, 64]),
            "monopole": st.sampled_from(["drop", "error"]),
            "solver_tol": st.sampled_from([1e-12, 1e-8]),
            "max_boundary": st.sampled_from([None, 256, 2048]),
        },
        weight=2,
        then=lambda sw: sw.mass_matrices(np.zeros(sw.n_params)),
    ),
    Target(
        "ClosedFormModel",
        paper.ClosedFormModel,
        {
            "mass": st.floats(0.1, 10),
            "fluid_density": st.floats(0, 10),
            "eps": st.floats(0.01, 0.3),
            "modes": st.just(paper.MASON_BURDICK),
            "printed": st.booleans(),
        },
        then=lambda m: m.connection(np.zeros(3)),
    ),
    Target("ClosedFormModel.mass_matrix", CFM.mass_matrix, {"s": params_of(CFM.shape)}, weight=2),
    Target("ClosedFormModel.connection", CFM.connection, {"s": params_of(CFM.shape)}, weight=2),
    Target("ClosedFormModel.curvature", CFM.curvature, {"s": params_of(CFM.shape)}, weight=2),
    Target(
        "ClosedFormModel.control_system",
        CFM.control_system,
        {"impulse": st.sampled_from(["zero", "free"]), "symbolic": st.just(False)},
    ),
)

# gaits
add(
    Target(
        "gaits.Fourier",
        G.Fourier,
        {
            "period": st.floats(0.5, 10),
            "mean": vec(3),
            "cos": vec(3).map(lambda a: a[None]),
            "sin": vec(3).map(lambda a: a[None]),
        },
        weight=2,
        then=lambda g: g.reversed(),
    ),
    Target(
        "gaits.Ellipse",
        G.Ellipse,
        {
            "plane": st.just((0, 1)),
            "radii": st.tuples(st.floats(0.1, 1), st.floats(0.1, 1)),
            "period": st.floats(0.5, 10),
            "n_params": st.just(3),
            "center": st.one_of(st.none(), vec(3)),
            "phase": small,
        },
        weight=2,
    ),
    Target(
        "gaits.Circle",
        G.Circle,
        {
            "plane": st.just((1, 2)),
            "radius": st.floats(0.1, 1),
            "period": st.floats(0.5, 10),
            "n_params": st.just(3),
            "center": st.one_of(st.none(), vec(3)),
            "phase": small,
        },
        weight=2,
    ),
    Target(
        "gaits.Samples",
        G.Samples,
        {
            "t": st.just(np.linspace(0, 1, 5)),
            "s": st.just(np.sin(np.linspace(0, 1, 5))[:, None] * [1.0, 0.5]),
            "kind": st.sampled_from(["cubic", "linear"]),
        },
        weight=2,
    ),
    Target(
        "gaits.FunctionGait",
        G.FunctionGait,
        {
            "f": st.just(lambda t: ([0.1 * np.cos(t), 0.1 * np.sin(t)], [0.0, 0.0])),
            "n_params": st.just(2),
            "period": st.one_of(st.none(), st.just(TWO_PI)),
        },
        weight=2,
    ),
    Target(
        "gaits.as_gait",
        G.as_gait,
        {"g": gaits_of(SW_MB), "n_params": st.just(3)},
        weight=2,
    ),
    Target(
        "Gait.__call__",
        G.Circle((0, 1), 0.2, TWO_PI, 3).__call__,
        {"t": st.one_of(st.floats(-10, 10), vec(4, -10, 10))},
        weight=2,
    ),
)

# control
for key, model in CONTROL_MODELS.items():
    zero, free = testing.states(model, "zero"), testing.states(model, "free")
    n = model.n_params
    depth = st.sampled_from([1, 2] if key == "closed_form" else [1])

    add(
        Target(
            f"vector_fields[{key}]", control.vector_fields, {"model": st.just(model), "q": free}
        ),
        Target(f"jacobians[{key}]", control.jacobians, {"model": st.just(model), "q": free}),
        Target(
            f"lie_bracket[{key}]",
            control.lie_bracket,
            {
                "model": st.just(model),
                "q": free,
                "word": st.sampled_from(["g1", "[g1,g2]", "[f,g1]", "[[g1,g2],[f,g3]]"]),
            },
        ),
        Target(
            f"lie_brackets[{key}]",
            control.lie_brackets,
            {"model": st.just(model), "q": free, "depth": depth},
        ),
        Target(
            f"lie_rank[{key}]",
            control.lie_rank,
            {"model": st.just(model), "q": zero, "depth": depth, "tol": st.just(None)},
        ),
        Target(
            f"lie_ranks[{key}]",
            control.lie_ranks,
            {
                "model": st.just(model),
                "states": st.lists(zero, min_size=1, max_size=3).map(np.array),
                "depth": depth,
                "progress": st.just(False),
            },
        ),
        Target(
            f"rank_scan[{key}]",
            control.rank_scan,
            {
                "model": st.just(model),
                "n": st.integers(1, 5),
                "low": zero.map(lambda q: q - 0.05),
                "high": zero.map(lambda q: q + 0.05),
                "depth": depth,
                "seed": st.integers(0, 2**64 - 1),
                "progress": st.just(False),
                "chunk": st.integers(1, 10),
            },
        ),
    )
add(
    Target(
        "state_names",
        control.state_names,
        {"n": st.integers(0, 5), "impulse": st.sampled_from(["zero", "free"])},
        weight=2,
        # a pure-Python list of n names: huge n is swept in a child (test_extreme_ints)
        hostile={"n": st.sampled_from([-1, -(2**63), 1.5, np.nan, None, "3", True])},
    ),
    Target(
        "system",
        control.system,
        {"model": st.sampled_from([CFM, SW_MB]), "impulse": st.sampled_from(["zero", "free"])},
    ),
    Target(
        "parse_word",
        control.parse_word,
        {
            "word": st.sampled_from(["g1", "[g1,g2]", "[f,[g1,g2]]"]),
            "names": st.just(["f", "g1", "g2"]),
        },
        weight=2,
    ),
)

# gauge, geometry, phases, analysis
LIN = gauge.Gauge.linear(np.arange(9.0).reshape(3, 3) / 10, np.zeros(3))
add(
    Target("gauge.adjoint", gauge.adjoint, {"omega": vec(3), "xi": vec(3)}, weight=2),
    Target(
        "gauge.Gauge",
        gauge.Gauge,
        {"offset": st.just(lambda s: np.zeros(3)), "jacobian": st.just(lambda s: np.zeros((3, 3)))},
        then=lambda g: g.connection(CFM, np.zeros(3)),
    ),
    Target(
        "gauge.Gauge.linear",
        gauge.Gauge.linear,
        {"matrix": vec(9).map(lambda a: a.reshape(3, 3)), "base": vec(3)},
        then=lambda g: g.curvature(CFM, np.zeros(3)),
    ),
    Target(
        "Gauge.connection",
        LIN.connection,
        {"model": st.sampled_from([CFM, SW_MB]), "s": params_of(MB)},
    ),
    Target(
        "Gauge.curvature",
        LIN.curvature,
        {"model": st.sampled_from([CFM, SW_MB]), "s": params_of(MB)},
    ),
    Target("geometry.se2_bracket", geometry.se2_bracket, {"x": vec(3), "y": vec(3)}, weight=2),
    Target("geometry.se2_exp", geometry.se2_exp, {"z": vec(3)}, weight=2),
    Target(
        "geometry.iterated_integrals",
        geometry.iterated_integrals,
        {
            "gait": gaits_of(SW_MB),
            "period": st.just(TWO_PI),
            "n": st.just(3),
            "panels": st.integers(1, 8),
            "nodes": st.integers(2, 12),
        },
    ),
    Target(
        "geometry.curvature_derivative",
        geometry.curvature_derivative,
        {
            "a": vec(6).map(lambda a: a.reshape(3, 2)),
            "da": vec(12).map(lambda a: a.reshape(2, 3, 2)),
            "d2a": vec(24).map(lambda a: a.reshape(2, 2, 3, 2)),
        },
        weight=2,
    ),
    Target(
        "geometry.geometric_phase",
        geometry.geometric_phase,
        {"model": st.just(SW_CONF), "gait": gaits_of(SW_CONF), "order": st.sampled_from([2, 3])},
    ),
    Target(
        "phases.holonomy",
        phases.holonomy,
        {**sim_valid(CFM), "core": st.just(CFM._core), "n": st.just(3)},
        params=_kw(phases.holonomy, T.simulate, 4),
    ),
    Target(
        "phases.phase_split",
        phases.phase_split,
        {**sim_valid(CFM), "core": st.just(CFM._core), "n": st.just(3)},
        params=_kw(phases.phase_split, T.simulate, 4),
    ),
    Target(
        "analysis.circles",
        analysis.circles,
        {
            "base": vec(3),
            "plane": st.just((0, 1)),
            "radii": vec(2, 0.1, 0.5),
            "period": st.just(TWO_PI),
        },
        weight=2,
    ),
    Target(
        "analysis.ellipses_by_phase",
        analysis.ellipses_by_phase,
        {
            "center": vec(3),
            "plane": st.just((0, 2)),
            "radii": st.just((0.3, 0.2)),
            "phases": vec(2),
            "period": st.just(TWO_PI),
        },
        weight=2,
    ),
    Target(
        "analysis.net_motion_per_cycle",
        analysis.net_motion_per_cycle,
        {
            "model": st.just(CFM),
            "strokes": st.lists(gaits_of(CFM), min_size=1, max_size=3).map(
                lambda gs: (
                    [G.Circle((0, 1), 0.3, TWO_PI, 3)] + [g for g in gs if g.period == TWO_PI]
                )
            ),
            "impulse": vec(3, -0.1, 0.1),
        },
    ),
    Target(
        "analysis.table",
        analysis.table,
        {"parameter": vec(2), "net": vec(6).map(lambda a: a.reshape(2, 3))},
        weight=2,
    ),
)

# trajectories
TR = CFM.simulate(G.Circle((0, 1), 0.5, TWO_PI, 3), 2 * TWO_PI, impulse=(0.1, 0.0, 0.0))
TR_SHORT = CFM.simulate(G.Circle((0, 1), 0.5, TWO_PI, 3), 1.0, t_eval=np.linspace(0, 1, 4))
TMP = tempfile.mkdtemp(prefix="swimrs-fuzz-")
paths = st.sampled_from(["tr.npz", "tr", "sub/none/tr.npz", "tr.csv", ""]).map(
    lambda p: os.path.join(TMP, p)
)


def _in_tmp(fn: Callable[..., Any]) -> Callable[..., Any]:
    """``fn`` run with the working directory in ``TMP``: hostile relative paths such as
    ``"abc"`` must not write into the checkout."""

    @functools.wraps(fn)
    def call(*args: Any, **kwargs: Any) -> Any:
        with contextlib.chdir(TMP):
            return fn(*args, **kwargs)

    return call


# the fluid: a conformal stroke at three output times
TR_FLUID = SW_CONF1.simulate(
    G.Circle((0, 1), 0.1, TWO_PI, 2), 1.0, impulse=(0.1, 0.0, 0.0), t_eval=np.linspace(0, 1, 3)
)
field_points = st.lists(
    st.complex_numbers(max_magnitude=4, allow_nan=False, allow_infinity=False),
    min_size=1,
    max_size=3,
).map(np.array)
fluid_times = st.sampled_from([float(t) for t in TR_FLUID.t])
for _meth in ("fluid_velocity", "fluid_potential", "stream_function", "pressure"):
    add(
        Target(
            f"Swimmer[conformal].{_meth}",
            getattr(SW_CONF1, _meth),
            {
                "traj": st.just(TR_FLUID),
                "t": fluid_times,
                "points": field_points,
                "frame": st.sampled_from(["lab", "body"]),
            },
            nan_ok=True,
            weight=0.5,
        )
    )
add(
    Target(
        "Swimmer[conformal].hydrodynamic_force",
        SW_CONF1.hydrodynamic_force,
        {"traj": st.just(TR_FLUID), "t": fluid_times},
        weight=0.5,
    ),
    Target(
        "Swimmer[conformal].flow",
        SW_CONF1.flow,
        {"traj": st.just(TR_FLUID), "t": fluid_times},
        weight=0.5,
        then=lambda f: (f.force(), f.boundary_pressure(), f.velocity([3.0 + 0j])),
    ),
    Target(
        "fluid.Flow",
        fluid.Flow,
        {
            "model": st.just(SW_MB),
            "s": params_of(MB),
            "s_dot": vec(3),
            "s_ddot": vec(3),
            "xi": vec(3),
            "xi_dot": vec(3),
        },
        weight=0.5,
        then=lambda f: (f.force(), f.velocity([3.0 + 0j]), f.pressure([0.0 - 3j])),
    ),
)


# the fluid's module-level functions, on the same stroke
FLUID_VALID = {"model": st.just(SW_CONF1), "traj": st.just(TR_FLUID), "t": fluid_times}
for _fn in ("fluid_velocity", "fluid_potential", "stream_function", "pressure"):
    add(
        Target(
            f"fluid.{_fn}",
            getattr(fluid, _fn),
            {**FLUID_VALID, "points": field_points, "frame": st.sampled_from(["lab", "body"])},
            nan_ok=True,
            weight=0.4,
        )
    )
SW_CHAIN2 = swimrs.Swimmer(swimrs.ChainShape.ellipses(2), interaction=False)
TR_CHAIN2 = SW_CHAIN2.simulate(
    G.Fourier(TWO_PI, mean=[0.2], cos=[[0.3]], sin=[[0.0]]), 1.0, t_eval=np.linspace(0, 1, 3)
)
add(
    Target(
        "fluid.link_forces",
        fluid.link_forces,
        {
            "model": st.just(SW_CHAIN2),
            "traj": st.just(TR_CHAIN2),
            "t": st.sampled_from([float(t) for t in TR_CHAIN2.t]),
        },
        weight=0.4,
    )
)
add(
    Target("fluid.hydrodynamic_force", fluid.hydrodynamic_force, FLUID_VALID, weight=0.4),
    Target("fluid.body_momentum_rate", fluid.body_momentum_rate, FLUID_VALID, weight=0.4),
    Target(
        "fluid.kinematics",
        fluid.kinematics,
        {"model": st.just(SW_CONF1), "traj": st.just(TR_FLUID), "index": st.integers(-3, 2)},
        weight=0.5,
    ),
    Target(
        "fluid.flow",
        fluid.flow,
        FLUID_VALID,
        weight=0.4,
        then=lambda f: (f.force(), f.boundary_velocity(), f.stream_function([0.0 + 3j])),
    ),
    # the output and memory limits: hostile values are refused, a valid call sets the default
    Target(
        "set_output_limit",
        swimrs.set_output_limit,
        {"nbytes": st.just(swimrs.output_limit())},
        weight=0.5,
    ),
    Target("output_limit", swimrs.output_limit),
    Target("set_memory_budget", swimrs.set_memory_budget, {"nbytes": st.just(None)}, weight=0.5),
    Target("memory_budget", swimrs.memory_budget),
    Target("memory_report", swimrs.memory_report),
)


# executors as clients: a thread pool given as the valid client (the process pools and their
# start methods are tests/test_clients.py); hostile clients come from the other targets
POOL = concurrent.futures.ThreadPoolExecutor(2)
atexit.register(POOL.shutdown)
_zero6 = st.just(np.zeros(6))
add(
    Target(
        "ClosedFormModel[closed_form].simulate_many[thread pool]",
        CFM.simulate_many,
        {**sim_valid(CFM), "client": st.just(POOL)},
        params=_kw(CFM.simulate_many, T.simulate_many),
        weight=0.5,
    ),
    Target(
        "rank_scan[closed_form][thread pool]",
        control.rank_scan,
        {
            "model": st.just(CFM),
            "n": st.integers(1, 5),
            "low": _zero6.map(lambda q: q - 0.05),
            "high": _zero6.map(lambda q: q + 0.05),
            "depth": st.just(1),
            "progress": st.just(False),
            "chunk": st.integers(1, 10),
            "client": st.just(POOL),
        },
        weight=0.5,
    ),
    Target(
        "design.optimize_gait[closed_form][thread pool]",
        design.optimize_gait,
        {
            "model": st.just(CFM),
            "order": st.just(1),
            "maxiter": st.just(2),
            "margin": st.just(0.3),
            "n_starts": st.just(2),
            "client": st.just(POOL),
        },
        weight=0.3,
    ),
)


# figures: few examples each (a figure costs 0.1-1 s); every one is closed
def _closed(out: Any) -> Any:
    import matplotlib.pyplot as plt

    plt.close("all")
    return None


OPT = design.optimize_gait(CFM, "x", order=1, maxiter=3, n_starts=1)
TR3 = spatial.Swimmer(spatial.EllipsoidShape()).simulate(
    [2.0, 1.0, 1.0], 2.0, impulse=[1, 0.2, 0, 0, 0, 0.1], t_eval=np.linspace(0, 2, 5)
)
PLAN = design.plan(CFM, (0.01, 0.0, 0.0), optimize=False)
PLOTS = {
    "plot_connection_field": (
        {"model": st.just(CFM), "base": vec(3), "extent": st.just(0.5), "n": st.just(5)}
    ),
    "plot_curvature_map": (
        {"model": st.just(SW_CONF), "base": params_of(CONFORMAL), "n": st.just(5)}
    ),
    "plot_flow": (
        {"model": st.just(SW_CONF1), "traj": st.just(TR_FLUID), "t": fluid_times, "n": st.just(20)}
    ),
    "plot_forces": {"model": st.just(SW_CONF1), "traj": st.just(TR_FLUID)},
    "plot_gait_family": {"parameter": st.just(np.linspace(0.1, 0.5, 5)), "net": vec(5)},
    "plot_gait_optimum": {"model": st.just(CFM), "optimum": st.just(OPT), "n": st.just(5)},
    "plot_invariant_drift": {"trajectories": st.just({"closed form": TR})},
    "plot_invariants": {"traj": st.just(TR)},
    "plot_path": {"traj": st.just(TR), "shape": st.just(CFM.shape), "outlines": st.just(3)},
    "animation_3d": {
        "traj": st.just(TR3),
        "shape": st.just(spatial.EllipsoidShape()),
        "frames": st.integers(1, 3),
    },
    "animate_3d": {
        "traj": st.just(TR3),
        "shape": st.just(spatial.EllipsoidShape()),
        "path": st.just(os.path.join(TMP, "fuzz3d.gif")),
        "frames": st.integers(1, 3),
    },
    "plot_curvature_map_3d": {
        "model": st.just(
            spatial.Swimmer(
                spatial.SphericalShape([(2, 0), (3, 1)], 0.05), solver_tol=1e-8, max_degree=24
            )
        ),
        "base": vec(2),
        "extent": st.just(0.3),
        "n": st.just(3),
    },
    "plot_path_3d": {
        "traj": st.just(TR3),
        "shape": st.just(spatial.EllipsoidShape()),
        "outlines": st.integers(0, 3),
    },
    "plot_plan": {"plan": st.just(PLAN), "shape": st.just(CFM.shape), "outlines": st.just(3)},
    "plot_rank_map": (
        {"models": st.just(CFM), "base": vec(6), "extent": st.just(1.0), "n": st.just(5)}
    ),
    "plot_stroke": {"traj": st.just(TR)},
    "animation": {"traj": st.just(TR_SHORT), "shape": st.just(CFM.shape), "frames": st.just(2)},
    "animate": {
        "traj": st.just(TR_SHORT),
        "shape": st.just(CFM.shape),
        "path": st.just(os.path.join(TMP, "fuzz.gif")),
        "frames": st.just(2),
    },
}


def _plotting() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    from swimrs import plotting

    return plotting


for _name, _valid in PLOTS.items():
    add(
        Target(
            f"plotting.{_name}",
            getattr(_plotting(), _name),
            _valid,
            weight=0.3,
            then=_closed,
            hostile={"ax": st.sampled_from(WRONG + [3, "ax"])},
        )
    )


def _roundtrip(tr: swimrs.Trajectory) -> Any:
    return (len(tr), repr(tr), tr.invariant_drift(), tr.net_motion(), tr.spatial_impulse)


add(
    Target("Trajectory.net_motion", TR.net_motion, {"period": st.just(TWO_PI)}, weight=2),
    Target("Trajectory.invariant_drift", TR.invariant_drift),
    Target("Trajectory.to_pandas", TR.to_pandas),
    Target("Trajectory.save", _in_tmp(TR.save), {"path": paths}),
    Target("Trajectory.to_csv", _in_tmp(TR.to_csv), {"path": paths}),
    Target("Trajectory.load", _in_tmp(swimrs.Trajectory.load), {"path": paths}),
    # four output times: at most four frames, whatever frames= is drawn
    Target(
        "Trajectory.animate",
        _in_tmp(TR_SHORT.animate),
        {
            "path": st.sampled_from(["a.gif", "sub/none/a.gif", "a.png", ""]).map(
                lambda p: os.path.join(TMP, p)
            ),
            "shape": st.just(CFM.shape),
            "frames": st.integers(1, 4),
            "fps": st.integers(1, 30),
        },
    ),
    Target(
        "Trajectory",
        swimrs.Trajectory,
        {
            "t": st.just(TR.t),
            "state": st.just(TR.state),
            "shape_velocity": st.just(TR.shape_velocity),
            "period": st.just(TWO_PI),
        },
        then=_roundtrip,
    ),
    Target(
        "ScanResult.quantiles",
        control.rank_scan(CFM, 20, -np.ones(6), np.ones(6), progress=False).quantiles,
        {"qs": st.just((0.0, 0.5, 1.0))},
    ),
    Target(
        "ScanResult.most_singular",
        control.rank_scan(CFM, 20, -np.ones(6), np.ones(6), progress=False).most_singular,
        {"k": st.integers(1, 30)},
    ),
)


# three dimensions: small shapes and loose tolerances keep each call cheap
ELL = spatial.EllipsoidShape()
SPH = spatial.SphericalShape([(2, 0), (3, 1)], eps=0.05)
SW3 = spatial.Swimmer(SPH, solver_tol=1e-8, max_degree=24)
SW3E = spatial.Swimmer(ELL)
axes3 = st.lists(st.floats(0.5, 2.0), min_size=3, max_size=3)
sph_s = st.lists(st.floats(-1.0, 1.0), min_size=2, max_size=2)
impulse6 = st.lists(st.floats(-1.0, 1.0), min_size=6, max_size=6)
LOOP3 = G.Fourier(2 * np.pi, mean=[0.0, 0.0], cos=[[0.3, 0.0]], sin=[[0.0, 0.3]])


def _egg(u: Any, v: Any) -> Any:
    return (1.2 * np.sin(v) * np.cos(u), np.sin(v) * np.sin(u), 0.9 * np.cos(v))


EGG = spatial.SurfaceShape(_egg, name="egg")
add(
    Target("spatial.SurfaceShape", spatial.SurfaceShape, {"function": st.just(_egg)}),
    Target(
        "spatial.SurfaceShape.points",
        EGG.points,
        {"u": st.floats(0.0, 6.0), "v": st.floats(0.0, 3.0)},
    ),
    Target(
        "spatial.SurfaceShape.rows",
        EGG.rows,
        {"u": st.just(np.zeros(3)), "v": st.just(np.linspace(0.0, 3.0, 3))},
    ),
    Target("spatial.SurfaceShape.surface", EGG.surface, {"n": st.integers(4, 12)}),
    Target("spatial.SurfaceShape.moments", EGG.moments, {"solver_tol": st.just(1e-10)}),
    Target(
        "spatial.added_mass_derivatives[sources]",
        spatial.added_mass_derivatives,
        {
            "shape": st.just(ELL),
            "s": st.lists(st.floats(0.9, 1.2), min_size=3, max_size=3),
            "method": st.just("sources"),
            "solver_tol": st.just(1e-5),
            "max_resolution": st.just(32),
        },
        weight=0.3,
    ),
    Target(
        "spatial.added_mass_hessian",
        spatial.added_mass_hessian,
        {"shape": st.just(ELL), "s": st.lists(st.floats(0.9, 1.2), min_size=3, max_size=3)},
    ),
    Target(
        "spatial.added_mass_hessian[star]",
        spatial.added_mass_hessian,
        {
            "shape": st.just(SPH),
            "s": sph_s,
            "solver_tol": st.just(1e-6),
            "max_degree": st.just(24),
        },
        weight=0.3,
    ),
    Target(
        "spatial.added_mass[surface]",
        spatial.added_mass,
        {
            "shape": st.just(EGG),
            "solver_tol": st.just(1e-6),
            "max_resolution": st.integers(24, 40),
        },
        weight=0.3,
    ),
)
OCTA = spatial.MeshShape.ellipsoid((1.0, 0.8, 0.6), 0)
add(
    Target(
        "spatial.MeshShape",
        spatial.MeshShape,
        {"vertices": st.just(OCTA.vertices), "faces": st.just(OCTA.faces)},
    ),
    Target(
        "spatial.MeshShape.ellipsoid",
        spatial.MeshShape.ellipsoid,
        {"axes": axes3, "level": st.integers(0, 2)},
    ),
    Target("spatial.MeshShape.box", spatial.MeshShape.box, {"sides": axes3}),
    Target(
        "spatial.MeshShape.from_surface",
        spatial.MeshShape.from_surface,
        {"surface": st.just(EGG), "level": st.integers(0, 2)},
    ),
    Target("spatial.MeshShape.read", spatial.MeshShape.read, {"path": st.just("/nonexistent.stl")}),
    Target("spatial.MeshShape.write", OCTA.write, {"path": st.just("/nonexistent/dir/o.stl")}),
    Target("spatial.MeshShape.triangles", OCTA.triangles, {}),
    Target("spatial.MeshShape.inertia", OCTA.inertia, {"mass": st.floats(0.1, 10.0)}),
    Target("spatial.MeshShape.moments", OCTA.moments, {}),
    Target("spatial.MeshShape.surface", OCTA.surface, {}),
    Target(
        "spatial.added_mass[mesh]",
        spatial.added_mass,
        {
            "shape": st.just(OCTA),
            "solver_tol": st.floats(1e-3, 0.9),
            "max_panels": st.integers(320, 1280),
        },
        weight=0.3,
    ),
)
add(
    Target("spatial.EllipsoidShape.validate", ELL.validate, {"s": axes3}, weight=2),
    Target("spatial.EllipsoidShape.surface", ELL.surface, {"s": axes3, "n": st.integers(4, 12)}),
    Target(
        "spatial.SphericalShape",
        spatial.SphericalShape,
        {"modes": st.just([(2, 0), (3, -1)]), "eps": st.floats(0.0, 0.2)},
    ),
    Target("spatial.SphericalShape.volume", SPH.volume, {"s": sph_s}),
    Target("spatial.SphericalShape.inertia", SPH.inertia, {"s": sph_s, "mass": st.just(1.0)}),
    Target(
        "spatial.SphericalShape.radius",
        SPH.radius,
        {"s": sph_s, "theta": st.floats(0.0, 3.0), "phi": st.floats(0.0, 6.0)},
    ),
    Target(
        "spatial.added_mass[ellipsoid]",
        spatial.added_mass,
        {"shape": st.just(ELL), "s": axes3, "method": st.just("lamb")},
        weight=2,
    ),
    Target(
        "spatial.added_mass[spherical]",
        spatial.added_mass,
        {"shape": st.just(SPH), "s": sph_s, "solver_tol": st.just(1e-8), "max_degree": st.just(24)},
        weight=0.3,
    ),
    Target(
        "spatial.added_mass_derivatives[ellipsoid]",
        spatial.added_mass_derivatives,
        {"shape": st.just(ELL), "s": axes3, "method": st.just("lamb")},
    ),
    Target(
        "spatial.added_mass_derivatives[spherical]",
        spatial.added_mass_derivatives,
        {"shape": st.just(SPH), "s": sph_s, "solver_tol": st.just(1e-8), "max_degree": st.just(24)},
        weight=0.3,
    ),
    Target("spatial.lamb_coefficients", spatial.lamb_coefficients, {"ratio": st.floats(1.0, 20.0)}),
    Target("spatial.Swimmer.connection", SW3.connection, {"s": sph_s}, weight=0.3),
    Target(
        "spatial.Swimmer.connection_derivatives",
        SW3.connection_derivatives,
        {"s": sph_s},
        weight=0.2,
    ),
    Target("spatial.Swimmer.mass_matrix_derivatives", SW3E.mass_matrix_derivatives, {"s": axes3}),
    Target("spatial.Swimmer.curvature", SW3.curvature, {"s": sph_s}, weight=0.2),
    Target("spatial.Swimmer.locked_jet", SW3.locked_jet, {"s": sph_s}, weight=0.2),
    Target(
        "spatial.lie_brackets",
        spatial.lie_brackets,
        {
            "sw": st.just(SW3),
            "s": sph_s,
            "impulse": st.none() | impulse6,
            "depth": st.integers(1, 2),
        },
        weight=0.2,
    ),
    Target(
        "spatial.lie_rank",
        spatial.lie_rank,
        {"sw": st.just(SW3), "s": sph_s, "impulse": st.none() | impulse6, "tol": st.just(1e-8)},
        weight=0.2,
    ),
    Target(
        "spatial.lie_rank_scan",
        spatial.lie_rank_scan,
        {
            "sw": st.just(SW3),
            "samples": st.lists(sph_s, min_size=1, max_size=2),
            "progress": st.just(False),
        },
        weight=0.2,
    ),
    Target(
        "spatial.Swimmer.curvature[batch]",
        SW3.curvature,
        {"s": st.lists(sph_s, min_size=1, max_size=3), "progress": st.just(False)},
        weight=0.2,
    ),
    Target(
        "spatial.Swimmer.simulate[rigid]",
        SW3E.simulate,
        {
            "stroke": axes3,
            "t_end": st.floats(0.1, 3.0),
            "impulse": impulse6,
            "rtol": st.just(1e-8),
            "atol": st.just(1e-10),
        },
        weight=0.5,
    ),
    Target("spatial.Swimmer.holonomy", SW3.holonomy, {"stroke": st.just(LOOP3)}, weight=0.2),
    Target(
        "spatial.Swimmer.phases",
        SW3.phases,
        {"stroke": st.just(LOOP3), "impulse": impulse6, "rtol": st.just(1e-6)},
        weight=0.2,
    ),
    Target(
        "spatial.Swimmer.simulate[stroke]",
        SW3.simulate,
        {"stroke": st.just(LOOP3), "t_end": st.floats(0.1, 7.0), "rtol": st.just(1e-6)},
        weight=0.2,
    ),
)


def _make_test(target: Target) -> Callable[..., None]:
    examples = max(1, int(round(BASE * target.weight)))

    @settings(max_examples=examples)
    @given(call=calls(target))
    def test(call: tuple[dict[str, Any], set[str]]) -> None:
        kwargs, spoilt = call
        out = outcome(target.fn, kwargs, spoilt, target.nan_ok)
        if out is not None and target.then is not None:
            outcome(lambda: target.then(out), {}, spoilt, False)

    return test


@pytest.mark.parametrize(
    "target",
    [pytest.param(t, id=t.name) for t in TARGETS],
)
def test_public_callable(target: Target) -> None:
    _make_test(target)()


def test_every_public_callable_is_a_target() -> None:
    """The list above covers swimrs.__all__, the gaits, the control and analysis modules."""
    names = {t.name for t in TARGETS}
    for mod, prefix in ((control, ""), (analysis, "analysis."), (geometry, "geometry.")):
        for n in getattr(mod, "__all__", dir(mod)):
            obj = getattr(mod, n)
            if n.startswith("_") or not inspect.isfunction(obj) or obj.__module__ != mod.__name__:
                continue
            if n.endswith("_sympy") or n in ("lie_bracket_sympy",):
                continue  # exact sympy algebra of user expressions: tested in test_control
            assert any(x == prefix + n or x.startswith(f"{prefix}{n}[") for x in names), n
    # the surfaces added since the last hardening: the fluid, design, plotting, the top level
    # (classes that are results or abstract bases are not called with user input)
    results = {"Kinematics", "BoundaryPressure", "GaitOptimum", "Plan", "Model", "Shape"}
    for mod, prefix in ((fluid, "fluid."), (design, "design."), (_plotting(), "plotting.")):
        for n in mod.__all__:
            obj = getattr(mod, n)
            if n in results or not (inspect.isfunction(obj) or inspect.isclass(obj)):
                continue
            if inspect.isclass(obj) and issubclass(obj, BaseException):
                continue
            assert any(x == prefix + n or x.startswith(f"{prefix}{n}[") for x in names), prefix + n
    for n in swimrs.__all__:
        if inspect.isfunction(getattr(swimrs, n)):
            assert any(x == n or x.endswith(f".{n}") for x in names), n
    # the strategies: test_strategies_under_hostile_arguments
    assert set(STRATEGIES) == {
        n for n in testing.__all__ if inspect.isfunction(getattr(testing, n))
    }
    for cls in (swimrs.Swimmer, swimrs.Trajectory):
        for n, _ in inspect.getmembers(cls, inspect.isfunction):
            if n.startswith("_"):
                continue
            assert any(x.endswith(f".{n}") for x in names), f"{cls.__name__}.{n}"


@settings(max_examples=BASE)
@given(cfg=testing.cli_configs("scan"))
def test_generated_scan_configs_run(cfg: dict[str, Any]) -> None:
    """Configurations drawn from the scan schema validate, run and exit 0."""
    from swimrs import cli

    assert cli.SCHEMAS["scan"].validate(cfg)["scan"]["n"] <= 200
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "scan.toml")
        with open(path, "w") as fh:
            fh.write(testing.toml_text(cfg))
        assert cli.main(["scan", path, "--out", os.path.join(d, "scan.npz")]) == 0
        assert os.path.exists(os.path.join(d, "scan.npz"))


@pytest.mark.slow
@settings(max_examples=max(2, BASE // 2))
@given(cfg=testing.cli_configs("simulate"))
def test_generated_simulate_configs_run(cfg: dict[str, Any]) -> None:
    """Configurations drawn from the simulate schema validate, run and exit 0."""
    from swimrs import cli

    full = cli.SCHEMAS["simulate"].validate(cfg)
    assert full["simulation"]["t_end"] is None or full["simulation"]["t_end"] <= 2 * (
        full["gait"].get("period") or full["gait"]["t"][-1]
    )
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "sim.toml")
        with open(path, "w") as fh:
            fh.write(testing.toml_text(cfg))
        assert cli.main(["simulate", path, "--out", os.path.join(d, "out")]) == 0
        assert os.path.exists(os.path.join(d, "out", "trajectory.npz"))


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: swimrs.testing.conformal_shapes(m="2"), "m must be an integer"),
        (lambda: swimrs.testing.conformal_shapes(m=2.5), "m must be an integer"),
        (lambda: swimrs.testing.conformal_shapes(m=(3, 1)), "low end is above"),
        (lambda: swimrs.testing.conformal_shapes(m=0), "m=0 must be between 1"),
        (lambda: swimrs.testing.conformal_shapes(margin="x"), "margin must be a real number"),
        (lambda: swimrs.testing.conformal_shapes(margin=1.0), "margin=1.0 must be finite"),
        (lambda: swimrs.testing.gaits("2"), "n_params must be an integer"),
        (lambda: swimrs.testing.gaits(2, kinds="circle"), "kinds="),
        (lambda: swimrs.testing.gaits(2, max_radius="big"), "max_radius must be a real"),
        (lambda: swimrs.testing.gaits(2, period=(2.0, 1.0)), "low end is above"),
    ],
)
def test_strategies_refuse_bad_arguments(make, match):
    with pytest.raises(swimrs.InputError, match=match):
        make().example()


#: Each strategy of swimrs.testing with valid arguments; the loop below spoils one at a time.
STRATEGIES: dict[str, tuple[Callable[..., Any], dict[str, Any]]] = {
    "admissible_params": (testing.admissible_params, {"shape": CONFORMAL, "margin": 0.2}),
    "cli_configs": (testing.cli_configs, {"command": "simulate"}),
    "cli_variants": (testing.cli_variants, {"command": "simulate"}),
    "conformal_shapes": (testing.conformal_shapes, {"m": 2, "margin": 0.2}),
    "edge_gauge": (testing.edge_gauge, {"shape": CONFORMAL, "s": np.zeros(4)}),
    "gaits": (testing.gaits, {"n_params": 2, "max_radius": 0.2, "period": 3.0}),
    "radial_shapes": (testing.radial_shapes, {"eps": 0.1, "max_modes": 2}),
    "states": (testing.states, {"model": CFM, "impulse": "zero"}),
    "toml_text": (testing.toml_text, {"config": {"swimmer": {"mass": 1.0}}}),
}
STRATEGY_HOSTILE = [
    np.nan,
    np.inf,
    -1.0,
    0.0,
    1e300,
    2**64,
    "",
    "abc",
    None,
    object(),
    [],
    [[1], []],
]


def _drawn(fn: Callable[..., Any], kwargs: dict[str, Any]) -> Any:
    out = fn(**kwargs)
    return out.example() if isinstance(out, st.SearchStrategy) else out


@pytest.mark.parametrize("name", sorted(STRATEGIES))
def test_strategies_under_hostile_arguments(name: str) -> None:
    """The same rule for the strategies, drawn outside a hypothesis test: every parameter
    spoilt in turn gives a result (finite), a swimrs error or a TypeError naming it."""
    fn, valid = STRATEGIES[name]
    outcome(lambda: _drawn(fn, valid), {}, set(), True)
    for p in signature_params(fn):
        for bad in STRATEGY_HOSTILE:
            outcome(lambda p=p, bad=bad: _drawn(fn, {**valid, p: bad}), {}, {p}, True)
