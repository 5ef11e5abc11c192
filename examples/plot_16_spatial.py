"""
Three dimensions: Kirchhoff's tumbling spheroid and a near-spherical swimmer
============================================================================

``swimrs.spatial`` carries the planar machinery to a body in a 3-D ideal fluid: Lamb's added
masses of ellipsoids (exact, through Carlson's ``R_D``), the exterior solve outside
near-spherical bodies ``r = 1 + eps sum s_j Y_lm`` with its error estimate, a second solver
for any smooth closed surface, flat panels on a triangulated mesh, Kirchhoff's
equations on SE(3), and swimming by shape changes with the local connection.
"""

import matplotlib.pyplot as plt
import numpy as np

from swimrs import gaits, plotting, spatial

# %%
# The Munk moment
# ---------------
# A prolate spheroid translating along its axis is unstable: the fluid's moment turns it
# broadside. Started with a tiny transverse impulse, it tumbles; the energy and the Casimirs
# ``|P|^2``, ``P . Pi`` stay constant to rounding (the Gauss–Legendre integrator).

sw = spatial.Swimmer(spatial.EllipsoidShape(), mass=1.0)
tr = sw.simulate([3.0, 1.0, 1.0], 60.0, impulse=[1.0, 1e-3, 4e-4, 0, 0, 2e-4])
print("largest drift of the invariants:", max(tr.invariant_drift().values()))
fig = plotting.plot_path_3d(tr, sw.shape, outlines=5)

# %%
# The near-spherical solve converges geometrically
# ------------------------------------------------
# ``added_mass(..., return_info=True)`` reports every degree tried and the difference between
# successive ones; the call raises ``SolverError`` if ``solver_tol`` is not reached.

shape = spatial.SphericalShape([(2, 0), (3, 1), (3, -2)], eps=0.1)
m, info = spatial.added_mass(shape, [1.0, 0.7, -0.5], solver_tol=1e-13, return_info=True)
deg, est = zip(*[(n, e) for n, e in info["tried"] if np.isfinite(e)], strict=True)
fig, ax = plt.subplots(figsize=(5, 3.4), constrained_layout=True)
ax.semilogy(deg, est, "o-")
ax.set_xlabel("multipole degree $L$")
ax.set_ylabel("estimated relative error")
ax.set_title("near-spherical added mass, modes to $l = 3$")

# %%
# Any smooth closed surface: the second solver
# --------------------------------------------
# ``SurfaceShape`` takes a vectorised callable ``X(u, v)`` (azimuth ``u``, polar angle ``v``):
# here a bent, kidney-shaped body. ``added_mass`` solves the exterior problem by fundamental
# solutions on the double Fourier sphere, raising the resolution until two successive ones
# agree; the bend couples translation and rotation.


def banana(u, v):
    return (
        np.sin(v) * np.cos(u) + 0.4 * np.cos(v) ** 2,
        0.8 * np.sin(v) * np.sin(u),
        1.3 * np.cos(v),
    )


body = spatial.SurfaceShape(banana, name="banana")
m, info = spatial.added_mass(body, solver_tol=1e-10, return_info=True)
print(f"resolution N = {info['n']}, estimate {info['estimate']:.1e}")
print("coupling block (about the origin):\n", m[:3, 3:].round(4) + 0.0)
fig = plt.figure(figsize=(8, 3.6), constrained_layout=True)
ax = fig.add_subplot(1, 2, 1, projection="3d")
x, y, z = body.surface(n=40)
ax.plot_surface(x, y, z, color="tab:orange", alpha=0.8, linewidth=0)
ax.set_box_aspect((np.ptp(x), np.ptp(y), np.ptp(z)))
ax.view_init(elev=8, azim=-90)  # along y: the bend in the x-z plane
ax.set_yticks([])
ax.set_title("a bent body X(u, v)")
ax2 = fig.add_subplot(1, 2, 2)
res, est = zip(*info["tried"], strict=True)
ax2.semilogy(res, est, "o-")
ax2.axhline(1e-10, color="grey", lw=0.8, ls=":", label="solver_tol")
ax2.legend()
ax2.set_xlabel("resolution $N$ ($2N(N-1)$ nodes, $N^2/4$ sources)")
ax2.set_ylabel("difference from the previous $N$")
ax2.set_title("the source solve converges geometrically")

# %%
# A triangulated mesh: the polyhedron is the body
# -----------------------------------------------
# ``MeshShape`` takes vertices and faces (or ``MeshShape.read("body.stl")``, through meshio).
# The panel solve refines the panels within the flat faces and extrapolates, with its estimate.
# Geodesic meshes of the bent body above approach the smooth body's added mass at second order
# in the edge length: the polyhedron's error, not the solver's (its estimates are the crosses).

