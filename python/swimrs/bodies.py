"""Added mass of static bodies: one closed curve, or several in one fluid, optionally inside a
fixed container (the multiply connected exterior problem of :mod:`swimrs` ``fluid::bodies``)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _arrays, _core, _ranges
from .shapes import CurveShape, closed_samples

_Curve = tuple[NDArray[np.complex128], list[int] | None]


def _nodes(n: Any, name: str) -> int | None:
    return None if n is None else _ranges.integer(n, name)


def _curve(c: Any, name: str) -> _Curve:
    if isinstance(c, CurveShape):
        return c.points, c.corners
    return closed_samples(c, name), None


def _bodies(shapes: Any) -> list[_Curve] | None:
    """The bodies of a list of :class:`CurveShape` (``None`` when ``shapes`` is one curve)."""
    if isinstance(shapes, CurveShape) or not isinstance(shapes, Sequence):
        return None
    if not any(isinstance(c, CurveShape) for c in shapes):
        return None
    for k, c in enumerate(shapes):
        if not isinstance(c, CurveShape):
            raise _arrays.InputError(
                f"shapes[{k}] must be a CurveShape like the others, got {type(c).__name__}"
            )
    return [_curve(c, f"shapes[{k}]") for k, c in enumerate(shapes)]


def added_mass(
    shapes: CurveShape | Sequence[CurveShape] | ArrayLike,
    fluid_density: float = 1.0,
    n_boundary: int | None = None,
    solver_tol: float = 1e-12,
    return_info: bool = False,
    max_boundary: int | None = None,
    container: CurveShape | ArrayLike | None = None,
) -> NDArray[np.float64] | tuple[NDArray[np.float64], dict[str, object]]:
    r"""Fluid added-mass matrix of static closed curves, about the origin of their coordinates.

    One curve gives the ``(3, 3)`` matrix over ``(v_x, v_y, omega)``. A list of ``K`` curves
    gives the ``(3K, 3K)`` matrix of the bodies in one fluid, over ``(v_x, v_y, omega)`` of each
    body in turn: the fluid's kinetic energy is ``(1/2) V^T M V`` when body ``k`` translates with
    ``(v_x, v_y)`` and rotates with ``omega`` about the coordinates' origin. The potential has zero
    circulation around every body (Kelvin's theorem, a fluid started from rest). With
    ``container``, the fluid lies between the bodies and that fixed wall.

    Parameters
    ----------
    shapes : CurveShape, list of CurveShape, or (N,) complex or (N, 2) float array
        A curve (smooth, with corners, or a polygon: see :class:`CurveShape`), smooth boundary
        samples equispaced in a periodic parameter (8 to 8192 points), or a list of disjoint
        curves.
    fluid_density : float
        ``rho``: 0, or between ``1e-100`` and ``1e100``.
    n_boundary : int, optional
        Fix the number of nodes of every curve (default: chosen from the error estimate, starting
        from the number of points and, for several bodies, from the gaps between them: at least
        two nodes per gap width at every closest approach).
    solver_tol : float
        Relative tolerance of the matrix (max-norm, relative to its largest entry).
    return_info : bool
        Also return the solver's report (see :meth:`Swimmer.solver_info`); for several bodies
        ``n`` counts the nodes of all curves.
    max_boundary : int, optional
        Largest number of nodes on one curve the adaptive resolution may use (default 4096).
        Bodies too close to be resolved within it raise :class:`SolverError` naming their
        closest approach.
    container : CurveShape or points, optional
        A fixed closed wall around every body.

    Returns
    -------
    (3, 3) or (3K, 3K) float array
        Quadratic form of the fluid kinetic energy; with ``return_info``, the pair
        ``(matrix, info)``.

    Raises
    ------
    ShapeError
        When bodies overlap, or a body is not inside the container.
    SolverError
        When the tolerance cannot be met (bodies too close for ``max_boundary``).

    Examples
    --------
    >>> import numpy as np, swimrs
    >>> t = 2 * np.pi * np.arange(128) / 128
    >>> m = swimrs.added_mass(2 * np.cos(t) + 1j * np.sin(t))  # semi-axes 2 (x), 1 (y)
    >>> np.allclose(np.diag(m), [np.pi, 4 * np.pi, np.pi * 9 / 8])
    True

    A cylinder of radius 1 in a tank of radius 2: ``rho pi a^2 (b^2 + a^2) / (b^2 - a^2)``.

    >>> tank = swimrs.CurveShape.circle(2.0)
    >>> m = swimrs.added_mass(swimrs.CurveShape.circle(1.0), container=tank)
    >>> bool(abs(m[0, 0] - 5 * np.pi / 3) < 1e-12)
    True
    """
    info_too = _arrays.boolean(return_info, "return_info")
    rho = _ranges.scale(fluid_density, "fluid_density", zero=True)
    nb, mb = _nodes(n_boundary, "n_boundary"), _nodes(max_boundary, "max_boundary")
    tol = _ranges.real(solver_tol, "solver_tol")
    bodies = _bodies(shapes)
    if bodies is None and container is None:
        pts, corners = _curve(shapes, "points")
        m, info = _core.added_mass(pts, rho, nb, tol, mb, corners)
    else:
        many = bodies if bodies is not None else [_curve(shapes, "shapes")]
        wall = None if container is None else _curve(container, "container")
        m, info = _core.added_mass_bodies(many, wall, rho, nb, tol, mb)
    return (m, info) if info_too else m
