"""Benchmark: curvature of the connection for batches of shapes, swimrs (exact derivatives)
against a NumPy baseline that differentiates the NumPy mass matrices by central differences.

Run:  python benches/bench_geometry.py [--n 100000] [--n-radial 10000] [--n-radial-baseline 1000]

Errors are measured on 100 shapes against a reference independent of both: Richardson
extrapolation of central differences of swimrs' plain (f64) connection.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import numpy_baseline as nb  # noqa: E402

import swimrs  # noqa: E402
from swimrs.geometry import se2_bracket  # noqa: E402


def curvature_from_da(a, da):
    """F[k, c, i, j] from A (k, 3, n) and dA (k, n, 3, n)."""
    f = np.transpose(da, (0, 2, 1, 3))  # [k, c, i, j] = d_i A_j
    f = f - np.transpose(f, (0, 1, 3, 2))
    ai = np.transpose(a, (0, 2, 1))  # (k, n, 3)
    br = se2_bracket(ai[:, :, None, :], ai[:, None, :, :])  # (k, n, n, 3)
    return f - np.transpose(br, (0, 3, 1, 2))


def numpy_curvature(mass, s, h=1e-6):
    n = s.shape[1]

    def conn(x):
        m = mass(x)
        return np.linalg.solve(m[:, :3, :3], m[:, :3, 3:])

    a = conn(s)
    da = np.empty((len(s), n, 3, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = h
        da[:, j] = (conn(s + e) - conn(s - e)) / (2 * h)
    return curvature_from_da(a, da)


def reference(sw, s, h=2e-3):
    n = s.shape[1]

    def fd(step):
        da = np.empty((len(s), n, 3, n))
        for j in range(n):
            e = np.zeros(n)
            e[j] = step
            da[:, j] = (sw.connection(s + e) - sw.connection(s - e)) / (2 * step)
        return da

    da = (4 * fd(h / 2) - fd(h)) / 3  # Richardson: O(h^4)
    da = (16 * ((4 * fd(h / 4) - fd(h / 2)) / 3) - da) / 15
    return curvature_from_da(sw.connection(s), da)


def conformal_shapes(rng, k, m):
    s = rng.uniform(-1, 1, size=(k, 2 * m))
    weight = np.repeat(np.arange(1, m + 1), 2)
    return s * (
        0.6 * rng.uniform(0.2, 1, (k, 1)) / np.sum(weight * np.abs(s), axis=1, keepdims=True)
    )


def timed(f, *args):
    t = time.perf_counter()
    out = f(*args)
    return time.perf_counter() - t, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--n-radial", type=int, default=10_000)
    ap.add_argument("--n-radial-baseline", type=int, default=1_000)
    args = ap.parse_args()
    rng = np.random.default_rng(2)
    rows = []
    for m in (2, 8):
        sw = swimrs.Swimmer(swimrs.ConformalShape(m))
        s = conformal_shapes(rng, args.n, m)
        sw.curvature(s[:100], progress=False)
        t_rs, f_rs = timed(lambda x, sw=sw: sw.curvature(x, progress=False), s)
        t_np, f_np = timed(numpy_curvature, lambda x: nb.conformal_mass(x, 1.0, 1.0), s)
        ref = reference(sw, s[:100])
        scale = np.abs(ref).max()
        e_rs = np.abs(f_rs[:100] - ref).max() / scale
        e_np = np.abs(f_np[:100] - ref).max() / scale
        rows.append((f"conformal m={m}", args.n, t_rs, args.n, t_np, e_rs, e_np))
    shape = swimrs.RadialShape.mason_burdick(0.1)
    sw = swimrs.Swimmer(shape)  # the star-shaped fast path, N from the error estimate
    s = rng.uniform(-1, 1, size=(args.n_radial, 3))
    sw.curvature(s[:50], progress=False)
    t_rs, f_rs = timed(lambda x: sw.curvature(x, progress=False), s)
    mean_n = np.mean([sw.solver_info(x)["n"] for x in s[:500]])
    kb = min(args.n_radial_baseline, args.n_radial)
    mass = lambda x: nb.radial_mass(x, shape.modes, 0.1, 1.0, 1.0, 128)  # noqa: E731
    t_np, f_np = timed(numpy_curvature, mass, s[:kb])
    ke = min(100, kb)
    # central differences need a connection that is smooth in s: a fixed N (per-shape N jumps
    # by rounding-level amounts that the differences would amplify)
    ref = reference(swimrs.Swimmer(shape, n_boundary=128, solver_tol=1e-10), s[:ke])
    scale = np.abs(ref).max()
    rows.append(
        (
            f"Mason-Burdick (star, adaptive N: mean {mean_n:.0f}; NumPy N=128)",
            args.n_radial,
            t_rs,
            kb,
            t_np,
            np.abs(f_rs[:ke] - ref).max() / scale,
            np.abs(f_np[:ke] - ref).max() / scale,
        )
    )
    head = ["curvature", "swimrs per shape", "NumPy FD per shape", "ratio", "swimrs error"]
    print("| " + " | ".join(head + ["NumPy FD error"]) + " |")
    print("|---|---|---|---|---|---|")
    for name, k1, t1, k2, t2, e1, e2 in rows:
        print(
            f"| {name}, {k1:.0e} shapes (NumPy {k2:.0e}) | {t1 / k1 * 1e6:.2f} µs | "
            f"{t2 / k2 * 1e6:.2f} µs | {(t2 / k2) / (t1 / k1):.1f}× | {e1:.1e} | {e2:.1e} |"
        )


if __name__ == "__main__":
    main()
