"""The results of the design functions: :class:`GaitOptimum` (:func:`~swimrs.design.optimize_gait`)
and :class:`Plan` (:func:`~swimrs.design.plan`), each with a one-line ``repr`` and a summary
table in a notebook."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .._display import repr_line, short, summary_html
from ..gaits import Fourier
from ..model import Model

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def _order(gait: Fourier) -> int:
    return int(gait.cos.shape[0])


@dataclasses.dataclass(repr=False)
class GaitOptimum:
    r"""The result of :func:`~swimrs.design.optimize_gait`.

    Attributes
    ----------
    gait : gaits.Fourier
        The optimal stroke: ``H`` harmonics of ``n`` shape parameters, period ``T``.
    efficiency : float
        Its efficiency :math:`\eta = w \cdot \Delta q / C` (net motion per cost).
    net : (3,) float64 array
        Net motion of one period :math:`\Delta q = (\Delta x, \Delta y, \Delta\theta)`
        in the body frame of the start, from pose 0.
    cost : float
        The stroke's cost :math:`C` (of kind ``cost_kind``).
    cost_estimate : float
        Estimated relative error of ``cost`` (the trapezoid rule against its even half).
    history : (k,) float64 array
        The efficiency at every objective evaluation of the best start, the orders of the
        continuation in turn.
    success : bool
        Whether SLSQP reported convergence at the last order (of the best start).
    message : str
        SLSQP's message and iteration count at each order.
    starts : list of float
        The efficiency each start reached (the best is this optimum).
    direction : (3,) float64 array
        The weight :math:`w` on :math:`(\Delta x, \Delta y, \Delta\theta)` optimised.
    cost_kind : {"euclidean_length", "metric_length", "energy"}
        The cost optimised.
    stopped : bool
        ``True`` when the ``callback`` stopped the run early (raising ``StopIteration``);
        the optimum is then the best point reached.

    Example
    -------
    >>> from swimrs import design, paper
    >>> cf = paper.ClosedFormModel()
    >>> opt = design.optimize_gait(cf, 'x', order=1, margin=0.3, maxiter=20)
    >>> type(opt).__name__, opt.gait.cos.shape, opt.efficiency > 0
    ('GaitOptimum', (1, 3), True)
    """

    gait: Fourier
    efficiency: float
    net: NDArray[np.float64]
    cost: float
    cost_estimate: float
    history: NDArray[np.float64]
    success: bool
    message: str
    starts: list[float]
    direction: NDArray[np.float64] = dataclasses.field(default_factory=lambda: np.eye(3)[0])
    cost_kind: str = "euclidean_length"
    stopped: bool = False

    def plot(self, model: Model, plane: tuple[int, int] | None = None) -> Figure:
        """:func:`swimrs.plotting.plot_gait_optimum`: the loop over the curvature map."""
        from ..plotting import plot_gait_optimum  # matplotlib

        return plot_gait_optimum(model, self, plane)

    def _rows(self) -> list[tuple[str, Any]]:
        return [
            ("efficiency", self.efficiency),
            ("net", self.net),
            ("cost_kind", self.cost_kind),
            ("cost", self.cost),
            ("order", _order(self.gait)),
            ("n_params", self.gait.n_params),
            ("success", self.success),
            ("starts", len(self.starts)),
        ]

    def __repr__(self) -> str:
        return repr_line("GaitOptimum", self._rows())

    def _repr_html_(self) -> str:
        rows = [(k, short(v)) for k, v in self._rows()]
        rows[4:4] = [("period", short(self.gait.period)), ("direction", short(self.direction))]
        rows += [
            ("cost_estimate", short(self.cost_estimate)),
            ("starts' efficiency", short(self.starts)),
            ("history", short(self.history)),
            ("stopped", short(self.stopped)),
            ("message", short(self.message, 200)),
        ]
        return summary_html("GaitOptimum", rows)


@dataclasses.dataclass(repr=False)
class Plan:
    """The result of :func:`swimrs.design.plan`.

    Example
    -------
    >>> from swimrs import design, paper
    >>> cf = paper.ClosedFormModel()
    >>> p = design.plan(cf, (0.01, 0.0, 0.0), order=1, optimize=False)
    >>> type(p).__name__, p.error < 1e-9
    ('Plan', True)
    """

    #: The stroke (period ``t_end``; ``gait(t)`` gives ``(s, s')``). For a
    #: :class:`~swimrs.control.SymbolicSystem` its value is the control ``u(t)``.
    gait: Fourier
    #: The re-simulation at rtol 1e-12 (for a SymbolicSystem: ``t`` and ``state`` only).
    trajectory: Any
    #: Largest component of the re-simulated final pose's error ``|q(T) - target|``.
    error: float
    #: The cost of the stroke and its kind.
    cost: float
    cost_kind: str
    #: The cost's gradient projected on the tangent space of the target set, relative (0 at a
    #: constrained minimum away from the admissibility and bound constraints).
    optimality: float
    target: NDArray[np.float64]
    start: NDArray[np.float64]
    impulse: NDArray[np.float64]
    t_end: float
    #: Pose residual of the final Newton iteration (the sensitivity integration).
    residual: float
    #: Residual norm after each accepted Newton step, and the cost after the minimisation.
    history: NDArray[np.float64]
    #: The pose that holding the rest shape reaches in ``t_end`` (the drift of the impulse).
    drift: NDArray[np.float64]
    #: The body-frame impulse at ``t_end`` (fixed by the conserved spatial and angular impulse).
    final_impulse: NDArray[np.float64]
    optimized: bool
    message: str
    #: ``True`` when the ``callback`` stopped the planner early (raising ``StopIteration``).
    stopped: bool = False

    def _rows(self) -> list[tuple[str, Any]]:
        return [
            ("target", self.target),
            ("error", self.error),
            ("cost_kind", self.cost_kind),
            ("cost", self.cost),
            ("order", _order(self.gait)),
            ("t_end", self.t_end),
            ("optimized", self.optimized),
        ]

    def __repr__(self) -> str:
        return repr_line("Plan", self._rows())

    def _repr_html_(self) -> str:
        rows = [(k, short(v)) for k, v in self._rows()]
        rows[1:1] = [("start", short(self.start))]
        rows += [
            ("impulse", short(self.impulse)),
            ("final_impulse", short(self.final_impulse)),
            ("drift", short(self.drift)),
            ("residual", short(self.residual)),
            ("optimality", short(self.optimality)),
            ("history", short(self.history)),
            ("stopped", short(self.stopped)),
            ("message", short(self.message, 200)),
        ]
        return summary_html("Plan", rows)
