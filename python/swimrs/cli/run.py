"""The runners of the configuration commands (``simulate``, ``scan``, ``animate``, ``optimize``,
``plan``) and of ``paper-report``: each loads and validates its configuration
(:mod:`swimrs.cli.schemas`), refuses a blocked output folder before any work, builds the model
(:mod:`swimrs.cli.build`), runs it and writes its files, which exist only if the run succeeds
(:mod:`swimrs.cli.output`)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from .. import _files, design, gaits
from .._core import InputError
from .._progress import progress_bar
from ..swimmer import Swimmer
from ..trajectory import Trajectory
from . import output
from .build import blame, gait_from, model_from, swimmer_from
from .schemas import SCHEMAS, scan_box


def _simulated(cfg: dict[str, Any], path: str) -> tuple[Swimmer, gaits.Gait, Trajectory]:
    """The swimmer, the gait and the run of a validated ``simulate`` (or ``animate``)
    configuration."""
    with blame(path, "swimmer"):
        sw = swimmer_from(cfg["swimmer"])
    with blame(path, "gait"):
        g = gait_from(cfg["gait"], sw.n_params)
    sim = cfg["simulation"]
    with blame(path, "simulation"):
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
    output.check_folder(outdir)
    sw, g, tr = _simulated(cfg, path)
    import matplotlib  # deferred: the figures need it, the rest of the command line does not

    matplotlib.use("Agg")
    from .. import plotting

    names = ("trajectory.npz", "trajectory.csv", "path.png", "invariants.png")
    with output.writing(outdir, [outdir / f for f in names]):
        tr.save(outdir / "trajectory.npz")
        tr.to_csv(outdir / "trajectory.csv")
        output.savefig(plotting.plot_path(tr, sw.shape), outdir / "path.png")
        output.savefig(plotting.plot_invariants(tr), outdir / "invariants.png")
    print(f"{len(tr)} output times, {tr.stats['steps']} steps; written to {outdir}/")
    if g.period and tr.t[-1] >= g.period:
        for k, net in enumerate(tr.net_motion()):
            print(f"period {k}: dx={net[0]:.6e} dy={net[1]:.6e} dtheta={net[2]:.6e}")
    return tr


def run_scan(path: str, out: str | None = None) -> Any:
    """Run ``swimrs scan`` on a TOML configuration (see ``examples/scan.toml`` and
    ``SCHEMAS["scan"]``): writes the states, ranks and singular values (``.npz``) and a JSON
    summary, which exist only if the run succeeds."""
    cfg = SCHEMAS["scan"].load(path)
    target = out or cfg["output"]["file"]
    base = target[:-4] if target.endswith(".npz") else target
    output.check_folder(Path(target).parent)
    from .. import control  # sympy

    model = model_from(cfg, path)
    sc = cfg["scan"]
    dim = model.n_params + (6 if sc["impulse"] == "free" else 3)
    low, high = scan_box(sc, dim)
    with blame(path, "scan"):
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
    with output.writing(Path(target).parent, [Path(base + ".npz"), Path(base + ".json")]):
        res.save(target)
    summary = res.summary()
    print(
        f"{summary['n']} states, dim {dim}, depth {res.depth} ({res.impulse} impulse, "
        f"{res.algebra} algebra): rank histogram {summary['rank_histogram']}"
    )
    print(f"sigma_min/sigma_max quantiles: {summary['ratio_quantiles']}")
    print(f"written to {base}.npz and {base}.json")
    return res


def run_animate(path: str, out: str | None = None) -> Path:
    """Run ``swimrs animate`` on a TOML configuration (``SCHEMAS["animate"]``: the keys of
    ``simulate`` and an ``[animation]`` table): simulates and writes the animation (GIF with
    Pillow, or MP4 with ffmpeg), which exists only if the run succeeds."""
    cfg = SCHEMAS["animate"].load(path)
    target = Path(out or cfg["output"]["file"])
    output.check_folder(target.parent)
    with blame(path, "output"):
        if target.suffix.lower() not in (".gif", ".mp4"):
            raise InputError(f"output.file = {str(target)!r} must end in .gif or .mp4")
    sw, _, tr = _simulated(cfg, path)
    import matplotlib

    matplotlib.use("Agg")
    an = cfg["animation"]
    with output.writing(target.parent, [target]), blame(path, "animation"):
        fl = None if an["fluid"] == "none" else an["fluid"]
        tr.animate(target, sw.shape, frames=an["frames"], fps=an["fps"], fluid=fl, model=sw)
    print(f"{min(an['frames'], len(tr))} frames written to {target}")
    return target


def run_optimize(path: str, out: str | None = None) -> Any:
    """Run ``swimrs optimize`` on a TOML configuration (see ``examples/optimize.toml`` and
    ``SCHEMAS["optimize"]``): writes ``optimum.json`` (the gait's coefficients, efficiency, net
    motion, cost, history), ``gait_optimum.png`` (the loop over the curvature map) and
    ``path.png`` (two periods of the optimal stroke), which exist only if the run succeeds."""
    cfg = SCHEMAS["optimize"].load(path)
    outdir = Path(out or cfg["output"]["dir"])
    output.check_folder(outdir)
    model = model_from(cfg, path)
    oc = cfg["optimize"]
    direction = oc["weights"] if oc["weights"] is not None else oc["direction"]
    with blame(path, "optimize"):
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
    import matplotlib  # deferred: the figures need it, the rest of the command line does not

    matplotlib.use("Agg")
    from .. import plotting

    names = ("optimum.json", "gait_optimum.png", "path.png")
    with output.writing(outdir, [outdir / f for f in names]):
        _files.write_json(
            outdir / "optimum.json",
            {
                "gait": output.gait_json(opt.gait),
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
        output.savefig(opt.plot(model), outdir / "gait_optimum.png")
        output.savefig(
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
    cfg = SCHEMAS["plan"].load(path)
    outdir = Path(out or cfg["output"]["dir"])
    output.check_folder(outdir)
    model = model_from(cfg, path)
    pc = cfg["plan"]
    with blame(path, "plan"):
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
    import matplotlib  # deferred: the figures need it, the rest of the command line does not

    matplotlib.use("Agg")
    from .. import plotting

    names = ("plan.json", "trajectory.npz", "trajectory.csv", "plan.png")
    with output.writing(outdir, [outdir / f for f in names]):
        _files.write_json(
            outdir / "plan.json",
            {
                "gait": output.gait_json(p.gait),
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
        output.savefig(plotting.plot_plan(p, model.shape), outdir / "plan.png")
    print(
        f"plan to {p.target.tolist()} in t = {p.t_end:.6g}: final pose error {p.error:.2e} "
        f"(re-simulated), {p.cost_kind} {p.cost:.6g}, optimality {p.optimality:.1e}"
    )
    print(f"written to {outdir}/")
    return p


def run_paper_report(out: str, quick: bool) -> None:
    """Run ``swimrs paper-report``: checks the paper's claims (:mod:`swimrs.report`; fewer
    sampled states with ``quick``) and writes the Markdown report ``out``, with a line per check
    on standard error (a bar on a terminal)."""
    from .. import report  # sympy

    bar, update = progress_bar(len(report.CHECKS), None, True, "paper-report", "claim")

    def step(done: int, total: int, key: str | None) -> None:
        if update is not None:
            bar.set_postfix_str(key or "")
            update(done, total)
        elif key is not None:
            print(f"swimrs: paper-report [{done + 1}/{total}] {key}", file=sys.stderr, flush=True)

    target = Path(out)
    output.check_file(target)  # before 45 s of work, not after
    cfg = report.Settings(n_closed=2000, n_full=40) if quick else report.Settings()
    try:
        claims = report.check_claims(settings=cfg, progress=step)
    finally:
        if bar is not None:
            bar.close()
    with output.writing(target.parent, [target]):
        target.write_text(report.markdown(claims))
    for cl in claims:
        print(f"{cl.verdict:>15}  {cl.title}")
    print(f"report written to {out}")
