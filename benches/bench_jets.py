"""Benchmark: the full Mason–Burdick swimmer (eps 0.1) at the speed of its caricature.

Run:  python benches/bench_jets.py

1. Shape jets of the exterior solve: ``connection_derivatives(s, order)`` for orders 1-6, and
   ``control.lie_rank`` at depth 1-3 (Taylor series along a direction lattice, one LU per shape).
2. The certified local model (Chebyshev box of the rigid rows, ``Swimmer.local_model``) against
   the differentiated exterior solve: one stroke's net motion and its exact gradient
   (``design.net_motion_gradient``, 4 harmonics) with the model and without it, and the
   baseline a user would write, central differences over ``holonomy`` (2 P simulations);
   the largest differences of the net motion and the Jacobian between the three; a stroke too
   large for a box, served by the model along the stroke, against the solve.
3. Design on the full model: ``design.plan(sw, (0.02, 0, 0))`` and
   ``design.optimize_gait(sw, "x", order=2)`` with defaults.

Prints Markdown tables measured in this run.
"""

from __future__ import annotations

import time

import numpy as np
from bench_design import best, fd_gradient  # the same baseline and timer

import swimrs
from swimrs import control, design, gaits


def swimmer() -> swimrs.Swimmer:
    return swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))


def jets() -> None:
    sw = swimmer()
    s = np.array([0.3, -0.2, 0.1])
    print("| shape jets (MB eps 0.1, s = (0.3, -0.2, 0.1)) | time | worst order estimate |")
    print("|---|---|---|")
    for order in (1, 2, 3, 4, 6):
        t, _ = best(lambda o=order: sw.connection_derivatives(s, order=o), 5)
        info = sw.solver_info(s, order=order)
        est = max(info.get("order_estimates", [info["estimate"]]))
        print(f"| connection_derivatives order {order} | {1e3 * t:.2f} ms | {est:.1e} |")
    q = np.concatenate([[0.0, 0.0, 0.0], s])
    for depth in (1, 2, 3):
        t, r = best(lambda d=depth: control.lie_rank(sw, q, depth=d), 3)
        print(f"| lie_rank depth {depth} (rank {r.rank}) | {1e3 * t:.1f} ms | |")


def local() -> None:
    rng = np.random.default_rng(3)
    h = 4
    g = gaits.Fourier(
        2 * np.pi,
        rng.normal(size=3) * 0.1,
        rng.normal(size=(h, 3)) * 0.3,
        rng.normal(size=(h, 3)) * 0.3,
    )
    sw = swimmer()
    t_build, _ = best(lambda: design.net_motion_gradient(sw, g, rtol=1e-10, atol=1e-12), 1)
    box = sw.local_model
    t_loc, (net_l, jac_l) = best(
        lambda: design.net_motion_gradient(sw, g, rtol=1e-10, atol=1e-12), 3
    )
    t_dir, (net_d, jac_d) = best(
        lambda: design.net_motion_gradient(sw, g, rtol=1e-10, atol=1e-12, local=False), 1
    )
    t_ref, (net_r, jac_r) = best(lambda: design.net_motion_gradient(sw, g, local=False), 1)
    t_fd, jac_fd = best(lambda: fd_gradient(sw, g), 1)
    scale = np.abs(jac_r).max()
    print()
    print(
        f"local model: box degrees {box['degrees']}, {box['terms']} terms x 18 rows, estimate "
        f"{box['estimate']:.1e} (solver_tol {box['tol']:.0e}); built and first stroke "
        f"{t_build:.2f} s"
    )
    print()
    print(
        "| net motion + gradient, H=4, P=27 (MB eps 0.1) | time | vs FD | max abs dnet "
        "| max abs dJ / max abs J |"
    )
    print("|---|---|---|---|---|")
    rows = [
        ("local model, rtol 1e-10", t_loc, net_l, jac_l),
        ("exterior solve, rtol 1e-10", t_dir, net_d, jac_d),
        ("exterior solve, rtol 1e-12 (reference)", t_ref, net_r, jac_r),
    ]
    for name, t, net, jac in rows:
        dnet = np.abs(net - net_r).max()
        djac = np.abs(jac - jac_r).max() / scale
        print(f"| {name} | {1e3 * t:.0f} ms | {t_fd / t:.0f}x | {dnet:.1e} | {djac:.1e} |")
    djac = np.abs(jac_fd - jac_r).max() / scale
    print(
        f"| baseline: central differences of holonomy | {1e3 * t_fd:.0f} ms | 1x | | {djac:.1e} |"
    )


def along() -> None:
    """A stroke too large for a certified box (amplitude 6 in s2, eps s = 0.6): the rows come
    from the model along the stroke."""
    g = gaits.Fourier(
        2 * np.pi, np.zeros(3), np.array([[1.0, 6.0, 0.5]]), np.array([[0.5, 0.0, 1.0]])
    )
    sw = swimmer()
    t_a, (net_a, jac_a) = best(lambda: design.net_motion_gradient(sw, g, rtol=1e-10, atol=1e-12), 1)
    info = sw.local_model
    t_d, (net_d, jac_d) = best(
        lambda: design.net_motion_gradient(sw, g, rtol=1e-10, atol=1e-12, local=False), 1
    )
    dnet = np.abs(net_a - net_d).max()
    djac = np.abs(jac_a - jac_d).max() / np.abs(jac_d).max()
    print()
    print(
        "| large stroke (no box), H=1, rtol 1e-10 | time | max abs dnet | max abs dJ / max abs J |"
    )
    print("|---|---|---|---|")
    print(
        f"| model along the stroke ({info['last_size']} samples) | {t_a:.2f} s | "
        f"{dnet:.1e} | {djac:.1e} |"
    )
    print(f"| exterior solve at every right-hand side | {t_d:.2f} s | | |")


def design_runs() -> None:
    import scipy.optimize  # noqa: F401  (imports outside the timings)
    import sympy  # noqa: F401

    print()
    print("| design on MB eps 0.1, defaults | time | result |")
    print("|---|---|---|")
    sw = swimmer()
    t, p = best(lambda: design.plan(sw, (0.02, 0, 0)), 1)
    print(f"| plan(sw, (0.02, 0, 0)) | {t:.1f} s | error {p.error:.1e}, cost {p.cost:.4f} |")
    sw = swimmer()
    budget = 300.0
    t0 = time.perf_counter()

    def enough(_r) -> None:
        if time.perf_counter() - t0 > budget:
            raise StopIteration

    t, o = best(lambda: design.optimize_gait(sw, "x", order=2, callback=enough), 1)
    print(
        f"| optimize_gait(sw, 'x', order=2), stopped after {budget:.0f} s | {t:.1f} s | "
        f"success {o.success}, efficiency {o.efficiency:.5f}, {len(o.history)} iterations: "
        f"{o.message} |"
    )


def main() -> None:
    jets()
    local()
    along()
    design_runs()


if __name__ == "__main__":
    main()
