"""Command line: ``swimrs demo`` (the main job), ``swimrs simulate CONFIG.toml``,
``swimrs scan CONFIG.toml`` (Monte Carlo rank scan), ``swimrs animate CONFIG.toml``,
``swimrs optimize CONFIG.toml`` (optimal gait), ``swimrs plan CONFIG.toml`` (point-to-point
motion) and ``swimrs paper-report``.

Each configuration command has one declarative schema in :data:`SCHEMAS` (see
:mod:`swimrs._schema`); a configuration is validated against it before any work, and the readers
below take the validated table, every default filled in."""

from __future__ import annotations

import argparse
import shutil
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from . import __version__, _arrays, gaits
from ._core import InputError, SwimrsError
from ._progress import progress_bar
from ._schema import (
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
from .shapes import ConformalShape, RadialShape, Shape
from .swimmer import Swimmer
from .trajectory import Trajectory

EXIT_STATUS = """exit status:
  0    success
  2    a bad command line or configuration, or an error swimrs raised during the run: one
       line "swimrs: error: ..." on standard error, and no output file or folder is left
  130  interrupted (Ctrl-C); what the run had written is removed
A traceback (any other status) is a bug in swimrs: please report it."""


#: The embedded default of ``swimrs demo``: the Mason–Burdick swimmer of the paper.
DEMO_CONFIG: dict[str, Any] = {
    "eps": 0.1,
    "mass": 1.0,
    "fluid_density": 1.0,
    "shapes": [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.5, -0.5, 1.0)],
    "strokes": [((0, 1), 1.0), ((1, 2), 1.0)],
    "period": 2 * np.pi,
    "periods": 2,
    "impulses": [(0.0, 0.0, 0.0), (0.5, 0.0, 0.05)],
    "rtol": 1e-10,
}


def _matrix(name: str, a: np.ndarray) -> str:
    rows = [" ".join(f"{v: .6e}" for v in row) for row in np.atleast_2d(a)]
    pad = " " * (len(name) + 3)
    return f"{name} = " + f"\n{pad}".join(rows)


def _savefig(fig: Any, path: Path) -> None:
    fig.savefig(path, dpi=110, bbox_inches="tight")
    import matplotlib.pyplot as plt

    plt.close(fig)


