"""The flow at one instant of a prescribed motion: :class:`Flow` and its :class:`Kinematics`.

A thin front over the core's ``rust/src/flow/`` (see :mod:`swimrs.fluid` for the method).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _arrays, _core, _ranges
from ..model import require_boundary

if TYPE_CHECKING:
    from ..model import Model

_F = NDArray[np.float64]
_C = NDArray[np.complex128]
#: The boundary pressure of :func:`pressure`: nodes and pressure, or one pair per time.
BoundaryPressure = tuple[_C, _F]

__all__ = ["BOUNDARY_NODES", "FRAMES", "TOL_RANGE", "BoundaryPressure", "Flow", "Kinematics"]

FRAMES = ("lab", "body")
BOUNDARY_NODES = _arrays.BOUNDARY_NODES
#: Admissible tolerances of the boundary quadrature (the core's table).
TOL_RANGE = (
    float(_ranges.RANGES["tol.flow"].low or 0),
    float(_ranges.RANGES["tol.flow"].high or 0),
)


@dataclass
class Kinematics:
    r"""The instantaneous motion of the body.

    Attributes
    ----------
    s, s_dot, s_ddot : (n,) arrays
        Shape, shape velocity and shape acceleration.
    xi, xi_dot : (3,) arrays
        Body-frame velocity ``(d1*', d2*', theta')`` and its time derivative (in the body frame:
        :math:`\dot\xi = d\xi/dt` of the body-frame components).
    pose : (3,) array
        ``(d1, d2, theta)``, the body frame in the lab.

    Example
    -------
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import fluid, gaits
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    >>> tr = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0, impulse=(0.2, 0, 0),
    ...                  t_eval=[0.0, 0.5, 1.0])
    >>> k = fluid.kinematics(sw, tr, 1)
    >>> k.xi.shape, k.xi_dot.shape, k.s_ddot.shape
    ((3,), (3,), (2,))
    """

    s: _F
    s_dot: _F
    s_ddot: _F
    xi: _F
    xi_dot: _F
    pose: _F


def swimmer_core(model: Any, what: str) -> _core.Swimmer:
    """The core swimmer of a model with a boundary; a model without one is refused in words."""
    require_boundary(model, what)
    core: _core.Swimmer = model._core
    return core


class Flow:
    """The flow around the body at one instant of a prescribed motion.

    Parameters
    ----------
    model : swimrs.Swimmer
        Gives the shape family and the fluid density.
    s, s_dot, s_ddot : (n,) float arrays
        Shape, shape velocity, shape acceleration (``s_dot``, ``s_ddot`` default to zero).
    xi, xi_dot : (3,) float arrays
        Body-frame velocity and acceleration (the derivative of the body-frame components).
        For a free swimmer use :func:`flow`, which takes them from the equations of motion.
    pose : (3,) float array
        ``(d1, d2, theta)``: where the body frame is in the lab.
    tol : float
        Relative accuracy of the boundary quadrature of force and torque (``1e-12`` to
        ``1e-3``); the node count doubles from the solver's until two levels agree.
    n_boundary : int, optional
        A fixed node count instead (16 to 8192, rounded up to a multiple of 8, as for
        :class:`swimrs.Swimmer`); the estimate is still reported.

    Attributes
    ----------
    kinematics : Kinematics
    n : int
        Boundary nodes used.
    error_estimate : float
        The larger of ``|F_N - F_{N/2}|`` over ``\\oint |p| ds`` (force and torque together)
        and the largest coefficient in the upper half of the wavenumbers of the boundary data
        the field is made of (velocity and potential), against their size (at least the
        rounding floor ``8 N eps``).
    solver_info : dict
        What the resolution did: method, n, estimate, tol and every ``(N, estimate)`` tried.

    Example
    -------
    >>> import numpy as np, swimrs
    >>> from swimrs import fluid
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    >>> f = fluid.Flow(sw, [0.0, 0.0], xi_dot=(1.0, 0.0, 0.0))  # the unit circle accelerating
    >>> np.round(f.force(), 12) + 0.0  # F = -rho pi a: the added mass
    array([-3.14159265,  0.        ,  0.        ])
    >>> float(abs(f.velocity([2.0 + 0j], frame='body')[0]))  # at rest: no flow
    0.0
    """

    def __init__(
        self,
        model: Model,
        s: ArrayLike,
        s_dot: ArrayLike | None = None,
        s_ddot: ArrayLike | None = None,
        xi: ArrayLike = (0.0, 0.0, 0.0),
        xi_dot: ArrayLike = (0.0, 0.0, 0.0),
        pose: ArrayLike = (0.0, 0.0, 0.0),
        tol: float = 1e-10,
        n_boundary: int | None = None,
    ) -> None:
        core = swimmer_core(model, "the fluid field")
        n = int(model.n_params)
        self.kinematics = Kinematics(
            _vector(s, "s", n),
            _vector(np.zeros(n) if s_dot is None else s_dot, "s_dot", n),
            _vector(np.zeros(n) if s_ddot is None else s_ddot, "s_ddot", n),
            _vector(xi, "xi", 3),
            _vector(xi_dot, "xi_dot", 3),
            _vector(pose, "pose", 3),
        )
        self._swimmer = core
        self.tol = _ranges.real(tol, "tol.flow")
        nb = None if n_boundary is None else _ranges.integer(n_boundary, "n_boundary")
        k = self.kinematics
        self._flow = _core.flow_at(
            core, k.s, k.s_dot, k.s_ddot, k.xi, k.xi_dot, k.pose, self.tol, nb
        )
        self.n = int(self._flow.n)
        self.error_estimate = float(self._flow.error_estimate)
        self.solver_info: dict[str, Any] = self._flow.info()

    def _u(self) -> _F:
        k = self.kinematics
        return np.concatenate([k.xi, k.s_dot])

    def _to_lab(self, v: _C) -> _C:
        return np.asarray(np.exp(1j * self.kinematics.pose[2]) * v, dtype=np.complex128)

    def boundary(self, frame: str = "lab") -> _C:
        """The boundary nodes ``x(sigma_j)`` (N,) complex, in the lab or the body frame."""
        x = np.asarray(self._flow.nodes(), dtype=np.complex128)
        if _frame(frame) == "body":
            return x
        d1, d2, _ = self.kinematics.pose
        return complex(d1, d2) + self._to_lab(x)

    def boundary_pressure(self) -> _F:
        """Pressure ``p - p_inf`` (N,) at the boundary nodes (see the module notes on the gauge
        when the area changes)."""
        return np.asarray(self._flow.boundary_pressure(), dtype=np.float64)

    def force(self) -> _F:
        """``(F_x, F_y, torque)`` of the fluid on the body: the pressure integrated over the
        boundary, force in the lab frame, torque about the body frame's origin (the centre of
        mass)."""
        return np.asarray(self._flow.force(), dtype=np.float64)

    def boundary_velocity(self, frame: str = "lab") -> _C:
        """Fluid velocity ``u + i v`` (N,) at the boundary nodes (normal part from the Neumann
        condition, tangential part from the boundary potential)."""
        v = np.asarray(self._flow.boundary_velocity(), dtype=np.complex128)
        return v if _frame(frame) == "body" else self._to_lab(v)

    def _body_points(self, points: Any, frame: str) -> _C:
        p = _arrays.points(points)
        if not np.all(np.isfinite(p)):
            raise _arrays.InputError("points must be finite")
        # the largest output of a field at the points: a complex velocity
        _arrays.check_output(2 * len(p), f"the field at {len(p)} points")
        if _frame(frame) == "body":
            return p
        d1, d2, th = self.kinematics.pose
        return np.asarray(np.exp(-1j * th) * (p - complex(d1, d2)), dtype=np.complex128)

    def velocity(self, points: ArrayLike, frame: str = "lab", method: str = "cauchy") -> _C:
        """Fluid velocity ``u + i v`` (P,) complex at field points (``points`` complex (P,) or
        real (P, 2), in ``frame``; the velocity's components in the same frame); ``NaN``
        inside the body. ``method="laurent"`` (conformal family) sums the exact series
        instead of the Cauchy integral."""
        x = self._body_points(points, frame)
        if _method(method) == "laurent":
            _, w = self._swimmer.laurent_field(self.kinematics.s, self._u(), x)
        else:
            w = self._flow.field(["velocity"], x)[0]
        v = np.conj(w)
        return v if _frame(frame) == "body" else self._to_lab(v)

    def _complex_potential(self, points: Any, frame: str, method: str) -> _C:
        x = self._body_points(points, frame)
        if _method(method) == "laurent":
            s, u = self.kinematics.s, self._u()
            w, _ = self._swimmer.laurent_field(s, u, x)
            # the series' stream function is zero at z = infinity; shift it to the node sigma=0
            w0, _ = self._swimmer.laurent_field(s, u, self._flow.nodes()[:1])
            return np.asarray(w - 1j * w0.imag, dtype=np.complex128)
        return np.asarray(self._flow.field(["potential"], x)[0], dtype=np.complex128)

    def potential(self, points: ArrayLike, frame: str = "lab", method: str = "cauchy") -> _F:
        """Fluid potential (P,) at field points (lab value; ``frame`` says how ``points`` are
        given); ``NaN`` inside the body."""
        return self._complex_potential(points, frame, method).real

    def stream_function(self, points: ArrayLike, frame: str = "lab", method: str = "cauchy") -> _F:
        """Stream function (P,) at field points, zero at the boundary node ``sigma = 0``
        (multivalued when the area changes: see the module notes); ``NaN`` inside."""
        return self._complex_potential(points, frame, method).imag

    def pressure(self, points: ArrayLike | None = None, frame: str = "lab") -> _F:
        """Pressure (P,) at field points by the unsteady Bernoulli equation, or at the boundary
        nodes (N,) when ``points`` is None (:meth:`boundary_pressure`)."""
        if points is None:
            return self.boundary_pressure()
        x = self._body_points(points, frame)
        return np.asarray(self._flow.field_pressure(x), dtype=np.float64)


def _vector(v: Any, name: str, k: int) -> _F:
    a = _arrays.finite(_arrays.real_array(v, name, (1,)), name)
    if a.shape != (k,):
        raise _arrays.InputError(f"{name} must have shape ({k},), got {a.shape}")
    return a


def _frame(frame: Any) -> str:
    return _arrays.choice(frame, "frame", FRAMES)


def _method(method: Any) -> str:
    return _arrays.choice(method, "method", ("cauchy", "laurent"))
