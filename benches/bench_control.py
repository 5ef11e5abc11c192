"""Benchmark: Monte Carlo rank scans, swimrs.control.rank_scan against the way a user would do
it with sympy: bracket the closed-form fields symbolically, ``lambdify`` the bracket matrix to
NumPy, evaluate it on the batch of states and take a batched ``numpy.linalg.svd``.

Run:  python benches/bench_control.py [--n 200000] [--n-full 2000]

Each side is timed best of five in the same run, the two sides alternating. The baseline runs
on swimrs' states and is checked to give the same ranks and the same non-null singular values
(max difference printed).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
import sympy as sp

from swimrs import control, paper


def baseline(model, impulse, depth):
    """``f(states) -> singular values (n, dim)`` from sympy brackets lambdified to NumPy."""
    sysm = model.control_system(impulse)
    words = control.lie_brackets_sympy(sysm, depth)
    mat = sp.Matrix.hstack(*words.values())
    fn = sp.lambdify([list(sysm.states)], list(mat), "numpy")  # row-major entries
    dim, m = mat.shape

    def run(states):
        entries = fn(list(states.T))  # arrays, or scalars for constant entries
        a = np.empty((len(states), dim, m))
        for i in range(dim):
            for j in range(m):
                a[:, i, j] = entries[i * m + j]
        norms = np.linalg.norm(a, axis=1)
        big = norms.max(axis=1, keepdims=True)
        keep = norms > 1e-12 * big
        a = np.where(keep[:, None, :], a / np.where(keep, norms, 1.0)[:, None, :], 0.0)
        return np.linalg.svd(a, compute_uv=False)

    return run


REPEAT = 5


def timed(f, *a, repeat=3, **k):
    """Result and best time of ``repeat`` calls (the machine is shared and noisy)."""
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        out = f(*a, **k)
        best = min(best, time.perf_counter() - t)
    return out, best


def closed_form_case(label, impulse, depth, n, threads_note):
    cf = paper.ClosedFormModel()
    dim = 6 if impulse == "zero" else 9
    lo, hi = -np.ones(dim), np.ones(dim)
    lo[2], hi[2] = -np.pi, np.pi
    control.rank_scan(cf, 1000, lo, hi, depth=depth, impulse=impulse, progress=False)  # compile
    run = baseline(cf, impulse, depth)
    # the two sides alternate, so that a slow spell of the machine hits both
    t_rs = t_np = np.inf
    for _ in range(REPEAT):
        res, t = timed(
            control.rank_scan, cf, n, lo, hi, depth=depth, impulse=impulse, progress=False, repeat=1
        )
        t_rs = min(t_rs, t)
        sv, t = timed(run, res.states, repeat=1)
        t_np = min(t_np, t)
    # non-null singular values agree to rounding; the null ones are both rounding noise
    live = res.singular_values > res.tol * res.singular_values[:, :1]
    diff = np.abs(sv[:, :dim] - res.singular_values)[live].max()
    null = max(sv[:, :dim][~live].max(initial=0), res.singular_values[~live].max(initial=0))
    ranks = (sv > res.tol * sv[:, :1]).sum(axis=1)
    same = bool(np.all(ranks == res.ranks))
    print(
        f"| {label} | {n / t_rs:,.0f} | {n / t_np:,.0f} | {t_np / t_rs:.1f}x | "
        f"{res.histogram} | {diff:.1e} | {null:.1e} | {same} |"
    )


def full_case(
    n, model="ConformalShape(2)", depth=2, label="full conformal m=2", kwargs="", scan=""
):
    if model.startswith("ConformalShape"):
        dim = 10
        lo, hi = -0.1 * np.ones(dim), 0.1 * np.ones(dim)
    else:
        dim = 9
        lo, hi = -np.ones(dim), np.ones(dim)
    lo[:6], hi[:6] = -1.0, 1.0
    lo[2], hi[2] = -np.pi, np.pi
    out = {}
    for threads in (1, 2):
        os.environ["RAYON_NUM_THREADS"] = str(threads)
        code = (
            "import numpy as np, time; from swimrs import ConformalShape, RadialShape, Swimmer,"
            f" control; sw=Swimmer({model}{kwargs});"
            f"lo=np.array({lo.tolist()}); hi=np.array({hi.tolist()});"
            f"control.rank_scan(sw, 50, lo, hi, depth={depth}, impulse='free',"
            f" progress=False{scan});"
            "best=1e9\n"
            "for _ in range(3):\n"
            "    t=time.perf_counter()\n"
            f"    r=control.rank_scan(sw, {n}, lo, hi, depth={depth}, impulse='free',"
            f" progress=False{scan})\n"
            "    best=min(best, time.perf_counter()-t)\n"
            "print(best, r.histogram)"
        )
        import subprocess
        import sys

        txt = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True).stdout
        t, hist = txt.split(" ", 1)
        out[threads] = (float(t), hist.strip())
    os.environ.pop("RAYON_NUM_THREADS", None)
    (t1, h), (t2, _) = out[1], out[2]
    print(
        f"| {label}, free impulse, depth {depth} | {n / t1:,.0f} (1 thread) | "
        f"{n / t2:,.0f} (2 threads) | {t1 / t2:.2f}x | {h} |"
    )


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=200_000)
    ap.add_argument("--n-full", type=int, default=2000)
    a = ap.parse_args()
    print("rank_scan throughput (states/s, 2 cores, best of 5, alternating) against sympy")
    print("lambdify + batched numpy SVD on the same states")
    print()
    print("| case | swimrs | baseline | speed-up | ranks | max sv diff | null sv | same ranks |")
    print("|---|---|---|---|---|---|---|---|")
    closed_form_case("closed form, p = 0, depth 1 (6x6)", "zero", 1, a.n, "")
    closed_form_case("closed form, free impulse, depth 2", "free", 2, a.n // 4, "")
    print()
    print("| case | 1 thread | 2 threads | scaling | ranks |")
    print("|---|---|---|---|---|")
    full_case(a.n_full)
    mb = "RadialShape.mason_burdick(0.1)"
    label = "full Mason-Burdick (star, adaptive N), s in [-1, 1]^3"
    full_case(2 * a.n_full, mb, 1, label)
    full_case(a.n_full, mb, 2, label)
    # a rank test needs far less than 1e-12 (its tolerance is 1e-8 of the largest singular value)
    loose = label + ", solver_tol 1e-9"
    full_case(2 * a.n_full, mb, 1, loose, ", solver_tol=1e-9")
    full_case(a.n_full, mb, 2, loose, ", solver_tol=1e-9")
    # the certified box model of the rigid rows on the scan's shape box (built by the warm-up
    # scan, then cached on the swimmer; the default from 20000 states)
    boxed = label + ", box model (local=True)"
    full_case(20 * a.n_full, mb, 1, boxed, scan=", local=True")
    full_case(10 * a.n_full, mb, 2, boxed, scan=", local=True")
    # depth 3: the jets of the exterior solve at every state (the box serves orders <= 2)
    full_case(max(a.n_full // 20, 10), mb, 3, label)


if __name__ == "__main__":
    main()