from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

faces, errors, estimates = [], [], []
for level in (0, 1, 2):
    mesh = spatial.MeshShape.from_surface(body, level)
    mm, mi = spatial.added_mass(mesh, max_panels=max(1280, 16 * mesh.n_faces), return_info=True)
    faces.append(mesh.n_faces)
    errors.append(np.abs(mm - m).max() / np.abs(m).max())
    estimates.append(mi["estimate"])
    print(
        f"{mesh.n_faces} faces: {mi['n']} panels, order {mi['order']:.2f}, "
        f"estimate {mi['estimate']:.1e}, difference from the smooth body {errors[-1]:.1e}"
    )
fig = plt.figure(figsize=(8, 3.6), constrained_layout=True)
ax = fig.add_subplot(1, 2, 1, projection="3d")
tri = mesh.triangles()
ax.add_collection3d(Poly3DCollection(tri, facecolor="tab:orange", edgecolor="k", lw=0.2))
lo, hi = tri.reshape(-1, 3).min(0), tri.reshape(-1, 3).max(0)
ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), zlim=(lo[2], hi[2]))
ax.set_box_aspect(hi - lo)
ax.view_init(elev=8, azim=-90)
ax.set_yticks([])
ax.set_title(f"its geodesic mesh, {mesh.n_faces} faces")
ax2 = fig.add_subplot(1, 2, 2)
ax2.loglog(faces, errors, "o-", label="mesh vs smooth body")
ax2.loglog(faces, estimates, "x", color="grey", ms=8, label="the panel solve's estimate")
ax2.loglog(faces, errors[0] * (np.array(faces) / faces[0]) ** -1.0, "k:", label="second order")
ax2.set_xticks(faces, [str(f) for f in faces])
ax2.minorticks_off()
ax2.set_xlabel("faces of the mesh")
ax2.set_ylabel("relative difference")
ax2.legend()
ax2.set_title("the polyhedron converges to the surface")

# %%
# A rigid mesh body tumbles
# -------------------------
# ``Swimmer(mesh)`` is a rigid body: the added mass by the panel solve about its centroid,
# the inertia of the uniform polyhedron, and Kirchhoff's equations. A flat box pushed along
# its long side with a little spin turns broadside, as the spheroid did.

flat = spatial.MeshShape.box((2.0, 1.0, 0.4))
tumbler = spatial.Swimmer(flat, mass=0.8)
tr = tumbler.simulate(None, 14.0, impulse=[1.0, 0.05, 0.0, 0.02, 0.0, 0.05])
print("largest drift of the invariants:", max(tr.invariant_drift().values()))
fig = plotting.plot_path_3d(tr, flat, outlines=6)

# %%
# Swimming along the axis
# -----------------------
# An axisymmetric family ``(Y_20, Y_30)`` swims along its axis by a loop in shape space; the
# same stroke traversed back and forth (reciprocal) goes nowhere: the scallop theorem.

swimmer = spatial.Swimmer(spatial.SphericalShape([(2, 0), (3, 0)], eps=0.1))
loop = gaits.Fourier(2 * np.pi, mean=[0.3, 0.2], cos=[[0.5, 0.0]], sin=[[0.0, 0.5]])
t = np.linspace(0, 2 * np.pi, 41)
tr = swimmer.simulate(loop, 2 * np.pi, t_eval=t)
fig, ax = plt.subplots(figsize=(5, 3.4), constrained_layout=True)
ax.plot(t, tr.position[:, 2], label="loop")
there = gaits.Fourier(2 * np.pi, mean=[0.3, 0.2], cos=[[0.5, 0.3]], sin=[[0.0, 0.0]])
ax.plot(t, swimmer.simulate(there, 2 * np.pi, t_eval=t).position[:, 2], "--", label="reciprocal")
ax.set_xlabel("$t$")
ax.set_ylabel("$z$ of the centre of mass")
ax.set_title("an axisymmetric 3-D swimmer over one stroke")
_ = ax.legend()

# %%
# The curvature of the 3-D connection
# -----------------------------------
# ``Swimmer.curvature`` is exact: ``F_ij = d_i A_j - d_j A_i - [A_i, A_j]`` from the
# differentiated exterior solve. On a slice of shape space of a family without symmetry every
# component of the se(3)-valued curvature is alive; a small loop about a point moves the body
# by ``-F pi r^2``.

generic = spatial.Swimmer(
    spatial.SphericalShape([(2, 1), (2, -1), (3, -2)], eps=0.15), solver_tol=1e-8
)
fig = plotting.plot_curvature_map_3d(generic, [0.3, -0.2, 0.4], (0, 1), extent=0.6, n=7)
