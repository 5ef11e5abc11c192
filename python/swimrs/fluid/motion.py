"""The fluid along a simulated motion: the body's kinematics from the equations of motion, the
:class:`~swimrs.fluid.Flow` at a time of a trajectory, and the field, pressure and forces at
its times.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _arrays, _core, _ranges
from ..gaits import as_gait
from ..trajectory import Trajectory
from .instant import FRAMES, BoundaryPressure, Flow, Kinematics, swimmer_core

if TYPE_CHECKING:
    from ..gaits import GaitLike
    from ..model import Model

_F = NDArray[np.float64]
_C = NDArray[np.complex128]

__all__ = [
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


class _Instant:
    """A time of a motion and its state: an output time's stored row, or the dense output."""

    def __init__(self, t: float, state: _F, s_dot: _F | None) -> None:
        self.t, self.state, self.s_dot = t, state, s_dot


def _instants(traj: Any, t: Any) -> tuple[list[_Instant], bool]:
    """The instants of ``t`` (a scalar, an array, or ``None`` for every output time): output
    times use their stored state; other times of the span the trajectory's dense output."""
    if not isinstance(traj, Trajectory):
        raise _arrays.InputError(f"traj must be a Trajectory, got {_arrays.describe(traj)}")
    if len(traj.t) == 0:
        raise _arrays.InputError("the trajectory is empty")
    if t is None:
        rows = zip(traj.t, traj.state, traj.shape_velocity, strict=True)
        return [_Instant(float(ti), y, sd) for ti, y, sd in rows], False
    tt = np.atleast_1d(_arrays.finite(_arrays.real_array(t, "t", (0, 1)), "t"))
    scale = max(1.0, float(np.max(np.abs(traj.t))))
    idx = np.searchsorted(traj.t, tt)
    out: list[_Instant] = []
    between: list[int] = []
    for n, (ti, i) in enumerate(zip(tt, idx, strict=True)):
        cands = [j for j in (i - 1, i) if 0 <= j < len(traj.t)]
        j = min(cands, key=lambda j: abs(traj.t[j] - ti))
        if abs(traj.t[j] - ti) <= 1e-12 * scale:
            out.append(_Instant(float(traj.t[j]), traj.state[j], traj.shape_velocity[j]))
        else:
            out.append(_Instant(float(ti), np.empty(0), None))
            between.append(n)
    if between:
        if traj.dense is None:
            raise _arrays.InputError(
                f"t={_arrays.fmt(tt[between[0]])} is not an output time of the trajectory and "
                "it has no dense output: simulate with dense_output=True, or with t_eval= "
                "containing the times you need"
            )
        states = traj(tt[between])  # InputError for a time outside the span
        for n, row in zip(between, states, strict=True):
            out[n].state = row
    return out, np.ndim(t) == 0


def kinematics(
    model: Model, traj: Trajectory, index: int, gait: GaitLike | None = None
) -> Kinematics:
    r"""The body's velocity and acceleration at output ``index`` of a free motion, from the
    equations of motion (eq. (3.44), Ham_reconstr).

    :math:`\xi = M_r^{-1} (p - N \dot s)` and
    :math:`\dot\xi = M_r^{-1} (\dot p - \dot M_r\, \xi - \dot N \dot s - N \ddot s)` with
    :math:`\dot p = (\dot\theta p_2,\ -\dot\theta p_1,\ \dot d_2^* p_1 - \dot d_1^* p_2)` and
    the exact shape derivatives of :math:`M_r` and :math:`N`; :math:`\ddot s` from the stroke
    (``gait``, default ``traj.gait``).

    Example
    -------
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import fluid, gaits
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    >>> tr = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0, impulse=(0.2, 0, 0),
    ...                  t_eval=[0.0, 0.5, 1.0])
    >>> k = fluid.kinematics(sw, tr, 1)
    >>> bool(np.allclose(k.s, tr.shape[1]))
    True
    """
    if not isinstance(traj, Trajectory):
        raise _arrays.InputError(f"traj must be a Trajectory, got {_arrays.describe(traj)}")
    k = len(traj.t)
    index = _arrays.integer(index, "index", -k, k - 1)
    inst = _Instant(float(traj.t[index]), traj.state[index], traj.shape_velocity[index])
    return _kinematics(model, traj, inst, gait)


