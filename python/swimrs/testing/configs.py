"""Valid configurations of the ``swimrs`` commands (:func:`cli_configs`), drawn from their
schemas (:data:`swimrs.cli.schemas.SCHEMAS`), and their TOML text (:func:`toml_text`).

A configuration is drawn from its command's schema: a combination of the variants, the schema's
minimal example for it, then every optional key that applies either left out (its default) or
drawn. A value comes from a per-key override where the key needs domain knowledge (admissible
shapes and strokes, a cheap run), else generically from its type at order one. A new command
needs its schema and the overrides of its domain keys."""

from __future__ import annotations

import itertools
from collections.abc import Callable
from typing import Any

import numpy as np
from hypothesis import strategies as st
from numpy.typing import NDArray

from .. import _arrays, _core
from .. import gaits as _gaits
from .._schema import Bool, Choice, Float, Int, Key, ListOf, Numbers, Schema, Table, Tuple
from ..cli.build import shape_from
from ..cli.schemas import SCHEMAS
from ..shapes import Shape
from .motion import gaits
from .shapes import edge_gauge

_F = NDArray[np.float64]

#: An override's "leave the key out".
_ABSENT: Any = type("Absent", (), {"__repr__": lambda self: "ABSENT"})()
#: Margin of every drawn stroke and scan box to the edge of the admissible set.
_CLI_MARGIN = 0.5


class _Draft:
    """The configuration being drawn: the chosen variants, the raw tables so far, ``output``."""

    def __init__(self, schema: Schema, variants: dict[str, str], output: str | None) -> None:
        self.schema, self.variants, self.output = schema, variants, output
        self.cfg: dict[str, Any] = schema.example(variants)

    def get(self, path: str, default: Any = None) -> Any:
        """The raw value at a dotted path, or ``default`` if it was not written."""
        node: Any = self.cfg
        for name in path.split("."):
            if not isinstance(node, dict) or name not in node:
                return default
            node = node[name]
        return node

    def valid(self, path: str) -> dict[str, Any]:
        """The table at ``path`` so far, validated (defaults filled in)."""
        table: Table = self.schema.root
        for name in path.split("."):
            table = table.allowed(None)[name].type
        return table.check(self.get(path, {}), path)

    def shape(self) -> Shape:
        return shape_from(self.valid("swimmer"))


def _order_one(lo: Any, hi: Any, width: float) -> tuple[Any, Any]:
    """``[-width, width]`` within ``[lo, hi]`` (or a window of that width at the nearer end)."""
    a = -width if lo is None else max(lo, -width)
    b = width if hi is None else min(hi, width)
    if a > b:
        a, b = (lo, lo + width) if lo is not None and lo > width else (hi - width, hi)
    return a, b


def _generic(t: Any, path: str) -> st.SearchStrategy[Any]:
    """Values of a schema type at order one (numbers 0 or ``1e-6 <= |x| <= 1``, integers in
    ``-8..8``, within the type's bounds)."""
    if isinstance(t, Bool):
        return st.booleans()
    if isinstance(t, Choice):
        return st.sampled_from(t.values)
    if isinstance(t, Int):
        return st.integers(*_order_one(t.lo, t.hi, 8))
    if isinstance(t, Float):
        a, b = _order_one(t.lo, t.hi, 1.0)
        x = st.floats(
            a, b, exclude_min=t.lo_open and a == t.lo, exclude_max=t.hi_open and b == t.hi
        )
        # not tiny either: a density or a tolerance of 1e-300 is out of order one too
        return x.filter(lambda v: v == 0 or abs(v) >= 1e-6)
    if isinstance(t, Numbers) and all(isinstance(n, int) for n in t.shape):
        s: st.SearchStrategy[Any] = _generic(t.item, path)
        for n in reversed(t.shape):
            s = st.lists(s, min_size=int(n), max_size=int(n))
        return s
    if isinstance(t, Tuple):
        return st.tuples(*(_generic(x, path) for x in t.items)).map(list)
    if isinstance(t, ListOf):
        return st.lists(_generic(t.item, path), min_size=t.min_len, max_size=t.min_len + 3)
    raise _core.InputError(
        f"cli_configs: {path} ({t.describe()}) has no generic value; give it an override"
    )


