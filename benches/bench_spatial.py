"""Benchmark: three dimensions — the added mass of a near-spherical body and one 3-D stroke,
swimrs against the NumPy/SciPy code a user would otherwise write.

Run:  python benches/bench_spatial.py [--shapes 5] [--stroke] [--derivatives] [--sources] [--mesh]

Prints Markdown tables measured in this one run:

- the (6, 6) added mass of near-spherical bodies with modes up to ``l = 8`` (random
  coefficients, ``eps = 0.02``) to ``solver_tol = 1e-10``: swimrs (adaptive in the degree,
  its estimate included) against ``spatial_baseline.added_mass`` (dense ``numpy.linalg.lstsq``
  with SciPy's harmonics) at the degree swimrs accepted; the largest difference is printed;
- with ``--stroke``: one loop of the axisymmetric swimmer ``(Y_20, Y_30)``, ``eps = 0.1``, at
  rtol 1e-10 from rest, swimrs against SciPy's DOP853 with a NumPy right-hand side (the
  cached-harmonics solve ``spatial_baseline.Cached`` at the degree swimrs uses, then
  ``xi = -A s'`` and the quaternion's rate); the final poses are compared.
- with ``--derivatives``: the exact shape derivatives (8, 6, 6) of that added mass to
  ``solver_tol = 1e-10`` against the central differences a user would take of swimrs's own
  ``added_mass`` (16 solves, step ``1e-4``); the differences' error against the exact ones is
  printed.
- with ``--sources``: the general source solve (a callable ellipsoid 1.5:1.2:1 and the
  near-spherical body as a callable) to ``solver_tol = 1e-10`` against
  ``spatial_baseline.sources_added_mass`` (FFT derivatives, ``numpy.linalg.lstsq``) at the
  resolution swimrs accepted; errors against Lamb and against the star solve are printed.

- with ``--mesh``: the panel solve on a mesh (``spatial.MeshShape``: the unit cube's 12 faces
  and a 320-face geodesic ellipsoid) at its default ``max_panels``, against
  ``spatial_baseline.mesh_added_mass``, the same levels and extrapolation written in NumPy
  (vectorised exact kernels, ``numpy.linalg.solve``); the difference is printed.

Capytaine (constant panels, a few per cent on the sphere) is the optional comparison of
``benches/bench_capytaine.py``, not part of this run.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import spatial_baseline as sb  # noqa: E402

from swimrs import gaits, spatial  # noqa: E402

MODES = [(2, 0), (3, 1), (4, -2), (5, 3), (6, 0), (7, -4), (8, 2), (8, -8)]


def bench_added_mass(n_shapes: int) -> None:
    rng = np.random.default_rng(1)
    shape = spatial.SphericalShape(MODES, eps=0.02)
    t_rs, t_np, diff, degrees, est = [], [], [], [], []
    for _ in range(n_shapes):
        s = rng.uniform(-1, 1, len(MODES))
        t0 = time.perf_counter()
        m, info = spatial.added_mass(shape, s, solver_tol=1e-10, return_info=True)
        t_rs.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        ref = sb.added_mass(MODES, 0.02, s, info["n"])
        t_np.append(time.perf_counter() - t0)
        diff.append(np.abs(m - ref).max() / np.abs(m).max())
        degrees.append(info["n"])
        est.append(info["estimate"])
    a, b = np.median(t_rs), np.median(t_np)
    print(
        "| added mass, near-spherical, modes to l = 8 (per shape) | swimrs | NumPy/SciPy | ratio |"
    )
    print("|---|---|---|---|")
    print(
        f"| {n_shapes} shapes, solver_tol 1e-10 (degree {min(degrees)}-{max(degrees)}, "
        f"estimate <= {max(est):.1e}; NumPy at the accepted degree, max rel. diff "
        f"{max(diff):.1e}) | {a * 1e3:.0f} ms | {b * 1e3:.0f} ms | {b / a:.1f}x |"
    )


def bench_stroke() -> None:
    modes, eps = [(2, 0), (3, 0)], 0.1
    sw = spatial.Swimmer(spatial.SphericalShape(modes, eps), solver_tol=1e-12)
    period = 2 * np.pi
    loop = gaits.Fourier(period, mean=[0.3, 0.2], cos=[[0.5, 0.0]], sin=[[0.0, 0.5]])
    t0 = time.perf_counter()
    tr = sw.simulate(loop, period, t_eval=[0, period], rtol=1e-10, atol=1e-12)
    t_rs = time.perf_counter() - t0
    degree = max(sw.solver_info(loop(t)[0])["n"] for t in np.linspace(0, period, 5))
    base = sb.Cached(modes, eps, degree)
    calls = [0]

    def rhs(t, y):
        calls[0] += 1
        s, ds = loop(t)
        m, n = base.locked(s)
        xi = -np.linalg.solve(m, n @ ds)
        q = y[:4]
        w = xi[3:]
        dq = 0.5 * np.array(
            [
                -q[1] * w[0] - q[2] * w[1] - q[3] * w[2],
                q[0] * w[0] + q[2] * w[2] - q[3] * w[1],
                q[0] * w[1] + q[3] * w[0] - q[1] * w[2],
                q[0] * w[2] + q[1] * w[1] - q[2] * w[0],
            ]
        )
        from swimrs.spatial.swimmer import rotation_matrices

        return np.concatenate([dq, rotation_matrices(q) @ xi[:3]])

    from scipy.integrate import solve_ivp

    t0 = time.perf_counter()
    sol = solve_ivp(
        rhs, (0, period), [1, 0, 0, 0, 0, 0, 0], method="DOP853", rtol=1e-10, atol=1e-12
    )
    t_np = time.perf_counter() - t0
    d = np.abs(sol.y[4:, -1] - tr.position[-1]).max()
    print()
    print("| one 3-D stroke, rtol 1e-10 | swimrs | SciPy DOP853 + NumPy | ratio |")
    print("|---|---|---|---|")
    print(
        f"| axisymmetric loop, net dz = {tr.net_motion()[2]:.6e} (final position diff {d:.1e}) "
        f"| {t_rs * 1e3:.0f} ms ({tr.report['samples']} solves, {tr.report['rhs']} rhs) "
        f"| {t_np:.1f} s ({calls[0]} rhs) | {t_np / t_rs:.0f}x |"
    )


def bench_derivatives() -> None:
    rng = np.random.default_rng(2)
    shape = spatial.SphericalShape(MODES, eps=0.02)
    s = rng.uniform(-1, 1, len(MODES))
    h = 1e-4
    t0 = time.perf_counter()
    fd = np.stack(
        [
            (
                spatial.added_mass(shape, s + h * e, solver_tol=1e-10)
                - spatial.added_mass(shape, s - h * e, solver_tol=1e-10)
            )
            / (2 * h)
            for e in np.eye(len(MODES))
        ]
    )
    t_fd = time.perf_counter() - t0
    print()
    print(
        "| shape derivatives (8, 6, 6) of the added mass, 8 modes to l = 8 | exact | "
        "central differences (16 solves at 1e-10) | ratio |"
    )
    print("|---|---|---|---|")
    ref = None
    for tol in (1e-10, 1e-8):
        t0 = time.perf_counter()
        d, info = spatial.added_mass_derivatives(
            shape, s, solver_tol=tol, max_degree=64, return_info=True
        )
        t_rs = time.perf_counter() - t0
        ref = d if ref is None else ref
        err = np.abs(fd - ref).max() / np.abs(ref).max()
        own = np.abs(d - ref).max() / np.abs(ref).max()
        print(
            f"| solver_tol {tol:.0e} (degree {info['n']}, estimate {info['estimate']:.1e}, "
            f"error {own:.1e}; the differences' error {err:.1e}) | {t_rs * 1e3:.0f} ms "
            f"| {t_fd * 1e3:.0f} ms | {t_fd / t_rs:.1f}x |"
        )


def bench_sources() -> None:
    """The general source solve on two static surfaces against the NumPy baseline at the
    resolution swimrs accepted (one solve, where swimrs's ladder solves every coarser one)."""
    rng = np.random.default_rng(1)
    sph = spatial.SphericalShape(MODES, eps=0.02)
    s = rng.uniform(-1, 1, len(MODES))
    c = sph.centre(s)

    def star(u, v):
        r = sph.radius(s, v, u)
        return (
            r * np.sin(v) * np.cos(u) - c[0],
            r * np.sin(v) * np.sin(u) - c[1],
            r * np.cos(v) - c[2],
        )

    egg = spatial.SurfaceShape(
        lambda u, v: (1.5 * np.sin(v) * np.cos(u), 1.2 * np.sin(v) * np.sin(u), np.cos(v))
    )
    cases = [
        ("ellipsoid 1.5:1.2:1 (callable)", egg, spatial.added_mass(ELL, [1.5, 1.2, 1.0])),
        ("near-spherical, modes to l = 8", spatial.SurfaceShape(star), None),
    ]
    print()
    print(
        "| source solve of a static surface, solver_tol 1e-10 | swimrs (whole ladder) | "
        "NumPy baseline (accepted N only) | ratio |"
    )
    print("|---|---|---|---|")
    for name, shape, exact in cases:
        t0 = time.perf_counter()
        m, info = spatial.added_mass(shape, solver_tol=1e-10, return_info=True)
        t_rs = time.perf_counter() - t0
        t0 = time.perf_counter()
        ref = sb.sources_added_mass(shape.rows, info["n"])
        t_np = time.perf_counter() - t0
        if exact is None:
            exact = spatial.added_mass(sph, s, solver_tol=1e-12)
        err = np.abs(m - exact).max() / np.abs(exact).max()
        err_np = np.abs(ref - exact).max() / np.abs(exact).max()
        print(
            f"| {name}: N = {info['n']}, estimate {info['estimate']:.1e}, error {err:.1e} "
            f"(NumPy {err_np:.1e}) | {t_rs * 1e3:.0f} ms | {t_np * 1e3:.0f} ms "
            f"| {t_np / t_rs:.1f}x |"
        )


def bench_mesh() -> None:
    """The panel solve on two meshes against the same computation in NumPy."""
    print()
    print("| panel solve on a mesh, default max_panels | swimrs | NumPy baseline | ratio |")
    print("|---|---|---|---|")
    for mesh in (spatial.MeshShape.box(), spatial.MeshShape.ellipsoid((1.5, 1.2, 1.0), 2)):
        t0 = time.perf_counter()
        m, info = spatial.added_mass(mesh, return_info=True)
        t_rs = time.perf_counter() - t0
        levels = len(info["tried"]) + 1
        t0 = time.perf_counter()
        ref = sb.mesh_added_mass(mesh.triangles(), levels)
        t_np = time.perf_counter() - t0
        diff = np.abs(m - ref).max() / np.abs(ref).max()
        print(
            f"| {mesh.name}, {mesh.n_faces} faces: {levels} levels to {info['n']} panels, order "
            f"{info['order']:.2f}, estimate {info['estimate']:.1e}, difference {diff:.1e} | "
            f"{t_rs:.2f} s | {t_np:.2f} s | {t_np / t_rs:.1f}x |"
        )


ELL = spatial.EllipsoidShape()

if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--shapes", type=int, default=5)
    ap.add_argument("--stroke", action="store_true")
    ap.add_argument("--derivatives", action="store_true")
    ap.add_argument("--sources", action="store_true")
    ap.add_argument("--mesh", action="store_true")
    args = ap.parse_args()
    bench_added_mass(args.shapes)
    if args.stroke:
        bench_stroke()
    if args.derivatives:
        bench_derivatives()
    if args.sources:
        bench_sources()
    if args.mesh:
        bench_mesh()