def _gait_of(model: Any, traj: Trajectory, gait: Any) -> Any:
    g = gait if gait is not None else getattr(traj, "gait", None)
    if g is None:
        raise _arrays.InputError(
            "the trajectory does not carry its stroke (it was loaded from a file?): pass gait="
        )
    return as_gait(g, int(model.n_params))


def _chain_core(model: Any) -> _core.Chain | None:
    """The core of an articulated chain (whose links' pressure, forces and kinematics the core
    computes, without one boundary), or ``None``."""
    core = getattr(model, "_core", None)
    return core if isinstance(core, _core.Chain) else None


def _kinematics(model: Any, traj: Trajectory, inst: _Instant, gait: Any) -> Kinematics:
    """:func:`kinematics` at an instant (an output time or a time of the dense output)."""
    chain = _chain_core(model)
    core = swimmer_core(model, "the fluid field") if chain is None else None
    g = _gait_of(model, traj, gait)
    n = int(model.n_params)
    s = inst.state[6 : 6 + n]
    sd = inst.s_dot if inst.s_dot is not None else np.asarray(g(inst.t)[1], dtype=float)
    sdd = np.asarray(g.acceleration(inst.t), dtype=float)
    p = inst.state[3:6]
    if core is not None:
        xi, xid = _core.flow_kinematics(core, s, sd, sdd, p)
    elif chain is not None:
        xi, xid = (np.asarray(v, dtype=np.float64) for v in chain.flow_kinematics(s, sd, sdd, p))
    return Kinematics(s, sd, sdd, xi, xid, inst.state[0:3])


def flow(
    model: Model,
    traj: Trajectory,
    t: float,
    gait: GaitLike | None = None,
    tol: float = 1e-10,
    n_boundary: int | None = None,
) -> Flow:
    """The :class:`Flow` at any time ``t`` of the span of a motion simulated by
    ``model`` (body acceleration from the equations of motion: :func:`kinematics`).

    Example
    -------
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import fluid, gaits
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    >>> tr = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0, impulse=(0.2, 0, 0),
    ...                  t_eval=[0.0, 0.5, 1.0])
    >>> f = fluid.flow(sw, tr, 0.5)
    >>> f.n >= 32, f.error_estimate < 1e-10
    (True, True)
    """
    inst, _ = _instants(traj, _arrays.real(t, "t"))
    k = _kinematics(model, traj, inst[0], gait)
    return Flow(model, k.s, k.s_dot, k.s_ddot, k.xi, k.xi_dot, k.pose, tol, n_boundary)


def _size(points: Any, per: int) -> tuple[int, str]:
    """Values per time of a field at ``points`` (``per`` floats each)."""
    n = len(_arrays.points(points))
    return n * per, f"{n} points"


def _each(
    model: Any,
    traj: Any,
    t: Any,
    fn: Any,
    gait: Any = None,
    tol: float = 1e-10,
    stack: bool = True,
    values: tuple[int, str] = (0, ""),
) -> Any:
    """``fn`` of the flow at each time ``t`` of ``traj``; ``values`` (per time, and what they
    are) sizes the output against the output limit before any work."""
    insts, scalar = _instants(traj, t)
    per, what = values
    if per:
        _arrays.check_output(len(insts) * per, f"{len(insts)} times x {what}")
    out = []
    for inst in insts:
        k = _kinematics(model, traj, inst, gait)
        out.append(fn(Flow(model, k.s, k.s_dot, k.s_ddot, k.xi, k.xi_dot, k.pose, tol)))
    if scalar:
        return out[0]
    return np.array(out) if stack else out


