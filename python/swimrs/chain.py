"""Articulated swimmers: rigid links joined by revolute joints, the shape being the joint angles.

A :class:`ChainShape` is ``K`` links, each a :class:`CurveShape` in its own frame with two joint
points; ``s`` are the ``K - 1`` relative joint angles. ``swimrs.Swimmer(chain, ...)`` makes a
:class:`ChainSwimmer`, whose mass matrices come from the exact added mass of the links in one
fluid (``interaction=True``: the multiply connected exterior problem, zero circulation around
every link) or from each link's own added mass moved to its pose (``interaction=False``: the
isolated-link model of GeometricSystemPlotter and Kanso et al.).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _arrays, _core, _ranges, fluid, geometry
from ._progress import with_progress
from .gaits import GaitLike
from .model import Model
from .shapes import CurveShape, Shape
from .trajectory import Trajectory

#: batches from this many shapes show a progress bar by default (each is milliseconds)
_BATCH_PROGRESS_MIN = 64

__all__ = ["ChainShape", "ChainSwimmer"]


class ChainShape:
    """An articulated chain of rigid links (``K >= 2``; ``n = K - 1`` joint angles).

    Parameters
    ----------
    links : sequence of CurveShape
        Each link's boundary in its own frame.
    joints : sequence of (prev, next)
        Each link's two joint points in its frame (complex or ``(x, y)``): ``prev`` joins the
        previous link's ``next``. The first link's ``prev`` and the last one's ``next`` are unused.

    Example
    -------
    >>> import swimrs
    >>> chain = swimrs.ChainShape.ellipses(n_links=3)
    >>> chain.n_params, len(chain.links)
    (2, 3)
    """

    def __init__(self, links: Sequence[CurveShape], joints: Sequence[Any]) -> None:
        if len(links) < 2 or any(not isinstance(c, CurveShape) for c in links):
            raise _arrays.InputError(
                f"links must be a list of at least 2 CurveShape, got {links!r}"
            )
        if len(joints) != len(links):
            raise _arrays.InputError(
                f"joints must give (prev, next) for each of the {len(links)} links, "
                f"got {len(joints)}"
            )
        self.links = list(links)
        self.joints = [
            (_arrays.point(j[0], f"joints[{k}][0]"), _arrays.point(j[1], f"joints[{k}][1]"))
            for k, j in enumerate(joints)
        ]
        self._desc: str | None = None

    @classmethod
    def ellipses(
        cls,
        n_links: int = 3,
        length: float = 1.0,
        aspect: float = 0.1,
        separation: float = 0.1,
    ) -> ChainShape:
        """GeometricSystemPlotter's chain: link ``j`` an ellipse of semi-axes ``length/2`` and
        ``aspect * length/2``, the tips of neighbours ``separation`` apart along the chain at zero
        joint angles (the joints halfway between the tips)."""
        k = _ranges.integer(n_links, "n_links")
        ll = _ranges.real(length, "length")
        asp = _ranges.real(aspect, "aspect")
        sep = _ranges.real(separation, "separation")
        a, b = ll / 2, asp * ll / 2
        link = CurveShape.ellipse(a, b)
        tip = a + sep / 2
        shape = cls([link] * k, [(-tip, tip)] * k)
        shape._desc = (
            f"ChainShape.ellipses(n_links={k}, length={ll!r}, aspect={asp!r}, separation={sep!r})"
        )
        return shape

    @property
    def n_params(self) -> int:
        """Number of joint angles ``K - 1``."""
        return len(self.links) - 1

    def areas(self) -> NDArray[np.float64]:
        """The links' areas (K,)."""
        return np.array([c.area() for c in self.links])

    def __repr__(self) -> str:
        return self._desc or f"ChainShape(<{len(self.links)} links>)"


