"""A body in a 3-D ideal fluid: its mass matrix and its motion by Kirchhoff's equations."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _arrays, _core, _ranges, gaits
from .._progress import with_progress
from .mass import PANEL_TOL, SPECTRAL_TOL, added_mass
from .mesh import MeshShape
from .shapes import EllipsoidShape, SpatialShape, SphericalShape
from .trajectory import SpatialTrajectory, rotation_matrices, rotation_vector

__all__ = ["SpatialTrajectory", "Swimmer", "rotation_matrices", "rotation_vector"]


class Swimmer:
    """A body of the 3-D family ``shape`` with mass ``mass`` (uniform density) in a fluid of
    density ``fluid_density``: mass matrices and the motion.

    A :class:`MeshShape` is a rigid body (no shape parameters, ``s = []``): its mass matrices
    are taken about its centroid (axes as the mesh's), the added mass by the panel solve (once,
    kept), the inertia exact for the polyhedron, and :meth:`simulate` integrates Kirchhoff's
    equations; the shape-change methods (connection, curvature, strokes) raise ``InputError``.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import spatial
    >>> sw = spatial.Swimmer(spatial.EllipsoidShape(), mass=2.0)
    >>> m = sw.mass_matrix([1.0, 1.0, 1.0])
    >>> bool(np.isclose(m[0, 0], 2.0 + 2 * np.pi / 3)), bool(np.isclose(m[3, 3], 0.8))
    (True, True)
    """

    def __init__(
        self,
        shape: SpatialShape,
        mass: float = 1.0,
        fluid_density: float = 1.0,
        *,
        solver_tol: float | None = None,
        max_degree: int = 40,
        max_panels: int = 8192,
    ) -> None:
        if not isinstance(shape, (EllipsoidShape, SphericalShape, MeshShape)):
            raise _arrays.InputError(
                f"shape must be an EllipsoidShape, a SphericalShape or a MeshShape, got "
                f"{_arrays.describe(shape)}"
            )
        self.shape = shape
        self.mass = _ranges.scale(mass, "mass")
        self.fluid_density = _ranges.scale(fluid_density, "fluid_density", zero=True)
        #: Whether the body is rigid (a :class:`MeshShape`).
        self.static = isinstance(shape, MeshShape)
        if solver_tol is None:
            solver_tol = PANEL_TOL if self.static else SPECTRAL_TOL
        self.solver_tol = _ranges.real(solver_tol, "solver_tol")
        self.max_degree = _ranges.integer(max_degree, "max_degree")
        self.max_panels = _ranges.integer(max_panels, "max_panels")
        self._rigid_added_mass: NDArray[np.float64] | None = None

    def __repr__(self) -> str:
        return (
            f"spatial.Swimmer({self.shape!r}, mass={self.mass}, fluid_density={self.fluid_density})"
        )

    def _family(self) -> tuple[str, list[tuple[int, int]], float, float, float, float, int]:
        """The swimmer as the core takes it."""
        if isinstance(self.shape, MeshShape):
            raise _arrays.InputError(
                f"{self.shape.name}: a MeshShape is a rigid body, with no shape parameters to "
                "change; it has mass_matrix, added_mass, body_mass and simulate (Kirchhoff)"
            )
        kind, modes, eps = (
            ("spherical", self.shape.modes, self.shape.eps)
            if isinstance(self.shape, SphericalShape)
            else ("ellipsoid", [], 0.0)
        )
        return (
            kind,
            modes,
            eps,
            self.mass,
            self.fluid_density,
            self.solver_tol,
            self.max_degree,
        )

    def _locked(self, s: ArrayLike) -> tuple[Any, Any, Any, dict[str, Any] | None]:
        a = self.shape.validate(s)
        return _core.spatial_locked(self._family(), a.tolist())

    def mass_matrices(self, s: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The locked mass matrix ``M_r`` (6, 6) of body + fluid and the coupling ``N``
        (6, n_params) of the kinetic energy
        ``T = xi^T M_r xi / 2 + xi^T N s' + s'^T M_d s' / 2``.

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import spatial
        >>> sw = spatial.Swimmer(spatial.SphericalShape([(2, 0), (3, 0)], 0.1))
        >>> m, n = sw.mass_matrices([0.0, 0.0])  # the unit sphere: no coupling
        >>> n.shape, bool(np.abs(n).max() < 1e-14)
        ((6, 2), True)
        """
        m, n, _, _ = self._locked(s)
        return np.asarray(m), np.asarray(n)

    def connection(self, s: ArrayLike) -> NDArray[np.float64]:
        """The local connection ``A = M_r^-1 N`` (6, n_params): with zero impulse the body
        moves with ``xi = (V, Omega) = -A s'`` in its own frame.

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import spatial
        >>> sw = spatial.Swimmer(spatial.SphericalShape([(2, 0), (3, 0)], 0.1))
        >>> a = sw.connection([0.5, 0.3])  # axisymmetric: only V_z
        >>> bool(np.abs(np.delete(a, 2, axis=0)).max() < 1e-14), bool(abs(a[2, 0]) > 1e-4)
        (True, True)
        """
        return np.asarray(self._locked(s)[2])

    def _jet(self, s: ArrayLike) -> tuple[Any, ...]:
        return _core.spatial_locked_jet(self._family(), self.shape.validate(s).tolist())

    def locked_jet(self, s: ArrayLike) -> dict[str, Any]:
        """Everything one differentiated solve at ``s`` gives: ``mass`` ``M_r`` (6, 6),
        ``coupling`` ``N`` (6, n), ``connection`` ``A`` (6, n), ``mass_derivatives`` (n, 6, 6),
        ``connection_derivatives`` (n, 6, n), ``curvature`` (6, n, n) and ``info`` (what the
        solve did).

        Example
        -------
        >>> from swimrs import spatial
        >>> sw = spatial.Swimmer(spatial.SphericalShape([(2, 0), (3, 0)], 0.1))
        >>> jet = sw.locked_jet([0.3, 0.2])
        >>> jet["connection_derivatives"].shape, jet["info"]["method"]
        ((2, 6, 2), 'star')
        """
        m, n, a, dm, da, f, info = self._jet(s)
        if info is None:
            info = {"method": "lamb", "n": 0, "estimate": 0.0, "tol": self.solver_tol, "tried": []}
        return {
            "mass": np.asarray(m),
            "coupling": np.asarray(n),
            "connection": np.asarray(a),
            "mass_derivatives": np.asarray(dm),
            "connection_derivatives": np.asarray(da),
            "curvature": np.asarray(f),
            "info": dict(info),
        }

    def mass_matrix_derivatives(self, s: ArrayLike) -> NDArray[np.float64]:
        """Exact shape derivatives of the locked mass matrix: ``(n_params, 6, 6)``, ``[i]``
        along ``s_i`` (the fluid's by differentiating the exterior solve, the body's inertia
        about its moving centre of mass by quadrature), each held to ``solver_tol``.

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import spatial
        >>> sw = spatial.Swimmer(spatial.EllipsoidShape(), mass=1.0, fluid_density=0.0)
        >>> d = sw.mass_matrix_derivatives([1.0, 2.0, 3.0])  # I_x = M (b^2 + c^2) / 5
        >>> bool(abs(d[1, 3, 3] - 2 * 2.0 / 5) < 1e-15), d.shape
        (True, (3, 6, 6))
        """
        return np.asarray(self._jet(s)[3])

    def connection_derivatives(self, s: ArrayLike) -> NDArray[np.float64]:
        """Exact shape derivatives of the local connection:
        ``dA[i] = dA / ds_i = M_r^-1 (dN_i - dM_r,i A)``, shape ``(n_params, 6, n_params)``.

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import spatial
        >>> sw = spatial.Swimmer(spatial.SphericalShape([(2, 0), (3, 0)], 0.1))
        >>> da = sw.connection_derivatives([0.5, 0.3])  # axisymmetric: only V_z moves
        >>> da.shape, bool(np.abs(np.delete(da, 2, axis=1)).max() < 1e-14)
        ((2, 6, 2), True)
        """
        return np.asarray(self._jet(s)[4])

    def curvature(self, s: ArrayLike, progress: bool | None = None) -> NDArray[np.float64]:
        r"""The curvature of the connection, exact: ``F[c, i, j]`` (6, n, n) with
        :math:`F_{ij} = \partial_i A_j - \partial_j A_i - [A_i, A_j]` and the se(3) bracket
        :math:`[(V_1, \Omega_1), (V_2, \Omega_2)] = (\Omega_1 \times V_2 - \Omega_2 \times
        V_1, \Omega_1 \times \Omega_2)`. A small counterclockwise loop of radius ``r`` in the
        plane ``(i, j)`` about ``s`` moves the body from rest by ``-F[:, i, j] pi r^2 + O(r^3)``
        (as :math:`(X, \text{rotation vector})`). A batch ``s`` of shape ``(k, n)`` gives
        ``(k, 6, n, n)``, in parallel over the shapes (each row the single call's, bitwise),
        with a progress bar when ``progress`` (default: for 16 shapes or more on a terminal).

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import spatial
        >>> sw = spatial.Swimmer(spatial.SphericalShape([(2, 0), (3, 0)], 0.1))
        >>> f = sw.curvature([0.3, 0.2])
        >>> bool(f[2, 0, 1] > 1e-3), bool(np.abs(f + f.transpose(0, 2, 1)).max() == 0)
        (True, True)
        """
        a, batched = _arrays.shape_params(s, self.shape.n_params)
        if not batched:
            return np.asarray(self._jet(a)[5])
        show = _arrays.boolean(progress, "progress", allow_none=True)
        return np.asarray(
            with_progress(
                lambda cb: _core.spatial_curvature_batch(self._family(), a, cb),
                len(a),
                show,
                len(a) >= 16,
                "3-D curvature",
            )
        )

    def solver_info(self, s: ArrayLike) -> dict[str, Any]:
        """What the exterior solve at ``s`` did: ``method`` (``"star"``, or ``"lamb"`` for an
        ellipsoid's closed form), ``n`` (the multipole degree), ``estimate``, ``tol``,
        ``tried``.

        Example
        -------
        >>> from swimrs import spatial
        >>> sw = spatial.Swimmer(spatial.SphericalShape([(2, 0)], 0.1))
        >>> info = sw.solver_info([1.0])
        >>> info["method"], info["estimate"] <= info["tol"]
        ('star', True)
        """
        info = self._locked(s)[3]
        if info is None:
            return {"method": "lamb", "n": 0, "estimate": 0.0, "tol": self.solver_tol, "tried": []}
        return dict(info)

    def added_mass(self, s: ArrayLike) -> NDArray[np.float64]:
        """The fluid's (6, 6) added mass about the body frame (see :func:`added_mass`).

        Example
        -------
        >>> from swimrs import spatial
        >>> sw = spatial.Swimmer(spatial.EllipsoidShape(), fluid_density=2.0)
        >>> round(float(sw.added_mass([1, 1, 1])[1, 1]), 12)
        4.188790204786
        """
        if isinstance(self.shape, MeshShape):
            self.shape.validate(s)
            if self._rigid_added_mass is None:
                # the same polyhedron about its centroid (no parallel-axis terms to undo)
                centred = MeshShape(
                    self.shape.vertices - self.shape.centre(),
                    self.shape.faces,
                    name=self.shape.name,
                )
                self._rigid_added_mass = added_mass(
                    centred,
                    None,
                    self.fluid_density,
                    solver_tol=self.solver_tol,
                    max_panels=self.max_panels,
                )
            return np.array(self._rigid_added_mass)
        return added_mass(
            self.shape,
            s,
            self.fluid_density,
            solver_tol=self.solver_tol,
            max_degree=self.max_degree,
        )

    def body_mass(self, s: ArrayLike) -> NDArray[np.float64]:
        """The body's own (6, 6) mass matrix ``diag(M, M, M, I)`` about its centre of mass.

        Example
        -------
        >>> from swimrs import spatial
        >>> sw = spatial.Swimmer(spatial.EllipsoidShape(), mass=5.0)
        >>> sw.body_mass([2.0, 1.0, 1.0]).diagonal().round(12).tolist()
        [5.0, 5.0, 5.0, 2.0, 5.0, 5.0]
        """
        a = self.shape.validate(s)
        out = np.zeros((6, 6))
        out[:3, :3] = self.mass * np.eye(3)
        if isinstance(self.shape, EllipsoidShape):
            _, b = _core.spatial_ellipsoid(a.tolist(), 0.0, self.mass)
            out[3:, 3:] = np.diag(np.asarray(b)[3:])
        elif isinstance(self.shape, MeshShape):
            out[3:, 3:] = self.shape.inertia(self.mass)
        else:
            out[3:, 3:] = self.shape.inertia(a, self.mass)
        return out

    def mass_matrix(self, s: ArrayLike) -> NDArray[np.float64]:
        """The locked (6, 6) mass matrix of body + fluid, ``body_mass(s) + added_mass(s)``."""
        return self.body_mass(s) + self.added_mass(s)

    def holonomy(self, stroke: gaits.Fourier, *, rtol: float = 1e-12) -> NDArray[np.float64]:
        """The net motion of one period of ``stroke`` from rest (zero impulse): the geometric
        phase, as ``(displacement (3), rotation vector (3))`` in the fixed frame from the
        identity pose.

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import gaits, spatial
        >>> sw = spatial.Swimmer(spatial.SphericalShape([(2, 0), (3, 0)], 0.1))
        >>> loop = gaits.Fourier(2 * np.pi, mean=[0.3, 0.2], cos=[[0.5, 0]], sin=[[0, 0.5]])
        >>> h = sw.holonomy(loop)
        >>> bool(h[2] < -1e-3), bool(np.abs(h[[0, 1, 3, 4, 5]]).max() < 1e-12)
        (True, True)
        """
        _periodic(stroke)
        tr = self.simulate(stroke, stroke.period, t_eval=[0.0, stroke.period], rtol=rtol)
        return tr.net_motion()

    def phases(
        self, stroke: gaits.Fourier, impulse: ArrayLike, *, rtol: float = 1e-12
    ) -> dict[str, NDArray[np.float64]]:
        """One period of ``stroke`` with the body-frame impulse ``impulse`` at the start, split
        into its geometric phase (the same stroke from rest) and the rest:
        ``total = g_geo g_dyn`` in SE(3), each as ``(displacement (3), rotation vector (3))``
        from the identity; ``g_dyn = g_geo^-1 g_total`` is the dynamic phase.

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import gaits, spatial
        >>> sw = spatial.Swimmer(spatial.SphericalShape([(2, 0), (3, 0)], 0.1))
        >>> loop = gaits.Fourier(2 * np.pi, mean=[0.3, 0.2], cos=[[0.5, 0]], sin=[[0, 0.5]])
        >>> ph = sw.phases(loop, [0, 0, 0.01, 0, 0, 0])
        >>> sorted(ph), bool(ph["dynamic"][2] > 0.01)
        (['dynamic', 'geometric', 'total'], True)
        """
        _periodic(stroke)
        t = [0.0, stroke.period]
        tot = self.simulate(stroke, stroke.period, impulse=impulse, t_eval=t, rtol=rtol)
        geo = self.simulate(stroke, stroke.period, t_eval=t, rtol=rtol)
        r_g, x_g = geo.rotation[-1], geo.position[-1]
        r_t, x_t = tot.rotation[-1], tot.position[-1]
        r_d = r_g.T @ r_t
        x_d = r_g.T @ (x_t - x_g)
        return {
            "total": tot.net_motion(),
            "geometric": geo.net_motion(),
            "dynamic": np.concatenate([x_d, rotation_vector(r_d)]),
        }

    def simulate(
        self,
        stroke: gaits.Gait | ArrayLike | None,
        t_end: float,
        *,
        impulse: ArrayLike | None = None,
        pose: tuple[ArrayLike, ArrayLike] | None = None,
        t_eval: ArrayLike | None = None,
        rtol: float = 1e-12,
        atol: float = 1e-14,
        max_steps: int = 1_000_000,
    ) -> SpatialTrajectory:
        """The motion under the stroke ``stroke`` from the body-frame impulse ``impulse``.

        With a shape held fixed (an array) the body is rigid and follows Kirchhoff's
        equations; with a periodic stroke (:class:`swimrs.gaits.Fourier`) it swims:
        ``xi = -A(s) s' + M_r(s)^-1 mu`` and ``mu = (P, Pi)`` follows Kirchhoff's equations,
        so the spatial impulse is conserved. ``A(s(t))`` and ``M_r^-1(s(t))`` are tabulated
        over one period by trigonometric interpolation until their estimate is below
        ``max(rtol / 10, 10 solver_tol)`` (``report["samples"]``, ``report["estimate"]``).

        Parameters
        ----------
        stroke : array_like (n_params,), gaits.Fourier or None
            A shape held fixed, or a periodic stroke; ``None`` (or ``[]``) for a rigid
            :class:`MeshShape`.
        t_end : float
        impulse : array_like, shape (6,), optional
            ``(P, Pi)`` in the body frame at ``t = 0``; default zero (pure geometric motion).
        pose : (quaternion (4,), position (3,)), optional
            The initial pose; default the identity at the origin.
        t_eval : array_like, optional
            Output times in ``[0, t_end]``, increasing; default 201 equispaced times.
        rtol, atol : float
            Local error tolerances of the 4-stage Gauss–Legendre method (order 8, step
            doubling). The energy of a rigid body, ``|P|^2``, ``P . Pi`` and ``|q|`` are kept
            to rounding whatever the tolerance.
        max_steps : int

        Returns
        -------
        SpatialTrajectory

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import gaits, spatial
        >>> sw = spatial.Swimmer(spatial.SphericalShape([(2, 0), (3, 0)], 0.1))
        >>> loop = gaits.Fourier(2 * np.pi, mean=[0.3, 0.2], cos=[[0.5, 0]], sin=[[0, 0.5]])
        >>> tr = sw.simulate(loop, 2 * np.pi, t_eval=[0, 2 * np.pi])
        >>> dz = tr.net_motion()[2]  # an axisymmetric swimmer moves along its axis
        >>> bool(abs(dz) > 1e-3), bool(np.abs(np.delete(tr.net_motion(), 2)).max() < 1e-12)
        (True, True)
        """
        t_end = _ranges.real(t_end, "t_end")
        mu = np.zeros(6) if impulse is None else _arrays.real_array(impulse, "impulse", (1,))
        _arrays.finite(mu, "impulse")
        if mu.shape != (6,):
            raise _arrays.InputError(f"impulse must have 6 entries (P, Pi), got shape {mu.shape}")
        q0, x0 = _pose(pose)
        t, dropped = _times(t_eval, t_end)
        rtol = _ranges.real(rtol, "rtol")
        atol = _ranges.real(atol, "atol")
        steps = _ranges.integer(max_steps, "max_steps")
        y0 = np.concatenate([mu, q0, x0])
        if stroke is None and self.static:
            stroke = []
        if isinstance(stroke, gaits.Gait):
            self._family()  # a rigid body has no strokes
            _periodic(stroke)
            if stroke.n_params != self.shape.n_params:
                raise _arrays.InputError(
                    f"the stroke has {stroke.n_params} shape parameters; the family has "
                    f"{self.shape.n_params}"
                )
            ys, xi, (n_steps, rejected, rhs), (samples, est) = _core.spatial_stroke(
                self._family(),
                stroke._core,
                y0.tolist(),
                t.tolist(),
                rtol,
                atol,
                steps,
            )
            shape = np.asarray(stroke(t)[0])
            m = self.mass_matrix(shape[0])
            report: dict[str, Any] = {"samples": samples, "estimate": est}
            velocity: NDArray[np.float64] | None = np.asarray(xi)[dropped:]
        else:
            if stroke is None:
                raise _arrays.InputError("stroke=None is for a rigid MeshShape; give a shape s")
            s = self.shape.validate(stroke)
            m = self.mass_matrix(s)
            ys, (n_steps, rejected, rhs) = _core.spatial_kirchhoff(
                m.ravel().tolist(), y0.tolist(), t.tolist(), rtol, atol, steps
            )
            shape = np.tile(s, (len(t), 1))
            report = {}
            velocity = None
        ys = np.asarray(ys)[dropped:]
        report.update(steps=n_steps, rejected=rejected, rhs=rhs)
        return SpatialTrajectory(
            t=t[dropped:],
            impulse=ys[:, :6],
            quaternion=ys[:, 6:10],
            position=ys[:, 10:],
            mass_matrix=m,
            report=report,
            shape=shape[dropped:],
            body_velocity=velocity,
        )