def _maybe(draw: Any, values: st.SearchStrategy[Any]) -> Any:
    """An optional key: left out (its default) or drawn."""
    return draw(values) if draw(st.booleans()) else _ABSENT


def _log_uniform(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(np.log10(lo), np.log10(hi)).map(lambda x: float(10.0**x))


#: An override: ``(draw, draft, key) -> value or _ABSENT``.
_Override = Callable[[Any, _Draft, Key], Any]


def _fixed(values: st.SearchStrategy[Any]) -> _Override:
    """An optional key drawn from ``values`` instead of its type."""
    return lambda draw, d, key: _maybe(draw, values)


def _closed_form(d: _Draft) -> bool:
    return bool(d.get("model.kind") == "closed_form")


def _body(draw: Any, d: _Draft, key: Key) -> Any:
    if _closed_form(d):
        return _ABSENT
    conformal = d.variants["swimmer.family"] == "conformal"
    return _maybe(draw, st.sampled_from(("paper", "transported") if conformal else ("paper",)))


def _solver(draw: Any, d: _Draft, key: Key) -> Any:
    if _closed_form(d):
        return _ABSENT
    own = "spectral" if d.variants["swimmer.family"] == "conformal" else "star"
    return _maybe(draw, st.sampled_from(("auto", own, "bie")))


def _mason_burdick(draw: Any, d: _Draft, key: Key) -> Any:
    # the printed closed form exists for the Mason-Burdick modes only
    return _maybe(draw, st.just(True) if d.get("model.printed") else st.booleans())


def _modes(draw: Any, d: _Draft, key: Key) -> Any:
    mb = d.get("swimmer.mason_burdick")
    if mb is True or (mb is None and (d.get("model.printed") or draw(st.booleans()))):
        return _ABSENT
    # wavenumbers >= 2: those the closed form takes too
    pool = [("cos", k) for k in range(2, 5)] + [("sin", k) for k in range(2, 5)]
    picked = draw(st.lists(st.sampled_from(pool), min_size=2, max_size=3, unique=True))
    return [[kind, k] for kind, k in picked]


def _output(draw: Any, d: _Draft, key: Key) -> Any:
    if d.output is None:
        return _ABSENT
    return {name: d.output for name in key.type.keys}


def _gait_table(g: _gaits.Fourier) -> dict[str, Any]:
    if isinstance(g, _gaits.Ellipse):
        i = g.plane[0]
        out: dict[str, Any] = {
            "type": "circle" if isinstance(g, _gaits.Circle) else "ellipse",
            "plane": list(g.plane),
            "period": g.period,
            "center": g.mean.tolist(),
            "phase": float(np.arctan2(-g.sin[0, i], g.cos[0, i])),
        }
        if isinstance(g, _gaits.Circle):
            out["radius"] = g.radii[0]
        else:
            out["radii"] = list(g.radii)
        return out
    return {
        "type": "fourier",
        "period": g.period,
        "mean": g.mean.tolist(),
        "cos": g.cos.tolist(),
        "sin": g.sin.tolist(),
    }


def _drop_defaults(draw: Any, table: Table, values: dict[str, Any]) -> dict[str, Any]:
    """``values`` with some of the keys that equal their default left out."""
    keys = table.allowed(values.get(table.tag) if table.tag else None)
    return {
        name: v
        for name, v in values.items()
        if not (
            not keys[name].required
            and not callable(keys[name].default)
            and keys[name].default == v
            and draw(st.booleans())
        )
    }


def _gait(draw: Any, d: _Draft, key: Key) -> Any:
    """A stroke of :func:`gaits` (margin 0.5), or for ``samples`` one sampled at 8 to 24 knots
    (the cubic splines through them stay well inside the margin)."""
    shape, kind = d.shape(), d.variants["gait.type"]
    period = draw(st.one_of(st.just(2 * np.pi), st.floats(1.0, 8.0)))
    kinds = ("circle", "ellipse", "fourier") if kind == "samples" else (kind,)
    g = draw(gaits(shape.n_params, shape, kinds, period=period, margin=_CLI_MARGIN))
    if kind != "samples":
        return _drop_defaults(draw, key.type, _gait_table(g))
    interp = draw(st.sampled_from(("cubic", "periodic", "linear")))
    t = np.linspace(0.0, g.period, draw(st.integers(8, 24)))
    s, _ = g(t)
    s[-1] = s[0]  # one period of a closed stroke: exactly periodic
    values = {"type": "samples", "t": t.tolist(), "s": s.tolist(), "kind": interp}
    return _drop_defaults(draw, key.type, values)


def _t_end(draw: Any, d: _Draft, key: Key) -> Any:
    """Up to two periods (or two spans of the samples)."""
    g = d.valid("gait")
    span = g["period"] if g["type"] != "samples" else g["t"][-1] - g["t"][0]
    return _maybe(draw, st.sampled_from((0.5, 1.0, 2.0)).map(lambda x: x * span))


def _scan_bounds(d: _Draft) -> tuple[_F, bool]:
    """Half-widths of the largest scan box, and whether the default box fits in it.

    Positions in ``[-1, 1]``, ``theta`` in ``[-pi, pi]``, impulses in ``[-1, 1]``, shape
    parameters in ``[-h, h]`` with ``e(s) <= h sum_j e(e_j) <= 1 - margin``."""
    shape = d.shape()
    free = d.get("scan.impulse", "zero") == "free"
    unit = sum(edge_gauge(shape, row) for row in np.eye(shape.n_params))
    h = (1 - _CLI_MARGIN) / unit
    rigid = [1.0, 1.0, np.pi] + [1.0] * (3 if free else 0)
    return np.array(rigid + [min(h, 1.0)] * shape.n_params), h >= 1.0


def _box_side(sign: float) -> _Override:
    def side(draw: Any, d: _Draft, key: Key) -> Any:
        bound, default_fits = _scan_bounds(d)
        if default_fits and draw(st.booleans()):
            return _ABSENT
        frac = draw(st.lists(st.floats(0.0, 1.0), min_size=bound.size, max_size=bound.size))
        return (sign * bound * np.array(frac)).tolist()

    return side


def _model_kind(draw: Any, d: _Draft, key: Key) -> Any:
    # the closed form is the radial family's
    if d.variants["swimmer.family"] == "conformal":
        return _maybe(draw, st.just("swimmer"))
    return _maybe(draw, st.sampled_from(key.type.values))


def _printed(draw: Any, d: _Draft, key: Key) -> Any:
    return _maybe(draw, st.booleans() if _closed_form(d) else st.just(False))


def _optimize_table(draw: Any) -> dict[str, Any]:
    """A cheap ``[optimize]`` table, drawn whole (its defaults, order 4 and 200 iterations,
    take minutes on the full radial model): order 1 or 2, at most 5 iterations."""
    vec = st.lists(st.floats(-0.05, 0.05), min_size=3, max_size=3)
    out: dict[str, Any] = {
        "order": draw(st.integers(1, 2)),
        "maxiter": draw(st.integers(1, 5)),
        "margin": draw(st.floats(0.3, 0.6)),
    }
    optional = {
        "direction": st.sampled_from(("x", "y", "theta")),
        "weights": st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3).filter(any),
        "period": st.floats(1.0, 8.0),
        "impulse": vec,
        "n_starts": st.integers(1, 2),
        "seed": st.integers(0, 2**63 - 1),
    }
    for name, values in optional.items():
        v = _maybe(draw, values)
        if v is not _ABSENT:
            out[name] = v
    return out


