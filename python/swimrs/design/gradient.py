"""Exact gradients of a stroke's net motion.

:func:`net_motion_gradient` integrates the motion of one period of a Fourier stroke together with
its forward sensitivities (the variational equations of Ham_reconstr, in Rust, with the exact shape
derivatives of :math:`A` and :math:`M_r^{-1}`), so the derivative of the net motion with respect to
every Fourier coefficient is exact to the integrator's tolerance: the building block of gait
optimisation and point-to-point planning."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from .. import _arrays, _core, _ranges
from ..gaits import Fourier, as_gait
from ..model import Model

if TYPE_CHECKING:
    from numpy.typing import ArrayLike


def fourier_coefficients(gait: Fourier) -> NDArray[np.float64]:
    """The coefficient vector ``theta = (mean, cos_1..cos_H, sin_1..sin_H)`` of a Fourier gait,
    ``n (1 + 2H)`` entries, the order of the columns of :func:`net_motion_gradient`.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import design, gaits
    >>> g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
    >>> design.fourier_coefficients(g).shape  # mean, then cos and sin of each harmonic
    (9,)
    """
    if not isinstance(gait, Fourier):
        raise _arrays.InputError(
            f"gait must be a gaits.Fourier (or Circle, Ellipse), got {_arrays.describe(gait)}"
        )
    return np.concatenate([gait.mean, gait.cos.ravel(), gait.sin.ravel()])


def model_fourier(gait: Fourier, n_params: int) -> Fourier:
    """``gait`` as a Fourier stroke of the model's ``n_params`` parameters (a circle or an
    ellipse built without ``n_params`` is completed, as :func:`swimrs.gaits.as_gait` does)."""
    if not isinstance(gait, Fourier):
        raise _arrays.InputError(
            f"gait must be a gaits.Fourier (or Circle, Ellipse), got {_arrays.describe(gait)}"
        )
    out = as_gait(gait, n_params)
    assert isinstance(out, Fourier)
    return out


def net_motion_gradient(
    model: Model,
    gait: Fourier,
    impulse: ArrayLike = (0.0, 0.0, 0.0),
    rtol: float = 1e-12,
    atol: float = 1e-14,
    max_steps: int = 1_000_000,
    local: bool = True,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Net motion of one period and its exact gradient in the Fourier coefficients.

    For the full swimmer of the radial family (up to three parameters) the rigid rows come,
    with ``local=True``, from a certified Chebyshev model on a box around the stroke
    (:attr:`swimrs.Swimmer.local_model` describes it): built once from error-controlled
    solves, checked against direct solves, held to ``solver_tol``, reused by every later
    stroke inside the box and replaced when a stroke leaves it. Where none can be certified
    the exterior solve serves.

    Parameters
    ----------
    model : Swimmer or paper.ClosedFormModel (derived fields, ``printed=False``)
    gait : gaits.Fourier
        The stroke, started at pose 0 (Circle and Ellipse are Fourier gaits; one built
        without ``n_params`` is completed to the model's).
    impulse : (3,) float array
        Initial body-frame impulse.
    rtol, atol : float
        Tolerances of the Dormand–Prince integration of motion and sensitivities together.
    local : bool
        Use the certified box model of the rigid rows where it exists (default).

    Returns
    -------
    net : (3,) array
        ``(dx, dy, dtheta)`` after one period, in the body frame at the start (as
        :meth:`Model.holonomy`).
    jacobian : (3, P) array
        ``d net / d theta`` over :func:`fourier_coefficients` (``P = n (1 + 2H)``).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import design, gaits, paper
    >>> cf = paper.ClosedFormModel()
    >>> g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
    >>> net, J = design.net_motion_gradient(cf, g)
    >>> bool(np.allclose(net, cf.holonomy(g), atol=1e-10)), J.shape
    (True, (3, 9))
    """
    m = _arrays.model(model)
    if getattr(m, "printed", False):
        raise _arrays.InputError(
            "the printed fields have no connection to differentiate; use the derived closed "
            "form (printed=False)"
        )
    gait = model_fourier(gait, m.n_params)
    theta = fourier_coefficients(gait)
    p0 = _arrays.real_array(impulse, "impulse", (1,))
    if p0.shape != (3,):
        raise _arrays.InputError(f"impulse must have 3 entries, got shape {p0.shape}")
    _t, y, _ = _core.stroke_sensitivity(
        m._core,
        int(gait.cos.shape[0]),
        float(gait.period),
        theta,
        (float(p0[0]), float(p0[1]), float(p0[2])),
        _ranges.real(rtol, "rtol"),
        _ranges.real(atol, "atol"),
        _ranges.integer(max_steps, "max_steps"),
        _arrays.boolean(local, "local"),
    )
    final = y[-1]
    jac = final[6:].reshape(6, len(theta))
    return final[:3].copy(), jac[:3].copy()
