"""Benchmark: many bodies — the added mass of GSP's three-link chain with interaction, and one
stroke, swimrs against the NumPy/SciPy code a user would otherwise write.

Run:  python benches/bench_bodies.py [--shapes 20] [--stroke]

Prints Markdown tables measured in this one run:

- the links' (9, 9) added mass per shape: swimrs (adaptive, ``solver_tol=1e-12``, error
  estimate included) against a dense NumPy Nyström solve (``numpy_baseline.links_added_mass``)
  at the fixed resolution that reaches the same accuracy (checked: the largest difference);
- with ``--stroke``: one stroke of the chain with interaction at rtol 1e-10, zero impulse,
  swimrs against SciPy's DOP853 with a NumPy right-hand side (the chain's kinematics by the
  complex step, the links' added mass by the dense Nystrom solve, ``xi = -A(s) s'``; slow).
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


def chain_form(s: np.ndarray, n: int, rho: float = 1.0, mass: float = 1.0) -> np.ndarray:
    """The full (3 + 2)^2 mass matrix of GSP's 3-link chain with interaction, in NumPy: link
    poses in the centre-of-mass, mean-angle frame, their rates by the complex step, the body
    form, and F^T M F with M from ``numpy_baseline.links_added_mass``."""
    tip = A + 0.05

    def poses(s):
        th = np.concatenate([[0.0], np.cumsum(s)]).astype(s.dtype)
        x = [np.zeros(2, dtype=s.dtype)]
        for k in range(2):
            e0 = np.array([np.cos(th[k]), np.sin(th[k])])
            e1 = np.array([np.cos(th[k + 1]), np.sin(th[k + 1])])
            x.append(x[k] + tip * (e0 + e1))
        xs = np.array(x)
        tr = th.mean()
        rot = np.array([[np.cos(tr), np.sin(tr)], [-np.sin(tr), np.cos(tr)]])
        return (xs - xs.mean(0)) @ rot.T, th - tr

    c, phi = poses(s)
    dc, dphi = np.zeros((3, 2, 2)), np.zeros((3, 2))
    for j in range(2):
        sc = s.astype(complex)
        sc[j] += 1e-30j
        cc, pc = poses(sc)
        dc[:, :, j], dphi[:, j] = cc.imag / 1e-30, pc.imag / 1e-30
    m = nb.links_added_mass(c[:, 0] + 1j * c[:, 1], phi, A, B, rho, n)
    f = np.zeros((9, 5))
    body = np.zeros((5, 5))
    mk = mass / 3
    for k in range(3):
        jac = np.zeros((3, 5))
        jac[0, 0] = jac[1, 1] = jac[2, 2] = 1.0
        jac[0, 2], jac[1, 2] = -c[k, 1], c[k, 0]
        jac[:2, 3:], jac[2, 3:] = dc[k], dphi[k]
        body += jac.T @ np.diag([mk, mk, mk * (A**2 + B**2) / 4]) @ jac
        # the link's rigid motion about the origin: v = v_c - i w c, w
        f[3 * k : 3 * k + 3] = jac
        f[3 * k, :] += c[k, 1] * jac[2]
        f[3 * k + 1, :] -= c[k, 0] * jac[2]
    return body + f.T @ m @ f


def baseline_stroke(n: int, rtol: float) -> tuple[float, np.ndarray, int]:
    from scipy.integrate import solve_ivp

    g = gaits.Circle((0, 1), 0.6, 2 * np.pi, 2)
    calls = [0]

    def rhs(t, y):
        calls[0] += 1
        s, u = g(t)
        full = chain_form(np.asarray(s, float), n)
        xi = -np.linalg.solve(full[:3, :3], full[:3, 3:] @ np.asarray(u, float))
        c, sn = np.cos(y[2]), np.sin(y[2])
        return [c * xi[0] - sn * xi[1], sn * xi[0] + c * xi[1], xi[2]]

    t = time.perf_counter()
    sol = solve_ivp(rhs, (0, 2 * np.pi), [0.0, 0.0, 0.0], method="DOP853", rtol=rtol, atol=1e-12)
    return time.perf_counter() - t, sol.y[:, -1], calls[0]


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
        sw.simulate(g, 2 * np.pi, rtol=1e-10, atol=1e-12)  # warm up
        t = time.perf_counter()
        tr = sw.simulate(g, 2 * np.pi, rtol=1e-10, atol=1e-12)
        t_rs = time.perf_counter() - t
        t_np, end, calls = baseline_stroke(256, 1e-10)
        diff = float(np.abs(tr.pose[-1] - end).max())
        print("\none stroke of the 3-link chain with interaction, rtol 1e-10\n")
        print("| | time | right-hand sides | final pose difference |")
        print("|---|---|---|---|")
        print(f"| SciPy DOP853 + NumPy (256 nodes per link) | {t_np:.1f} s | {calls} | |")
        print(
            f"| swimrs ({tr.solver_info['method']}) | {t_rs * 1e3:.0f} ms | "
            f"{tr.solver_info.get('samples', '-')} solves | {diff:.1e} |"
        )
        print(f"\nratio {t_np / t_rs:.0f}x")


if __name__ == "__main__":
    main()
