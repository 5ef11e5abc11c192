"""Benchmark (optional): the 3-D added mass against Capytaine's constant-panel BEM.

Run:  python benches/bench_capytaine.py [--panels 10,20,40] [--mesh]

Needs ``capytaine`` (an optional extra, not installed by the package or by CI); without it the
script says so and exits 0. Capytaine solves the radiation problem with constant sources on
flat panels; with ``free_surface = inf`` and ``water_depth = inf`` its Green function is the
unbounded Rankine kernel, so its added mass is the one ``swimrs.spatial`` computes. The meshes
are the swimrs surfaces sampled on ``(n, 2n)`` rings of ``(theta, phi)`` (quadrilaterals, the
pole caps triangles).

Prints a Markdown table: per body and mesh, the panels, Capytaine's time and its error
(max-norm over the largest entry) against the swimrs solve at ``solver_tol = 1e-12`` (whose
own error estimate is printed), and swimrs's time to 1e-10.

With ``--mesh``: the panel solve of ``spatial.MeshShape`` (the polyhedron is the body) against
Capytaine on the same polyhedron, its faces cut into four zero, one and two times (the same
flat faces, smaller panels): Capytaine's values converge to the polyhedron's added mass, which
swimrs extrapolates. Two independent panel codes on one body.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from swimrs import spatial

try:
    import capytaine as cpt
except ImportError:  # pragma: no cover - optional
    cpt = None

MODES = [(2, 0), (3, 1), (4, -2), (5, 3), (6, 0), (7, -4), (8, 2), (8, -8)]


def mesh(shape, s, n: int):
    """A panel mesh of ``shape`` at ``s``: ``n`` latitude bands, ``2n`` meridians, outward."""
    th = np.linspace(0.0, np.pi, n + 1)[1:-1]
    ph = np.linspace(0.0, 2 * np.pi, 2 * n, endpoint=False)
    T, P = np.meshgrid(th, ph, indexing="ij")
    c = shape.centre(s)

    def point(t, p):
        r = shape.radius(s, t, p)
        return np.stack([r * np.sin(t) * np.cos(p), r * np.sin(t) * np.sin(p), r * np.cos(t)], -1)

    rings = point(T, P).reshape(-1, 3)
    north = point(np.array(0.0), np.array(0.0))
    south = point(np.array(np.pi), np.array(0.0))
    verts = np.vstack([rings, north, south]) - c
    m = 2 * n
    ni, si = len(rings), len(rings) + 1
    idx = lambda i, j: i * m + (j % m)  # noqa: E731
    faces = []
    for j in range(m):
        faces.append([ni, ni, idx(0, j + 1), idx(0, j)][::-1])
        faces.append([si, si, idx(n - 2, j), idx(n - 2, j + 1)][::-1])
    for i in range(n - 2):
        for j in range(m):
            faces.append([idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)])
    return cpt.Mesh(vertices=verts, faces=np.array(faces))


def capytaine_added_mass(m) -> np.ndarray:
    body = cpt.FloatingBody(
        mesh=m, dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)), center_of_mass=(0, 0, 0)
    )
    solver = cpt.BEMSolver()
    dofs = list(body.dofs)
    out = np.zeros((6, 6))
    for j, d in enumerate(dofs):
        pb = cpt.RadiationProblem(
            body=body, free_surface=np.inf, water_depth=np.inf, omega=1.0, rho=1.0, radiating_dof=d
        )
        r = solver.solve(pb)
        out[:, j] = [r.added_masses[k] for k in dofs]
    return out


def _midpoint(v: list, index: dict, a: int, b: int) -> int:
    p = tuple((np.array(v[a]) + np.array(v[b])) / 2)
    if p not in index:
        index[p] = len(v)
        v.append(p)
    return index[p]


def refined(vertices: np.ndarray, faces: np.ndarray, times: int):
    """The faces cut into four by their edges' midpoints ``times`` times (flat, so the same
    polyhedron), as a Capytaine mesh of triangles (the fourth vertex repeated)."""
    v, f = [tuple(p) for p in vertices], [tuple(t) for t in faces]
    for _ in range(times):
        index = {p: i for i, p in enumerate(v)}
        nf = []
        for a, b, c in f:
            ab, bc, ca = (_midpoint(v, index, x, y) for x, y in ((a, b), (b, c), (c, a)))
            nf += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
        f = nf
    quads = np.array([(a, b, c, c) for a, b, c in f])
    return cpt.Mesh(vertices=np.array(v), faces=quads)


def main_mesh() -> None:
    if cpt is None:
        print("capytaine is not installed (pip install capytaine): nothing to compare")
        return
    cpt.set_logging("ERROR")
    bodies = [
        spatial.MeshShape.box((1.0, 1.0, 1.0)),
        spatial.MeshShape.ellipsoid((1.0, 1.0, 1.0), 1),
        spatial.MeshShape.ellipsoid((1.5, 1.2, 1.0), 2),
    ]
    print("| polyhedron | swimrs (estimate, time) | Capytaine panels | time | difference |")
    print("|---|---|---|---|---|")
    for body in bodies:
        t0 = time.perf_counter()
        ref, info = spatial.added_mass(body, return_info=True)
        t_rs = time.perf_counter() - t0
        levels = []
        for k in range(3):
            m = refined(body.vertices, body.faces, k)
            t0 = time.perf_counter()
            am = capytaine_added_mass(m)
            levels.append(am)
            t_c = time.perf_counter() - t0
            err = np.abs(am - ref).max() / np.abs(ref).max()
            print(
                f"| {body.name}, {body.n_faces} faces | {info['estimate']:.1e} on "
                f"{info['n']} panels, {t_rs:.2f} s | {m.nb_faces} | {t_c:.2f} s | {err:.1e} |"
            )
        # Capytaine's own three levels extrapolated as swimrs does (observed order)
        a, b, c = levels
        p = np.log2(np.linalg.norm(b - a) / np.linalg.norm(c - b))
        ext = c + (c - b) / (2**p - 1)
        err = np.abs(ext - ref).max() / np.abs(ref).max()
        print(f"| {body.name} | | Capytaine extrapolated (order {p:.2f}) | | {err:.1e} |")
        sys.stdout.flush()


def main(panels: list[int]) -> None:
    if cpt is None:
        print("capytaine is not installed (pip install capytaine): nothing to compare")
        return
    cpt.set_logging("ERROR")
    rng = np.random.default_rng(1)
    bodies = [
        ("sphere", spatial.EllipsoidShape(), np.ones(3)),
        ("ellipsoid 1.5 : 1.2 : 1", spatial.EllipsoidShape(), np.array([1.5, 1.2, 1.0])),
        (
            "near-spherical, 8 modes to l = 8, eps 0.02",
            spatial.SphericalShape(MODES, eps=0.02),
            rng.uniform(-1, 1, len(MODES)),
        ),
    ]
    print("| body | panels | Capytaine time | Capytaine error | swimrs time (1e-10) |")
    print("|---|---|---|---|---|")
    for name, shape, s in bodies:
        ref, info = spatial.added_mass(shape, s, solver_tol=1e-12, return_info=True)
        t0 = time.perf_counter()
        spatial.added_mass(shape, s, solver_tol=1e-10)
        t_rs = time.perf_counter() - t0
        for n in panels:
            m = mesh(shape, s, n)
            t0 = time.perf_counter()
            am = capytaine_added_mass(m)
            t_c = time.perf_counter() - t0
            err = np.abs(am - ref).max() / np.abs(ref).max()
            print(
                f"| {name} (swimrs {info['method']}, estimate {info['estimate']:.0e}) | "
                f"{m.nb_faces} | {t_c:.2f} s | {err:.1e} | {t_rs * 1e3:.0f} ms |"
            )
        sys.stdout.flush()


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--panels", default="10,20,40")
    ap.add_argument("--mesh", action="store_true", help="MeshShape against Capytaine")
    args = ap.parse_args()
    if args.mesh:
        main_mesh()
    else:
        main([int(x) for x in args.panels.split(",")])
