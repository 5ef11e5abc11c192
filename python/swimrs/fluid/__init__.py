r"""The fluid around the swimmer: velocity, potential, stream function, pressure and the forces
on the body, at any instant of a motion.

The paper's central step is to replace the hydrodynamic forces on the body by kinetic terms of
the body + fluid Lagrangian. This module computes the forces the other way, from the fluid: the
pressure of the unsteady Bernoulli equation integrated over the body. Along every motion of the
equations of motion the two agree — the pressure force and torque equal the rate of change of
the body's own momentum — which is what :func:`hydrodynamic_force` lets a test check.

**How the pressure is computed** (inertial frame, body-frame components throughout). The fluid
potential is :math:`\psi = \sum_q u_q\, \psi_q(x; s)` with :math:`u = (\xi, \dot s)`
(body-frame velocity and shape velocity) and :math:`\psi_q` the potential of a unit rate of
generalized velocity :math:`q`. With the boundary parametrised by :math:`\sigma` (nodes
:math:`\sigma_j = 2\pi j / N`) and :math:`U_b` the lab velocity of the boundary point
:math:`x(\sigma, t)` in body components, the chain rule gives
:math:`\partial_t \phi|_\mathrm{lab} = \tfrac{d}{dt} \psi(x(\sigma, t), t)|_\sigma - \nabla\psi
\cdot U_b`, so that on the body (unsteady Bernoulli,
:math:`p - p_\infty = -\rho\, (\partial_t \phi + \tfrac12 |\nabla\phi|^2)`)

.. math::

   p / \rho = -\tfrac{d}{dt} \psi_b + \tfrac12 \psi_n^2 + \psi_\tau\, (U_b \cdot \tau)
              - \tfrac12 \psi_\tau^2

with :math:`\psi_n = U_b \cdot n` (the Neumann condition) and :math:`\psi_\tau` the tangential
derivative of the boundary potential (spectral differentiation in :math:`\sigma`). The rate
:math:`\tfrac{d}{dt} \psi_b = \sum_q \bigl(\dot u_q\, \psi_q + u_q\, (\partial_s \psi_q) \cdot
\dot s\bigr)` needs

- the accelerations :math:`\dot u = (\dot\xi, \ddot s)`: :math:`\ddot s` from the stroke (exact
  for Fourier strokes) and :math:`\dot\xi` from the equations of motion,
  :math:`\dot\xi = M_r^{-1} (\dot p - \dot M_r\, \xi - \dot N \dot s - N \ddot s)` with
  :math:`\dot p` from equation (3.44), Ham_reconstr, and
  :math:`\dot M_r = (\partial_s M_r) \cdot \dot s`, :math:`\dot N` the exact shape derivatives
  of the mass matrices;
- the shape derivative of the boundary potentials at fixed :math:`\sigma`: exact, by dual
  numbers through the Laurent coefficients (conformal family) or by implicit differentiation of
  the star Nyström system, the flux projection included (radial family); see
  ``rust/src/fluid/flow.rs``.

Everything is computed in the core (``rust/src/flow/``); this module is its typed front.

Nothing is differenced in time. Force and torque (about the body frame's origin, the centre of
mass) are :math:`F = -\oint p\, n\, ds` and :math:`\tau = -\oint p\, (x \times n)\, ds`, by the
trapezoid rule on the nodes (spectrally accurate); :math:`N` doubles until two levels agree to
``tol`` relative to :math:`\oint |p|\, ds` and the boundary data the field is made of are
resolved to ``tol`` (their upper wavenumbers), and :attr:`Flow.error_estimate` says what was
reached. The resolution is the mass matrices' policy: the same largest :math:`N` (the swimmer's
``max_boundary``) and the same ``SolverError`` when it is not enough.

**The field.** The complex velocity :math:`u - i v` is analytic outside the body, as is the
complex potential :math:`W = \psi + i \chi` apart from the :math:`(Q / 2\pi) \log` of a net
source (:math:`Q` the rate of change of the area). From their boundary values
(:math:`u - i v = \bar\tau\, (\psi_\tau + i \psi_n)`; :math:`\chi` the integral of the normal
velocity along the boundary) the field is a Cauchy integral, evaluated in the barycentric form
[IPP] on the nodes far from the curve and, near it, on panels of Gauss–Legendre nodes with the
Helsing–Ojala [HO] exact integrals of the data's interpolant (close evaluation:
``rust/src/fluid/field.rs``); the conformal family also has its exact Laurent series
(:meth:`Flow.velocity` with ``method="laurent"``), and the two agree to about :math:`10^{-12}`.
The field's :math:`\partial_t \psi` (for the pressure in the fluid) is the Cauchy integral of the
boundary values of :math:`\partial_t W` at fixed points,
:math:`\tfrac{d}{dt} W(x(\sigma, t))|_\sigma - W'(x)\, x_t`.

**Gauge.** A shape change that alters the area is a net source; then :math:`\psi` grows like
:math:`(Q / 2\pi) \log r`, :math:`p_\infty` is infinite and the pressure is defined up to a
function of time (a uniform pressure, which exerts no force or torque). The potential is taken
with its source part zero on the body — the monopole convention of the mass matrices — and the
stream function is zero at the boundary node :math:`\sigma = 0`; with net flux it jumps by
:math:`Q` across a cut from an interior reference point (the body frame's origin, unless it is
outside the body or too close to its boundary) along the negative body-frame :math:`x` axis.
Without net flux (rigid motion, area-preserving families) the pressure is
:math:`p - p_\infty`, unambiguous.

Supported: the conformal and radial families (whatever solver the swimmer's mass matrices use:
the flow uses the family's exact or fast solver, which agree with the others to the solver
tolerance) and smooth static curves; curves with corners are refused (the velocity is singular
there).
"""

from .instant import BOUNDARY_NODES, FRAMES, TOL_RANGE, BoundaryPressure, Flow, Kinematics
from .motion import (
    body_momentum_rate,
    flow,
    fluid_potential,
    fluid_velocity,
    hydrodynamic_force,
    kinematics,
    link_forces,
    pressure,
    stream_function,
)

__all__ = [
    "BOUNDARY_NODES",
    "FRAMES",
    "TOL_RANGE",
    "BoundaryPressure",
    "Flow",
    "Kinematics",
    "body_momentum_rate",
    "flow",
    "fluid_potential",
    "fluid_velocity",
    "hydrodynamic_force",
    "kinematics",
    "link_forces",
    "pressure",
    "stream_function",
]