def demo(out: str = "swimrs-demo", quiet: bool = False) -> int:
    """Mass matrices and connection, then circular strokes of the Mason–Burdick swimmer with
    zero and non-zero initial impulse, full model against the paper's closed-form model; a table
    of net motion per stroke and PNG figures in ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    from . import paper, plotting

    cfg = DEMO_CONFIG
    shape = RadialShape.mason_burdick(cfg["eps"])
    sw = Swimmer(shape, mass=cfg["mass"], fluid_density=cfg["fluid_density"])
    print(
        f"swimrs {__version__}: Mason-Burdick swimmer, eps={cfg['eps']}, M={cfg['mass']}, "
        f"rho={cfg['fluid_density']} (solver={sw.solver}, tolerance {sw.solver_tol:.0e})"
    )
    for s in cfg["shapes"]:
        mr, n, _ = sw.mass_matrices(s)
        a = sw.connection(s)
        info = sw.solver_info(s)
        print(
            f"\ns = {s}  (area {shape.area(s):.6f}, min F {shape.min_radius(s):.4f}; "
            f"{info['method']} N={info['n']}, estimated error {info['estimate']:.1e})"
        )
        print(_matrix("M_r", mr))
        print(_matrix("N  ", n))
        print(_matrix("A  ", a))

    models = {
        "full": sw,
        "closed-form": paper.ClosedFormModel(cfg["mass"], cfg["fluid_density"], cfg["eps"]),
        "printed": paper.ClosedFormModel(
            cfg["mass"], cfg["fluid_density"], cfg["eps"], printed=True
        ),
    }
    outdir = Path(out)
    outdir.mkdir(parents=True, exist_ok=True)
    T = cfg["period"]
    rows = []
    runs: dict[tuple[Any, Any, str], Trajectory] = {}
    jobs = [
        (pl, r, p, name) for pl, r in cfg["strokes"] for p in cfg["impulses"] for name in models
    ]
    print(f"\nsimulating {len(jobs)} strokes ({cfg['periods']} periods each, rtol {cfg['rtol']})")
    for k, (plane, radius, imp, name) in enumerate(jobs, 1):
        g = gaits.Circle(plane, radius, T, 3)
        tr = models[name].simulate(g, cfg["periods"] * T, impulse=imp, rtol=cfg["rtol"])
        net = tr.net_motion()[0]
        rows.append((plane, imp, name, net, tr.invariant_drift()))
        runs[(plane, imp, name)] = tr
        if not quiet:
            print(f"  [{k}/{len(jobs)}] {name:11s} plane s{plane[0] + 1}-s{plane[1] + 1} p0={imp}")
    print("\nnet motion over the first stroke, body frame at its start")
    head = f"{'stroke':8s} {'impulse p0':18s} {'model':11s} {'dx':>13s} {'dy':>13s} {'dtheta':>13s}"
    print(head + f" {'invariant drift':>16s}")
    for plane, imp, name, net, d in rows:
        lab = f"s{plane[0] + 1}-s{plane[1] + 1}"
        drift = max(d.values())
        print(
            f"{lab:8s} {str(imp):18s} {name:11s} {net[0]:13.6e} {net[1]:13.6e} {net[2]:13.6e} "
            f"{drift:16.2e}"
        )
    print(
        "\n'printed' keeps the paper's fields as printed; their impulse rows contradict the"
        "\nequations of motion, so its invariants drift (see swimrs.paper)."
    )

    for (plane, imp, name), tr in runs.items():
        if name != "full":
            continue
        pl = f"s{plane[0] + 1}s{plane[1] + 1}"
        tag = f"{pl}_{'p0' if not any(imp) else 'p'}"
        title = f"stroke in (s{plane[0] + 1}, s{plane[1] + 1}), p(0) = {imp}"
        _savefig(plotting.plot_path(tr, shape, title=title), outdir / f"path_{tag}.png")
        if not any(imp):  # the stroke in shape space is the same whatever the impulse
            _savefig(plotting.plot_stroke(tr, plane), outdir / f"stroke_{pl}.png")
        else:
            _savefig(plotting.plot_invariants(tr), outdir / f"invariants_{tag}.png")
            compare = {m: runs[(plane, imp, m)] for m in models}
            _savefig(plotting.plot_invariant_drift(compare), outdir / f"drift_models_{tag}.png")
    stroke = gaits.Circle((0, 1), 1.0, T, 3)
    fig = plotting.plot_curvature_map(sw, (0.0, 0.0, 0.0), (0, 1), extent=1.5, n=61, gait=stroke)
    _savefig(fig, outdir / "curvature_s1s2.png")

    from . import control

    cf = paper.ClosedFormModel(cfg["mass"], cfg["fluid_density"], cfg["eps"])
    q = np.array([0.1, -0.2, 0.4, 0.5, 0.2, -0.3, 0.3, 0.1, -0.2])
    print("\nControllability (swimrs.control; `swimrs paper-report` checks the paper's claims):")
    for label, model in (("full", sw), ("closed form", cf)):
        r0 = control.lie_rank(model, np.r_[q[:3], q[6:]], depth=1, impulse="zero")
        r1 = control.lie_rank(model, q, depth=2, impulse="free")
        kept = ", ".join(r1.conserved) or "none found"
        print(
            f"  {label:11s} p = 0: rank {r0.rank}/{r0.dim};  p != 0: rank {r1.rank}/{r1.dim} "
            f"(conserved: {kept})"
        )
    fig = plotting.plot_rank_map(
        [cf, sw],
        (0.0, 0.0, 0.3, 0.5, 0.0, 0.0),
        extent=5.0,
        n=61,
        labels=["closed form (derived), p = 0", "full model, p = 0"],
    )
    _savefig(fig, outdir / "rank_map_s2s3.png")
    _demo_design(sw, cf, outdir)
    _demo_fluid(sw, outdir, T)
    print(f"figures written to {outdir}/")
    return 0


def _demo_design(sw: Swimmer, cf: Any, outdir: Path) -> None:
    """The demo's design part: the closed form's optimal gait (and what it does on the full
    model), and a planned motion of the full model with initial impulse."""
    from . import design, plotting

    print("\nDesign (swimrs.design):")
    opt = design.optimize_gait(cf, "x", order=2, margin=0.3, maxiter=100)
    eta_full = float(sw.holonomy(opt.gait)[0]) / opt.cost
    print(
        f"  optimal 2nd-order gait of the closed form along x: efficiency {opt.efficiency:.6f} "
        f"(dx {opt.net[0]:.4e} per length {opt.cost:.4f}); the same stroke on the full model: "
        f"{eta_full:.6f}"
    )
    _savefig(opt.plot(cf), outdir / "gait_optimum_closed_form.png")
    imp = (0.2, 0.1, 0.05)
    n = sw.n_params
    hold = gaits.Fourier(2 * np.pi, np.zeros(n), np.zeros((1, n)), np.zeros((1, n)))
    drift = sw.simulate(hold, 2 * np.pi, impulse=imp, rtol=1e-12, atol=1e-14).pose[-1]
    target = drift + np.array([0.01, -0.005, 0.01])
    p = design.plan(sw, target, impulse=imp, order=2, optimize=False)
    print(
        f"  plan, full model, p(0) = {imp}: the drift alone reaches "
        f"({drift[0]:.4f}, {drift[1]:.4f}, {drift[2]:.4f}); target offset by "
        f"(0.01, -0.005, 0.01) reached with final pose error {p.error:.1e} (re-simulated)"
    )
    _savefig(plotting.plot_plan(p, sw.shape), outdir / "plan_full.png")
    p.trajectory.animate(outdir / "plan_full.gif", sw.shape, frames=40, fps=15)


def _demo_fluid(sw: Swimmer, outdir: Path, period: float) -> None:
    """The demo's fluid part: the flow around the swimmer, the forces from the pressure beside
    the body's momentum rate, and an animation with the pressure field."""
    from . import fluid, plotting

    imp = (0.2, 0.1, 0.05)
    g = gaits.Circle((0, 1), 1.0, period, 3)
    tr = sw.simulate(
        g, period, impulse=imp, rtol=1e-12, atol=1e-14, t_eval=np.linspace(0, period, 31)
    )
    force = fluid.hydrodynamic_force(sw, tr, tr.t)
    rate = fluid.body_momentum_rate(sw, tr, tr.t)
    rel = float(np.abs(force - rate).max() / np.abs(rate).max())
    print(
        f"\nFluid (swimrs.fluid): stroke s1-s2, p(0) = {imp}: pressure force and torque vs the "
        f"body's momentum rate over one stroke, max relative difference {rel:.1e}"
    )
    _savefig(plotting.plot_flow(sw, tr, float(tr.t[7])), outdir / "flow_pressure.png")
    _savefig(plotting.plot_forces(sw, tr), outdir / "forces_full.png")
    tr.animate(outdir / "swim_pressure.gif", frames=24, fps=12, fluid="pressure", model=sw)


