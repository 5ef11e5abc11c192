"""Static closed triangulated surfaces (meshes): the polyhedron is the body."""

from __future__ import annotations

import os
import warnings
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _arrays, _core, _ranges
from .shapes import SpatialShape
from .surface import SurfaceShape


def _mid(v: list[NDArray[np.float64]], mids: dict[tuple[int, int], int], a: int, b: int) -> int:
    """The index of the point of the unit sphere above the midpoint of edge ``(a, b)``, made
    once per edge."""
    key = (min(a, b), max(a, b))
    if key not in mids:
        p = v[a] + v[b]
        v.append(p / np.linalg.norm(p))
        mids[key] = len(v) - 1
    return mids[key]


def _icosphere(level: int) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The unit sphere's geodesic mesh: the icosahedron with each face cut into four
    ``level`` times, the new vertices pushed out to the sphere (``20 * 4**level`` faces)."""
    t = (1.0 + 5.0**0.5) / 2.0
    base = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t)]
    base += [(0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    v = [np.array(p, dtype=float) / np.linalg.norm(p) for p in base]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4)]
    f += [(11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8)]
    f += [(3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(level):
        mids: dict[tuple[int, int], int] = {}
        nf = []
        for a, b, c in f:
            ab, bc, ca = _mid(v, mids, a, b), _mid(v, mids, b, c), _mid(v, mids, c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    return np.array(v), np.array(f, dtype=np.int64)


class MeshShape(SpatialShape):
    """A static closed triangulated surface: ``vertices`` ``(n, 3)`` and ``faces`` ``(m, 3)``
    (indices into the vertices). The polyhedron is the body: its flat faces are exact, and
    :func:`swimrs.spatial.added_mass` solves the exterior problem on them by flat panels
    (``method="panels"``), refining each face into four while the panels number at most
    ``max_panels`` and extrapolating (Richardson, with the observed order), with the error
    estimate and ``SolverError`` when it exceeds ``solver_tol``.

    The mesh must be closed and manifold (each edge shared by exactly two faces running along
    it in opposite directions), in one piece, with no degenerate face and not passing through
    itself (checked by the solve); each is a ``ShapeError`` naming the edge or face. Faces
    oriented inward are reversed (``reversed`` says so): ``faces`` is always outward.

    Parameters
    ----------
    vertices : array_like, shape (n, 3)
    faces : array_like of int, shape (m, 3)
    name : str
        For ``repr`` and messages.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import spatial
    >>> cube = spatial.MeshShape.box((2.0, 1.0, 1.0))
    >>> cube.n_faces, round(cube.volume(), 12), round(cube.area, 12)
    (12, 2.0, 10.0)
    """

    n_params = 0

    def __init__(self, vertices: ArrayLike, faces: ArrayLike, *, name: str = "mesh") -> None:
        if not isinstance(name, str):
            raise _arrays.InputError(f"name must be a str, got {_arrays.describe(name)}")
        v = _arrays.vectors(vertices, "vertices", 3, 2)
        if v.ndim != 2:
            raise _arrays.InputError(f"vertices must have shape (n, 3), got shape {v.shape}")
        if len(v) < 4:
            raise _arrays.InputError(f"a closed surface has at least 4 vertices, got {len(v)}")
        f = _face_indices(faces, len(v))
        fi = f
        try:
            out, rev, (area, volume, c) = _core.spatial_mesh_check(np.ascontiguousarray(v), fi)
        except _core.ShapeError as e:
            raise _core.ShapeError(f"{name}: {e}") from None
        self.name = name
        self.vertices: NDArray[np.float64] = np.ascontiguousarray(v)
        self.faces: NDArray[np.int64] = np.asarray(out, dtype=np.int64).reshape(-1, 3)
        self.vertices.flags.writeable = False
        self.faces.flags.writeable = False
        #: Whether the faces given were oriented inward (and have been reversed).
        self.reversed = bool(rev)
        #: The surface's area.
        self.area = float(area)
        self._volume = float(volume)
        self._centre = np.asarray(c, dtype=np.float64)

    def __repr__(self) -> str:
        return f"MeshShape({self.name}, {self.n_faces} faces)"

    @property
    def n_faces(self) -> int:
        """The number of faces."""
        return int(self.faces.shape[0])

    @classmethod
    def read(cls, path: str | os.PathLike[str], *, name: str | None = None) -> MeshShape:
        """A mesh file read by `meshio <https://github.com/nschloe/meshio>`_ (STL, OBJ, PLY,
        OFF, VTK, Gmsh and the other formats it reads; ``pip install 'swimrs[mesh]'``): its
        triangles, quadrilaterals cut into two, with vertices at exactly the same point merged
        (an STL file stores each triangle's corners apart).

        Example
        -------
        >>> import tempfile, os
        >>> from swimrs import spatial
        >>> ball = spatial.MeshShape.ellipsoid((1.0, 1.0, 1.0), level=1)
        >>> path = os.path.join(tempfile.mkdtemp(), "ball.obj")
        >>> ball.write(path)
        >>> spatial.MeshShape.read(path).n_faces
        80
        """
        meshio, p = _meshio(), _path(path)
        try:
            with warnings.catch_warnings():
                # meshio's test for a binary STL multiplies the triangle count in 32 bits
                warnings.filterwarnings("ignore", "overflow", RuntimeWarning, r"meshio\.")
                m = meshio.read(p)
        except Exception as e:  # meshio raises its own errors and OSError
            raise _arrays.InputError(f"cannot read a mesh from {p!r}: {e}") from None
        tri = []
        for block in m.cells:
            if block.type == "triangle":
                tri.append(np.asarray(block.data, dtype=np.int64))
            elif block.type == "quad":
                q = np.asarray(block.data, dtype=np.int64)
                tri += [q[:, [0, 1, 2]], q[:, [0, 2, 3]]]
            elif block.type in ("tetra", "hexahedron", "wedge", "pyramid"):
                raise _arrays.InputError(
                    f"{p!r} holds a volume mesh ({block.type} cells): give its surface"
                )
        if not tri:
            kinds = sorted({b.type for b in m.cells})
            raise _arrays.InputError(f"{p!r} holds no triangles (cells: {kinds})")
        pts, inverse = np.unique(
            np.asarray(m.points, dtype=np.float64), axis=0, return_inverse=True
        )
        faces = inverse.reshape(-1)[np.concatenate(tri)]
        stem = os.path.splitext(os.path.basename(p))[0]
        return cls(pts[:, :3] if pts.shape[1] >= 3 else pts, faces, name=name or stem)

    def write(self, path: str | os.PathLike[str]) -> None:
        """Writes the mesh by meshio, in the format of ``path``'s extension (outward faces).

        Example
        -------
        >>> import tempfile, os
        >>> from swimrs import spatial
        >>> path = os.path.join(tempfile.mkdtemp(), "box.stl")
        >>> spatial.MeshShape.box((1.0, 1.0, 1.0)).write(path)
        >>> os.path.getsize(path) > 0
        True
        """
        meshio, p = _meshio(), _path(path)
        try:
            meshio.write_points_cells(p, self.vertices, [("triangle", self.faces)])
        except Exception as e:
            raise _arrays.InputError(f"cannot write a mesh to {p!r}: {e}") from None

    @classmethod
    def ellipsoid(cls, axes: ArrayLike = (1.0, 1.0, 1.0), level: int = 2) -> MeshShape:
        """The geodesic mesh of the ellipsoid with semi-axes ``axes``: the icosahedron's faces
        cut into four ``level`` times (``20 * 4**level`` faces), the vertices on the ellipsoid.

        Example
        -------
        >>> from swimrs import spatial
        >>> spatial.MeshShape.ellipsoid((2.0, 1.0, 1.0), level=2)
        MeshShape(ellipsoid (2, 1, 1), 320 faces)
        """
        a = _arrays.vectors(axes, "axes", 3)
        if a.ndim != 1 or not (a > 0).all():
            raise _arrays.InputError(f"axes must be three semi-axes > 0, got {a.tolist()}")
        lev = _ranges.integer(level, "level.mesh", "level")
        v, f = _icosphere(lev)
        label = ", ".join(f"{x:g}" for x in a)
        return cls(v * a, f, name=f"ellipsoid ({label})")

    @classmethod
    def from_surface(cls, surface: SurfaceShape, level: int = 3) -> MeshShape:
        """The geodesic mesh of a :class:`SurfaceShape`: the vertices of the unit sphere's
        geodesic mesh (as :meth:`ellipsoid`) mapped by ``X(u, v)`` at their azimuth and polar
        angle. The polyhedron approaches the surface as the square of its edges' length.

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import spatial
        >>> ball = spatial.SurfaceShape(
        ...     lambda u, v: (np.sin(v) * np.cos(u), np.sin(v) * np.sin(u), np.cos(v)), name="ball"
        ... )
        >>> spatial.MeshShape.from_surface(ball, level=1)
        MeshShape(ball, 80 faces)
        """
        if not isinstance(surface, SurfaceShape):
            raise _arrays.InputError(
                f"surface must be a SurfaceShape, got {_arrays.describe(surface)}"
            )
        lev = _ranges.integer(level, "level.mesh", "level")
        v, f = _icosphere(lev)
        u = np.mod(np.arctan2(v[:, 1], v[:, 0]), 2 * np.pi)
        polar = np.arccos(np.clip(v[:, 2], -1.0, 1.0))
        return cls(surface.rows(u, polar), f, name=surface.name)

    @classmethod
    def box(cls, sides: ArrayLike = (1.0, 1.0, 1.0)) -> MeshShape:
        """The rectangular box with edges ``sides`` centred at the origin: 12 triangles.

        Example
        -------
        >>> from swimrs import spatial
        >>> (spatial.MeshShape.box((1.0, 2.0, 3.0)).centre().round(12) + 0.0).tolist()
        [0.0, 0.0, 0.0]
        """
        a = _arrays.vectors(sides, "sides", 3)
        if a.ndim != 1 or not (a > 0).all():
            raise _arrays.InputError(f"sides must be three lengths > 0, got {a.tolist()}")
        corners = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)], float)
        v = (corners - 0.5) * a
        f = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1)]
        f += [(2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
        label = ", ".join(f"{x:g}" for x in a)
        return cls(v, np.array(f), name=f"box ({label})")

    def _check(self, s: NDArray[np.float64]) -> None:
        return None

    def _no_params(self, s: ArrayLike | None) -> None:
        if s is not None:
            self.validate(s)

    def radius(self, s: ArrayLike, theta: ArrayLike, phi: ArrayLike) -> NDArray[np.float64]:
        """A mesh has no radius function: raises ``InputError`` (use ``vertices``)."""
        raise _arrays.InputError(f"{self.name}: a MeshShape has no radius; use its vertices")

    def surface(self, s: ArrayLike | None = None, n: int = 40) -> Any:
        """A mesh has no ``(u, v)`` grid: raises ``InputError`` (use :meth:`triangles`)."""
        raise _arrays.InputError(
            f"{self.name}: a MeshShape has no (u, v) grid; plot its triangles()"
        )

    def triangles(self) -> NDArray[np.float64]:
        """The faces' corners, ``(m, 3, 3)``: what matplotlib's ``Poly3DCollection`` draws.

        Example
        -------
        >>> from swimrs import spatial
        >>> spatial.MeshShape.box().triangles().shape
        (12, 3, 3)
        """
        return np.asarray(self.vertices[self.faces], dtype=np.float64)

    def moments(self) -> tuple[float, float, NDArray[np.float64]]:
        """The area, the enclosed volume and its centroid, exact for the polyhedron.

        Example
        -------
        >>> from swimrs import spatial
        >>> area, volume, c = spatial.MeshShape.box((1.0, 1.0, 2.0)).moments()
        >>> area, volume
        (10.0, 2.0)
        """
        return self.area, self._volume, np.array(self._centre, dtype=np.float64)

    def inertia(self, mass: float = 1.0) -> NDArray[np.float64]:
        """The (3, 3) inertia tensor of the uniform solid of mass ``mass`` about its centroid,
        exact for the polyhedron (tetrahedra from the centroid:
        ``∫ x x^T dV = det / 120 (a a^T + b b^T + c c^T + (a + b + c)(a + b + c)^T)``).

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import spatial
        >>> i = spatial.MeshShape.box((1.0, 2.0, 3.0)).inertia(12.0)  # M (b^2 + c^2) / 12
        >>> np.diag(i).round(12).tolist()
        [13.0, 10.0, 5.0]
        """
        m = _ranges.scale(mass, "mass")
        # tetrahedra from the centroid: nothing cancels for a body far from the origin
        tri = self.triangles() - self._centre
        a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
        det = np.einsum("ni,ni->n", a, np.cross(b, c))
        s = a + b + c
        outer = sum(np.einsum("ni,nj->nij", x, x) for x in (a, b, c, s))
        second = np.einsum("n,nij->ij", det / 120.0, outer)
        out = (np.trace(second) * np.eye(3) - second) * (m / self._volume)
        return np.asarray(0.5 * (out + out.T), dtype=np.float64)

    def volume(self, s: ArrayLike | None = None) -> float:
        """The enclosed volume (exact)."""
        self._no_params(s)
        return self._volume

    def centre(self, s: ArrayLike | None = None) -> NDArray[np.float64]:
        """The centroid of the enclosed volume (uniform density; exact)."""
        self._no_params(s)
        return np.array(self._centre, dtype=np.float64)


def _face_indices(faces: Any, n: int) -> NDArray[np.int64]:
    """``faces`` as an ``(m, 3)`` int64 array of indices into ``n`` vertices, or
    ``InputError`` naming the first bad entry."""
    try:
        f = np.asarray(faces)
    except Exception as e:  # ragged lists and the like
        raise _arrays.InputError(f"faces must be an (m, 3) array of vertex indices: {e}") from None
    if f.ndim != 2 or f.shape[1:] != (3,):
        raise _arrays.InputError(f"faces must have shape (m, 3), got shape {f.shape}")
    if f.dtype.kind not in "iuf" or f.dtype == np.bool_:
        raise _arrays.InputError(
            f"faces must be integer vertex indices in [0, {n - 1}], got an array of dtype {f.dtype}"
        )
    whole = np.isfinite(f) & (f == np.round(f)) if f.dtype.kind == "f" else np.ones(f.shape, bool)
    inside = whole & (f >= 0) & (f <= n - 1)
    if not inside.all():
        k = tuple(int(x) for x in np.argwhere(~inside)[0])
        raise _arrays.InputError(
            f"faces[{k[0]}, {k[1]}] = {f[k].item()!r} is not a vertex index: it must be an "
            f"integer in [0, {n - 1}]"
        )
    return np.ascontiguousarray(f, dtype=np.int64)


def _path(path: Any) -> str:
    if not isinstance(path, (str, os.PathLike)):
        raise _arrays.InputError(f"path must be a str or a path, got {_arrays.describe(path)}")
    return str(os.fspath(path))


def _meshio() -> Any:
    try:
        import meshio
    except ImportError:  # pragma: no cover - depends on the environment
        raise _arrays.InputError(
            "reading and writing mesh files needs meshio: pip install 'swimrs[mesh]'"
        ) from None
    return meshio
