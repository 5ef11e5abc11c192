"""The panel solve on a closed triangulated surface (``spatial.MeshShape``).

Oracles: Lamb's added masses of the ellipsoid the geodesic meshes approach (second order in
the edge length, the whole 6x6 matrix); the general source solve on the smooth body a mesh
samples (an asymmetric body, so the translation-rotation coupling is checked too); the exact
transformation laws under a rotation and a translation of the mesh (the discretisation moves
with it); the estimate against a finer solve of the same polyhedron; and the mesh checks.
"""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import spatial


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


def test_geodesic_meshes_of_an_ellipsoid_converge_to_lamb_at_second_order() -> None:
    axes = (2.0, 1.0, 0.8)
    lamb = spatial.added_mass(spatial.EllipsoidShape(), list(axes))
    errors = []
    for level in (0, 1, 2):
        mesh = spatial.MeshShape.ellipsoid(axes, level)
        m, info = spatial.added_mass(
            mesh, max_panels=16 * mesh.n_faces, solver_tol=0.05, return_info=True
        )
        assert info["method"] == "panels" and info["estimate"] <= 0.05
        assert np.allclose(m, m.T, rtol=0, atol=1e-14 * np.abs(m).max())
        assert np.linalg.eigvalsh(m).min() > 0
        errors.append(_rel(m, lamb))
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    # the polyhedron's error in the geometry is O(h^2); the panel solve's is below its estimate
    assert errors[-1] < 0.04, errors
    assert rates[-1] > 1.7, (errors, rates)


def test_the_estimate_bounds_the_error_of_the_box() -> None:
    box = spatial.MeshShape.box()
    fine, fine_info = spatial.added_mass(box, max_panels=3072, solver_tol=0.5, return_info=True)
    for max_panels in (192, 768):
        m, info = spatial.added_mass(box, max_panels=max_panels, solver_tol=0.5, return_info=True)
        err = _rel(m, fine)
        assert err + fine_info["estimate"] <= info["estimate"], (max_panels, err, info)
    # a cube's translational added mass, 0.638 rho a^3, with no coupling and isotropic
    assert abs(fine[0, 0] - 0.638) < 0.638 * fine_info["estimate"] + 5e-4
    assert np.allclose(np.diag(fine)[:3], fine[0, 0], rtol=1e-12)
    assert np.abs(fine[:3, 3:]).max() < 1e-12
    assert 0.5 < fine_info["order"] < 2.0  # the edges' singularity: order about 1


def _rotation(angle: float, axis: np.ndarray) -> np.ndarray:
    a = axis / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def test_rotating_and_moving_the_mesh_transforms_the_matrix_exactly() -> None:
    egg = spatial.MeshShape.ellipsoid((1.3, 1.0, 0.7), 1)
    r = _rotation(0.7, np.array([1.0, 2.0, -0.5]))
    d = np.array([0.4, -0.3, 0.9])
    moved = spatial.MeshShape(egg.vertices @ r.T + d, egg.faces)
    m0 = spatial.added_mass(egg, max_panels=1280, solver_tol=0.5)
    m1 = spatial.added_mass(moved, max_panels=1280, solver_tol=0.5)
    # (v, w) about the origin is (v + w x d, w) about the moved body's reference point
    b = np.zeros((6, 6))
    b[:3, :3] = b[3:, 3:] = r
    dx = np.array([[0, -d[2], d[1]], [d[2], 0, -d[0]], [-d[1], d[0], 0]])
    x = np.eye(6)
    x[:3, 3:] = -dx
    expected = x.T @ (b @ m0 @ b.T) @ x
    assert _rel(m1, expected) < 1e-11
    assert np.abs(m1[:3, 3:]).max() > 0.1 * np.abs(m1).max()  # the coupling is tested


@pytest.mark.slow
def test_a_mesh_of_an_asymmetric_surface_approaches_the_source_solve() -> None:
    def pear(u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, ...]:
        # polynomials in the unit sphere's (x, y, z): smooth on the sphere, no mirror plane
        x, y, z = np.sin(v) * np.cos(u), np.sin(v) * np.sin(u), np.cos(v)
        return (
            x * (1 + 0.2 * z) + 0.1 * y * y,
            0.9 * y + 0.1 * x * z,
            z + 0.15 * x * x + 0.1 * x * y,
        )

    surface = spatial.SurfaceShape(pear, name="pear")
    smooth = spatial.added_mass(surface, solver_tol=1e-9)
    assert np.abs(smooth[:3, 3:]).max() > 0.05 * np.abs(smooth).max()
    errors = []
    for level in (1, 2):
        mesh = spatial.MeshShape.from_surface(surface, level)
        m = spatial.added_mass(mesh, max_panels=16 * mesh.n_faces, solver_tol=0.05)
        errors.append(_rel(m, smooth))
    assert errors[1] < 0.04 and errors[0] / errors[1] > 3.0, errors