# --- the configurations: one schema per command ------------------------------------------
#: Output times a ``simulate`` configuration may ask for (100 per period: 10,000 periods, about
#: 100 MB of trajectory and a CSV of a million rows).
MAX_OUTPUT_TIMES = 1_000_000
#: States a ``scan`` configuration may ask for (each stores ``2 dim + 1`` numbers: 1.5 GB at
#: ``dim = 9``).
MAX_SCAN_STATES = 10_000_000

_POSITIVE = Float(0.0, lo_open=True)
#: A positive physical scale, in the library's range (swimrs._arrays.TINY..HUGE).
_SCALE = Float(_arrays.TINY, _arrays.HUGE)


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
        "pose": Key(Numbers(Float(), (3,)), "initial (d1, d2, theta)", [0.0, 0.0, 0.0]),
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
    lo, hi = _box(scan, len(names))
    bad = np.flatnonzero(lo > hi)
    if bad.size:
        k = int(bad[0])
        raise ConfigError(f"scan.low[{k}] = {lo[k]:g} > scan.high[{k}] = {hi[k]:g}")


def _box(scan: dict[str, Any], dim: int) -> tuple[np.ndarray, np.ndarray]:
    """The scan box; a missing side is 1 in every coordinate (pi for theta) with its sign."""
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
            Numbers(Float(), (3,)), "the pose (d1, d2, theta) to reach", example=[0.01, 0.0, 0.0]
        ),
        "start": Key(Numbers(Float(), (3,)), "the pose at t = 0", [0.0, 0.0, 0.0]),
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
                "model": Key(
                    Table(
                        {
                            "kind": Key(
                                Choice(("swimmer", "closed_form")),
                                "the full model of [swimmer] or the paper's closed form",
                                "swimmer",
                            ),
                            "printed": Key(Bool(), "closed form: the fields as printed", False),
                        }
                    ),
                    "the model scanned",
                ),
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
        "a swimmer, a stroke, a run, animated: examples/config.toml plus [animation]",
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