def fluid_velocity(
    model: Model,
    traj: Trajectory,
    t: ArrayLike,
    points: ArrayLike,
    frame: str = "lab",
    gait: GaitLike | None = None,
) -> _C:
    """Fluid velocity ``u + i v`` at field points: (P,) complex for a scalar ``t``, (k, P)
    for an array of times of ``traj``'s span (between output times from its dense output);
    ``points`` and the velocity in ``frame``.

    Example
    -------
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import fluid, gaits
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    >>> tr = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0, impulse=(0.2, 0, 0),
    ...                  t_eval=[0.0, 0.5, 1.0])
    >>> fluid.fluid_velocity(sw, tr, tr.t, [3.0 + 0j]).shape
    (3, 1)
    """
    chain = _chain_core(model)
    if chain is not None:
        return _chain_velocity(model, chain, traj, t, points, frame, gait)
    return np.asarray(
        _each(model, traj, t, lambda f: f.velocity(points, frame), gait, values=_size(points, 2)),
        dtype=np.complex128,
    )


def _chain_velocity(
    model: Any, chain: Any, traj: Any, t: Any, points: Any, frame: Any, gait: Any
) -> _C:
    """:func:`fluid_velocity` around an interacting chain: the sum of one Cauchy integral per
    link (``rust/src/fluid/bodies/pressure.rs``), the values at the points held to 1e-10
    (compared on half and a quarter of the nodes)."""
    body = _arrays.choice(frame, "frame", FRAMES) == "body"
    p = _arrays.points(points)
    if not np.all(np.isfinite(p)):
        raise _arrays.InputError("points must be finite")
    insts, scalar = _instants(traj, t)
    _arrays.check_output(2 * len(p) * len(insts), f"the field at {len(p)} points")
    out = []
    for inst in insts:
        k = _kinematics(model, traj, inst, gait)
        d1, d2, th = k.pose
        rot = np.exp(1j * th)
        x = p if body else np.asarray((p - complex(d1, d2)) / rot, dtype=np.complex128)
        u = np.concatenate([k.xi, k.s_dot])
        v, _info = chain.fluid_velocity(k.s, u, x, 1e-10)
        out.append(np.asarray(v if body else rot * v, dtype=np.complex128))
    return out[0] if scalar else np.array(out)


def _chain_scalar(
    model: Any, chain: Any, traj: Any, t: Any, points: Any, frame: Any, gait: Any, which: int
) -> _F:
    """The potential (``which=1``), stream function (2) or pressure (3) at points around an
    interacting chain: ``W = phi + i psi`` and ``dW/dt`` at the fixed lab points as sums of one
    Cauchy integral per link (``rust/src/fluid/bodies/pressure.rs``; zero at infinity),
    ``p = -rho (d phi / dt + |u|^2 / 2)``, held to 1e-10 (compared on half and a quarter of
    the nodes)."""
    body = _arrays.choice(frame, "frame", FRAMES) == "body"
    p = _arrays.points(points)
    if not np.all(np.isfinite(p)):
        raise _arrays.InputError("points must be finite")
    insts, scalar = _instants(traj, t)
    _arrays.check_output(len(p) * len(insts), f"the field at {len(p)} points")
    out = []
    for inst in insts:
        k = _kinematics(model, traj, inst, gait)
        d1, d2, th = k.pose
        x = p if body else np.asarray((p - complex(d1, d2)) / np.exp(1j * th), np.complex128)
        u = np.concatenate([k.xi, k.s_dot])
        du = np.concatenate([k.xi_dot, k.s_ddot])
        flow = chain.fluid_flow(k.s, u, du, x, 1e-10)
        out.append(np.asarray(flow[which], dtype=np.float64))
    return out[0] if scalar else np.array(out)


def fluid_potential(
    model: Model,
    traj: Trajectory,
    t: ArrayLike,
    points: ArrayLike,
    frame: str = "lab",
    gait: GaitLike | None = None,
) -> _F:
    """Fluid potential at field points: (P,) or (k, P).

    Example
    -------
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import fluid, gaits
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    >>> tr = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0, impulse=(0.2, 0, 0),
    ...                  t_eval=[0.0, 0.5, 1.0])
    >>> fluid.fluid_potential(sw, tr, 0.5, [3.0 + 0j, 0.0 + 0j]).shape  # NaN inside the body
    (2,)

    Around an interacting chain: the potential of the links' motion, zero at infinity.
    """
    chain = _chain_core(model)
    if chain is not None:
        return _chain_scalar(model, chain, traj, t, points, frame, gait, 1)
    return np.asarray(
        _each(model, traj, t, lambda f: f.potential(points, frame), gait, values=_size(points, 1)),
        dtype=float,
    )


