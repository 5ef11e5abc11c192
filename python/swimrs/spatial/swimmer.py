"""A body in a 3-D ideal fluid: its mass matrix and its motion by Kirchhoff's equations."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _arrays, _core, _ranges, gaits
from .mass import added_mass
from .shapes import EllipsoidShape, SpatialShape, SphericalShape


def rotation_matrices(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rotation matrices (..., 3, 3) of unit quaternions (..., 4) ``(w, x, y, z)``, body to
    space.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs.spatial.swimmer import rotation_matrices
    >>> q = np.array([np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)])  # 90 degrees about z
    >>> np.round(rotation_matrices(q) @ [1.0, 0.0, 0.0], 12).tolist()
    [0.0, 1.0, 0.0]
    """
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


@dataclass(frozen=True)
class SpatialTrajectory:
    """The motion of a body in 3-D: at each time ``t[k]`` the body-frame impulse
    ``impulse[k] = (P, Pi)`` (6), the orientation ``quaternion[k]`` (4, body to space) and the
    position ``position[k]`` (3) of the body frame's origin; ``mass_matrix`` is the (6, 6)
    body + fluid matrix it moved with and ``report`` the integrator's counts.

    Example
    -------
    >>> from swimrs import spatial
    >>> sw = spatial.Swimmer(spatial.EllipsoidShape())
    >>> tr = sw.simulate([2, 1, 1], 1.0, impulse=[1, 0, 0, 0, 0, 0], t_eval=[0.5, 1.0])
    >>> len(tr), tr.position.shape, tr.rotation.shape
    (2, (2, 3), (2, 3, 3))
    """

    t: NDArray[np.float64]
    impulse: NDArray[np.float64]
    quaternion: NDArray[np.float64]
    position: NDArray[np.float64]
    mass_matrix: NDArray[np.float64]
    report: dict[str, Any] = field(default_factory=dict)
    #: (n, n_params) the shape at each time (held fixed for a rigid body).
    shape: NDArray[np.float64] | None = None
    #: (n, 6) the body velocity along a stroke (``None``: a rigid body, ``M^-1 (P, Pi)``).
    body_velocity: NDArray[np.float64] | None = None

    def __len__(self) -> int:
        return len(self.t)

    @property
    def rotation(self) -> NDArray[np.float64]:
        """(n, 3, 3) rotation matrices, body to space."""
        return rotation_matrices(self.quaternion)

    @property
    def velocity(self) -> NDArray[np.float64]:
        """(n, 6) body-frame velocity ``(V, Omega)``: ``M^-1 (P, Pi)`` for a rigid body,
        ``-A s' + M_r^-1 (P, Pi)`` along a stroke."""
        if self.body_velocity is not None:
            return self.body_velocity
        return np.asarray(np.linalg.solve(self.mass_matrix, self.impulse.T).T, dtype=float)

    @property
    def energy(self) -> NDArray[np.float64]:
        """(n,) kinetic energy of the rigid body + fluid, ``(P, Pi) . (V, Omega) / 2`` (along a
        stroke, the part of the locked motion at the first shape: not an invariant)."""
        return np.asarray(0.5 * np.einsum("ki,ki->k", self.impulse, self.velocity), dtype=float)

    @property
    def casimirs(self) -> NDArray[np.float64]:
        """(n, 2) the Casimirs ``|P|^2`` and ``P . Pi`` of Kirchhoff's equations."""
        p, pi = self.impulse[:, :3], self.impulse[:, 3:]
        return np.stack([np.einsum("ki,ki->k", p, p), np.einsum("ki,ki->k", p, pi)], -1)

    @property
    def spatial_impulse(self) -> NDArray[np.float64]:
        """(n, 6) the impulse in the fixed frame, ``(R P, R Pi + X x R P)``: constant in
        exact arithmetic."""
        r = self.rotation
        rp = np.einsum("kij,kj->ki", r, self.impulse[:, :3])
        rpi = np.einsum("kij,kj->ki", r, self.impulse[:, 3:])
        return np.concatenate([rp, rpi + np.cross(self.position, rp)], -1)

    def net_motion(self) -> NDArray[np.float64]:
        """(6,) the motion from the first to the last time in the fixed frame: the
        displacement of the body frame's origin and the rotation vector of ``R_end R_0^T``.

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import spatial
        >>> sw = spatial.Swimmer(spatial.EllipsoidShape(), fluid_density=0.0)
        >>> tr = sw.simulate([1, 1, 1], 1.0, impulse=[0, 0, 0, 0, 0, 0.4 * np.pi / 2])
        >>> np.round(tr.net_motion(), 12).tolist()  # a quarter turn about z
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.570796326795]
        """
        r = self.rotation
        rot = _rotation_vector(r[-1] @ r[0].T)
        return np.concatenate([self.position[-1] - self.position[0], rot])

    def invariant_drift(self) -> dict[str, float]:
        """The largest change along the path, relative to the first value's scale, of the
        energy, ``|P|^2``, ``P . Pi`` (over ``|P| |Pi|``), ``|q|`` and the spatial impulse.

        Example
        -------
        >>> from swimrs import spatial
        >>> sw = spatial.Swimmer(spatial.EllipsoidShape(), mass=1.0)
        >>> tr = sw.simulate([2.0, 1.0, 0.8], 10.0, impulse=[1, 0.2, 0, 0, 0.1, 0.3])
        >>> all(v < 1e-10 for v in tr.invariant_drift().values())
        True
        """

        def rel(x: NDArray[np.float64], scale: float) -> float:
            return float(np.max(np.abs(x - x[0])) / max(scale, np.finfo(float).tiny))

        c = self.casimirs
        p = np.linalg.norm(self.impulse[0, :3])
        pi = np.linalg.norm(self.impulse[0, 3:])
        s = self.spatial_impulse
        out = (
            {}
            if self.body_velocity is not None
            else {
                "energy": rel(self.energy, abs(float(self.energy[0]))),
            }
        )
        return out | {
            "P.P": rel(c[:, 0], float(p * p)),
            "P.Pi": rel(c[:, 1], float(p * pi)),
            "|q|": rel(np.linalg.norm(self.quaternion, axis=1), 1.0),
            "spatial impulse": rel(s, float(np.max(np.abs(s[0])))),
        }