def _plan_table(draw: Any) -> dict[str, Any]:
    """A cheap ``[plan]`` table, drawn whole: a target a few thousandths away (in reach of a
    first-order stroke of every family), order 1 or 2, the cost not minimised."""
    out: dict[str, Any] = {
        "target": draw(st.lists(st.floats(-0.003, 0.003), min_size=3, max_size=3)),
        "order": draw(st.integers(1, 2)),
        "margin": draw(st.floats(0.3, 0.6)),
        "optimize": False,
    }
    for name, values in {
        "t_end": st.floats(1.0, 8.0),
        "cost": st.sampled_from(("auto", "euclidean_energy")),
    }.items():
        v = _maybe(draw, values)
        if v is not _ABSENT:
            out[name] = v
    return out


_SWIMMER_OVERRIDES: dict[str, _Override] = {
    "swimmer.mass": _fixed(st.floats(0.5, 2.0)),
    "swimmer.body": _body,
    "swimmer.solver": _solver,
    "swimmer.mason_burdick": _mason_burdick,
    "swimmer.eps": _fixed(st.floats(0.05, 0.2)),
    "swimmer.modes": _modes,
    "swimmer.m": _fixed(st.integers(1, 3)),
    "output": _output,
}

#: Per command, the keys whose values need more than their type: admissible strokes and boxes,
#: runs of a few seconds at most.
_OVERRIDES: dict[str, dict[str, _Override]] = {
    "simulate": {
        **_SWIMMER_OVERRIDES,
        "gait": _gait,
        "simulation.t_end": _t_end,
        "simulation.rtol": _fixed(_log_uniform(1e-10, 1e-6)),
        "simulation.atol": _fixed(_log_uniform(1e-12, 1e-8)),
    },
    "scan": {
        **_SWIMMER_OVERRIDES,
        "model.kind": _model_kind,
        "model.printed": _printed,
        "scan.n": lambda draw, d, key: draw(st.integers(1, 200)),
        "scan.depth": _fixed(st.just(1)),
        "scan.seed": _fixed(st.integers(0, 2**64 - 1)),
        "scan.tol": _fixed(_log_uniform(1e-12, 1e-4)),
        "scan.low": _box_side(-1.0),
        "scan.high": _box_side(1.0),
    },
    "animate": {
        **_SWIMMER_OVERRIDES,
        "gait": _gait,
        "simulation.t_end": _t_end,
        "simulation.rtol": _fixed(_log_uniform(1e-10, 1e-6)),
        "simulation.atol": _fixed(_log_uniform(1e-12, 1e-8)),
        "animation.frames": _fixed(st.integers(1, 8)),
        "animation.fps": _fixed(st.integers(1, 30)),
        "animation.fluid": _fixed(st.sampled_from(["none", "none", "none", "streamlines"])),
        "output": lambda draw, d, key: (
            _ABSENT if d.output is None else {"file": str(d.output) + ".gif"}
        ),
    },
    "optimize": {
        **_SWIMMER_OVERRIDES,
        "model.kind": _model_kind,
        "model.printed": _fixed(st.just(False)),
        "optimize": lambda draw, d, key: _optimize_table(draw),
    },
    "plan": {
        **_SWIMMER_OVERRIDES,
        "model.kind": _model_kind,
        "model.printed": _fixed(st.just(False)),
        "plan": lambda draw, d, key: _plan_table(draw),
    },
}