def test_inward_faces_are_reversed_and_read_back_from_a_file(tmp_path) -> None:  # noqa: ANN001
    ball = spatial.MeshShape.ellipsoid((1.0, 0.9, 0.8), 1)
    inward = spatial.MeshShape(ball.vertices, ball.faces[:, ::-1])
    assert inward.reversed and not ball.reversed
    assert np.array_equal(inward.faces, ball.faces[:, [2, 0, 1]])  # a cyclic shift
    assert inward.volume() == pytest.approx(ball.volume(), rel=1e-14)
    m = spatial.added_mass(ball, max_panels=1280, solver_tol=0.5)
    assert np.allclose(spatial.added_mass(inward, max_panels=1280, solver_tol=0.5), m, 0, 1e-13)
    for ext in ("stl", "obj", "ply"):
        path = tmp_path / f"ball.{ext}"
        ball.write(path)
        back = spatial.MeshShape.read(path)
        assert back.n_faces == ball.n_faces and back.name == "ball"
        # an STL file keeps single precision
        tol = 1e-6 if ext == "stl" else 1e-13
        assert _rel(spatial.added_mass(back, max_panels=1280, solver_tol=0.5), m) < tol


def test_the_moments_of_a_box_are_exact() -> None:
    box = spatial.MeshShape(
        spatial.MeshShape.box((2.0, 3.0, 4.0)).vertices + 1.0, spatial.MeshShape.box().faces
    )
    area, volume, c = box.moments()
    assert area == pytest.approx(2 * (6 + 8 + 12), rel=1e-14)
    assert volume == pytest.approx(24.0, rel=1e-14)
    assert np.allclose(c, 1.0, atol=1e-14)


def _octahedron() -> tuple[np.ndarray, np.ndarray]:
    v = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
    f = np.array(
        [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]]
    )
    return v, f


def test_broken_meshes_are_refused_by_name() -> None:
    v, f = _octahedron()
    assert spatial.MeshShape(v, f).volume() == pytest.approx(4 / 3, rel=1e-14)
    # two tetrahedra sharing the edge (0, 1): B is A turned by pi about the x axis
    tets = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0, -1, 0], [0, 0, -1]], float)
    a = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    b = [[0, 4, 1], [0, 1, 5], [0, 5, 4], [1, 4, 5]]
    cases = {
        "belongs to no other face": (v, f[:-1]),
        "oriented inconsistently": (v, np.vstack([f[:-1], f[-1:, ::-1]])),
        "repeats a vertex": (v, np.vstack([f[:-1], [[0, 0, 5]]])),
        # a face through three collinear points
        "degenerate": (np.vstack([v, [[0.5, 0.5, 0.0]]]), np.vstack([f, [[0, 6, 2]]])),
        "more than one closed surface": (np.vstack([v, v + 5]), np.vstack([f, f + 6])),
        "belongs to 4 faces": (tets, np.array(a + b)),
    }
    for what, (vv, ff) in cases.items():
        with pytest.raises(swimrs.ShapeError, match=what):
            spatial.MeshShape(vv, ff)


def test_a_surface_passing_through_itself_is_refused() -> None:
    box = spatial.MeshShape.box()
    v = box.vertices.copy()
    v[7] = [-1.0, -0.2, 0.1]  # a corner pulled through the opposite faces
    mesh = spatial.MeshShape(v, box.faces)  # closed and oriented: only the solve can tell
    with pytest.raises(swimrs.ShapeError, match="passes through itself: faces 0 and 2 cross"):
        spatial.added_mass(mesh, max_panels=192, solver_tol=0.5)


def test_far_from_the_origin_the_body_and_its_estimate_are_the_same() -> None:
    box = spatial.MeshShape.box((1.0, 0.7, 0.4))
    far = spatial.MeshShape(box.vertices + [3e6, -1e6, 2e6], box.faces)
    near = spatial.Swimmer(box, max_panels=768, solver_tol=0.05)
    moved = spatial.Swimmer(far, max_panels=768, solver_tol=0.05)
    _, info = spatial.added_mass(box, max_panels=768, solver_tol=0.05, return_info=True)
    _, far_info = spatial.added_mass(far, max_panels=768, solver_tol=0.05, return_info=True)
    assert far_info["estimate"] == pytest.approx(info["estimate"], rel=1e-6)
    # about the centroid, 3e6 away: the rounding of the coordinates, 1e-16 * 3e6 / 0.4
    assert _rel(moved.mass_matrix([]), near.mass_matrix([])) < 1e-8
    assert far.volume() == pytest.approx(box.volume(), rel=1e-9)
    assert np.allclose(far.inertia(2.0), box.inertia(2.0), rtol=0, atol=1e-9)


