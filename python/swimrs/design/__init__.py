"""From analysis to design: exact gradients of a stroke's net motion (:mod:`.gradient`),
optimal gaits (:mod:`.efficiency`, :mod:`.optimal`) and point-to-point planning (:mod:`.plan`,
on :mod:`.planning` and :mod:`.symbolic_plan`).

:func:`net_motion_gradient` integrates the motion of one period of a Fourier stroke together with
its forward sensitivities (the variational equations of Ham_reconstr, in Rust, with the exact shape
derivatives of :math:`A` and :math:`M_r^{-1}`), so the derivative of the net motion with respect to
every Fourier coefficient is exact to the integrator's tolerance: the building block of gait
optimisation and point-to-point planning.
"""

from __future__ import annotations

from .efficiency import BOX_TIMES_PER_HARMONIC as BOX_TIMES_PER_HARMONIC
from .efficiency import BOX_TOLERANCE as BOX_TOLERANCE
from .efficiency import CONSTRAINT_ANGLES as CONSTRAINT_ANGLES
from .efficiency import CONSTRAINT_TIMES as CONSTRAINT_TIMES
from .efficiency import CONSTRAINT_TIMES_PER_HARMONIC as CONSTRAINT_TIMES_PER_HARMONIC
from .efficiency import COST_TIMES as COST_TIMES
from .efficiency import COSTS as COSTS
from .efficiency import DIRECTIONS as DIRECTIONS
from .efficiency import WALL as WALL
from .efficiency import Constraint as Constraint
from .efficiency import Efficiency as Efficiency
from .efficiency import gait_efficiency
from .gradient import fourier_coefficients, net_motion_gradient
from .optimal import GaitOptimum, optimize_gait
from .optimal import walled as walled
from .plan import plan
from .planning import Plan

__all__ = [
    "GaitOptimum",
    "Plan",
    "fourier_coefficients",
    "gait_efficiency",
    "net_motion_gradient",
    "optimize_gait",
    "plan",
]