def _schema(command: str) -> Schema:
    if not isinstance(command, str) or command not in SCHEMAS:  # (a list is not hashable)
        raise _core.InputError(
            f"command={command!r}: only {', '.join(SCHEMAS)} read a configuration"
        )
    return SCHEMAS[command]


def cli_variants(command: str) -> list[dict[str, str]]:
    """Every combination of the variants of a command's configuration: one value of each tag
    (``{"swimmer.family": "radial", "gait.type": "samples"}``), for :func:`cli_configs`.

    Example
    -------
    >>> from swimrs.testing import cli_variants
    >>> len(cli_variants("simulate"))  # 2 swimmer families, 4 gait types
    8
    """
    tags = _schema(command).tags()
    return [dict(zip(tags, vs, strict=True)) for vs in itertools.product(*tags.values())]


def _set(d: _Draft, path: str, value: Any) -> None:
    *parents, name = path.split(".")
    table = d.get(".".join(parents)) if parents else d.cfg
    if value is _ABSENT:
        table.pop(name, None)
    else:
        table[name] = value


@st.composite
def _config(
    draw: Any, command: str, output: str | None, variants: dict[str, str] | None
) -> dict[str, Any]:
    schema = _schema(command)
    combos = cli_variants(command)
    if variants is None:
        chosen = draw(st.sampled_from(combos))
    elif isinstance(variants, dict) and variants in combos:
        chosen = dict(variants)
    else:
        raise _core.InputError(
            f"variants={variants!r} is not a combination of {command}'s variants {schema.tags()}"
        )
    d = _Draft(schema, chosen, output)
    overrides, tags = _OVERRIDES.get(command, {}), schema.tags()
    done: list[str] = []  # tables an override drew whole
    for e in schema.walk():
        parent = e.path.rpartition(".")[0]
        if (
            any(e.path.startswith(p + ".") for p in done)
            or (e.tag and chosen[e.tag] not in e.values)
            or not isinstance(d.get(parent) if parent else d.cfg, dict)
        ):
            continue
        if e.path in overrides:
            _set(d, e.path, overrides[e.path](draw, d, e.key))
            if isinstance(e.key.type, Table):
                done.append(e.path)
        elif e.path in tags:
            if e.key.default == chosen[e.path] and draw(st.booleans()):
                _set(d, e.path, _ABSENT)
        elif isinstance(e.key.type, Table):
            if d.get(e.path) is None and draw(st.booleans()):
                _set(d, e.path, {})
        elif not e.key.required:
            _set(d, e.path, _maybe(draw, _generic(e.key.type, e.path)))
    # an empty optional table is its default: leave it out as a user would
    for name, key in schema.root.keys.items():
        if not key.required and d.cfg.get(name) == {}:
            del d.cfg[name]
    schema.validate(d.cfg)  # a ConfigError here is a defect of the overrides
    return d.cfg


