"""Benchmark: the exact gradient of a stroke's net motion in its Fourier coefficients (forward
sensitivities in Rust) against the baseline a user would write: central differences over
``holonomy`` (2 P simulations), the same tolerances.

Run:  python benches/bench_design.py

Then: a 4th-order gait optimisation with these gradients against the same SciPy optimiser with
finite-difference gradients over simulations (same start, constraint and tolerance).

Prints a Markdown table (time per gradient, ratio, largest difference) measured in this run.
"""

from __future__ import annotations

import time

import numpy as np

import swimrs
from swimrs import design, gaits, paper


def stroke(n: int, harmonics: int, scale: float) -> gaits.Fourier:
    rng = np.random.default_rng(1)
    return gaits.Fourier(
        2 * np.pi,
        rng.normal(size=n) * scale,
        rng.normal(size=(harmonics, n)) * scale,
        rng.normal(size=(harmonics, n)) * scale,
    )


def fd_gradient(model, g: gaits.Fourier, h: float = 1e-6) -> np.ndarray:
    theta = design.fourier_coefficients(g)
    n, k = g.n_params, g.cos.size
    cols = []
    for j in range(len(theta)):
        e = np.zeros_like(theta)
        e[j] = h

        def at(v: np.ndarray) -> np.ndarray:
            mean, cos, sin = v[:n], v[n : n + k].reshape(-1, n), v[n + k :].reshape(-1, n)
            return model.holonomy(gaits.Fourier(g.period, mean, cos, sin))

        cols.append((at(theta + e) - at(theta - e)) / (2 * h))
    return np.array(cols).T


def best(f, repeat: int) -> tuple[float, object]:
    out, times = None, []
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    return min(times), out


def main() -> None:
    cases = [
        ("closed form, H=4", paper.ClosedFormModel(), 4, 0.3, 5),
        ("conformal m=2 (spectral), H=4", swimrs.Swimmer(swimrs.ConformalShape(2)), 4, 0.04, 3),
        (
            "Mason-Burdick (star), H=1",
            swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1)),
            1,
            0.4,
            1,
        ),
    ]
    print(
        "| net-motion gradient | P | exact (sensitivities) | central differences | ratio "
        "| max diff / max |"
    )
    print("|---|---|---|---|---|---|")
    for name, model, harmonics, scale, repeat in cases:
        g = stroke(model.n_params, harmonics, scale)
        te, (_, jac) = best(lambda m=model, g=g: design.net_motion_gradient(m, g), repeat)
        tf, fd = best(lambda m=model, g=g: fd_gradient(m, g), 1)
        diff = np.abs(jac - fd).max() / np.abs(jac).max()
        print(
            f"| {name} | {jac.shape[1]} | {te * 1e3:.1f} ms | {tf * 1e3:.0f} ms | "
            f"{tf / te:.1f}× | {diff:.1e} |"
        )


def optimizer_bench() -> None:
    """optimize_gait (exact gradients) against the same SLSQP with SciPy's finite-difference
    gradients over simulations (holonomy), the same start, constraint and tolerance: the
    conformal m=2 swimmer at order 4 (margin 0.3), the full Mason-Burdick one at order 1
    (margin 0.5)."""
    optimizer_case(swimrs.Swimmer(swimrs.ConformalShape(2)), "conformal m=2", 4, 0.3)
    mb = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    optimizer_case(mb, "Mason-Burdick full model", 1, 0.5)