def stream_function(
    model: Model,
    traj: Trajectory,
    t: ArrayLike,
    points: ArrayLike,
    frame: str = "lab",
    gait: GaitLike | None = None,
) -> _F:
    """Stream function at field points: (P,) or (k, P) (see the module notes on its gauge).

    Example
    -------
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import fluid, gaits
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    >>> tr = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0, impulse=(0.2, 0, 0),
    ...                  t_eval=[0.0, 0.5, 1.0])
    >>> fluid.stream_function(sw, tr, 0.5, [3.0 + 0j]).shape
    (1,)

    Around an interacting chain: the stream function with the gauge zero at infinity.
    """
    chain = _chain_core(model)
    if chain is not None:
        return _chain_scalar(model, chain, traj, t, points, frame, gait, 2)
    out = _each(
        model, traj, t, lambda f: f.stream_function(points, frame), gait, values=_size(points, 1)
    )
    return np.asarray(out, dtype=np.float64)


def pressure(
    model: Model,
    traj: Trajectory,
    t: ArrayLike,
    points: ArrayLike | None = None,
    frame: str = "lab",
    gait: GaitLike | None = None,
) -> _F | BoundaryPressure | list[BoundaryPressure]:
    """Pressure at field points ((P,) or (k, P)); with ``points=None`` the boundary pressure as
    ``(nodes, p)``: lab-frame boundary nodes and the pressure there, each (N,) (or a list of
    pairs for an array of times: the node count adapts per instant).

    Example
    -------
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import fluid, gaits
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    >>> tr = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0, impulse=(0.2, 0, 0),
    ...                  t_eval=[0.0, 0.5, 1.0])
    >>> nodes, p = fluid.pressure(sw, tr, 0.5)
    >>> nodes.shape == p.shape
    True

    Around an interacting chain: the pressure at points (zero at infinity); the pressure on
    the links is in :func:`link_forces`, and ``points=None`` is refused.
    """
    chain = _chain_core(model)
    if chain is not None:
        if points is None:
            raise _arrays.InputError(
                "pressure(points=None): a chain has no one boundary; give points, or use "
                "link_forces for the pressure force on each link"
            )
        return _chain_scalar(model, chain, traj, t, points, frame, gait, 3)
    if points is None:
        pairs: BoundaryPressure | list[BoundaryPressure] = _each(
            model,
            traj,
            t,
            lambda f: (f.boundary("lab"), f.boundary_pressure()),
            gait,
            stack=False,
        )
        return pairs
    return np.asarray(
        _each(model, traj, t, lambda f: f.pressure(points, frame), gait, values=_size(points, 1)),
        dtype=float,
    )


def hydrodynamic_force(
    model: Model,
    traj: Trajectory,
    t: ArrayLike | None = None,
    gait: GaitLike | None = None,
    tol: float = 1e-10,
) -> _F:
    """``(F_x, F_y, torque)`` of the fluid on the body, from the pressure: (3,) for a scalar
    ``t``, (k, 3) for an array (default: the output times); force in the lab frame, torque
    about the centre of mass.

    Example
    -------
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import fluid, gaits
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    >>> tr = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0, impulse=(0.2, 0, 0),
    ...                  t_eval=[0.0, 0.5, 1.0])
    >>> F = fluid.hydrodynamic_force(sw, tr, tr.t)
    >>> bool(np.allclose(F, fluid.body_momentum_rate(sw, tr, tr.t), atol=1e-12))
    True

    For an articulated chain (:class:`swimrs.ChainSwimmer`) the force is the sum over its links
    of the pressure on each, the torque about the body frame's origin (the centre of mass for
    ``frame="centre"``); :func:`link_forces` gives each link's share.
    """
    chain = _chain_core(model)
    if chain is not None:
        return _chain_each(model, chain, traj, t, gait, lambda k: _chain_force(chain, k, tol)[0])
    return np.asarray(
        _each(
            model, traj, t, lambda f: f.force(), gait, tol, values=(3, "3 force and torque values")
        ),
        dtype=np.float64,
    )