def cli_configs(
    command: str, output: str | None = None, variants: dict[str, str] | None = None
) -> st.SearchStrategy[dict[str, Any]]:
    """Valid configurations of a ``swimrs`` command, as dicts of TOML tables (write them with
    :func:`toml_text`), drawn from the command's schema (``swimrs.cli.SCHEMAS``).

    Every combination of the variants is drawn (:func:`cli_variants`: the swimmer family, the
    gait type), then every optional key is left out or drawn: strokes and scan boxes admissible
    with margin 0.5 (cheap solves), half a period to two, a scan of 1 to 200 states at depth
    1, tolerances, methods, solvers and model kinds where they apply. Each configuration
    passes ``SCHEMAS[command].validate`` and runs within a few seconds.

    Parameters
    ----------
    command : {"simulate", "scan", "animate", "optimize", "plan"}
        The commands that read a configuration.
    output : str, optional
        Set ``[output]`` (``dir`` for simulate, ``file`` for scan); by default the table is
        left out, so pass ``--out`` on the command line.
    variants : dict, optional
        Fix the combination of variants, one of :func:`cli_variants`; by default it is drawn.

    Example
    -------
    >>> import pathlib, tempfile
    >>> from swimrs import cli
    >>> from swimrs.testing import cli_configs, toml_text
    >>> cfg = cli_configs("simulate", variants={"swimmer.family": "conformal",
    ...                                         "gait.type": "samples"}).example()
    >>> cli.SCHEMAS["simulate"].validate(cfg)["gait"]["type"]
    'samples'
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (d / "sim.toml").write_text(toml_text(cfg))
    >>> cli.main(["simulate", str(d / "sim.toml"), "--out", str(d / "out")])  # doctest: +SKIP
    0
    """
    _schema(command)
    return _config(command, output, variants)


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise _core.InputError(f"cannot write {v!r} ({type(v).__name__}) as a TOML value")


def toml_text(config: dict[str, Any]) -> str:
    """A configuration of :func:`cli_configs` (tables of values) as TOML text.

    Example
    -------
    >>> from swimrs.testing import toml_text
    >>> print(toml_text({"scan": {"n": 10, "low": [0.0, 1.5]}}))
    [scan]
    n = 10
    low = [0.0, 1.5]
    <BLANKLINE>
    """
    if not isinstance(config, dict) or not all(isinstance(b, dict) for b in config.values()):
        raise _core.InputError(
            f"config must be a dict of tables (dicts), got {_arrays.describe(config)}"
        )
    lines = []
    for table, body in config.items():
        lines.append(f"[{table}]")
        lines += [f"{k} = {_toml_value(v)}" for k, v in body.items()]
        lines.append("")
    return "\n".join(lines)