def _periodic(stroke: Any) -> None:
    """Refuses a stroke that is not a periodic ``gaits.Fourier`` (the 3-D motion tabulates
    the connection over one period)."""
    if not isinstance(stroke, gaits.Fourier):
        raise _arrays.InputError(
            f"a 3-D stroke must be a periodic gaits.Fourier, got {_arrays.describe(stroke)}"
        )


def _pose(pose: Any) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    if pose is None:
        return np.array([1.0, 0.0, 0.0, 0.0]), np.zeros(3)
    if not isinstance(pose, (tuple, list)) or len(pose) != 2:
        raise _arrays.InputError(
            f"pose must be a pair (quaternion (4,), position (3,)), got {_arrays.describe(pose)}"
        )
    q = _arrays.finite(_arrays.real_array(pose[0], "pose quaternion", (1,)), "pose quaternion")
    x = _arrays.finite(_arrays.real_array(pose[1], "pose position", (1,)), "pose position")
    if q.shape != (4,) or x.shape != (3,):
        raise _arrays.InputError(
            f"pose must be (quaternion (4,), position (3,)), got shapes {q.shape} and {x.shape}"
        )
    n = float(np.linalg.norm(q))
    if not 1e-8 < n < 1e8:
        raise _arrays.InputError(f"the pose quaternion's norm is {n}; it must be near 1")
    return q / n, _arrays.bounded(x, "pose position")


def _times(t_eval: Any, t_end: float) -> tuple[NDArray[np.float64], int]:
    """The integration's times (from 0) and how many leading ones the output drops."""
    if t_eval is None:
        return np.linspace(0.0, t_end, 201), 0
    t = _arrays.finite(_arrays.real_array(t_eval, "t_eval", (1,)), "t_eval")
    if len(t) < 1 or t[0] < 0 or t[-1] > t_end or np.any(np.diff(t) < 0):
        raise _arrays.InputError(
            f"t_eval must be increasing times in [0, t_end={t_end}], got {_arrays.describe(t)}"
        )
    if t[0] > 0:
        return np.concatenate([[0.0], t]), 1
    return t, 0