def test_bad_arguments_name_the_value_and_range() -> None:
    v, f = _octahedron()
    mesh = spatial.MeshShape(v, f)
    with pytest.raises(swimrs.InputError, match="max_panels"):
        spatial.added_mass(mesh, max_panels=10)
    with pytest.raises(swimrs.SolverError, match="refined twice"):
        spatial.added_mass(spatial.MeshShape.ellipsoid((1, 1, 1), 3), max_panels=8192)
    with pytest.raises(swimrs.SolverError, match="did not reach solver_tol"):
        spatial.added_mass(mesh, max_panels=128, solver_tol=1e-6)
    with pytest.raises(swimrs.InputError, match="method='star'"):
        spatial.added_mass(mesh, method="star")
    with pytest.raises(swimrs.InputError, match="for a MeshShape"):
        spatial.added_mass(spatial.EllipsoidShape(), method="panels")
    with pytest.raises(swimrs.InputError, match="no shape parameters"):
        spatial.added_mass(mesh, [1.0])
    with pytest.raises(swimrs.InputError, match="no parameters"):
        spatial.added_mass_derivatives(mesh)
    with pytest.raises(swimrs.InputError, match=r"shape \(n, 3\)|shape \(\.\.\., 3\)"):
        spatial.MeshShape(v[:, :2], f)
    with pytest.raises(swimrs.InputError, match=r"faces\[8, 2\] = 9 is not .* \[0, 5\]"):
        spatial.MeshShape(v, np.vstack([f, [[0, 1, 9]]]))
    with pytest.raises(swimrs.InputError, match="integer"):
        spatial.MeshShape(v, f + 0.5)
    with pytest.raises(swimrs.InputError, match="dtype bool"):
        spatial.MeshShape(v, f > 2)
    with pytest.raises(swimrs.InputError, match="is not a vertex index"):
        spatial.MeshShape(v, np.vstack([f, [[0, 1, 2**63]]]).astype(np.uint64))
    with pytest.raises(swimrs.InputError, match="at least 4 vertices"):
        spatial.MeshShape(v[:3], f[:1])
    with pytest.raises(swimrs.InputError, match="level"):
        spatial.MeshShape.ellipsoid((1, 1, 1), 9)
    with pytest.raises(swimrs.InputError, match="cannot read"):
        spatial.MeshShape.read("/nonexistent/ball.stl")


def test_a_numpy_implementation_of_the_same_solve_agrees_to_rounding() -> None:
    """benches/spatial_baseline.mesh_added_mass: the same kernels, levels and extrapolation,
    written apart in NumPy (vectorised, numpy.linalg.solve), on an off-centre body."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benches"))
    import spatial_baseline as sb

    egg = spatial.MeshShape.ellipsoid((1.3, 1.0, 0.7), 0)
    body = spatial.MeshShape(egg.vertices @ _rotation(0.4, np.ones(3)).T + 0.3, egg.faces)
    m, info = spatial.added_mass(body, max_panels=1280, solver_tol=0.5, return_info=True)
    ref = sb.mesh_added_mass(body.triangles(), len(info["tried"]) + 1)
    assert _rel(m, ref) < 1e-12


def test_a_rigid_mesh_body_tumbles_by_kirchhoff_with_its_invariants_kept() -> None:
    box = spatial.MeshShape.box((2.0, 1.0, 0.5))
    # the inertia of the uniform box, exact: M (b^2 + c^2) / 12, ...
    assert np.allclose(np.diag(box.inertia(12.0)), [1.25, 4.25, 5.0], rtol=0, atol=1e-13)
    sw = spatial.Swimmer(box, mass=1.0, max_panels=768, solver_tol=0.05)
    moved = spatial.Swimmer(
        spatial.MeshShape(box.vertices + [0.3, -1.0, 2.0], box.faces),
        mass=1.0,
        max_panels=768,
        solver_tol=0.05,
    )
    # about the centroid: the same body anywhere in the coordinates
    assert _rel(moved.mass_matrix([]), sw.mass_matrix([])) < 1e-11
    tr = sw.simulate(None, 100.0, impulse=[1.0, 0.2, 0.1, 0.05, -0.02, 0.01], rtol=1e-10)
    drift = tr.invariant_drift()
    assert max(drift["energy"], drift["P.P"], drift["P.Pi"]) < 1e-12, drift
    assert drift["spatial impulse"] < 1e-8, drift
    with pytest.raises(swimrs.InputError, match="rigid body"):
        sw.connection([])
    with pytest.raises(swimrs.InputError, match="rigid body"):
        sw.curvature([])
