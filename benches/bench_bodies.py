"""Benchmark: many bodies — the added mass of GSP's three-link chain with interaction, and one
stroke, swimrs against the NumPy/SciPy code a user would otherwise write.

Run:  python benches/bench_bodies.py [--shapes 20] [--stroke]

Prints Markdown tables measured in this one run:

- the links' (9, 9) added mass per shape: swimrs (adaptive, ``solver_tol=1e-12``, error
  estimate included) against a dense NumPy Nyström solve (``numpy_baseline.links_added_mass``)
  at the fixed resolution that reaches the same accuracy (checked: the largest difference);
- with ``--stroke``: the time of one stroke of the chain with interaction at rtol 1e-10 (the
  SciPy baseline of the issue is not written yet: the chain's kinematics in NumPy are).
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
from swimrs import gaits  # noqa: E402

A, B = 0.5, 0.05  # GSP's links: length 1, aspect 0.1


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--shapes", type=int, default=20)
    ap.add_argument("--stroke", action="store_true")
    args = ap.parse_args()
    rng = np.random.default_rng(3)
    sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), fluid_density=1.0, interaction=True)
    shapes = rng.uniform(-1.0, 1.0, (args.shapes, 2))
    sw.links_added_mass(shapes[0])  # warm up
    t = time.perf_counter()
    ours = [sw.links_added_mass(s) for s in shapes]
    t_rs = (time.perf_counter() - t) / len(shapes)
    info = sw.solver_info(shapes[0])
    rows = []
    for n in (128, 256):
        t = time.perf_counter()
        base = [nb.links_added_mass(*sw.poses(s), A, B, 1.0, n) for s in shapes]
        t_np = (time.perf_counter() - t) / len(shapes)
        diff = max(
            float(np.abs(a - b).max() / np.abs(a).max()) for a, b in zip(ours, base, strict=True)
        )
        rows.append((n, t_np, diff))
    print(f"links' added mass of GSP's 3-link chain, {len(shapes)} shapes in [-1, 1]^2")
    print(f"(swimrs: {info['n']} nodes at the first shape, estimate {info['estimate']:.1e})\n")
    print("| NumPy nodes per link | NumPy per shape | swimrs per shape | ratio | max rel. diff |")
    print("|---|---|---|---|---|")
    for n, t_np, diff in rows:
        print(
            f"| {n} | {t_np * 1e3:.1f} ms | {t_rs * 1e3:.1f} ms | {t_np / t_rs:.1f}x | {diff:.1e} |"
        )
    if args.stroke:
        g = gaits.Circle((0, 1), 0.6, 2 * np.pi, 2)
        t = time.perf_counter()
        tr = sw.simulate(g, 2 * np.pi, rtol=1e-10, atol=1e-12)
        t_stroke = time.perf_counter() - t
        print(f"\none stroke (rtol 1e-10), swimrs: {t_stroke:.2f} s, {len(tr.t)} output times")


if __name__ == "__main__":
    main()
