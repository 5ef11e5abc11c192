"""A body in a 3-D ideal fluid: its mass matrix and its motion by Kirchhoff's equations."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _arrays, _core, _ranges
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
    report: dict[str, int] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.t)

    @property
    def rotation(self) -> NDArray[np.float64]:
        """(n, 3, 3) rotation matrices, body to space."""
        return rotation_matrices(self.quaternion)

    @property
    def velocity(self) -> NDArray[np.float64]:
        """(n, 6) body-frame velocity ``(V, Omega) = M^-1 (P, Pi)``."""
        return np.asarray(np.linalg.solve(self.mass_matrix, self.impulse.T).T, dtype=float)

    @property
    def energy(self) -> NDArray[np.float64]:
        """(n,) kinetic energy of body + fluid, ``(P, Pi) . (V, Omega) / 2``."""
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
        return {
            "energy": rel(self.energy, abs(float(self.energy[0]))),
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

    def simulate(
        self,
        stroke: ArrayLike,
        t_end: float,
        *,
        impulse: ArrayLike,
        pose: tuple[ArrayLike, ArrayLike] | None = None,
        t_eval: ArrayLike | None = None,
        rtol: float = 1e-12,
        atol: float = 1e-14,
        max_steps: int = 1_000_000,
    ) -> SpatialTrajectory:
        """The motion of the rigid body of shape ``stroke`` (held fixed: Kirchhoff's
        equations) from the body-frame impulse ``impulse = (P, Pi)``.

        Parameters
        ----------
        stroke : array_like, shape (n_params,)
            The shape, held fixed.
        t_end : float
        impulse : array_like, shape (6,)
            ``(P, Pi)`` in the body frame at ``t = 0``.
        pose : (quaternion (4,), position (3,)), optional
            The initial pose; default the identity at the origin.
        t_eval : array_like, optional
            Output times in ``[0, t_end]``, increasing; default 201 equispaced times.
        rtol, atol : float
            Local error tolerances of the 4-stage Gauss–Legendre method (order 8, step
            doubling). The energy, ``|P|^2``, ``P . Pi`` and ``|q|`` are kept to rounding
            whatever the tolerance; the pose is as accurate as the tolerance.
        max_steps : int

        Returns
        -------
        SpatialTrajectory

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import spatial
        >>> sw = spatial.Swimmer(spatial.EllipsoidShape(), mass=1.0, fluid_density=0.0)
        >>> tr = sw.simulate([1, 1, 1], 2.0, impulse=[1.0, 0, 0, 0, 0, 0])
        >>> np.round(tr.position[-1], 12).tolist()  # a free ball: V = P / M
        [2.0, 0.0, 0.0]
        """
        s = self.shape.validate(stroke)
        t_end = _ranges.real(t_end, "t_end")
        mu = _arrays.finite(_arrays.real_array(impulse, "impulse", (1,)), "impulse")
        if mu.shape != (6,):
            raise _arrays.InputError(f"impulse must have 6 entries (P, Pi), got shape {mu.shape}")
        q0, x0 = _pose(pose)
        t, dropped = _times(t_eval, t_end)
        rtol = _ranges.real(rtol, "rtol")
        atol = _ranges.real(atol, "atol")
        steps = _ranges.integer(max_steps, "max_steps")
        m = self.mass_matrix(s)
        y0 = np.concatenate([mu, q0, x0])
        ys, (n_steps, rejected, rhs) = _core.spatial_kirchhoff(
            m.ravel().tolist(), y0.tolist(), t.tolist(), rtol, atol, steps
        )
        ys = np.asarray(ys)[dropped:]
        t = t[dropped:]
        return SpatialTrajectory(
            t=t,
            impulse=ys[:, :6],
            quaternion=ys[:, 6:10],
            position=ys[:, 10:],
            mass_matrix=m,
            report={"steps": n_steps, "rejected": rejected, "rhs": rhs},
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
