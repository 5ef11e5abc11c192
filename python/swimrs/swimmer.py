"""The swimmer: shape family + body + fluid, its mass matrices and local connection."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _arrays, _core, _ranges, fluid, geometry
from ._core import ControlSystem as _ControlSystem
from ._core import Swimmer as _CoreSwimmer
from ._display import short, summary_html
from ._progress import with_progress
from .chain import ChainShape, ChainSwimmer
from .gaits import GaitLike
from .model import Model
from .shapes import Shape
from .trajectory import Trajectory

_BATCH_PROGRESS_MIN = 20_000
R = TypeVar("R")
BOUNDARY_NODES = _arrays.BOUNDARY_NODES


def _boundary_nodes(n: Any, name: str) -> int | None:
    return None if n is None else _ranges.integer(n, name)


def _batch(work: Callable[[Any], R], total: int, progress: bool | None, desc: str) -> R:
    """``work(callback)`` under a progress bar for a batch; by default shown for big batches on
    a terminal or in a Jupyter kernel."""
    return with_progress(work, total, progress, total >= _BATCH_PROGRESS_MIN, desc)


class Swimmer(Model):
    r"""A deformable body in an unbounded 2-D ideal fluid.

    The kinetic energy of body plus fluid is eq. (3.38), kinetic_energy1,
    :math:`T = \tfrac12(\xi^T M_r \xi + 2 \xi^T N \dot s + \dot s^T M_d \dot s)` over the
    body-frame velocity :math:`\xi = (\dot d_1^*, \dot d_2^*, \dot\theta)` and the shape
    velocity :math:`\dot s`.

    Parameters
    ----------
    shape : ConformalShape, RadialShape or CurveShape
        The shape family.
    mass : float
        Body mass ``M``, between ``1e-100`` and ``1e100``.
    fluid_density : float
        Fluid density ``rho``: 0, or between ``1e-100`` and ``1e100``.
    body : {"paper", "transported"}
        ``"paper"`` (default): the paper's König decoupling, no rotation–deformation coupling
        ``L``. ``"transported"``: the mass carried by ``chi`` keeps
        ``L = rho_0 pi sum Im(conj(c_k) c_k') / (k+1)`` (conformal family only).
    solver : {"auto", "spectral", "star", "bie"}
        Exterior Neumann solver. ``"spectral"``: exact Laurent arithmetic (conformal family).
        ``"star"``: the Nyström method in polar coordinates, the fast path of the radial family.
        ``"bie"``: the general Nyström boundary integral equation (any family; graded at the
        corners of polygons). ``"auto"`` picks spectral, star, bie in that order of preference.
    n_boundary : int, optional
        Fix the number of boundary nodes of the Nyström solvers (16 to 8192, rounded up to a
        multiple of 8). Default: chosen per shape from the error estimate.
    solver_tol : float
        Relative tolerance of the exterior solves (default ``1e-12``, at least ``1e-13``): the
        estimated error of the mass matrix in the max norm, relative to its largest entry. The
        Nyström solvers compare each solve at ``N`` nodes with the solve on its even nodes and
        refine until the estimate meets it; with a fixed ``n_boundary`` the estimate is checked
        too. Either way :class:`swimrs.SolverError` is raised rather than a matrix that misses
        the tolerance (see :meth:`solver_info`).
    max_boundary : int, optional
        Largest number of nodes the adaptive resolution may use (default 2048 for the shape
        families, where one solve then takes about a second, and 4096 for static curves, solved
        once; up to 8192). Shapes that need more, very close to the edge of the admissible set,
        raise :class:`swimrs.SolverError`; in a simulation that ends the run with an
        :class:`swimrs.IntegrationError` at the time the stroke reaches such a shape.
    monopole : {"drop", "error"}
        Net flux of area-changing shape velocities (infinite energy in 2-D): ``"drop"`` removes
        the source part (data proportional to the equilibrium density, whose potential is
        constant on the boundary) and keeps the finite rest — in the conformal variable, the
        ``n = 0`` mode; ``"error"`` raises :class:`swimrs.SolverError`. Only ``M_d`` depends on
        it; ``M_r`` and ``N``, which govern the motion, never carry flux.

    Example
    -------
    >>> import numpy as np, swimrs
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    >>> Mr, N, Md = sw.mass_matrices([0.0, 0.0])  # the unit circle
    >>> np.round(Mr, 12) + 0.0  # M + rho pi in translation, the disk's M/2 in rotation
    array([[4.14159265, 0.        , 0.        ],
           [0.        , 4.14159265, 0.        ],
           [0.        , 0.        , 0.5       ]])
    >>> sw.connection([0.2, 0.0]).shape
    (3, 2)
    """

    _core: _CoreSwimmer
    has_boundary = True
    label = "the full model"

    def __new__(cls, shape: Any = None, *args: Any, **kwargs: Any) -> Any:
        # an articulated chain is its own model (swimrs.chain.ChainSwimmer)
        if cls is Swimmer and isinstance(shape, ChainShape):
            return ChainSwimmer(shape, *args, **kwargs)
        return super().__new__(cls)

    def __init__(
        self,
        shape: Shape,
        mass: float = 1.0,
        fluid_density: float = 1.0,
        body: str = "paper",
        solver: str = "auto",
        n_boundary: int | None = None,
        monopole: str = "drop",
        solver_tol: float = 1e-12,
        max_boundary: int | None = None,
    ) -> None:
        if not isinstance(shape, Shape):
            raise _arrays.InputError(
                f"shape must be a ConformalShape, RadialShape or CurveShape, got {shape!r}"
            )
        nb = _boundary_nodes(n_boundary, "n_boundary")
        mb = _boundary_nodes(max_boundary, "max_boundary")
        self.shape = shape
        self.mass = _ranges.scale(mass, "mass")
        self.fluid_density = _ranges.scale(fluid_density, "fluid_density", zero=True)
        self.body = str(body)
        self.monopole = str(monopole)
        self._args = (
            shape,
            mass,
            fluid_density,
            body,
            solver,
            n_boundary,
            monopole,
            solver_tol,
            max_boundary,
        )
        self._core = _core.Swimmer(
            shape._core,
            self.mass,
            self.fluid_density,
            self.body,
            str(solver),
            nb,
            self.monopole,
            _ranges.real(solver_tol, "solver_tol"),
            mb,
        )
        self.n_params = self._core.n_params

    def __reduce__(self) -> tuple[type[Swimmer], tuple[object, ...]]:
        return (Swimmer, self._args)

    @property
    def solver(self) -> str:
        """The exterior solver in use, ``"spectral"``, ``"star"`` or ``"bie"``."""
        return self._core.solver

    @property
    def n_boundary(self) -> int | None:
        """The fixed number of boundary nodes, or ``None`` when it is chosen per shape."""
        return self._core.n_boundary

    @property
    def local_model(self) -> dict[str, object] | None:
        """The certified Chebyshev box model of the rigid rows last built by the design functions
        (``method``, box ``lo``/``hi``, ``degrees`` per axis, ``terms`` per row, ``estimate``,
        ``tol``); ``{"failed": (lo, hi)}`` where none was certified; ``None`` before."""
        return self._core.local_model

    @property
    def solver_tol(self) -> float:
        """Relative tolerance of the exterior solves."""
        return self._core.solver_tol

    def solver_info(self, s: ArrayLike | None = None, order: int = 0) -> dict[str, object]:
        """What the exterior solve of the mass matrices at ``s`` does (``order=0``), or that of
        their exact shape derivatives to ``order`` 1 to 7 (:meth:`connection_derivatives`,
        :meth:`curvature`, brackets), which holds the derivatives to the tolerance too and so
        may use more nodes.

        Parameters
        ----------
        s : (n,) float array
            One shape (omit for a static curve).
        order : int, 0 <= order <= 7

        Returns
        -------
        dict
            ``method`` (``"spectral"``, ``"star"``, ``"bie"``), ``n`` (boundary nodes of the
            accepted solve; Laurent terms for spectral), ``estimate`` (estimated relative error
            of the mass matrix), ``tol``, ``strip`` (the half-width ``eta`` of the strip of
            analyticity of the boundary parametrisation, which sets the convergence rate
            ``exp(-2 eta N)``; ``None`` when unknown) and ``tried`` (``(N, estimate)`` of every
            solve made); for ``order >= 3`` also ``order_estimates``, the estimated relative
            error of the Taylor coefficients of each degree ``0..order``.

        Raises
        ------
        SolverError
            When the tolerance cannot be met (the message names the shape's margin, the ``N``
            tried and the estimates).
        """
        a, batched = self._params(s)
        if batched:
            raise _arrays.InputError("solver_info takes one shape of shape (n,)")
        info: dict[str, Any] = self._core.solver_info(
            a, _ranges.integer(order, "order.solver_info")
        )
        return info

    def _params(self, s: Any) -> tuple[NDArray[np.float64], bool]:
        if s is None and self.n_params == 0:
            return np.zeros(0), False
        return _arrays.shape_params(s, self.n_params)

    def mass_matrices(
        self, s: ArrayLike | None = None, progress: bool | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Mass matrices ``(M_r, N, M_d)`` of eq. (3.38), kinetic_energy1, body plus fluid.

        Parameters
        ----------
        s : (n,) or (k, n) float array
            One shape, or a batch (evaluated in parallel, GIL released; identical to
            one-at-a-time calls). Omit for a static curve.
        progress : bool, optional
            Progress bar for batches (default: shown for large batches on a terminal or in a
            Jupyter kernel).

        Returns
        -------
        M_r : (3, 3) or (k, 3, 3)
        N : (3, n) or (k, 3, n)
        M_d : (n, n) or (k, n, n)
            For a batch, the three are views into one ``(k, 3 + n, 3 + n)`` array.
        """
        a, batched = self._params(s)
        if not batched:
            return self._core.mass_matrices(a)
        full = _batch(
            lambda cb: self._core.mass_matrices_batch(a, cb), len(a), progress, "mass matrices"
        )
        # views into one (k, 3 + n, 3 + n) array, written in place by the core
        return full[:, :3, :3], full[:, :3, 3:], full[:, 3:, 3:]

    def connection(self, s: ArrayLike, progress: bool | None = None) -> NDArray[np.float64]:
        r"""Local connection :math:`A(s) = M_r^{-1} N` of eq. (3.40), Ham1:
        :math:`\xi = M_r^{-1} p - A \dot s`.

        Parameters
        ----------
        s : (n,) or (k, n) float array
        progress : bool, optional
            Progress bar for batches.

        Returns
        -------
        (3, n) or (k, 3, n) float array
        """
        a, batched = self._params(s)
        if not batched:
            return self._core.connection(a)
        return _batch(lambda cb: self._core.connection_batch(a, cb), len(a), progress, "connection")

    def connection_derivatives(
        self, s: ArrayLike, order: int = 1, progress: bool | None = None
    ) -> NDArray[np.float64]:
        """Exact shape derivatives of the connection.

        Spectral solver: dual and hyper-dual numbers through the exact Laurent arithmetic.
        Nyström solvers (star, bie): implicit differentiation of the discretised equations,
        ``A dpsi = db - dA psi`` (and the second-order analogue) with the one LU. Orders 3 to 7:
        truncated Taylor series along a lattice of directions, solved order by order with the
        one LU (``A_0 psi_k = b_k - sum_j A_j psi_{k-j}``) and interpolated to the multivariate
        derivatives. Every order is held to ``solver_tol`` (the resolution grows until each
        degree's estimate meets it; :meth:`solver_info` with the same ``order`` reports them).

        Parameters
        ----------
        s : (n,) or (k, n) float array
        order : int, 1 <= order <= 7
        progress : bool, optional
            Progress bar for batches.

        Returns
        -------
        order 1: (n, 3, n) array ``dA[k] = dA/ds_k`` (batch: (k, n, 3, n))
        order 2: (n, n, 3, n) array ``d2A[k, l] = d^2 A / ds_k ds_l`` (batch: (k, n, n, 3, n))
        order K: ``K`` axes of length n, then (3, n): ``d^K A / ds_l1 ... ds_lK``
        """
        a, batched = self._params(s)
        o = _ranges.integer(order, "order.connection")
        if batched:
            return _batch(
                lambda cb: self._core.connection_derivatives_batch(a, o, cb),
                len(a),
                progress,
                "connection derivatives",
            )
        if o == 1:
            return self._core.connection_derivatives(a)[1]
        if o == 2:
            return self._core.connection_second_derivatives(a)
        out: NDArray[np.float64] = self._core.connection_derivatives_batch(a[None, :], o, None)[0]
        return out

    def curvature(self, s: ArrayLike, progress: bool | None = None) -> NDArray[np.float64]:
        r"""Curvature of the connection,
        :math:`F_{ij} = \partial_i A_j - \partial_j A_i - [A_i, A_j]` (the paper's section
        *Curvature of the connection*), exact.

        Conventions: :math:`A_i` is column ``i`` of :math:`A`
        (:math:`\xi = M_r^{-1} p - A \dot s`) read as :math:`(v_1, v_2, \omega)` in se(2);
        :math:`[(v, \omega), (v', \omega')] = (\omega J v' - \omega' J v, 0)` with
        :math:`J(v_1, v_2) = (-v_2, v_1)` (the matrix commutator). For a small closed stroke
        with :math:`p = 0` the net motion is
        :math:`-\tfrac12 F_{ij} \oint ds^i\, ds^j + O(r^3)`, e.g. ``-F[:, i, j] * pi r^2``
        for a counter-clockwise circle of radius ``r`` in the plane ``(i, j)`` through the base
        point.

        Parameters
        ----------
        s : (n,) or (k, n) float array

        Returns
        -------
        (3, n, n) or (k, 3, n, n) array
        """
        a, batched = self._params(s)
        if not batched:
            return self._core.curvature(a)
        return _batch(lambda cb: self._core.curvature_batch(a, cb), len(a), progress, "curvature")

    def fluid_flux(self, s: ArrayLike | None = None) -> NDArray[np.float64]:
        r"""Net flux :math:`\oint V \cdot n \, ds` (rate of area change) of each unit generalized
        velocity ``(x, y, rotation, s_1..s_n)``, shape ``(3 + n,)``; the rigid entries vanish."""
        a, batched = self._params(s)
        if batched:
            raise _arrays.InputError("fluid_flux takes one shape of shape (n,)")
        return self._core.fluid_flux(a)

    def _velocity(self, velocity: Any) -> NDArray[np.float64]:
        u = _arrays.real_array(velocity, "velocity", (1,))
        if u.shape[0] != 3 + self.n_params:
            raise _arrays.InputError(
                f"velocity (d1*', d2*', theta', s') must have {3 + self.n_params} entries, "
                f"got {u.shape[0]}"
            )
        return u

    def boundary_potential(
        self, s: ArrayLike, velocity: ArrayLike
    ) -> tuple[NDArray[np.complex128], NDArray[np.float64]]:
        """Fluid potential on the boundary.

        Parameters
        ----------
        s : (n,) float array
        velocity : (3 + n,) float array
            Generalized velocity ``(d1*', d2*', theta', s')`` in the body frame.

        Returns
        -------
        points : (n_boundary,) complex array
        psi : (n_boundary,) float array
        """
        a, batched = self._params(s)
        if batched:
            raise _arrays.InputError("boundary_potential takes one shape of shape (n,)")
        return self._core.boundary_potential(a, self._velocity(velocity))

    def potential(
        self, s: ArrayLike, velocity: ArrayLike, points: ArrayLike, method: str = "auto"
    ) -> NDArray[np.float64]:
        """Fluid potential at field points (body frame): the zero-flux part, the source of an
        area change dropped as in the mass matrices.

        Parameters
        ----------
        s : (n,) float array
        velocity : (3 + n,) float array
            Generalized velocity ``(d1*', d2*', theta', s')``.
        points : (P,) complex or (P, 2) float array
        method : {"auto", "cauchy", "laurent", "green"}
            ``"cauchy"`` (the default for smooth boundaries) is the path of :mod:`swimrs.fluid`:
            Cauchy integrals with close evaluation, accurate up to the boundary.
            ``"laurent"`` sums the conformal family's exact series. ``"green"`` (the default
            for curves with corners) evaluates Green's representation on the Nyström solution,
            doubling ``N`` until two levels agree: an independent second method, inaccurate
            within a few node spacings of the boundary (a ``SolverError`` there).

        Returns
        -------
        (P,) float array
            ``psi`` at each point; ``NaN`` marks points inside the body (not in the fluid).
        """
        a, batched = self._params(s)
        if batched:
            raise _arrays.InputError("potential takes one shape of shape (n,)")
        m = _arrays.choice(method, "method", ("auto", "cauchy", "laurent", "green"))
        return self._core.potential(a, self._velocity(velocity), _arrays.points(points), m)

    def geometric_phase(
        self, gait: GaitLike, order: int = 3, printed: bool = False
    ) -> NDArray[np.float64]:
        r"""Curvature prediction of the net motion of a small closed stroke with :math:`p = 0`,
        :math:`\exp(-\tfrac12 F_{ij} I_{ij} + \tfrac13 (F_{ij,k} + [A_i, F_{jk}]) I_{ijk})`
        about :math:`s(0)` (see :mod:`swimrs.geometry`; ``printed=True`` uses the paper's sign
        :math:`-[A_i, F_{jk}]`)."""
        return geometry.geometric_phase(self, gait, order, printed)

    def shape_metric(
        self, s: ArrayLike, order: int = 0, progress: bool | None = None
    ) -> NDArray[np.float64] | tuple[NDArray[np.float64], NDArray[np.float64]]:
        a, batched = self._params(s)
        o = _ranges.integer(order, "order.curvature")
        rows = a if batched else a[None]
        if o == 0:
            full = _batch(
                lambda cb: self._core.mass_matrices_batch(rows, cb)[:, None],
                len(rows),
                progress,
                "shape metric",
            )
        else:
            full = _batch(
                lambda cb: self._core.mass_matrices_derivatives_batch(rows, cb),
                len(rows),
                progress,
                "shape metric",
            )
        mr, nn, md = full[:, 0, :3, :3], full[:, 0, :3, 3:], full[:, 0, 3:, 3:]
        conn = np.linalg.solve(mr, nn)  # A = M_r^-1 N, (k, 3, n)
        metric = np.asarray(md - np.einsum("kai,kaj->kij", nn, conn), dtype=np.float64)
        if o == 0:
            return metric if batched else metric[0]
        dmr, dnn, dmd = full[:, 1:, :3, :3], full[:, 1:, :3, 3:], full[:, 1:, 3:, 3:]
        # d(N^T M_r^-1 N) = dN^T A + A^T dN - A^T dM_r A
        cross = np.einsum("kqai,kaj->kqij", dnn, conn)
        d_metric = (
            dmd
            - cross
            - np.swapaxes(cross, 2, 3)
            + np.einsum("kai,kqab,kbj->kqij", conn, dmr, conn)
        )
        return (metric, d_metric) if batched else (metric[0], d_metric[0])

    shape_metric.__doc__ = Model.shape_metric.__doc__

    # -- the fluid: the contract's methods for a model with a boundary (docs: Model's) ------

    def fluid_velocity(
        self,
        traj: Trajectory,
        t: ArrayLike,
        points: ArrayLike,
        frame: str = "lab",
        gait: GaitLike | None = None,
    ) -> NDArray[np.complex128]:
        return fluid.fluid_velocity(self, traj, t, points, frame, gait)

    def fluid_potential(
        self,
        traj: Trajectory,
        t: ArrayLike,
        points: ArrayLike,
        frame: str = "lab",
        gait: GaitLike | None = None,
    ) -> NDArray[np.float64]:
        return fluid.fluid_potential(self, traj, t, points, frame, gait)

    def stream_function(
        self,
        traj: Trajectory,
        t: ArrayLike,
        points: ArrayLike,
        frame: str = "lab",
        gait: GaitLike | None = None,
    ) -> NDArray[np.float64]:
        return fluid.stream_function(self, traj, t, points, frame, gait)

    def pressure(
        self,
        traj: Trajectory,
        t: ArrayLike,
        points: ArrayLike | None = None,
        frame: str = "lab",
        gait: GaitLike | None = None,
    ) -> NDArray[np.float64] | fluid.BoundaryPressure | list[fluid.BoundaryPressure]:
        return fluid.pressure(self, traj, t, points, frame, gait)

    def hydrodynamic_force(
        self,
        traj: Trajectory,
        t: ArrayLike | None = None,
        gait: GaitLike | None = None,
        tol: float = 1e-10,
    ) -> NDArray[np.float64]:
        return fluid.hydrodynamic_force(self, traj, t, gait, tol)

    def flow(
        self,
        traj: Trajectory,
        t: float,
        gait: GaitLike | None = None,
        tol: float = 1e-10,
        n_boundary: int | None = None,
    ) -> fluid.Flow:
        return fluid.flow(self, traj, t, gait, tol, n_boundary)

    def control_core(self, free: bool) -> tuple[_ControlSystem, bool]:
        """The fields of Ham_reconstr with exact Jacobians from the shape derivatives of ``A``
        and :math:`M_r^{-1}` (see :class:`swimrs.model.Model`)."""
        free_ = bool(_arrays.boolean(free, "free"))
        return _core.ControlSystem.from_swimmer(self._core, free_), True

    def __repr__(self) -> str:
        return (
            f"Swimmer({self.shape!r}, mass={self.mass}, fluid_density={self.fluid_density}, "
            f"body={self.body!r}, solver={self.solver!r}, solver_tol={self.solver_tol!r})"
        )

    def _repr_html_(self) -> str:
        """A summary table of the model for Jupyter."""
        nb, mb = self.n_boundary, self._args[8]
        rows = [
            ("shape", repr(self.shape)),
            ("n_params", self.n_params),
            ("mass", self.mass),
            ("fluid_density", self.fluid_density),
            ("body", self.body),
            ("solver", self.solver),
            ("solver_tol", self.solver_tol),
            ("n_boundary", "adaptive" if nb is None else nb),
            ("max_boundary", "default" if mb is None else mb),
            ("monopole", self.monopole),
        ]
        return summary_html("Swimmer", [(k, short(v, 120)) for k, v in rows])