class Swimmer:
    """A body of the 3-D family ``shape`` with mass ``mass`` (uniform density) in a fluid of
    density ``fluid_density``: mass matrices and the motion.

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
        solver_tol: float = 1e-12,
        max_degree: int = 40,
    ) -> None:
        if not isinstance(shape, (EllipsoidShape, SphericalShape)):
            raise _arrays.InputError(
                f"shape must be an EllipsoidShape or a SphericalShape, got "
                f"{_arrays.describe(shape)}"
            )
        self.shape = shape
        self.mass = _ranges.scale(mass, "mass")
        self.fluid_density = _ranges.scale(fluid_density, "fluid_density", zero=True)
        self.solver_tol = _ranges.real(solver_tol, "solver_tol")
        self.max_degree = _ranges.integer(max_degree, "max_degree")

    def __repr__(self) -> str:
        return (
            f"spatial.Swimmer({self.shape!r}, mass={self.mass}, fluid_density={self.fluid_density})"
        )

    def _family(self) -> tuple[str, list[tuple[int, int]], float]:
        if isinstance(self.shape, SphericalShape):
            return "spherical", self.shape.modes, self.shape.eps
        return "ellipsoid", [], 0.0

    def _locked(self, s: ArrayLike) -> tuple[Any, Any, Any, dict[str, Any] | None]:
        a = self.shape.validate(s)
        kind, modes, eps = self._family()
        return _core.spatial_locked(
            kind,
            modes,
            eps,
            a.tolist(),
            self.mass,
            self.fluid_density,
            self.solver_tol,
            self.max_degree,
        )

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
            "dynamic": np.concatenate([x_d, _rotation_vector(r_d)]),
        }

    def simulate(
        self,
        stroke: gaits.Gait | ArrayLike,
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
        stroke : array_like (n_params,) or gaits.Fourier
            A shape held fixed, or a periodic stroke.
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
        if isinstance(stroke, gaits.Gait):
            _periodic(stroke)
            if stroke.n_params != self.shape.n_params:
                raise _arrays.InputError(
                    f"the stroke has {stroke.n_params} shape parameters; the family has "
                    f"{self.shape.n_params}"
                )
            kind, modes, eps = self._family()
            ys, xi, (n_steps, rejected, rhs), (samples, est) = _core.spatial_stroke(
                kind,
                modes,
                eps,
                self.mass,
                self.fluid_density,
                self.solver_tol,
                self.max_degree,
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


def _rotation_vector(rel: NDArray[np.float64]) -> NDArray[np.float64]:
    """The rotation vector (axis times angle in ``[0, pi]``) of a rotation matrix."""
    angle = float(np.arccos(np.clip((np.trace(rel) - 1) / 2, -1.0, 1.0)))
    axis = np.array([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]])
    norm = float(np.linalg.norm(axis))
    if norm > 1e-8 * max(angle, 1e-300) or angle < 1e-8:
        return axis * (angle / norm) if norm > 0 else np.zeros(3)
    # near a half turn: the axis from the symmetric part
    b = (rel + np.eye(3)) / 2
    k = int(np.argmax(np.diag(b)))
    v = b[:, k] / np.sqrt(b[k, k])
    return np.asarray(v * angle, dtype=float)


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
