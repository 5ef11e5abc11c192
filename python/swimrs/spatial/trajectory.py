"""The motion of a body in 3-D: poses on SE(3), impulses and their invariants."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray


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
    body + fluid matrix: the one a rigid body moved with, or along a stroke the locked
    ``M_r`` at the first output time's shape (it changes with the shape); ``report`` holds
    the integrator's counts.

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
        """(n,) ``(P, Pi) . (V, Omega) / 2``: for a rigid body the kinetic energy of body +
        fluid, an invariant. Along a stroke it is ``(xi^T M_r xi + xi^T N s') / 2`` at each
        time's shape, which leaves out the shape's own term ``s'^T M_d s' / 2`` and is not
        conserved (the stroke does work)."""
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
        rot = rotation_vector(r[-1] @ r[0].T)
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


def rotation_vector(rel: NDArray[np.float64]) -> NDArray[np.float64]:
    """The rotation vector (axis times angle in ``[0, pi]``) of a rotation matrix.

    With ``R = cos t 1 + sin t [a]x + (1 - cos t) a a^T``: the skew part gives ``w = sin t a``,
    the trace ``cos t``, and ``t = atan2(|w|, cos t)`` is accurate at every angle. Past a
    quarter turn the axis comes from the symmetric part, ``a a^T = (S - cos t 1) / (1 - cos t)``,
    with the sign of ``w``; near a half turn ``w`` carries no sign and either is the rotation.
    """
    w = 0.5 * np.array([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]])
    c = (float(np.trace(rel)) - 1.0) / 2.0
    sn = float(np.linalg.norm(w))
    angle = float(np.arctan2(sn, c))
    if c >= 0.0:
        return w * (angle / sn) if sn > 0.0 else np.zeros(3)
    aa = ((rel + rel.T) / 2 - c * np.eye(3)) / (1.0 - c)
    k = int(np.argmax(np.diag(aa)))
    axis = aa[:, k] / np.sqrt(aa[k, k])
    if float(axis @ w) < 0.0:
        axis = -axis
    return np.asarray(axis * angle, dtype=float)