def body_momentum_rate(
    model: Model, traj: Trajectory, t: ArrayLike | None = None, gait: GaitLike | None = None
) -> _F:
    r"""The rate of change of the body's own momentum — linear (lab frame) and angular about the
    centre of mass — from the equations of motion.

    :math:`P = B\, (\xi, \dot s)` with :math:`B` the body's rigid rows,
    :math:`\dot P = B\, (\dot\xi, \ddot s) + (\partial_s B \cdot \dot s)\, (\xi, \dot s)`, the
    linear part turned to the lab,
    :math:`R\, (\dot P_\mathrm{lin} + \dot\theta J P_\mathrm{lin})`. (3,) for a scalar ``t``,
    (k, 3) for an array: the quantity :func:`hydrodynamic_force` equals along a motion.

    Example
    -------
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import fluid, gaits
    >>> sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    >>> tr = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0, impulse=(0.2, 0, 0),
    ...                  t_eval=[0.0, 0.5, 1.0])
    >>> fluid.body_momentum_rate(sw, tr, 0.5).shape
    (3,)
    """
    chain = _chain_core(model)
    if chain is not None:
        return _chain_each(
            model,
            chain,
            traj,
            t,
            gait,
            lambda k: chain.body_momentum_rate(k.s, k.s_dot, k.s_ddot, k.xi, k.xi_dot, k.pose),
        )
    core = swimmer_core(model, "the body's momentum rate")
    insts, scalar = _instants(traj, t)
    out = []
    for inst in insts:
        k = _kinematics(model, traj, inst, gait)
        out.append(_core.body_momentum_rate(core, k.s, k.s_dot, k.s_ddot, k.xi, k.xi_dot, k.pose))
    return np.array(out[0]) if scalar else np.array(out)


def _chain_each(model: Any, chain: Any, traj: Any, t: Any, gait: Any, fn: Any) -> _F:
    """``fn(kinematics)`` of a chain at each time ``t`` of ``traj``, stacked."""
    insts, scalar = _instants(traj, t)
    out = [np.asarray(fn(_kinematics(model, traj, inst, gait)), dtype=np.float64) for inst in insts]
    return out[0] if scalar else np.array(out)


def _chain_force(chain: _core.Chain, k: Kinematics, tol: float) -> tuple[_F, _F, dict[str, Any]]:
    """The pressure force on a chain at the instant ``k``: ``(F_x, F_y, torque)`` (lab force,
    torque about the body frame's origin), each link's ``(F_x, F_y, torque)`` (K, 3) in the body
    frame, and what the solve did (``tol`` the boundary quadrature's relative accuracy)."""
    tol_ = _ranges.real(tol, "tol.flow")
    total, links, info = chain.pressure_force(k.s, k.s_dot, k.s_ddot, k.xi, k.xi_dot, k.pose, tol_)
    return np.asarray(total, dtype=np.float64), np.asarray(links), dict(info)


def link_forces(
    model: Model,
    traj: Trajectory,
    t: ArrayLike | None = None,
    gait: GaitLike | None = None,
    tol: float = 1e-10,
) -> _F:
    """The fluid's ``(F_x, F_y, torque)`` on each link of an articulated chain from the
    pressure: (K, 3) for a scalar ``t``, (k, K, 3) for an array (default: the output times);
    body-frame components, torques about the body frame's origin. Their sum, the force turned to
    the lab, is :func:`hydrodynamic_force`.

    Example
    -------
    >>> import numpy as np
    >>> import swimrs
    >>> from swimrs import fluid, gaits
    >>> sw = swimrs.Swimmer(swimrs.ChainShape.ellipses(n_links=2), interaction=False)
    >>> g = gaits.Fourier(2 * np.pi, mean=[0.3], cos=[[0.5]], sin=[[0.0]])
    >>> tr = sw.simulate(g, 1.0, t_eval=[0.0, 0.5])
    >>> fluid.link_forces(sw, tr, 0.5).shape
    (2, 3)
    """
    chain = _chain_core(model)
    if chain is None:
        raise _arrays.InputError(
            f"link_forces needs an articulated chain (a swimrs.ChainSwimmer), got "
            f"{_arrays.describe(model)}"
        )
    return _chain_each(model, chain, traj, t, gait, lambda k: _chain_force(chain, k, tol)[1])