def optimizer_case(model, label: str, h: int, margin: float) -> None:
    from scipy.optimize import minimize

    print()
    print(
        f"| order-{h} gait optimisation, {label}, direction x, margin {margin} | time "
        "| efficiency | evaluations |"
    )
    print("|---|---|---|---|")
    n = model.n_params
    # the random start optimize_gait draws for seed 0 (its first start), which it optimises by
    # continuation in the order; the baseline gets the same start, shrunk into the sampled set
    feasible = design.Constraint(model, h, 2 * np.pi, margin, None).feasible
    theta0 = design.optimal._random_start(np.random.default_rng(0), n * (1 + 2 * h), n, 1 - margin)
    t = time.perf_counter()
    res = design.optimize_gait(model, "x", order=h, margin=margin, seed=0)
    te = time.perf_counter() - t
    print(f"| exact gradients (swimrs) | {te:.1f} s | {res.efficiency:.8f} | {len(res.history)} |")

    eff = design.Efficiency(
        model, np.array([1.0, 0, 0]), "euclidean_length", h, 2 * np.pi, (0, 0, 0)
    )
    calls = [0]

    cons = _constraint_of(model, h, margin)
    outer = design.Constraint(model, h, 2 * np.pi, 0.5 * margin, None)

    def value(theta: np.ndarray) -> float:
        calls[0] += 1
        if not outer.ok(theta):
            return design.WALL  # the same wall as optimize_gait's, at half the margin
        g = eff.gait(theta)
        return -model.holonomy(g)[0] / eff.cost(theta)[0]

    t = time.perf_counter()
    fd = minimize(
        value,
        feasible(theta0),
        method="SLSQP",
        constraints=[cons],
        options={"maxiter": 200, "ftol": 1e-12},
    )
    tf = time.perf_counter() - t
    # its last iterate may sit just outside the sampled set (SLSQP's constraint tolerance):
    # shrunk back in, as optimize_gait does with its own
    eta_fd = -value(feasible(fd.x))
    print(f"| SciPy SLSQP, finite-difference gradients | {tf:.1f} s | {eta_fd:.8f} | {calls[0]} |")
    print(f"\nspeed-up {tf / te:.1f}×, efficiencies differ by {abs(res.efficiency - eta_fd):.1e}")


def _constraint_of(model, h: int, margin: float) -> dict:
    """The sampled admissibility constraint optimize_gait uses."""
    c = design.Constraint(model, h, 2 * np.pi, margin, None)
    return {"type": "ineq", "fun": lambda theta: c(theta)[0]}


def plan_bench() -> None:
    """design.plan on the three models (reach only, and with the cost minimised) against the
    baseline a user would write for reaching: SciPy's least_squares (trust region, the
    underdetermined pose equations) from the same guess, with finite-difference Jacobians over
    simulations."""
    from scipy.optimize import least_squares

    from swimrs.design import planning as _planning

    print()
    print(
        "| plan, target | reach (swimrs) | reach (SciPy least_squares, FD) | ratio "
        "| + cost minimised | error | cost reach → min |"
    )
    print("|---|---|---|---|---|---|---|")
    cases = [
        ("closed form", paper.ClosedFormModel(), 0.01, True),
        ("conformal m=2", swimrs.Swimmer(swimrs.ConformalShape(2)), 0.05, True),
        (
            "Mason-Burdick (star)",
            swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1)),
            0.01,
            False,
        ),
    ]
    for name, model, scale, baseline in cases:
        for tgt in ((1.0, 0.0, 0.0), (1.0, -0.5, 1.0)):
            target = scale * np.array(tgt)
            order = 4 if baseline else 2
            t = time.perf_counter()
            raw = design.plan(model, target, order=order, optimize=False)
            tr = time.perf_counter() - t
            t = time.perf_counter()
            best = design.plan(model, target, order=order) if baseline else None
            to = time.perf_counter() - t
            base = "—"
            ratio = "—"
            if baseline:
                st = _planning._Stage(
                    model,
                    order,
                    2 * np.pi,
                    np.zeros(model.n_params),
                    target,
                    np.zeros(3),
                    "euclidean_energy",
                    0.1,
                    None,
                    1e-11,
                    100,
                )
                z0 = st.guess(np.zeros(3))

                def resid(z, st=st, model=model):
                    if not st.admissible(z):
                        return np.full(3, 1e3)
                    return model.holonomy(st.red.gait(z)) - st.rel

                t = time.perf_counter()
                ls = least_squares(resid, z0, method="trf", xtol=1e-15, ftol=1e-15, gtol=1e-15)
                tb = time.perf_counter() - t
                base = f"{tb:.2f} s (|r| {np.linalg.norm(ls.fun):.0e})"
                ratio = f"{tb / tr:.1f}×"
            costs = f"{raw.cost:.4g} → {best.cost:.4g}" if best else f"{raw.cost:.4g}"
            err = max(raw.error, best.error if best else 0.0)
            mini = f"{to:.2f} s" if best else "—"
            where = ", ".join(f"{v:g}" for v in target)
            print(
                f"| {name}, ({where}) | {tr:.2f} s | {base} | {ratio} | {mini} "
                f"| {err:.1e} | {costs} |"
            )


if __name__ == "__main__":
    main()
    optimizer_bench()
    plan_bench()