# --- running them --------------------------------------------------------------------------
def _shape_from(sc: dict[str, Any]) -> Shape:
    if sc["family"] == "conformal":
        return ConformalShape(sc["m"], sc["normalize_area"])
    if sc["mason_burdick"]:
        return RadialShape.mason_burdick(sc["eps"])
    return RadialShape([tuple(m) for m in sc["modes"]], sc["eps"])


def _swimmer_from(sc: dict[str, Any]) -> Swimmer:
    return Swimmer(
        _shape_from(sc),
        mass=sc["mass"],
        fluid_density=sc["fluid_density"],
        body=sc["body"],
        solver=sc["solver"],
    )


def _gait_from(gc: dict[str, Any], n: int) -> gaits.Gait:
    kind = gc["type"]
    if kind == "circle":
        return gaits.Circle(gc["plane"], gc["radius"], gc["period"], n, gc["center"], gc["phase"])
    if kind == "ellipse":
        return gaits.Ellipse(gc["plane"], gc["radii"], gc["period"], n, gc["center"], gc["phase"])
    if kind == "fourier":
        return gaits.Fourier(gc["period"], gc["mean"], gc["cos"], gc["sin"])
    return gaits.Samples(gc["t"], gc["s"], gc["kind"])


@contextmanager
def _blame(path: str, table: str) -> Iterator[None]:
    """Library input errors while building from the configuration name the file and table."""
    try:
        yield
    except ConfigError:
        raise
    except InputError as e:
        raise ConfigError(f"{path}: [{table}] {e}") from e


def _check_folder(folder: Path) -> None:
    """Refuses, before any work, an output folder that a file blocks."""
    for q in (folder, *folder.parents):
        if q.exists():
            if not q.is_dir():
                raise ConfigError(f"cannot create the output folder {folder}: {q} is a file")
            return


@contextmanager
def _writing(folder: Path, files: Sequence[Path]) -> Iterator[None]:
    """Creates ``folder``; if writing fails, removes what this run created (the folders, or else
    the ``files`` that did not exist before) and reports an ``OSError`` as a swimrs error."""
    missing = [q for q in (folder, *folder.parents) if not q.exists()]
    new = [f for f in files if not f.exists()]
    try:
        folder.mkdir(parents=True, exist_ok=True)
        yield
    except BaseException as e:
        if missing:
            shutil.rmtree(missing[-1], ignore_errors=True)
        for f in new:
            f.unlink(missing_ok=True)
        if isinstance(e, OSError):
            raise SwimrsError(f"cannot write the output in {folder}: {e}") from e
        raise


def _simulated(cfg: dict[str, Any], path: str) -> tuple[Swimmer, gaits.Gait, Trajectory]:
    """The swimmer, the gait and the run of a validated ``simulate`` (or ``animate``)
    configuration."""
    with _blame(path, "swimmer"):
        sw = _swimmer_from(cfg["swimmer"])
    with _blame(path, "gait"):
        g = _gait_from(cfg["gait"], sw.n_params)
    sim = cfg["simulation"]
    with _blame(path, "simulation"):
        tr = sw.simulate(
            g,
            sim["t_end"] if sim["t_end"] is not None else g.period or 1.0,
            impulse=sim["impulse"],
            pose=sim["pose"],
            rtol=sim["rtol"],
            atol=sim["atol"],
            method=sim["method"],
        )
    return sw, g, tr


