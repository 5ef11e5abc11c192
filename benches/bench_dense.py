"""Benchmark: a trajectory at arbitrary times, ``traj(t)`` (the integrator's dense output),
against what a user would otherwise do — simulate again with those times as ``t_eval`` — and
against SciPy's ``OdeSolution`` of ``solve_ivp(..., dense_output=True)`` on the same equations.

Run:  python benches/bench_dense.py [--times 10000]

One stroke (circle of radius 0.5 in the (s1, s2) plane, zero impulse) of the
paper's closed form and of the full Mason–Burdick model (eps = 0.1, M = rho = 1) at rtol 1e-10.
Errors (largest over the pose) are against a re-simulation at the same times with rtol 1e-13;
SciPy integrates the same equations (the pose driven by the local connection) with DOP853.
Times are the best of five (three for the re-runs).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.integrate import solve_ivp

import swimrs
from swimrs import gaits, paper

T = 2 * np.pi
P0 = (0.0, 0.0, 0.0)


def best(f, repeat=5):
    out, b = None, np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        b = min(b, time.perf_counter() - t0)
    return b, out


def row(name, model, k):
    g = gaits.Circle((0, 1), 0.5, T, model.n_params)
    times = np.sort(np.random.default_rng(0).uniform(0, T, k))
    tr = model.simulate(g, T, impulse=P0)
    ref = model.simulate(g, T, impulse=P0, t_eval=times, rtol=1e-13, atol=1e-15).state
    t_dense, y_dense = best(lambda: tr(times))
    t_again, again = best(lambda: model.simulate(g, T, impulse=P0, t_eval=times).state, 3)

    # SciPy: solve_ivp on the same equations with zero impulse (the pose driven by the local
    # connection, xi = -A(s) s', eq. (3.44)), dense_output=True; its OdeSolution at the times
    def rhs(t, q):
        s, u = g(float(t))
        xi = -model.connection(s) @ u
        c, sn = np.cos(q[2]), np.sin(q[2])
        return np.concatenate([[c * xi[0] - sn * xi[1], sn * xi[0] + c * xi[1], xi[2]], u])

    q0 = np.concatenate([[0.0, 0.0, 0.0], g(0.0)[0]])
    sol = solve_ivp(rhs, (0, T), q0, method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True)
    t_scipy, y_scipy = best(lambda: sol.sol(times).T)
    err_scipy = np.abs(y_scipy[:, :3] - ref[:, :3]).max()
    err = np.abs(y_dense[:, :3] - ref[:, :3]).max()
    err_again = np.abs(again[:, :3] - ref[:, :3]).max()
    print(
        f"| {name}, {k} times | {t_dense * 1e3:.2f} ms ({err:.1e}) | {t_again * 1e3:.1f} ms "
        f"({err_again:.1e}) | {t_again / t_dense:.0f}× | {t_scipy * 1e3:.2f} ms "
        f"({err_scipy:.1e}) | {t_scipy / t_dense:.1f}× |"
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--times", type=int, default=10_000)
    k = ap.parse_args().times
    print(
        "| trajectory at arbitrary times | traj(t) (error) | simulate again with t_eval (error) "
        "| re-run / traj(t) | SciPy DOP853 OdeSolution(t) (error) | SciPy / traj(t) |"
    )
    print("|---|---|---|---|---|---|")
    row("closed form", paper.ClosedFormModel(), k)
    sw = swimrs.Swimmer(paper.ClosedFormModel().shape, mass=1.0, fluid_density=1.0)
    row("Mason-Burdick, full model", sw, k)


if __name__ == "__main__":
    main()
