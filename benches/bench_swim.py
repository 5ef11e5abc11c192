"""Benchmark: swimming strokes, swimrs against SciPy, and ensembles on 1 and 2 threads.

Run:  python benches/bench_swim.py [--ensemble 10000]

1. One Mason–Burdick stroke (circle in the (s1, s2) plane, eps = 0.1, M = rho = 1, non-zero
   impulse), full model, rtol 1e-10: swimrs (the star-shaped path at the N its estimate picks per
   shape, and the general solver at N = 128) against ``scipy.integrate.solve_ivp(method="DOP853")``
   whose right-hand side computes the same mass matrices with the NumPy baseline of
   ``numpy_baseline.py`` at N = 128, and against the conformal family's stroke of the same size
   (the Mason–Burdick boundary to first order). Errors are against a tight swimrs reference
   (solver_tol 1e-13, DOP853, rtol 1e-13); swimrs times are the best of five.
2. An ensemble of strokes (the conformal model of the same swimmer, exact solver): strokes per
   second with 1 and 2 rayon threads (separate processes), and the parallel speed-up.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import numpy_baseline as nb  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

import swimrs  # noqa: E402
from swimrs import gaits  # noqa: E402

T = 2 * np.pi
EPS, MASS, RHO = 0.1, 1.0, 1.0
P0 = (0.3, -0.1, 0.05)


def numpy_rhs(gait, shape):
    def f(t, q):
        s, u = gait(t)
        full = nb.radial_mass(q[None, 6:], shape.modes, EPS, MASS, RHO, 128)[0]
        mr, n = full[:3, :3], full[:3, 3:]
        xi = np.linalg.solve(mr, q[3:6] - n @ u)
        c, sn = np.cos(q[2]), np.sin(q[2])
        p1, p2 = q[3], q[4]
        return np.concatenate(
            [
                [c * xi[0] - sn * xi[1], sn * xi[0] + c * xi[1], xi[2]],
                [xi[2] * p2, -xi[2] * p1, xi[1] * p1 - xi[0] * p2],
                u,
            ]
        )

    return f


def best_time(f, repeat=5):
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


def stroke_benchmark() -> None:
    shape = swimrs.RadialShape.mason_burdick(EPS)
    star = swimrs.Swimmer(shape, mass=MASS, fluid_density=RHO)  # adaptive N, star-shaped path
    fixed = swimrs.Swimmer(shape, mass=MASS, fluid_density=RHO, solver="bie", n_boundary=128)
    g = gaits.Circle((0, 1), 1.0, T, 3)
    tight = swimrs.Swimmer(shape, mass=MASS, fluid_density=RHO, solver_tol=1e-13)
    ref = tight.simulate(g, T, impulse=P0, method="dop853", rtol=1e-13, atol=1e-15, t_eval=[T])
    ref = ref.state[-1]
    rows = []
    for label, sw, method in [
        ("swimrs star (adaptive N) dopri5", star, "dopri5"),
        ("swimrs star (adaptive N) dop853", star, "dop853"),
        ("swimrs general BIE N=128 dop853", fixed, "dop853"),
    ]:

        def run(sw=sw, method=method):
            return sw.simulate(g, T, impulse=P0, method=method, rtol=1e-10, atol=1e-12, t_eval=[T])

        dt, tr = best_time(run, repeat=5 if sw is star else 1)
        rows.append((label, dt, np.abs(tr.state[-1] - ref).max(), tr.stats["evaluations"]))
    # the conformal family's stroke of the same size: the Mason-Burdick boundary to first order
    conf = swimrs.Swimmer(swimrs.ConformalShape(2), mass=MASS, fluid_density=RHO)
    lin = swimrs.ConformalShape.from_mason_burdick(np.eye(3), EPS).T
    gc = gaits.Fourier(T, lin @ g.mean, g.cos @ lin.T, g.sin @ lin.T)

    def run_conf():
        return conf.simulate(gc, T, impulse=P0, method="dop853", rtol=1e-10, atol=1e-12, t_eval=[T])

    dt_conf, trc = best_time(run_conf)
    rows.append(
        ("swimrs conformal m=2 (same stroke) dop853", dt_conf, np.nan, trc.stats["evaluations"])
    )
    q0 = np.concatenate([np.zeros(3), P0, g(0.0)[0]])
    t0 = time.perf_counter()
    sol = solve_ivp(numpy_rhs(g, shape), (0, T), q0, method="DOP853", rtol=1e-10, atol=1e-12)
    dt_np = time.perf_counter() - t0
    rows.append(("SciPy DOP853 + NumPy", dt_np, np.abs(sol.y[:, -1] - ref).max(), sol.nfev))
    print(
        "| one Mason-Burdick stroke, full model, rtol 1e-10 | time | error vs tight"
        " reference | RHS evaluations | SciPy time / this | this / conformal |"
    )
    print("|---|---|---|---|---|---|")
    for name, dt, err, nev in rows:
        print(
            f"| {name} | {dt * 1e3:.2f} ms | {'—' if np.isnan(err) else f'{err:.1e}'} | {nev} | "
            f"{dt_np / dt:.1f}× | "
            f"{dt / dt_conf:.1f}× |"
        )


def ensemble_worker(k: int) -> dict:
    sw = swimrs.Swimmer(swimrs.ConformalShape(2), mass=MASS, fluid_density=RHO)
    rng = np.random.default_rng(0)
    lin = swimrs.ConformalShape.from_mason_burdick(np.eye(3), EPS).T
    gl = []
    for r, ph in zip(rng.uniform(0.5, 1.0, k), rng.uniform(0, 2 * np.pi, k), strict=True):
        c = gaits.Circle((0, 1), r, T, 3, phase=ph)
        gl.append(gaits.Fourier(T, lin @ c.mean, c.cos @ lin.T, c.sin @ lin.T))
    sw.simulate_many(gl[:8], T, progress=False)  # warm-up
    t0 = time.perf_counter()
    out = sw.simulate_many(gl, T, rtol=1e-10, progress=False)
    dt = time.perf_counter() - t0
    checksum = float(sum(tr.state[-1, 0] for tr in out))
    return {"seconds": dt, "strokes": k, "checksum": checksum}


def ensemble_benchmark(k: int) -> None:
    res = {}
    for threads in (1, 2):
        env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
        out = subprocess.run(
            [sys.executable, __file__, "--worker", str(k)],
            env=env,
            capture_output=True,
            text=True,
            check=True,
        )
        res[threads] = json.loads(out.stdout.strip().splitlines()[-1])
    assert res[1]["checksum"] == res[2]["checksum"], "results depend on the thread count"
    print()
    print(
        "| ensemble of strokes (conformal Mason-Burdick model, rtol 1e-10) | 1 thread | "
        "2 threads | speed-up |"
    )
    print("|---|---|---|---|")
    r1, r2 = res[1]["strokes"] / res[1]["seconds"], res[2]["strokes"] / res[2]["seconds"]
    print(f"| {k} strokes, strokes per second | {r1:.0f} | {r2:.0f} | {r2 / r1:.2f}× |")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--ensemble", type=int, default=10_000)
    ap.add_argument("--worker", type=int, default=None, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker is not None:
        print(json.dumps(ensemble_worker(args.worker)))
        return
    stroke_benchmark()
    ensemble_benchmark(args.ensemble)


if __name__ == "__main__":
    main()
