"""Command line: ``swimrs demo`` (the main job), ``swimrs simulate CONFIG.toml``,
``swimrs scan CONFIG.toml`` (Monte Carlo rank scan) and ``swimrs paper-report``."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import tomllib

from . import __version__, gaits
from ._core import InputError, SwimrsError
from .shapes import ConformalShape, RadialShape, Shape
from .swimmer import Swimmer
from .trajectory import Trajectory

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
    full_runs: dict[tuple[Any, Any], Trajectory] = {}
    jobs = [
        (pl, r, p, name) for pl, r in cfg["strokes"] for p in cfg["impulses"] for name in models
    ]
    print(f"\nsimulating {len(jobs)} strokes ({cfg['periods']} periods each, rtol {cfg['rtol']})")
    for k, (plane, radius, imp, name) in enumerate(jobs, 1):
        g = gaits.Circle(plane, radius, T, 3)
        tr = models[name].simulate(g, cfg["periods"] * T, impulse=imp, rtol=cfg["rtol"])
        net = tr.net_motion()[0]
        rows.append((plane, imp, name, net, tr.invariant_drift()))
        if name == "full":
            full_runs[(plane, imp)] = tr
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

    for (plane, imp), tr in full_runs.items():
        tag = f"s{plane[0] + 1}s{plane[1] + 1}_{'p0' if not any(imp) else 'p'}"
        title = f"stroke in (s{plane[0] + 1}, s{plane[1] + 1}), p(0) = {imp}"
        _savefig(plotting.plot_path(tr, shape, title=title), outdir / f"path_{tag}.png")
        _savefig(plotting.plot_stroke(tr, plane), outdir / f"stroke_{tag}.png")
        if any(imp):
            _savefig(plotting.plot_invariants(tr), outdir / f"invariants_{tag}.png")
    stroke = gaits.Circle((0, 1), 1.0, T, 3)
    fig = plotting.plot_curvature_map(sw, (0.0, 0.0, 0.0), (0, 1), extent=1.5, n=25, gait=stroke)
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
    print(f"figures written to {outdir}/")
    return 0


def _shape_from(cfg: dict[str, Any]) -> Shape:
    fam = cfg.get("family", "radial")
    if fam == "radial":
        if cfg.get("mason_burdick", "modes" not in cfg):
            return RadialShape.mason_burdick(cfg.get("eps", 0.1))
        return RadialShape([tuple(m) for m in cfg["modes"]], cfg.get("eps", 0.1))
    if fam == "conformal":
        return ConformalShape(cfg.get("m", 2), cfg.get("normalize_area", False))
    raise InputError(f'unknown family {fam!r}; expected "radial" or "conformal"')


def _gait_from(cfg: dict[str, Any], n: int) -> gaits.Gait:
    kind = cfg.get("type", "circle")
    period = cfg.get("period", 2 * np.pi)
    if kind == "circle":
        return gaits.Circle(
            cfg.get("plane", (0, 1)),
            cfg.get("radius", 1.0),
            period,
            n,
            cfg.get("center"),
            cfg.get("phase", 0.0),
        )
    if kind == "ellipse":
        return gaits.Ellipse(
            cfg.get("plane", (0, 1)),
            cfg["radii"],
            period,
            n,
            cfg.get("center"),
            cfg.get("phase", 0.0),
        )
    if kind == "fourier":
        return gaits.Fourier(period, cfg["mean"], cfg["cos"], cfg["sin"])
    if kind == "samples":
        return gaits.Samples(cfg["t"], cfg["s"], cfg.get("kind", "cubic"))
    raise InputError(f"unknown gait type {kind!r}; expected circle, ellipse, fourier, samples")


def run_config(path: str, out: str | None = None) -> Trajectory:
    """Run ``swimrs simulate`` on a TOML configuration (see ``examples/config.toml``)."""
    import matplotlib

    matplotlib.use("Agg")
    from . import plotting

    try:
        cfg = tomllib.loads(Path(path).read_text())
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise InputError(f"cannot read the configuration {path}: {e}") from None
    sc = cfg.get("swimmer", {})
    shape = _shape_from(sc)
    sw = Swimmer(
        shape,
        mass=sc.get("mass", 1.0),
        fluid_density=sc.get("fluid_density", 1.0),
        body=sc.get("body", "paper"),
        solver=sc.get("solver", "auto"),
    )
    g = _gait_from(cfg.get("gait", {}), shape.n_params)
    sim = cfg.get("simulation", {})
    tr = sw.simulate(
        g,
        sim.get("t_end", g.period or 1.0),
        impulse=sim.get("impulse", (0, 0, 0)),
        pose=sim.get("pose", (0, 0, 0)),
        rtol=sim.get("rtol", 1e-10),
        atol=sim.get("atol", 1e-12),
        method=sim.get("method", "dopri5"),
    )
    outdir = Path(out or cfg.get("output", {}).get("dir", "swimrs-out"))
    outdir.mkdir(parents=True, exist_ok=True)
    tr.save(outdir / "trajectory.npz")
    tr.to_csv(outdir / "trajectory.csv")
    _savefig(plotting.plot_path(tr, shape), outdir / "path.png")
    _savefig(plotting.plot_invariants(tr), outdir / "invariants.png")
    print(f"{len(tr)} output times, {tr.stats['steps']} steps; written to {outdir}/")
    if g.period and tr.t[-1] >= g.period:
        for k, net in enumerate(tr.net_motion()):
            print(f"period {k}: dx={net[0]:.6e} dy={net[1]:.6e} dtheta={net[2]:.6e}")
    return tr


def _model_from(cfg: dict[str, Any]) -> Any:
    sc = cfg.get("swimmer", {})
    kind = cfg.get("model", {}).get("kind", "swimmer")
    if kind == "closed_form":
        from .paper import MASON_BURDICK, ClosedFormModel

        return ClosedFormModel(
            sc.get("mass", 1.0),
            sc.get("fluid_density", 1.0),
            sc.get("eps", 0.1),
            [tuple(m) for m in sc.get("modes", MASON_BURDICK)],
            printed=cfg.get("model", {}).get("printed", False),
        )
    if kind != "swimmer":
        raise InputError(f'unknown model kind {kind!r}; expected "swimmer" or "closed_form"')
    return Swimmer(
        _shape_from(sc),
        mass=sc.get("mass", 1.0),
        fluid_density=sc.get("fluid_density", 1.0),
        body=sc.get("body", "paper"),
        solver=sc.get("solver", "auto"),
    )


def run_scan(path: str, out: str | None = None) -> Any:
    """Run ``swimrs scan`` on a TOML configuration (see ``examples/scan.toml``): writes the
    states, ranks and singular values (``.npz``) and a JSON summary."""
    from . import control

    try:
        cfg = tomllib.loads(Path(path).read_text())
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise InputError(f"cannot read the configuration {path}: {e}") from None
    model = _model_from(cfg)
    sc = cfg.get("scan", {})
    impulse = sc.get("impulse", "zero")
    n = model.n_params
    dim = n + (6 if impulse == "free" else 3)
    low = np.array(sc.get("low", [-1.0] * dim), dtype=float)
    high = np.array(sc.get("high", [1.0] * dim), dtype=float)
    if "low" not in sc:
        low[2], high[2] = -np.pi, np.pi
    res = control.rank_scan(
        model,
        sc.get("n", 100_000),
        low,
        high,
        depth=sc.get("depth", 1),
        impulse=impulse,
        seed=sc.get("seed", 0),
        tol=sc.get("tol"),
        algebra=sc.get("algebra", "strong"),
    )
    target = out or cfg.get("output", {}).get("file", "scan.npz")
    Path(target).parent.mkdir(parents=True, exist_ok=True)
    res.save(target)
    summary = res.summary()
    print(
        f"{summary['n']} states, dim {dim}, depth {res.depth} ({res.impulse} impulse, "
        f"{res.algebra} algebra): rank histogram {summary['rank_histogram']}"
    )
    print(f"sigma_min/sigma_max quantiles: {summary['ratio_quantiles']}")
    base = target[:-4] if target.endswith(".npz") else target
    print(f"written to {base}.npz and {base}.json")
    return res


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``swimrs`` command."""
    parser = argparse.ArgumentParser(prog="swimrs", description=__doc__)
    parser.add_argument("--version", action="version", version=f"swimrs {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("demo", help="the Mason-Burdick swimmer: matrices, strokes, figures")
    d.add_argument("--out", default="swimrs-demo", help="folder for the figures")
    s = sub.add_parser("simulate", help="simulate the swimmer of a TOML configuration")
    s.add_argument("config")
    s.add_argument("--out", default=None, help="output folder (default: the config's)")
    c = sub.add_parser("scan", help="Monte Carlo Lie-bracket rank scan of a TOML configuration")
    c.add_argument("config")
    c.add_argument("--out", default=None, help="output .npz (default: the config's)")
    r = sub.add_parser("paper-report", help="check the paper's controllability claims")
    r.add_argument("--out", default="report.md", help="Markdown file to write")
    r.add_argument("--quick", action="store_true", help="fewer sampled states (a smoke run)")
    args = parser.parse_args(argv)
    try:
        if args.command == "demo":
            return demo(args.out)
        if args.command == "simulate":
            run_config(args.config, args.out)
            return 0
        if args.command == "scan":
            run_scan(args.config, args.out)
            return 0
        if args.command == "paper-report":
            from . import report

            cfg = report.Settings(n_closed=2000, n_full=40) if args.quick else report.Settings()
            claims = report.check_claims(settings=cfg)
            Path(args.out).write_text(report.markdown(claims))
            for cl in claims:
                print(f"{cl.verdict:>15}  {cl.title}")
            print(f"report written to {args.out}")
            return 0
    except SwimrsError as e:
        print(f"swimrs: error: {e}", file=sys.stderr)
        return 2
    return 1


if __name__ == "__main__":
    sys.exit(main())
