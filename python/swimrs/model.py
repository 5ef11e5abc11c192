"""The one interface of the swimmer models: :class:`swimrs.Swimmer` (the full model) and
:class:`swimrs.paper.ClosedFormModel` (the paper's truncated closed form) are both a
:class:`Model`; its docstring is the contract a new model follows.

The motion (:meth:`Model.simulate`, :meth:`Model.simulate_many`, :meth:`Model.holonomy`,
:meth:`Model.phases`) is written once here, on the model's compiled dynamics (eqs. (3.44),
Ham_reconstr / (3.49), real_motion_eq, integrated in Rust). :mod:`swimrs.control`,
:mod:`swimrs.geometry`, :mod:`swimrs.gauge`, :mod:`swimrs.analysis` and :mod:`swimrs.design`
take any model through this interface; :mod:`swimrs.fluid` takes a model with a boundary.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _arrays, _ranges
from ._core import ControlSystem, InputError, SolverError
from ._dense import Event
from ._simulate import CLIENT_CHUNKS as CLIENT_CHUNKS
from ._simulate import on_client as _on_client
from ._simulate import simulate as _simulate
from ._simulate import simulate_many as _simulate_many
from .gaits import GaitLike, as_gait
from .geometry import phases as _phases
from .shapes import Shape
from .trajectory import Trajectory

if TYPE_CHECKING:
    from .fluid import BoundaryPressure, Flow


class NoBoundaryError(InputError):
    """What needs the body's boundary in the fluid (the fluid field, the pressure and forces,
    the shape metric) asked of a model that has none: the paper's closed form is a system of
    equations, not a body. An :class:`swimrs.InputError`.

    Example
    -------
    >>> import numpy as np, swimrs
    >>> from swimrs import gaits, paper
    >>> cf = paper.ClosedFormModel()
    >>> tr = cf.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 3), 1.0)
    >>> try:
    ...     cf.hydrodynamic_force(tr, 0.0)
    ... except swimrs.NoBoundaryError as e:
    ...     print(str(e)[:52])
    the closed-form model has no boundary: the hydrodyna
    """


def require_boundary(model: Any, what: str) -> None:
    """Refuse, with a :class:`NoBoundaryError` that says why, a ``model`` without a boundary
    (``what`` names what needed it); anything that is not a model is an
    :class:`swimrs.InputError`."""
    if getattr(model, "has_boundary", False):
        return
    if isinstance(model, Model):
        raise model._no_boundary(what)
    raise InputError(
        f"{what} needs a model with a boundary (a swimrs.Swimmer), got {_arrays.describe(model)}"
    )


#: The two invariant sets of the control form: ``"zero"`` (``p = 0``, driftless) and
#: ``"free"`` (the impulse in the state, with a drift).
IMPULSES = ("zero", "free")


def impulse_free(impulse: str) -> bool:
    """Whether ``impulse`` (``"zero"`` or ``"free"``) keeps the impulse in the state."""
    return _arrays.choice(impulse, "impulse", IMPULSES) == "free"


class Model:
    """Base class of the swimmer models, and their contract.

    Every model provides (a subclass implements 1–4; 5–8 are written here on top of them):

    1. ``n_params``, the number of shape parameters ``n``, and ``_core``, its compiled
       dynamics (a ``swimrs._core.Swimmer`` or ``swimrs._core.ClosedForm``);
    2. :meth:`connection`, the local connection ``A(s)`` (3, n);
    3. :meth:`curvature`, its curvature ``F`` (3, n, n);
    4. :meth:`control_core`, the compiled control-affine fields, with and without the impulse
       in the state (what :mod:`swimrs.control` computes brackets and ranks of);
    5. :meth:`simulate` and :meth:`simulate_many`, the self-propelled motion under a stroke;
    6. :meth:`holonomy`, the net motion of one period of a closed stroke;
    7. :meth:`phases`, its split into dynamic and geometric phase;
    8. ``has_boundary``, whether the model is a body in a fluid (default ``False``).

    Only a model with a boundary (``has_boundary = True``: :class:`swimrs.Swimmer`) provides
    what needs the body's boundary in the fluid; the others refuse it with a
    :class:`swimrs.NoBoundaryError` that says why (:meth:`_no_boundary`):

    9. :meth:`shape_metric` and, on it, :meth:`stroke_energy` (the shape block ``M_d`` of the
       mass matrix is the fluid's energy of the shape velocities);
    10. the fluid: :meth:`fluid_velocity`, :meth:`fluid_potential`, :meth:`stream_function`,
        :meth:`pressure`, :meth:`hydrodynamic_force` and :meth:`flow` (the
        :class:`swimrs.fluid.Flow` at an instant; see :mod:`swimrs.fluid`).

    Example
    -------
    >>> import numpy as np, swimrs
    >>> from swimrs import gaits, paper
    >>> isinstance(paper.ClosedFormModel(), swimrs.Model), issubclass(swimrs.Swimmer, swimrs.Model)
    (True, True)
    >>> g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
    >>> np.round(paper.ClosedFormModel().holonomy(g), 8)
    array([-0.04766091,  0.        ,  0.        ])
    """

    #: Whether the model is a body with a boundary in the fluid (contract item 8).
    has_boundary: bool = False
    #: How errors name the model.
    label = "this model"

    _core: Any
    #: The shape family.
    shape: Shape

    _n_params: int

    @property
    def n_params(self) -> int:
        """Number of shape parameters ``n``; a subclass sets it with ``self.n_params = n``."""
        return self._n_params

    @n_params.setter
    def n_params(self, n: int) -> None:
        self._n_params = int(n)

    def connection(self, s: ArrayLike) -> NDArray[np.float64]:
        r"""Local connection :math:`A(s)` (3, n): :math:`\xi = M_r^{-1} p - A \dot s`."""
        raise NotImplementedError

    def curvature(self, s: ArrayLike) -> NDArray[np.float64]:
        """Curvature ``F[c, i, j]`` (3, n, n) of the connection."""
        raise NotImplementedError

    def _no_boundary(self, what: str) -> NoBoundaryError:
        """The error of a model without a boundary asked for ``what`` (contract items 9, 10)."""
        return NoBoundaryError(
            f"{self.label} has no boundary: {what} needs a body with a boundary in the fluid; "
            "use the full model, swimrs.Swimmer(shape, ...)"
        )

    def shape_metric(
        self, s: ArrayLike, order: int = 0, progress: bool | None = None
    ) -> NDArray[np.float64] | tuple[NDArray[np.float64], NDArray[np.float64]]:
        r"""The kinetic metric on shape space at zero impulse,
        :math:`G(s) = M_d - N^T M_r^{-1} N`.

        :math:`T = \tfrac12 \dot s^T G \dot s` is the kinetic energy of body plus fluid when the
        body moves as the connection says (:math:`\xi = -A \dot s`, zero impulse): eq. (3.38),
        kinetic_energy1 with the rigid velocity eliminated, the Schur complement of :math:`M_r`
        in the full mass matrix. It holds
        the fluid's energy and the body's own deformation energy of the body model (``M_d`` is
        body plus fluid), under the model's monopole policy.

        Parameters
        ----------
        s : (n,) or (k, n) float array
        order : {0, 1}
            1 also returns the exact shape derivatives ``dG[k] = dG/ds_k``.
        progress : bool, optional
            Progress bar for batches.

        Returns
        -------
        G : (n, n) or (k, n, n)
        dG : (n, n, n) or (k, n, n, n), with ``order=1``

        Raises
        ------
        NoBoundaryError
            For a model without a boundary.
        """
        raise self._no_boundary("the shape metric")

    def stroke_energy(
        self, gait: GaitLike, rtol: float = 1e-10, return_info: bool = False
    ) -> float | tuple[float, dict[str, float]]:
        r""":math:`E = \oint \dot s^T G(s) \dot s \, dt` over one period of a closed stroke:
        twice the time integral of the kinetic energy at zero impulse (:meth:`shape_metric`);
        the energy cost of Hatton's inertial gaits normalises it by the period.

        The integrand is periodic and smooth, so the trapezoidal rule converges exponentially:
        ``N`` equispaced times are compared with their even half and doubled (16 to 4096) until
        the difference is below ``rtol |E|``.

        Returns
        -------
        float
            ``E``; with ``return_info``, ``(E, {"n": N, "estimate": relative difference})``.

        Raises
        ------
        SolverError
            When 4096 times do not meet ``rtol``.
        """
        g = as_gait(gait, self.n_params)
        if g.period is None:
            raise _arrays.InputError("stroke_energy needs a closed stroke (a gait with a period)")
        tol = _ranges.real(rtol, "rtol.quadrature")
        info = _arrays.boolean(return_info, "return_info")
        period = float(g.period)

        def trapezoid(n: int) -> float:
            s, ds = g(np.arange(n) * period / n)
            metric = self.shape_metric(s, progress=False)
            return float(np.einsum("ki,kij,kj->", ds, metric, ds) * period / n)

        n, prev = 16, None
        e = trapezoid(8)
        while n <= 4096:
            prev, e = e, trapezoid(n)
            est = abs(e - prev) / max(abs(e), np.finfo(float).tiny)
            if est <= tol:
                return (e, {"n": n, "estimate": est}) if info else e
            n *= 2
        raise SolverError(
            f"stroke_energy: 4096 times give a relative difference {est:.1e} above rtol={tol:g} "
            "(is the gait smooth?)"
        )

    # -- the fluid (swimrs.fluid): a model with a boundary overrides these -------------------

    def fluid_velocity(
        self,
        traj: Trajectory,
        t: ArrayLike,
        points: ArrayLike,
        frame: str = "lab",
        gait: GaitLike | None = None,
    ) -> NDArray[np.complex128]:
        """Fluid velocity ``u + i v`` at field points at any times of ``traj``'s span (output
        times use the stored state, others its dense output): (P,) complex for a scalar ``t``,
        (k, P) for an array; ``points`` (complex (P,) or real (P, 2)) and the
        velocity in ``frame`` (``"lab"`` or ``"body"``); ``NaN`` inside the body. Accurate up
        to the boundary (close evaluation): see :mod:`swimrs.fluid`."""
        raise self._no_boundary("the fluid velocity")

    def fluid_potential(
        self,
        traj: Trajectory,
        t: ArrayLike,
        points: ArrayLike,
        frame: str = "lab",
        gait: GaitLike | None = None,
    ) -> NDArray[np.float64]:
        """Fluid potential at field points: (P,) or (k, P) (gauge: :mod:`swimrs.fluid`)."""
        raise self._no_boundary("the fluid potential")

    def stream_function(
        self,
        traj: Trajectory,
        t: ArrayLike,
        points: ArrayLike,
        frame: str = "lab",
        gait: GaitLike | None = None,
    ) -> NDArray[np.float64]:
        """Stream function at field points: (P,) or (k, P) (gauge: :mod:`swimrs.fluid`)."""
        raise self._no_boundary("the stream function")

    def pressure(
        self,
        traj: Trajectory,
        t: ArrayLike,
        points: ArrayLike | None = None,
        frame: str = "lab",
        gait: GaitLike | None = None,
    ) -> NDArray[np.float64] | BoundaryPressure | list[BoundaryPressure]:
        """Pressure by the unsteady Bernoulli equation with the exact ``d phi / dt``: at field
        points ((P,) or (k, P)), or with ``points=None`` on the body as ``(nodes, p)`` (lab
        nodes and pressure, each (N,); a list of pairs for an array of times)."""
        raise self._no_boundary("the pressure")

    def hydrodynamic_force(
        self,
        traj: Trajectory,
        t: ArrayLike | None = None,
        gait: GaitLike | None = None,
        tol: float = 1e-10,
    ) -> NDArray[np.float64]:
        """``(F_x, F_y, torque)`` of the fluid on the body from the pressure integrated over the
        boundary: (3,) for a scalar ``t``, (k, 3) for an array of times of ``traj``'s span
        (default: its output times); force in the lab frame, torque about the centre of mass.
        Along a motion of the equations it equals the rate of change of the body's own
        momentum (the paper's reinterpretation; ``tests/test_fluid.py`` checks it to 1e-8)."""
        raise self._no_boundary("the hydrodynamic force")

    def flow(
        self,
        traj: Trajectory,
        t: float,
        gait: GaitLike | None = None,
        tol: float = 1e-10,
        n_boundary: int | None = None,
    ) -> Flow:
        """The flow around the body at any time ``t`` of ``traj``'s span (a
        :class:`swimrs.fluid.Flow`: boundary pressure, force, the field at any points), with the
        body's acceleration from the equations of motion."""
        raise self._no_boundary("the flow")

    def control_core(self, free: bool) -> tuple[ControlSystem, bool]:
        """The compiled control-affine system (``swimrs._core.ControlSystem``) with the impulse
        in the state (``free``) or at zero, and whether its fields conserve the spatial and
        angular impulse (those of Ham_reconstr do)."""
        raise NotImplementedError

    def simulate(
        self,
        gait: GaitLike,
        t_end: float,
        impulse: ArrayLike = (0.0, 0.0, 0.0),
        pose: ArrayLike = (0.0, 0.0, 0.0),
        rtol: float = 1e-10,
        atol: float = 1e-12,
        method: str = "dopri5",
        t_eval: ArrayLike | None = None,
        max_steps: int = 1_000_000,
        step: float | None = None,
        fixed_step: bool = False,
        progress: bool | None = None,
        phases: bool = False,
        dense_output: bool | None = None,
        events: Event | Sequence[Event] | None = None,
    ) -> Trajectory:
        r"""Self-propelled motion under a stroke (eqs. (3.44), Ham_reconstr / (3.49),
        real_motion_eq).

        Parameters
        ----------
        gait : swimrs.gaits.Gait or callable ``t -> (s, s')``
            The stroke; ``s(0)`` is the initial shape.
        t_end : float
            Final time, ``> 0``.
        impulse : (3,) float array
            Initial body-frame impulse ``(p1, p2, p3)`` (default 0: purely geometric motion).
        pose : (3,) float array
            Initial ``(d1, d2, theta)``.
        rtol, atol : float
            Tolerances of the adaptive methods (defaults 1e-10, 1e-12).
        method : {"dopri5", "dop853", "rk4"}
        t_eval : (k,) float array, optional
            Output times (default: 100 per period, or 1001 if the gait has no period).
        max_steps : int
        step : float, optional
            RK4's step (or the first step of the adaptive methods).
        fixed_step : bool
            Fixed steps with any method (convergence studies).
        progress : bool, optional
            tqdm bar over simulated time (default: on a terminal or in a Jupyter kernel, shown
            after two seconds).
            Ctrl-C stops the run within a fraction of a second either way.
        phases : bool
            Also integrate the dynamic and geometric phases (``Trajectory.phases``).
        dense_output : bool, optional
            Keep the integrator's continuous extension, so that the trajectory can be evaluated
            at any time, ``traj(t)`` (default: on for ``"dopri5"`` and ``"rk4"``, where it costs
            no evaluation; off for ``"dop853"``, whose order-7 extension costs three more
            evaluations per step).
        events : callable or list of callables, optional
            Functions ``g(t, state)`` of the state ``(d1, d2, theta, p1, p2, p3, s)`` whose zeros
            are located during the run, with SciPy's ``solve_ivp`` conventions: the attribute
            ``terminal`` (``True``, or the number of zeros) ends the run at the zero, which
            becomes the last output time; ``direction`` > 0 (< 0) counts only rising (falling)
            zeros. Zeros are found by Brent's method on the dense output, to the run's
            accuracy; they are reported in ``Trajectory.t_events`` and ``y_events``.

        Returns
        -------
        Trajectory
            With ``model`` (this model) and ``gait`` set; evaluable at any time of its span.

        Raises
        ------
        IntegrationError
            With ``t_reached`` and the partial trajectory ``partial`` when the stroke leaves the
            admissible set, the exterior solve cannot meet its tolerance or ``max_steps`` is
            exceeded. An exception raised by a callable gait or an event comes out unchanged.

        Example
        -------
        >>> import numpy as np
        >>> from swimrs import gaits, paper
        >>> cf = paper.ClosedFormModel()
        >>> def half_turn(t, state):  # s1 = cos t falls through 1/2 at t = pi/3
        ...     return state[6] - 0.5
        >>> half_turn.terminal = True
        >>> tr = cf.simulate(gaits.Circle((0, 1), 1.0, 2 * np.pi, 3), 2 * np.pi, events=half_turn)
        >>> tr.status, round(float(tr.t[-1]), 8), round(np.pi / 3, 8)
        (1, 1.04719755, 1.04719755)
        """
        traj = _simulate(
            self._core,
            self.n_params,
            gait,
            t_end,
            impulse=impulse,
            pose=pose,
            rtol=rtol,
            atol=atol,
            method=method,
            t_eval=t_eval,
            max_steps=max_steps,
            step=step,
            fixed_step=fixed_step,
            progress=progress,
            phases=phases,
            dense_output=dense_output,
            events=events,
        )
        traj.model = self
        return traj

    def simulate_many(
        self,
        gaits: GaitLike | Sequence[GaitLike],
        t_end: float,
        client: object = None,
        impulses: ArrayLike | None = None,
        poses: ArrayLike | None = None,
        rtol: float = 1e-10,
        atol: float = 1e-12,
        method: str = "dopri5",
        t_eval: ArrayLike | None = None,
        max_steps: int = 1_000_000,
        step: float | None = None,
        fixed_step: bool = False,
        progress: bool | None = None,
        dense_output: bool | None = None,
    ) -> list[Trajectory]:
        """An ensemble of motions in parallel (Rust threads, GIL released), identical to serial
        :meth:`simulate` calls.

        Parameters
        ----------
        gaits : Gait or list of Gait
            One gait per item, or one for all (Python callables are not allowed here).
        t_end : float
        client : optional
            Spread the items over a ``dask.distributed.Client`` or a ``concurrent.futures``
            executor (anything with ``submit(fn, *args, **kw)`` returning futures with
            ``result()``), in :data:`CLIENT_CHUNKS` chunks, each one Rust batch; the results
            are those of the call without a client, in order. Models and Rust gaits pickle
            (by their constructors' arguments), so process-based clients work too.
        impulses, poses : (k, 3) arrays, optional
            Initial impulse and pose per item (default zeros).
        rtol, atol, method, t_eval, max_steps, step, fixed_step, dense_output
            As :meth:`simulate`.
        progress : bool, optional
            tqdm bar (default: shown for 64+ items on a terminal or in a Jupyter kernel).

        Returns
        -------
        list of Trajectory

        Raises
        ------
        IntegrationError
            For the first failed item, with its ``index``, ``t_reached`` and ``partial``.
        """
        kwargs: dict[str, Any] = dict(
            impulses=impulses,
            poses=poses,
            rtol=rtol,
            atol=atol,
            method=method,
            t_eval=t_eval,
            max_steps=max_steps,
            step=step,
            fixed_step=fixed_step,
            progress=progress,
            dense_output=dense_output,
        )
        if client is None:
            out: list[Trajectory] = _simulate_many(
                self._core, self.n_params, gaits, t_end, **kwargs
            )
        else:
            out = _on_client(client, self, gaits, t_end, kwargs)
        for tr in out:
            tr.model = self
        return out

    def holonomy(
        self,
        gait: GaitLike,
        impulse: ArrayLike = (0.0, 0.0, 0.0),
        rtol: float = 1e-12,
        atol: float = 1e-14,
        method: str = "dopri5",
        max_steps: int = 1_000_000,
        step: float | None = None,
        fixed_step: bool = False,
        progress: bool | None = None,
    ) -> NDArray[np.float64]:
        """Net rigid motion of one period of a closed stroke, ``(dx, dy, dtheta)`` in the body
        frame at its start (exact, by integration; the options as :meth:`simulate`, with the
        tighter defaults ``rtol=1e-12``, ``atol=1e-14``)."""
        return _phases.holonomy(
            self._core,
            self.n_params,
            gait,
            impulse,
            rtol=rtol,
            atol=atol,
            method=method,
            max_steps=max_steps,
            step=step,
            fixed_step=fixed_step,
            progress=progress,
        )

    def phases(
        self,
        gait: GaitLike,
        impulse: ArrayLike = (0.0, 0.0, 0.0),
        rtol: float = 1e-12,
        atol: float = 1e-14,
        method: str = "dopri5",
        max_steps: int = 1_000_000,
        step: float | None = None,
        fixed_step: bool = False,
        progress: bool | None = None,
    ) -> dict[str, NDArray[np.float64] | float]:
        """Total, dynamic and geometric phase of one period (fixed-frame ``(d1, d2, theta)``
        increments; eqs. (3.57), theta_dyn_phase, (3.59), state_dyn_phase); the sum is checked
        on every call. The options as :meth:`holonomy`."""
        return _phases.phase_split(
            self._core,
            self.n_params,
            gait,
            impulse,
            rtol=rtol,
            atol=atol,
            method=method,
            max_steps=max_steps,
            step=step,
            fixed_step=fixed_step,
            progress=progress,
        )