class _ChainOutline(Shape):
    """The links of a chain swimmer as one drawable outline (see ``ChainSwimmer.outline``)."""

    def __init__(self, sw: ChainSwimmer) -> None:
        self._sw = sw

    @property
    def n_params(self) -> int:
        return self._sw.n_params

    def boundary(self, s: ArrayLike | None = None, n: int = 256) -> NDArray[np.complex128]:
        return self._sw.outline(np.zeros(0) if s is None else s, max(16, n // 2))

    def __repr__(self) -> str:
        return f"outline of {self._sw!r}"


def _frame(frame: Any, k: int) -> str:
    if isinstance(frame, str):
        if frame in ("centre", "center"):
            return "centre"
        raise _arrays.InputError(f'frame={frame!r} must be "centre" or a link index 0..{k - 1}')
    return str(_arrays.integer(frame, "frame", 0, k - 1))  # an index


class ChainSwimmer(Model):
    """An articulated chain swimming in an unbounded 2-D ideal fluid (made by
    ``swimrs.Swimmer(chain, ...)``).

    Parameters
    ----------
    shape : ChainShape
    mass : float
        Total mass, shared by the links in proportion to their areas unless ``link_masses``.
    fluid_density : float
    frame : "centre" or int
        The body frame: the links' centre of mass with their mean orientation (GSP's
        ``com-mean``), or the centroid and orientation of link ``k``.
    interaction : bool
        ``True``: the links interact through the fluid (the exact multiply connected problem);
        ``False``: each link's own added mass (the isolated-link model).
    link_masses : sequence of float, optional
    n_boundary, solver_tol, max_boundary
        As for :class:`Swimmer` (``n_boundary`` fixes the nodes of every link).
    margin : float
        The smallest gap allowed between two links (default 0: any positive gap); closer shapes
        raise :class:`ShapeError` naming the pair and the gap.

    Example
    -------
    >>> import numpy as np, swimrs
    >>> sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(3), interaction=False)
    >>> sw.connection([0.3, -0.2]).shape
    (3, 2)
    """

    has_boundary = False
    label = "the chain model"
    shape: ChainShape  # type: ignore[assignment]

    def __init__(
        self,
        shape: ChainShape,
        mass: float = 1.0,
        fluid_density: float = 1.0,
        frame: str | int = "centre",
        interaction: bool = True,
        link_masses: Sequence[float] | None = None,
        n_boundary: int | None = None,
        solver_tol: float = 1e-12,
        max_boundary: int | None = None,
        margin: float = 0.0,
    ) -> None:
        if not isinstance(shape, ChainShape):
            raise _arrays.InputError(f"shape must be a ChainShape, got {shape!r}")
        self.shape = shape
        self.mass = _ranges.scale(mass, "mass")
        self.fluid_density = _ranges.scale(fluid_density, "fluid_density", zero=True)
        self.interaction = _arrays.boolean(interaction, "interaction")
        k = len(shape.links)
        self.frame = _frame(frame, k)
        if link_masses is None:
            areas = shape.areas()
            masses = self.mass * areas / areas.sum()
        else:
            if len(link_masses) != k:
                raise _arrays.InputError(f"link_masses must have {k} entries, got {link_masses!r}")
            masses = np.array(
                [
                    _ranges.real(m, "link_mass", f"link_masses[{i}]")
                    for i, m in enumerate(link_masses)
                ]
            )
            self.mass = float(masses.sum())
        self.link_masses = masses
        links = [
            (c.points, c.corners, (p.real, p.imag), (q.real, q.imag), float(m))
            for c, (p, q), m in zip(shape.links, shape.joints, masses, strict=False)
        ]
        self._core = _core.Chain(
            links,
            self.frame,
            self.fluid_density,
            self.interaction,
            None if n_boundary is None else _ranges.integer(n_boundary, "n_boundary"),
            _ranges.real(solver_tol, "solver_tol"),
            None if max_boundary is None else _ranges.integer(max_boundary, "max_boundary"),
            _ranges.real(margin, "margin.chain", "margin"),
        )
        self.n_params = k - 1

    def _s(self, s: ArrayLike) -> NDArray[np.float64]:
        a, batched = _arrays.shape_params(s, self.n_params)
        if batched:
            raise _arrays.InputError(f"s must be one shape of shape ({self.n_params},)")
        return a

    def mass_matrices(
        self, s: ArrayLike, progress: bool | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """``(M_r (3, 3), N (3, n), M_d (n, n))`` at the joint angles ``s`` (n,), body plus
        fluid; for a batch ``s`` (k, n) the blocks get a leading axis ``k`` (parallel over
        shapes, equal to single calls bitwise)."""
        a, batched = _arrays.shape_params(s, self.n_params)
        if not batched:
            return self._core.mass_matrices(a)  # type: ignore[no-any-return]
        full = with_progress(
            lambda cb: self._core.mass_matrices_batch(a, cb),
            len(a),
            progress,
            len(a) >= _BATCH_PROGRESS_MIN,
            "mass matrices",
        )
        return full[:, :3, :3], full[:, :3, 3:], full[:, 3:, 3:]

    def connection(self, s: ArrayLike, progress: bool | None = None) -> NDArray[np.float64]:
        """The local connection ``A(s) = M_r^-1 N`` (3, n); for a batch ``s`` (k, n), (k, 3, n)
        in parallel over shapes."""
        a, batched = _arrays.shape_params(s, self.n_params)
        if not batched:
            return self._core.connection(a)  # type: ignore[no-any-return]
        return with_progress(  # type: ignore[no-any-return]
            lambda cb: self._core.connection_batch(a, cb),
            len(a),
            progress,
            len(a) >= _BATCH_PROGRESS_MIN,
            "connections",
        )

    def links_added_mass(self, s: ArrayLike) -> NDArray[np.float64]:
        """The links' fluid added mass (3K, 3K) at ``s`` over ``(v_x, v_y, omega)`` of each link
        about the body frame's origin."""
        return self._core.links_added_mass(self._s(s))[0]  # type: ignore[no-any-return]

    def check_shape(self, s: ArrayLike) -> None:
        """Raises :class:`swimrs.ShapeError` (naming the links and their gap) unless the joint
        angles ``s`` keep every two links apart by at least the swimmer's ``margin``."""
        self._core.check_shape(self._s(s))

    def solver_info(self, s: ArrayLike) -> dict[str, object]:
        """What the exterior solve at ``s`` did (method, nodes, estimate, tolerance)."""
        return self._core.solver_info(self._s(s))  # type: ignore[no-any-return]

    def poses(self, s: ArrayLike) -> tuple[NDArray[np.complex128], NDArray[np.float64]]:
        """The links' frame origins (K,) complex and orientations (K,) in the body frame."""
        return self._core.poses(self._s(s))  # type: ignore[no-any-return]

    def boundaries(self, s: ArrayLike, n: int = 128) -> list[NDArray[np.complex128]]:
        """Each link's boundary (n,) complex at ``s`` in the body frame (for plots)."""
        at, angle = self.poses(s)
        t = 2 * np.pi * np.arange(n) / n
        out = []
        for c, q, phi in zip(self.shape.links, at, angle, strict=False):
            coef = np.fft.fft(c.points) / len(c.points)
            k = np.fft.fftfreq(len(c.points), 1.0 / len(c.points))
            z = (coef[None, :] * np.exp(1j * np.outer(t, k))).sum(1)
            out.append(q + np.exp(1j * phi) * z)
        return out

    def outline(self, s: ArrayLike, n: int = 128) -> NDArray[np.complex128]:
        """All links' boundaries at ``s`` in the body frame as one complex array for drawing:
        each link closed, the links separated (and the array ended) by ``nan``, where a plotted
        line breaks."""
        parts = []
        for b in self.boundaries(s, n):
            parts.extend([b, b[:1], np.array([np.nan + 0j])])
        return np.concatenate(parts)

    @property
    def outline_shape(self) -> Shape:
        """A :class:`Shape` whose ``boundary(s, n)`` is :meth:`outline`: what the path plots and
        animations draw for a chain (all links, in this swimmer's body frame)."""
        return _ChainOutline(self)

    def hydrodynamic_force(
        self,
        traj: Trajectory,
        t: ArrayLike | None = None,
        gait: GaitLike | None = None,
        tol: float = 1e-10,
    ) -> NDArray[np.float64]:
        """``(F_x, F_y, torque)`` of the fluid on the chain from the pressure on its links
        (unsteady Bernoulli with the exact rate of the potential, nothing differenced in time):
        (3,) for a scalar ``t``, (k, 3) for an array (default: the output times); force in the
        lab frame, torque about the body frame's origin. Along a motion of the equations it
        equals the rate of change of the links' own momentum
        (:func:`swimrs.fluid.body_momentum_rate`)."""
        return fluid.hydrodynamic_force(self, traj, t, gait, tol)

    def fluid_velocity(
        self,
        traj: Trajectory,
        t: ArrayLike,
        points: ArrayLike,
        frame: str = "lab",
        gait: GaitLike | None = None,
    ) -> NDArray[np.complex128]:
        """Fluid velocity ``u + i v`` at field points around the chain (interaction only):
        (P,) complex for a scalar ``t``, (k, P) for an array; ``points`` and the velocity in
        ``frame``; ``NaN`` inside a link. The sum of one Cauchy integral per link of its
        boundary velocity (close evaluation near each link), the values held to 1e-10 by
        comparing them on half and a quarter of the nodes."""
        return fluid.fluid_velocity(self, traj, t, points, frame, gait)

    def fluid_pressure(
        self,
        traj: Trajectory,
        t: ArrayLike,
        points: ArrayLike,
        frame: str = "lab",
        gait: GaitLike | None = None,
    ) -> NDArray[np.float64]:
        """Pressure at field points around the chain (interaction only), zero at infinity:
        (P,) for a scalar ``t``, (k, P) for an array; ``points`` in ``frame``; ``NaN`` inside a
        link. ``p = -rho (d phi / dt + |u|^2 / 2)``, with ``d phi / dt`` at the fixed lab points
        a sum of one Cauchy integral per link of its exact boundary values (see
        :func:`swimrs.fluid.pressure`), held to 1e-10."""
        out: NDArray[np.float64] = np.asarray(
            fluid.pressure(self, traj, t, points, frame, gait), dtype=np.float64
        )
        return out

    def link_forces(
        self,
        traj: Trajectory,
        t: ArrayLike | None = None,
        gait: GaitLike | None = None,
        tol: float = 1e-10,
    ) -> NDArray[np.float64]:
        """Each link's ``(F_x, F_y, torque)`` from the pressure: (K, 3) or (k, K, 3), body-frame
        components, torques about the body frame's origin (:func:`swimrs.fluid.link_forces`)."""
        return fluid.link_forces(self, traj, t, gait, tol)

    def curvature(self, s: ArrayLike) -> NDArray[np.float64]:
        """The curvature ``F_ij = d_i A_j - d_j A_i - [A_i, A_j]`` (3, n, n) at ``s``, from the
        exact derivatives of the mass matrices (implicit differentiation of the many-body solve,
        held to ``solver_tol`` like the matrices)."""
        return self._core.curvature(self._s(s))  # type: ignore[no-any-return]

    def connection_derivatives(self, s: ArrayLike, order: int = 1) -> NDArray[np.float64]:
        """Exact joint-angle derivatives of the connection at ``s``.

        The full form ``B + F^T M F`` is differentiated by the product rule: the kinematics
        analytically (the poses are sums of exponentials in the joint angles), the links' added
        mass ``M`` by implicit differentiation of the many-body solve, once or twice with its one
        LU (or, for isolated links, from each link's own added mass, solved once in its own
        frame, moved to the poses). Held to
        ``solver_tol`` like the matrices: the estimate compares every derivative across
        resolutions too.

        Parameters
        ----------
        s : (n,) float array
        order : int, 1 or 2

        Returns
        -------
        order 1: (n, 3, n) array ``dA[q] = dA/ds_q``
        order 2: (n, n, 3, n) array ``d2A[k, l] = d^2 A / ds_k ds_l``
        """
        o = _ranges.integer(order, "order.chain_connection")
        if o == 1:
            return self._core.connection_derivatives(self._s(s))[1]  # type: ignore[no-any-return]
        return self._core.connection_second_derivatives(self._s(s))  # type: ignore[no-any-return]

    def geometric_phase(
        self, gait: GaitLike, order: int = 3, printed: bool = False
    ) -> NDArray[np.float64]:
        r"""Curvature prediction of the net motion of a small closed stroke with :math:`p = 0`,
        :math:`\exp(-\tfrac12 F_{ij} I_{ij} + \tfrac13 (F_{ij,k} + [A_i, F_{jk}]) I_{ijk})`
        about :math:`s(0)`, as for :meth:`swimrs.Swimmer.geometric_phase` (``order=2`` drops
        the third-order term; see :mod:`swimrs.geometry`)."""
        return geometry.geometric_phase(self, gait, order, printed)

    def mass_matrix_derivatives(self, s: ArrayLike, order: int = 1) -> NDArray[np.float64]:
        """Exact joint-angle derivatives of the full mass matrix ``(d, d)``, ``d = 3 + n``.

        Returns
        -------
        order 1: (n, d, d) array, ``[q]`` along joint ``q``
        order 2: (n, n, d, d) array, ``[k, l]`` the second derivative along joints ``k``, ``l``
        """
        o = _ranges.integer(order, "order.chain_connection")
        if o == 1:
            return self._core.mass_form_derivatives(self._s(s))[1]  # type: ignore[no-any-return]
        return self._core.mass_form_second_derivatives(self._s(s))  # type: ignore[no-any-return]

    def control_core(self, free: bool) -> tuple[Any, bool]:
        """The fields of Ham_reconstr with exact Jacobians from the first and second shape
        derivatives of ``A`` and :math:`M_r^{-1}`: brackets to depth 2 (deeper ones are
        refused)."""
        free_ = bool(_arrays.boolean(free, "free"))
        return _core.ControlSystem.from_chain(self._core, free_), True

    def __repr__(self) -> str:
        on = "interacting" if self.interaction else "isolated links"
        return f"Swimmer({self.shape!r}, mass={self.mass!r}, frame={self.frame!r}, {on})"
