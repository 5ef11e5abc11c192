"""Benchmark: mass matrices for batches of shapes, swimrs against the NumPy baseline.

Run:  python benches/bench_mass.py [--n 100000] [--n-radial-baseline 10000]

Prints a Markdown table (time per shape, ratio, largest difference between the two) measured in
this one run. The dense solve of the boundary integral equation at N = 1024 is compared with
``numpy.linalg.solve`` on the same matrix.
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


def full_matrices(sw: swimrs.Swimmer, s: np.ndarray) -> np.ndarray:
    mr, n, md = sw.mass_matrices(s, progress=False)
    return mr.base  # the three blocks are views into one (k, 3 + n, 3 + n) array


def timed(f, *args, repeat: int = 1):
    best, out = np.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = f(*args)
        best = min(best, time.perf_counter() - t)
    return best, out


def conformal_shapes(rng, k: int, m: int) -> np.ndarray:
    s = rng.uniform(-1, 1, size=(k, 2 * m))
    weight = np.repeat(np.arange(1, m + 1), 2)
    return s * (
        0.8 * rng.uniform(0.2, 1, (k, 1)) / np.sum(weight * np.abs(s), axis=1, keepdims=True)
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100_000, help="batch size")
    ap.add_argument("--n-radial-baseline", type=int, default=10_000)
    args = ap.parse_args()
    rng = np.random.default_rng(1)
    rows = []
    for m in (2, 8):
        s = conformal_shapes(rng, args.n, m)
        sw = swimrs.Swimmer(swimrs.ConformalShape(m))
        full_matrices(sw, s[:100])  # warm up the thread pool
        t_rs, a = timed(full_matrices, sw, s, repeat=3)
        t_np, b = timed(nb.conformal_mass, s, 1.0, 1.0)
        rows.append(
            (f"conformal m={m} (spectral)", args.n, t_rs, args.n, t_np, np.abs(a - b).max())
        )
    shape = swimrs.RadialShape.mason_burdick(0.1)
    s = rng.uniform(-1, 1, size=(args.n, 3))
    k = min(args.n_radial_baseline, args.n)
    t_np, b = timed(nb.radial_mass, s[:k], shape.modes, 0.1, 1.0, 1.0, 128)
    for label, sw in [
        ("star, adaptive N", swimrs.Swimmer(shape)),
        ("general BIE, N=128", swimrs.Swimmer(shape, solver="bie", n_boundary=128)),
    ]:
        full_matrices(sw, s[:100])
        t_rs, a = timed(full_matrices, sw, s)
        if sw.n_boundary is None:
            label += f" (mean {np.mean([sw.solver_info(x)['n'] for x in s[:1000]]):.0f})"
        rows.append((f"Mason-Burdick ({label})", args.n, t_rs, k, t_np, np.abs(a[:k] - b).max()))

    print("| mass matrices | swimrs per shape | NumPy per shape | ratio | max diff |")
    print("|---|---|---|---|---|")
    for name, k_rs, t_rs, k_np, t_np, diff in rows:
        per_rs, per_np = t_rs / k_rs, t_np / k_np
        print(
            f"| {name}, {k_rs:.0e} shapes (NumPy {k_np:.0e}) | {per_rs * 1e6:.2f} µs | "
            f"{per_np * 1e6:.2f} µs | {per_np / per_rs:.1f}× | {diff:.1e} |"
        )

    sw = swimrs.Swimmer(shape, n_boundary=1024)
    mat, rhs = sw._core.bie_system(np.array([0.5, -0.3, 0.8]), 1024)
    t_rs, x_rs = timed(swimrs._core.lu_solve, mat, rhs, repeat=7)
    t_np, x_np = timed(np.linalg.solve, mat, rhs, repeat=7)
    print()
    print(
        "| dense BIE solve, N=1024, 6 right-hand sides | swimrs (blocked LU, faer panels) "
        "| numpy.linalg.solve | swimrs / numpy | max diff |"
    )
    print("|---|---|---|---|---|")
    print(
        f"| best of 7 | {t_rs * 1e3:.1f} ms | {t_np * 1e3:.1f} ms | {t_rs / t_np:.2f} | "
        f"{np.abs(x_rs - x_np).max():.1e} |"
    )
    print(
        f"\n(threads: rayon {os.environ.get('RAYON_NUM_THREADS', 'all cores')}, "
        f"{os.cpu_count()} CPUs)"
    )


if __name__ == "__main__":
    main()