def run_config(path: str, out: str | None = None) -> Trajectory:
    """Run ``swimrs simulate`` on a TOML configuration (see ``examples/config.toml`` and
    ``SCHEMAS["simulate"]``): writes ``trajectory.npz``, ``.csv``, ``path.png`` and
    ``invariants.png`` in the output folder, which exists only if the run succeeds."""
    cfg = SCHEMAS["simulate"].load(path)
    outdir = Path(out or cfg["output"]["dir"])
    _check_folder(outdir)
    sw, g, tr = _simulated(cfg, path)
    import matplotlib

    matplotlib.use("Agg")
    from . import plotting

    names = ("trajectory.npz", "trajectory.csv", "path.png", "invariants.png")
    with _writing(outdir, [outdir / f for f in names]):
        tr.save(outdir / "trajectory.npz")
        tr.to_csv(outdir / "trajectory.csv")
        _savefig(plotting.plot_path(tr, sw.shape), outdir / "path.png")
        _savefig(plotting.plot_invariants(tr), outdir / "invariants.png")
    print(f"{len(tr)} output times, {tr.stats['steps']} steps; written to {outdir}/")
    if g.period and tr.t[-1] >= g.period:
        for k, net in enumerate(tr.net_motion()):
            print(f"period {k}: dx={net[0]:.6e} dy={net[1]:.6e} dtheta={net[2]:.6e}")
    return tr


def _model_from(cfg: dict[str, Any], path: str) -> Any:
    """The model of a validated configuration with a ``[model]`` table (scan, optimize, plan);
    a library error names the file and the table that set it."""
    sc = cfg["swimmer"]
    if cfg["model"]["kind"] != "closed_form":
        with _blame(path, "swimmer"):
            return _swimmer_from(sc)
    from .paper import MASON_BURDICK, ClosedFormModel

    modes = MASON_BURDICK if sc["mason_burdick"] else [tuple(m) for m in sc["modes"]]
    with _blame(path, "model"):
        return ClosedFormModel(
            sc["mass"], sc["fluid_density"], sc["eps"], modes, printed=cfg["model"]["printed"]
        )


def run_scan(path: str, out: str | None = None) -> Any:
    """Run ``swimrs scan`` on a TOML configuration (see ``examples/scan.toml`` and
    ``SCHEMAS["scan"]``): writes the states, ranks and singular values (``.npz``) and a JSON
    summary, which exist only if the run succeeds."""
    cfg = SCHEMAS["scan"].load(path)
    target = out or cfg["output"]["file"]
    base = target[:-4] if target.endswith(".npz") else target
    _check_folder(Path(target).parent)
    from . import control

    model = _model_from(cfg, path)
    sc = cfg["scan"]
    dim = model.n_params + (6 if sc["impulse"] == "free" else 3)
    low, high = _box(sc, dim)
    with _blame(path, "scan"):
        res = control.rank_scan(
            model,
            sc["n"],
            low,
            high,
            depth=sc["depth"],
            impulse=sc["impulse"],
            seed=sc["seed"],
            tol=sc["tol"],
            algebra=sc["algebra"],
            progress=None,
        )
    with _writing(Path(target).parent, [Path(base + ".npz"), Path(base + ".json")]):
        res.save(target)
    summary = res.summary()
    print(
        f"{summary['n']} states, dim {dim}, depth {res.depth} ({res.impulse} impulse, "
        f"{res.algebra} algebra): rank histogram {summary['rank_histogram']}"
    )
    print(f"sigma_min/sigma_max quantiles: {summary['ratio_quantiles']}")
    print(f"written to {base}.npz and {base}.json")
    return res


def _gait_json(g: gaits.Fourier) -> dict[str, Any]:
    return {
        "period": g.period,
        "mean": g.mean.tolist(),
        "cos": g.cos.tolist(),
        "sin": g.sin.tolist(),
    }


def _write_json(path: Path, data: dict[str, Any]) -> None:
    import json

    from . import _files

    def write(fh: Any) -> None:
        fh.write(json.dumps(data, indent=2).encode())

    _files.write_atomic(path, write)


def run_animate(path: str, out: str | None = None) -> Path:
    """Run ``swimrs animate`` on a TOML configuration (``SCHEMAS["animate"]``: the keys of
    ``simulate`` and an ``[animation]`` table): simulates and writes the animation (GIF with
    Pillow, or MP4 with ffmpeg), which exists only if the run succeeds."""
    cfg = SCHEMAS["animate"].load(path)
    target = Path(out or cfg["output"]["file"])
    _check_folder(target.parent)
    with _blame(path, "output"):
        if target.suffix.lower() not in (".gif", ".mp4"):
            raise InputError(f"output.file = {str(target)!r} must end in .gif or .mp4")
    sw, _, tr = _simulated(cfg, path)
    import matplotlib

    matplotlib.use("Agg")
    an = cfg["animation"]
    with _writing(target.parent, [target]), _blame(path, "animation"):
        fl = None if an["fluid"] == "none" else an["fluid"]
        tr.animate(target, sw.shape, frames=an["frames"], fps=an["fps"], fluid=fl, model=sw)
    print(f"{min(an['frames'], len(tr))} frames written to {target}")
    return target


