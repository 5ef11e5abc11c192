"""``swimrs demo``, the main job: the Mason–Burdick swimmer of the paper from its mass matrices to
its flow, printed as tables and drawn as PNG figures (and two GIFs) in one folder."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__, design, fluid, gaits
from ..shapes import RadialShape
from ..swimmer import Swimmer
from ..trajectory import Trajectory
from . import output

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


#: The demo's models in the legends of its figures.
_MODEL_WORDS = {
    "full": "full model",
    "closed-form": "closed form (derived)",
    "printed": "closed form (the paper's printed fields)",
}


def _matrix(name: str, a: np.ndarray) -> str:
    rows = [" ".join(f"{v: .6e}" for v in row) for row in np.atleast_2d(a)]
    pad = " " * (len(name) + 3)
    return f"{name} = " + f"\n{pad}".join(rows)


def demo(out: str = "swimrs-demo", quiet: bool = False) -> int:
    """Mass matrices and connection, then circular strokes of the Mason–Burdick swimmer with
    zero and non-zero initial impulse, full model against the paper's closed-form model; a table
    of net motion per stroke and PNG figures in ``out``."""
    # matplotlib and sympy load only for the figures and the closed form, not for `swimrs --help`
    import matplotlib

    matplotlib.use("Agg")
    from .. import paper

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
    output.check_folder(outdir)
    with output.writing(outdir):
        return _figures(cfg, sw, models, outdir, quiet)


def _figures(
    cfg: dict[str, Any], sw: Swimmer, models: dict[str, Any], outdir: Path, quiet: bool
) -> int:
    """The demo's strokes, table and figures in ``outdir``."""
    from .. import paper, plotting
    from ..plotting.base import run_words

    shape = sw.shape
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
        run = run_words(tr, with_model=False)
        title = f"path and body outlines over {cfg['periods']} periods, {sw.label}\n{run}"
        output.savefig(plotting.plot_path(tr, shape, title=title), outdir / f"path_{tag}.png")
        if not any(imp):  # the stroke in shape space is the same whatever the impulse
            output.savefig(plotting.plot_stroke(tr, plane), outdir / f"stroke_{pl}.png")
        else:
            title = f"impulse and the conservation of the invariants, {sw.label}\n{run}"
            fig = plotting.plot_invariants(tr, title=title)
            output.savefig(fig, outdir / f"invariants_{tag}.png")
            compare = {_MODEL_WORDS[m]: runs[(plane, imp, m)] for m in models}
            output.savefig(
                plotting.plot_invariant_drift(compare), outdir / f"drift_models_{tag}.png"
            )
    stroke = gaits.Circle((0, 1), 1.0, T, 3)
    fig = plotting.plot_curvature_map(sw, (0.0, 0.0, 0.0), (0, 1), extent=1.5, n=61, gait=stroke)
    output.savefig(fig, outdir / "curvature_s1s2.png")

    from .. import control  # sympy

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
    output.savefig(fig, outdir / "rank_map_s2s3.png")
    _demo_design(sw, cf, outdir)
    _demo_fluid(sw, outdir, T)
    print(f"figures written to {outdir}/")
    return 0


def _demo_design(sw: Swimmer, cf: Any, outdir: Path) -> None:
    """The demo's design part: the closed form's optimal gait (and what it does on the full
    model), and a planned motion of the full model with initial impulse."""
    from .. import plotting  # matplotlib

    print("\nDesign (swimrs.design):")
    opt = design.optimize_gait(cf, "x", order=2, margin=0.3, maxiter=100)
    eta_full = float(sw.holonomy(opt.gait)[0]) / opt.cost
    print(
        f"  optimal 2nd-order gait of the closed form along x: efficiency {opt.efficiency:.6f} "
        f"(dx {opt.net[0]:.4e} per length {opt.cost:.4f}); the same stroke on the full model: "
        f"{eta_full:.6f}"
    )
    output.savefig(opt.plot(cf), outdir / "gait_optimum_closed_form.png")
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
    output.savefig(plotting.plot_plan(p, sw.shape), outdir / "plan_full.png")
    plotting.animate(p.trajectory, sw.shape, outdir / "plan_full.gif", target=p.target)


def _demo_fluid(sw: Swimmer, outdir: Path, period: float) -> None:
    """The demo's fluid part: the flow around the swimmer, the forces from the pressure beside
    the body's momentum rate, and an animation with the pressure field."""
    from .. import plotting  # matplotlib

    imp = (0.2, 0.1, 0.05)
    g = gaits.Circle((0, 1), 1.0, period, 3)
    tr = sw.simulate(
        g, period, impulse=imp, rtol=1e-12, atol=1e-14, t_eval=np.linspace(0, period, 37)
    )
    force = fluid.hydrodynamic_force(sw, tr, tr.t)
    rate = fluid.body_momentum_rate(sw, tr, tr.t)
    rel = float(np.abs(force - rate).max() / np.abs(rate).max())
    print(
        f"\nFluid (swimrs.fluid): stroke s1-s2, p(0) = {imp}: pressure force and torque vs the "
        f"body's momentum rate over one stroke, max relative difference {rel:.1e}"
    )
    output.savefig(plotting.plot_flow(sw, tr, float(tr.t[9])), outdir / "flow_pressure.png")
    output.savefig(plotting.plot_forces(sw, tr), outdir / "forces_full.png")
    # every output time at 20 frames a second: smooth, and under a megabyte with the pressure
    tr.animate(outdir / "swim_pressure.gif", frames=len(tr.t), fps=20, fluid="pressure", model=sw)
