"""Three dimensions: rigid and near-spherical bodies in an unbounded 3-D ideal fluid.

The paper's first perspective [ZC, § 6]: the same geometry on SE(3). This subpackage mirrors
the planar API:

- shapes: :class:`EllipsoidShape` (semi-axes as the shape parameters; Lamb's added masses
  through Carlson's ``R_D``, exact) and :class:`SphericalShape` (``r = 1 + eps sum s_j Y_j``,
  real spherical harmonics, the 3-D Mason–Burdick family), and :class:`SurfaceShape` (any
  smooth closed surface ``X(u, v)``, a map of the sphere, static) and :class:`MeshShape` (a
  closed triangulated surface, read from a file by meshio; the polyhedron is the body);
- :func:`added_mass`: the (6, 6) fluid added mass over ``(v_x, v_y, v_z, w_x, w_y, w_z)``,
  from Lamb's formulas, the star-shaped exterior solve (multipoles) or the general source
  solve (fundamental solutions on the double Fourier sphere), or flat panels on a mesh
  (Richardson-extrapolated), each error-controlled, and
  :func:`added_mass_derivatives` and :func:`added_mass_hessian`, its exact first and second
  shape derivatives;
- :class:`Swimmer`: body + fluid mass matrix and the motion of the rigid body by Kirchhoff's
  equations (:meth:`Swimmer.simulate`), integrated on SE(3) by a Gauss–Legendre method that
  keeps the energy and the Casimirs ``|P|^2``, ``P . Pi`` to rounding;
- controllability: :func:`lie_brackets`, :func:`lie_rank`, :func:`lie_rank_scan` (fields and
  brackets to depth 2 with exact Jacobians, with and without impulse).

Example
-------
>>> from swimrs import spatial
>>> sw = spatial.Swimmer(spatial.EllipsoidShape(), mass=1.0)
>>> tr = sw.simulate([3.0, 1.0, 1.0], 60.0, impulse=[1.0, 1e-3, 0, 0, 0, 0])
>>> bool(abs(tr.impulse[:, 1]).max() > 0.5)  # the Munk moment turns the spheroid broadside
True
"""

from .control import lie_brackets, lie_rank, lie_rank_scan
from .mass import added_mass, added_mass_derivatives, added_mass_hessian, lamb_coefficients
from .mesh import MeshShape
from .shapes import EllipsoidShape, SpatialShape, SphericalShape
from .surface import SurfaceShape
from .swimmer import Swimmer
from .trajectory import SpatialTrajectory

__all__ = [
    "EllipsoidShape",
    "MeshShape",
    "SpatialShape",
    "SpatialTrajectory",
    "SphericalShape",
    "SurfaceShape",
    "Swimmer",
    "added_mass",
    "added_mass_derivatives",
    "added_mass_hessian",
    "lamb_coefficients",
    "lie_brackets",
    "lie_rank",
    "lie_rank_scan",
]