def run_optimize(path: str, out: str | None = None) -> Any:
    """Run ``swimrs optimize`` on a TOML configuration (see ``examples/optimize.toml`` and
    ``SCHEMAS["optimize"]``): writes ``optimum.json`` (the gait's coefficients, efficiency, net
    motion, cost, history), ``gait_optimum.png`` (the loop over the curvature map) and
    ``path.png`` (two periods of the optimal stroke), which exist only if the run succeeds."""
    from . import design

    cfg = SCHEMAS["optimize"].load(path)
    outdir = Path(out or cfg["output"]["dir"])
    _check_folder(outdir)
    model = _model_from(cfg, path)
    oc = cfg["optimize"]
    direction = oc["weights"] if oc["weights"] is not None else oc["direction"]
    with _blame(path, "optimize"):
        opt = design.optimize_gait(
            model,
            direction,
            cost=oc["cost"],
            order=oc["order"],
            period=oc["period"],
            impulse=oc["impulse"],
            n_starts=oc["n_starts"],
            margin=oc["margin"],
            seed=oc["seed"],
            maxiter=oc["maxiter"],
        )
    tr = model.simulate(opt.gait, 2 * opt.gait.period, impulse=oc["impulse"], rtol=1e-12)
    import matplotlib

    matplotlib.use("Agg")
    from . import plotting

    names = ("optimum.json", "gait_optimum.png", "path.png")
    with _writing(outdir, [outdir / f for f in names]):
        _write_json(
            outdir / "optimum.json",
            {
                "gait": _gait_json(opt.gait),
                "efficiency": opt.efficiency,
                "net": opt.net.tolist(),
                "direction": opt.direction.tolist(),
                "cost_kind": opt.cost_kind,
                "cost": opt.cost,
                "cost_estimate": opt.cost_estimate,
                "success": opt.success,
                "message": opt.message,
                "starts": opt.starts,
                "history": opt.history.tolist(),
            },
        )
        _savefig(opt.plot(model), outdir / "gait_optimum.png")
        _savefig(
            plotting.plot_path(tr, model.shape, title="two periods of the optimal stroke"),
            outdir / "path.png",
        )
    print(
        f"optimal gait (order {oc['order']}, {opt.cost_kind}): efficiency {opt.efficiency:.6g}, "
        f"net dx={opt.net[0]:.6e} dy={opt.net[1]:.6e} dtheta={opt.net[2]:.6e}, "
        f"cost {opt.cost:.6g} ({'converged' if opt.success else opt.message})"
    )
    print(f"written to {outdir}/")
    return opt


def run_plan(path: str, out: str | None = None) -> Any:
    """Run ``swimrs plan`` on a TOML configuration (see ``examples/plan.toml`` and
    ``SCHEMAS["plan"]``): writes ``plan.json`` (the stroke's coefficients, the final pose
    error of its re-simulation, the cost), ``trajectory.npz``, ``trajectory.csv`` and
    ``plan.png``, which exist only if the run succeeds."""
    from . import design

    cfg = SCHEMAS["plan"].load(path)
    outdir = Path(out or cfg["output"]["dir"])
    _check_folder(outdir)
    model = _model_from(cfg, path)
    pc = cfg["plan"]
    with _blame(path, "plan"):
        p = design.plan(
            model,
            pc["target"],
            start=pc["start"],
            impulse=pc["impulse"],
            t_end=pc["t_end"],
            rest_shape=pc["rest_shape"],
            cost=None if pc["cost"] == "auto" else pc["cost"],
            order=pc["order"],
            margin=pc["margin"],
            optimize=pc["optimize"],
            final_impulse=pc["final_impulse"],
        )
    import matplotlib

    matplotlib.use("Agg")
    from . import plotting

    names = ("plan.json", "trajectory.npz", "trajectory.csv", "plan.png")
    with _writing(outdir, [outdir / f for f in names]):
        _write_json(
            outdir / "plan.json",
            {
                "gait": _gait_json(p.gait),
                "target": p.target.tolist(),
                "start": p.start.tolist(),
                "impulse": p.impulse.tolist(),
                "t_end": p.t_end,
                "error": p.error,
                "cost_kind": p.cost_kind,
                "cost": p.cost,
                "optimality": p.optimality,
                "drift": p.drift.tolist(),
                "final_impulse": p.final_impulse.tolist(),
                "message": p.message,
            },
        )
        p.trajectory.save(outdir / "trajectory.npz")
        p.trajectory.to_csv(outdir / "trajectory.csv")
        _savefig(plotting.plot_plan(p, model.shape), outdir / "plan.png")
    print(
        f"plan to {p.target.tolist()} in t = {p.t_end:.6g}: final pose error {p.error:.2e} "
        f"(re-simulated), {p.cost_kind} {p.cost:.6g}, optimality {p.optimality:.1e}"
    )
    print(f"written to {outdir}/")
    return p


