"""The configurations of the ``swimrs`` commands: one declarative schema per command in
:data:`SCHEMAS` (the types are :mod:`swimrs._schema`'s). A configuration is validated against its
schema before any work, every default filled in; the builders (:mod:`swimrs.cli.build`) and the
runners (:mod:`swimrs.cli.run`) take the validated table. :mod:`swimrs.testing` draws valid
configurations from the same schemas.

Example
-------
>>> from swimrs.cli.schemas import SCHEMAS
>>> cfg = SCHEMAS["simulate"].validate({"swimmer": {}, "gait": {}})
>>> cfg["swimmer"]["family"], cfg["gait"]["type"], cfg["simulation"]["method"]
('radial', 'circle', 'dopri5')
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _arrays
from .._schema import (
    Bool,
    Choice,
    ConfigError,
    Float,
    Int,
    Key,
    ListOf,
    Numbers,
    Schema,
    Table,
    Text,
    Tuple,
    show,
)

#: Output times a ``simulate`` configuration may ask for (100 per period: 10,000 periods, about
#: 100 MB of trajectory and a CSV of a million rows).
MAX_OUTPUT_TIMES = 1_000_000
#: States a ``scan`` configuration may ask for (each stores ``2 dim + 1`` numbers: 1.5 GB at
#: ``dim = 9``).
MAX_SCAN_STATES = 10_000_000

_POSITIVE = Float(0.0, lo_open=True)
#: A positive physical scale, in the library's range (swimrs._arrays.TINY..HUGE).
_SCALE = Float(_arrays.TINY, _arrays.HUGE)
#: A pose coordinate: bounded like every physical scale (1e308 broke the figures).
_POSE = Float(-_arrays.HUGE, _arrays.HUGE)


def _n_params(sc: dict[str, Any]) -> int:
    """Shape parameters of a validated ``[swimmer]`` table."""
    if sc["family"] == "conformal":
        return 2 * int(sc["m"])
    return 3 if sc["mason_burdick"] else len(sc["modes"])


def _radial_modes(raw: dict[str, Any], sc: dict[str, Any], path: str) -> None:
    if sc["family"] != "radial":
        return
    if sc["mason_burdick"] and sc["modes"] is not None:
        raise ConfigError(f"{path}.mason_burdick = true and {path}.modes conflict; give one")
    if not sc["mason_burdick"] and sc["modes"] is None:
        raise ConfigError(f"missing key {path}.modes (required with {path}.mason_burdick = false)")


def _swimmer_options(raw: dict[str, Any], sc: dict[str, Any], path: str) -> None:
    """The options the library refuses for a family, refused before any work."""
    rho = sc["fluid_density"]
    if 0 < rho < _arrays.TINY:
        raise ConfigError(f"{path}.fluid_density = {rho!r} must be 0 or at least 1e-100")
    family = sc["family"]
    only = {"spectral": "conformal", "star": "radial"}
    if sc["solver"] in only and only[sc["solver"]] != family:
        raise ConfigError(
            f'{path}.solver = "{sc["solver"]}" needs family = "{only[sc["solver"]]}" '
            f"(this swimmer is {family})"
        )
    if sc["body"] == "transported" and family != "conformal":
        raise ConfigError(f'{path}.body = "transported" exists for family = "conformal" only')


SWIMMER = Table(
    {
        "family": Key(Choice(("radial", "conformal")), "the shape family", "radial"),
        "mass": Key(_SCALE, "body mass M", 1.0),
        "fluid_density": Key(Float(0.0, _arrays.HUGE), "fluid density rho (0 or >= 1e-100)", 1.0),
        "body": Key(Choice(("paper", "transported")), "body model", "paper"),
        "solver": Key(Choice(("auto", "spectral", "star", "bie")), "exterior solver", "auto"),
    },
    tag="family",
    variants={
        "radial": {
            "mason_burdick": Key(
                Bool(),
                "the Mason-Burdick modes cos 2, cos 3, sin 3",
                lambda t: "modes" not in t,
                "true unless modes are given",
            ),
            "eps": Key(_SCALE, "amplitude scale eps", 0.1),
            "modes": Key(
                ListOf(Tuple((Choice(("cos", "sin")), Int(0, 512)))),
                'one ["cos", k] or ["sin", k] per shape parameter',
                None,
            ),
        },
        "conformal": {
            "m": Key(Int(1, 64), "complex coefficients (2 m shape parameters)", 2),
            "normalize_area": Key(Bool(), "hold the area fixed", False),
        },
    },
    checks=(_radial_modes, _swimmer_options),
)

_PLANE = Key(Numbers(Int(0), (2,)), "indices of the two shape parameters that move", [0, 1])
_PERIOD = Key(_POSITIVE, "period of the stroke", 2 * np.pi, "2 pi")
_CENTER = Key(Numbers(Float(), ("n",)), "centre, one entry per shape parameter", None, "0")
_PHASE = Key(Float(), "starting angle", 0.0)


def _gait_arrays(raw: dict[str, Any], g: dict[str, Any], path: str) -> None:
    if g["type"] == "fourier" and len({len(g["mean"]), len(g["cos"][0]), len(g["sin"][0])}) > 1:
        raise ConfigError(
            f"{path}.mean, {path}.cos and {path}.sin need one column per shape parameter, got "
            f"{len(g['mean'])}, {len(g['cos'][0])} and {len(g['sin'][0])}"
        )
    if g["type"] == "samples" and len(g["s"]) != len(g["t"]):
        raise ConfigError(
            f"{path}.s needs one row per time: {path}.t has {len(g['t'])}, {path}.s {len(g['s'])}"
        )


GAIT = Table(
    {
        "type": Key(
            Choice(("circle", "ellipse", "fourier", "samples")), "the kind of stroke", "circle"
        )
    },
    tag="type",
    variants={
        "circle": {
            "plane": _PLANE,
            "radius": Key(_POSITIVE, "radius", 1.0),
            "period": _PERIOD,
            "center": _CENTER,
            "phase": _PHASE,
        },
        "ellipse": {
            "plane": _PLANE,
            "radii": Key(Numbers(_POSITIVE, (2,)), "semi-axes", example=[1.0, 0.5]),
            "period": _PERIOD,
            "center": _CENTER,
            "phase": _PHASE,
        },
        "fourier": {
            "period": _PERIOD,
            "mean": Key(Numbers(Float(), ("n",)), "mean shape", example=[0.0, 0.0, 0.0]),
            "cos": Key(
                Numbers(Float(), ("h", "n")), "cosine rows, one per harmonic", example=[[1, 0, 0]]
            ),
            "sin": Key(
                Numbers(Float(), ("h", "n")), "sine rows, one per harmonic", example=[[0, 1, 0]]
            ),
        },
        "samples": {
            "t": Key(Numbers(Float(), ("k",)), "increasing times", example=[0.0, 1.0, 2.0]),
            "s": Key(
                Numbers(Float(), ("k", "n")),
                "the shape at each time, one row per time",
                example=[[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0, 0.5, 0.0]],
            ),
            "kind": Key(Choice(("cubic", "periodic", "linear")), "interpolation", "cubic"),
        },
    },
    checks=(_gait_arrays,),
)

SIMULATION = Table(
    {
        "t_end": Key(_POSITIVE, "final time", None, "the gait's period, or 1 without one"),
        "impulse": Key(Numbers(Float(), (3,)), "initial impulse (p1, p2, p3)", [0.0, 0.0, 0.0]),
        "pose": Key(Numbers(_POSE, (3,)), "initial (d1, d2, theta)", [0.0, 0.0, 0.0]),
        "rtol": Key(Float(0.0, 1.0, lo_open=True, hi_open=True), "relative tolerance", 1e-10),
        "atol": Key(_POSITIVE, "absolute tolerance", 1e-12),
        "method": Key(Choice(("dopri5", "dop853", "rk4")), "integrator", "dopri5"),
    }
)


def _gait_period(g: dict[str, Any]) -> float | None:
    if g["type"] != "samples":
        return float(g["period"])
    return float(g["t"][-1] - g["t"][0]) if g["kind"] == "periodic" else None


def _simulate_sizes(raw: dict[str, Any], cfg: dict[str, Any], path: str) -> None:
    n, g = _n_params(cfg["swimmer"]), cfg["gait"]
    plane = g.get("plane")
    if plane is not None and (max(plane) >= n or plane[0] == plane[1]):
        raise ConfigError(
            f"gait.plane = {show(plane)} must be two different indices in 0..{n - 1} "
            f"(the swimmer has {n} shape parameters)"
        )
    for key in ("center", "mean", "cos", "sin", "s"):
        v = g.get(key)
        got = None if v is None else len(v[0]) if isinstance(v[0], list) else len(v)
        if got is not None and got != n:
            raise ConfigError(
                f"gait.{key} has {got} entries per shape; the swimmer has {n} shape parameters"
            )
    period, t_end = _gait_period(g), cfg["simulation"]["t_end"]
    if period and t_end is not None and 100 * t_end / period > MAX_OUTPUT_TIMES:
        raise ConfigError(
            f"simulation.t_end = {show(t_end)} asks for {100 * t_end / period:.3g} output times "
            f"(100 per period of {period:.6g}); the limit is {MAX_OUTPUT_TIMES} "
            f"(t_end <= {MAX_OUTPUT_TIMES // 100} periods)"
        )


def _model_kind(raw: dict[str, Any], cfg: dict[str, Any], path: str) -> None:
    """``[model]`` against ``[swimmer]`` (scan, optimize, plan)."""
    kind, sc = cfg["model"]["kind"], cfg["swimmer"]
    if cfg["model"]["printed"] and kind != "closed_form":
        raise ConfigError('model.printed = true applies to model.kind = "closed_form" only')
    if kind == "closed_form":
        if sc["family"] != "radial":
            raise ConfigError(
                'model.kind = "closed_form" is the radial family; swimmer.family = "conformal"'
            )
        for key in ("body", "solver"):
            if key in raw.get("swimmer", {}):
                raise ConfigError(f'swimmer.{key} does not apply to model.kind = "closed_form"')
        if cfg["model"]["printed"] and not sc["mason_burdick"]:
            raise ConfigError("model.printed = true exists for the Mason-Burdick modes only")


def _scan_model(raw: dict[str, Any], cfg: dict[str, Any], path: str) -> None:
    _model_kind(raw, cfg, path)
    n, scan = _n_params(cfg["swimmer"]), cfg["scan"]
    names = ["d1", "d2", "theta"] + (["p1", "p2", "p3"] if scan["impulse"] == "free" else [])
    names += [f"s{k + 1}" for k in range(n)]
    for key in ("low", "high"):
        if scan[key] is not None and len(scan[key]) != len(names):
            raise ConfigError(
                f"scan.{key} has {len(scan[key])} entries; the state ({', '.join(names)}) has "
                f"{len(names)}"
            )
    lo, hi = scan_box(scan, len(names))
    bad = np.flatnonzero(lo > hi)
    if bad.size:
        k = int(bad[0])
        raise ConfigError(f"scan.low[{k}] = {lo[k]:g} > scan.high[{k}] = {hi[k]:g}")


def scan_box(scan: dict[str, Any], dim: int) -> tuple[np.ndarray, np.ndarray]:
    """The corners ``(low, high)`` (each ``(dim,)`` float64) of the box of a validated ``[scan]``
    table; a missing side is 1 in every coordinate (pi for theta) with its sign.

    Example
    -------
    >>> from swimrs.cli.schemas import scan_box
    >>> low, high = scan_box({"low": None, "high": [1.0, 2.0, 3.0, 4.0]}, 4)
    >>> low.tolist(), high.tolist()
    ([-1.0, -1.0, -3.141592653589793, -1.0], [1.0, 2.0, 3.0, 4.0])
    """
    sides = []
    for key, sign in (("low", -1.0), ("high", 1.0)):
        if scan[key] is None:
            side = np.full(dim, sign)
            side[2] = sign * np.pi
        else:
            side = np.array(scan[key], dtype=float)
        sides.append(side)
    return sides[0], sides[1]


MODEL = Table(
    {
        "kind": Key(
            Choice(("swimmer", "closed_form")),
            "the full model of [swimmer] or the paper's closed form",
            "swimmer",
        ),
        "printed": Key(Bool(), "closed form: the fields as printed", False),
    }
)


def _design_model(raw: dict[str, Any], cfg: dict[str, Any], path: str) -> None:
    _model_kind(raw, cfg, path)
    if cfg["model"]["printed"]:
        raise ConfigError("model.printed = true has no connection to optimise or plan on")


def _plan_sizes(raw: dict[str, Any], cfg: dict[str, Any], path: str) -> None:
    _design_model(raw, cfg, path)
    n, rest = _n_params(cfg["swimmer"]), cfg["plan"]["rest_shape"]
    if rest is not None and len(rest) != n:
        raise ConfigError(
            f"plan.rest_shape has {len(rest)} entries; the swimmer has {n} shape parameters"
        )


_MARGIN = Key(Float(0.0, 1.0, lo_open=True, hi_open=True), "admissibility margin", 0.1)
_IMPULSE = Key(Numbers(Float(), (3,)), "initial impulse (p1, p2, p3)", [0.0, 0.0, 0.0])

OPTIMIZE = Table(
    {
        "direction": Key(Choice(("x", "y", "theta")), "the net motion to maximise", "x"),
        "weights": Key(
            Numbers(Float(), (3,)), "weights on (dx, dy, dtheta), instead of direction", None
        ),
        "cost": Key(
            Choice(("euclidean_length", "metric_length", "energy")),
            "cost per period (metric costs: conformal family)",
            "euclidean_length",
        ),
        "order": Key(Int(1, 16), "harmonics of the stroke", 4),
        "period": _PERIOD,
        "impulse": _IMPULSE,
        "n_starts": Key(Int(1, 1000), "random starts (the best is kept)", 1),
        "margin": _MARGIN,
        "seed": Key(Int(0, 2**63 - 1), "seed of the random starts", 0),
        "maxiter": Key(Int(1, 100_000), "SLSQP iterations per order and start", 200),
    }
)

PLAN = Table(
    {
        "target": Key(
            Numbers(_POSE, (3,)), "the pose (d1, d2, theta) to reach", example=[0.01, 0.0, 0.0]
        ),
        "start": Key(Numbers(_POSE, (3,)), "the pose at t = 0", [0.0, 0.0, 0.0]),
        "impulse": _IMPULSE,
        "t_end": Key(Float(1e-6, 1e6), "duration", 2 * np.pi, "2 pi"),
        "rest_shape": Key(Numbers(Float(), ("n",)), "s(0) = s(t_end)", None, "0"),
        "cost": Key(
            Choice(("auto", "energy", "euclidean_energy")),
            'the cost minimised ("auto": energy where the model has it)',
            "auto",
        ),
        "order": Key(Int(1, 16), "harmonics of the stroke", 4),
        "margin": _MARGIN,
        "optimize": Key(Bool(), "minimise the cost (else: reach the target only)", True),
        "final_impulse": Key(
            Numbers(Float(), (3,)), "impulse required at t_end (checked against conservation)", None
        ),
    }
)


#: One schema per command; ``SCHEMAS[cmd].validate(cfg)`` checks a parsed configuration and fills
#: in the defaults, ``SCHEMAS[cmd].example()`` is a minimal valid one.
SCHEMAS: dict[str, Schema] = {
    "simulate": Schema(
        "simulate",
        Table(
            {
                "swimmer": Key(SWIMMER, "the swimmer: shape family and constants"),
                "gait": Key(GAIT, "the stroke"),
                "simulation": Key(SIMULATION, "the run", {}),
                "output": Key(
                    Table({"dir": Key(Text(), "folder for the results", "swimrs-out")}),
                    "where the results go (--out overrides)",
                    {},
                ),
            },
            checks=(_simulate_sizes,),
        ),
        "a swimmer, a stroke, a run: examples/config.toml",
    ),
    "scan": Schema(
        "scan",
        Table(
            {
                "model": Key(MODEL, "the model scanned"),
                "swimmer": Key(SWIMMER, "the swimmer (closed form: mass, fluid_density, eps)", {}),
                "scan": Key(
                    Table(
                        {
                            "n": Key(Int(1, MAX_SCAN_STATES), "number of states", 100_000),
                            "impulse": Key(
                                Choice(("zero", "free")),
                                '"zero": state (d, theta, s); "free": (d, theta, p, s)',
                                "zero",
                            ),
                            "depth": Key(Int(1, 7), "brackets of up to depth + 1 fields", 1),
                            "algebra": Key(
                                Choice(("strong", "controls")),
                                "with the drift or the controls only",
                                "strong",
                            ),
                            "seed": Key(Int(0, 2**64 - 1), "seed of the sampled states", 0),
                            "tol": Key(
                                Float(0.0, 1.0, lo_open=True, hi_open=True),
                                "relative rank tolerance",
                                None,
                                "swimrs.control's",
                            ),
                            "low": Key(
                                Numbers(Float(), ("dim",)),
                                "lower corner of the box",
                                None,
                                "-1 (theta: -pi)",
                            ),
                            "high": Key(
                                Numbers(Float(), ("dim",)),
                                "upper corner of the box",
                                None,
                                "1 (theta: pi)",
                            ),
                        }
                    ),
                    "the sampled states",
                ),
                "output": Key(
                    Table({"file": Key(Text(), "the .npz (and .json) to write", "scan.npz")}),
                    "where the results go (--out overrides)",
                    {},
                ),
            },
            checks=(_scan_model,),
        ),
        "a Monte Carlo Lie-bracket rank scan: examples/scan.toml",
    ),
    "animate": Schema(
        "animate",
        Table(
            {
                "swimmer": Key(SWIMMER, "the swimmer: shape family and constants"),
                "gait": Key(GAIT, "the stroke"),
                "simulation": Key(SIMULATION, "the run", {}),
                "animation": Key(
                    Table(
                        {
                            "frames": Key(Int(1, 10_000), "frames of the animation", 60),
                            "fps": Key(Int(1, 100), "frames per second", 20),
                            "fluid": Key(
                                Choice(("none", "streamlines", "pressure", "speed")),
                                "the fluid around the body (swimrs.fluid)",
                                "none",
                            ),
                        }
                    ),
                    "the animation",
                    {},
                ),
                "output": Key(
                    Table({"file": Key(Text(), "the .gif (or .mp4, with ffmpeg)", "swim.gif")}),
                    "where the animation goes (--out overrides)",
                    {},
                ),
            },
            checks=(_simulate_sizes,),
        ),
        "a swimmer, a stroke, a run, animated: examples/animate.toml",
    ),
    "optimize": Schema(
        "optimize",
        Table(
            {
                "model": Key(MODEL, "the model", {}),
                "swimmer": Key(SWIMMER, "the swimmer (closed form: mass, fluid_density, eps)", {}),
                "optimize": Key(OPTIMIZE, "the optimal gait sought", {}),
                "output": Key(
                    Table({"dir": Key(Text(), "folder for the results", "swimrs-optimize")}),
                    "where the results go (--out overrides)",
                    {},
                ),
            },
            checks=(_design_model,),
        ),
        "the most efficient Fourier stroke: examples/optimize.toml",
    ),
    "plan": Schema(
        "plan",
        Table(
            {
                "model": Key(MODEL, "the model", {}),
                "swimmer": Key(SWIMMER, "the swimmer (closed form: mass, fluid_density, eps)", {}),
                "plan": Key(PLAN, "the motion planned"),
                "output": Key(
                    Table({"dir": Key(Text(), "folder for the results", "swimrs-plan")}),
                    "where the results go (--out overrides)",
                    {},
                ),
            },
            checks=(_plan_sizes,),
        ),
        "a stroke from rest to rest that reaches a target pose: examples/plan.toml",
    ),
}