def _paper_report(out: str, quick: bool) -> None:
    """``swimrs paper-report``: a line per check on standard error (a bar on a terminal)."""
    from . import report

    bar, update = progress_bar(len(report.CHECKS), None, True, "paper-report", "claim")

    def step(done: int, total: int, key: str | None) -> None:
        if update is not None:
            bar.set_postfix_str(key or "")
            update(done, total)
        elif key is not None:
            print(f"swimrs: paper-report [{done + 1}/{total}] {key}", file=sys.stderr, flush=True)

    cfg = report.Settings(n_closed=2000, n_full=40) if quick else report.Settings()
    try:
        claims = report.check_claims(settings=cfg, progress=step)
    finally:
        if bar is not None:
            bar.close()
    Path(out).write_text(report.markdown(claims))
    for cl in claims:
        print(f"{cl.verdict:>15}  {cl.title}")
    print(f"report written to {out}")


def _one_line(e: BaseException) -> str:
    return " ".join(str(e).split()) or type(e).__name__


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``swimrs`` command (exit status: see ``EXIT_STATUS``)."""
    raw = argparse.RawDescriptionHelpFormatter
    parser = argparse.ArgumentParser(
        prog="swimrs", description=__doc__.split("\n\n")[0], epilog=EXIT_STATUS, formatter_class=raw
    )
    parser.add_argument("--version", action="version", version=f"swimrs {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("demo", help="the Mason-Burdick swimmer: matrices, strokes, figures")
    d.add_argument("--out", default="swimrs-demo", help="folder for the figures")
    for name, what, out_help in (
        ("simulate", "simulate the swimmer of a TOML configuration", "output folder"),
        ("scan", "Monte Carlo Lie-bracket rank scan of a TOML configuration", "output .npz"),
        ("animate", "animate the swimmer of a TOML configuration", "output .gif or .mp4"),
        ("optimize", "the optimal gait of a TOML configuration", "output folder"),
        ("plan", "plan a point-to-point motion of a TOML configuration", "output folder"),
    ):
        schema = SCHEMAS[name]
        c = sub.add_parser(
            name,
            help=what,
            description=f"{what} ({schema.help}).",
            epilog=f"configuration keys:\n{schema.describe()}\n\n{EXIT_STATUS}",
            formatter_class=raw,
        )
        c.add_argument("config")
        c.add_argument("--out", default=None, help=f"{out_help} (default: the config's)")
    r = sub.add_parser("paper-report", help="check the paper's controllability claims")
    r.add_argument("--out", default="report.md", help="Markdown file to write")
    r.add_argument("--quick", action="store_true", help="fewer sampled states (a smoke run)")
    args = parser.parse_args(argv)
    try:
        if args.command == "demo":
            return demo(args.out)
        if args.command == "simulate":
            run_config(args.config, args.out)
        elif args.command == "scan":
            run_scan(args.config, args.out)
        elif args.command == "animate":
            run_animate(args.config, args.out)
        elif args.command == "optimize":
            run_optimize(args.config, args.out)
        elif args.command == "plan":
            run_plan(args.config, args.out)
        elif args.command == "paper-report":
            _paper_report(args.out, args.quick)
    except SwimrsError as e:
        print(f"swimrs: error: {_one_line(e)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("swimrs: interrupted", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
