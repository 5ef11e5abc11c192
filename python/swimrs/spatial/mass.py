"""The (6, 6) added mass of a body in an unbounded 3-D ideal fluid."""

from __future__ import annotations

from typing import Any, Literal, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _arrays, _core, _ranges
from .mesh import MeshShape
from .shapes import EllipsoidShape, SpatialShape, SphericalShape
from .surface import SurfaceShape

METHODS = ("auto", "lamb", "star", "sources", "panels")

#: The default ``solver_tol``: of the spectral solves, and of the panel solve on a mesh.
SPECTRAL_TOL, PANEL_TOL = 1e-12, 1e-2


def _panels(
    shape: SpatialShape, method: str, rho: float, solver_tol: float, max_panels: int
) -> tuple[NDArray[np.float64], dict[str, Any]]:
    """The panel solve on a mesh (the only method for a :class:`MeshShape`)."""
    if not isinstance(shape, MeshShape):
        raise _arrays.InputError(
            f"method='panels' is for a MeshShape, got {_arrays.describe(shape)}; use "
            "MeshShape.ellipsoid or MeshShape.read for a mesh"
        )
    if method not in ("auto", "panels"):
        raise _arrays.InputError(f"method={method!r} is not for a MeshShape; use 'panels'")
    m, info = _core.spatial_mesh_added_mass(
        shape.vertices, shape.faces, rho, solver_tol, max_panels
    )
    return np.asarray(m), dict(info)


def _sources(
    shape: SpatialShape, s: NDArray[np.float64], rho: float, solver_tol: float, max_res: int
) -> tuple[NDArray[np.float64], dict[str, Any]]:
    """The source solve (the general second method) for any of the shapes."""
    kind, fn, modes, eps = "callable", None, [], 0.0
    if isinstance(shape, SurfaceShape):
        fn = shape.rows
    elif isinstance(shape, EllipsoidShape):
        kind = "ellipsoid"
    else:
        assert isinstance(shape, SphericalShape)
        kind, modes, eps = "spherical", shape.modes, shape.eps
    m, info = _core.spatial_sources_added_mass(
        kind, fn, modes, eps, s.tolist(), rho, solver_tol, max_res
    )
    return np.asarray(m), dict(info)


def _solve(
    shape: SpatialShape,
    s: NDArray[np.float64],
    rho: float,
    method: str,
    solver_tol: float,
    max_degree: int,
    max_resolution: int = 80,
    max_panels: int = 8192,
) -> tuple[NDArray[np.float64], dict[str, Any]]:
    if method == "panels" or isinstance(shape, MeshShape):
        return _panels(shape, method, rho, solver_tol, max_panels)
    if method == "sources" or isinstance(shape, SurfaceShape):
        if method in ("lamb", "star"):
            raise _arrays.InputError(
                f"method={method!r} is not for a SurfaceShape; use 'sources' or 'auto'"
            )
        return _sources(shape, s, rho, solver_tol, max_resolution)
    if isinstance(shape, EllipsoidShape):
        if method in ("auto", "lamb"):
            f, _ = _core.spatial_ellipsoid(s.tolist(), rho, 1.0)
            m = np.diag(np.asarray(f))
            return m, {"method": "lamb", "n": 0, "estimate": 0.0, "tol": solver_tol, "tried": []}
        m, info = _core.spatial_ellipsoid_star(s.tolist(), rho, solver_tol, max_degree)
        return np.asarray(m), dict(info)
    if isinstance(shape, SphericalShape):
        if method == "lamb":
            raise _arrays.InputError("method='lamb' is for EllipsoidShape; use 'star' or 'auto'")
        m, info, *_ = _core.spatial_star_added_mass(
            shape.modes, shape.eps, s.tolist(), rho, solver_tol, max_degree
        )
        return np.asarray(m), dict(info)
    raise _arrays.InputError(
        f"shape must be an EllipsoidShape or a SphericalShape, got {_arrays.describe(shape)}"
    )


def _inputs(
    shape: Any,
    s: ArrayLike | None,
    fluid_density: Any,
    method: Any,
    solver_tol: Any,
    max_degree: Any,
    return_info: Any,
) -> tuple[NDArray[np.float64], float, str, float, int, bool]:
    """The checked arguments of :func:`added_mass` and :func:`added_mass_derivatives`."""
    if not isinstance(shape, SpatialShape):
        raise _arrays.InputError(
            "shape must be an EllipsoidShape, a SphericalShape, a SurfaceShape or a MeshShape, "
            "got "
            f"{_arrays.describe(shape)}"
        )
    if s is None:
        s = np.ones(3) if isinstance(shape, EllipsoidShape) else np.zeros(shape.n_params)
    elif isinstance(shape, (SurfaceShape, MeshShape)):
        raise _arrays.InputError(f"a {type(shape).__name__} has no shape parameters: leave s=None")
    if solver_tol is None:
        solver_tol = PANEL_TOL if isinstance(shape, MeshShape) else SPECTRAL_TOL
    return (
        shape.validate(s),
        _ranges.scale(fluid_density, "fluid_density", zero=True),
        _arrays.choice(method, "method", METHODS),
        _ranges.real(solver_tol, "solver_tol"),
        _ranges.integer(max_degree, "max_degree"),
        _arrays.boolean(return_info, "return_info"),
    )


@overload
def added_mass(
    shape: SpatialShape,
    s: ArrayLike | None = ...,
    fluid_density: float = ...,
    *,
    method: str = ...,
    solver_tol: float | None = ...,
    max_degree: int = ...,
    max_resolution: int = ...,
    max_panels: int = ...,
    return_info: Literal[False] = ...,
) -> NDArray[np.float64]: ...
@overload
def added_mass(
    shape: SpatialShape,
    s: ArrayLike | None = ...,
    fluid_density: float = ...,
    *,
    method: str = ...,
    solver_tol: float | None = ...,
    max_degree: int = ...,
    max_resolution: int = ...,
    max_panels: int = ...,
    return_info: Literal[True],
) -> tuple[NDArray[np.float64], dict[str, Any]]: ...
def added_mass(
    shape: SpatialShape,
    s: ArrayLike | None = None,
    fluid_density: float = 1.0,
    *,
    method: str = "auto",
    solver_tol: float | None = None,
    max_degree: int = 40,
    max_resolution: int = 80,
    max_panels: int = 8192,
    return_info: bool = False,
) -> NDArray[np.float64] | tuple[NDArray[np.float64], dict[str, Any]]:
    """The fluid's (6, 6) added mass over ``(v_x, v_y, v_z, w_x, w_y, w_z)`` about the body
    frame's origin (the centre of mass; the ellipsoid's centre; a :class:`SurfaceShape`'s or a
    :class:`MeshShape`'s coordinates' origin).

    Parameters
    ----------
    shape : EllipsoidShape, SphericalShape, SurfaceShape or MeshShape
    s : array_like, shape (n_params,), optional
        Shape parameters; default the unit sphere's (``(1, 1, 1)`` for an ellipsoid, zeros for
        a near-spherical family; none for a :class:`SurfaceShape`).
    fluid_density : float
    method : {"auto", "lamb", "star", "sources", "panels"}
        ``"lamb"``: Lamb's formulas through Carlson's ``R_D`` (ellipsoids, exact); ``"star"``:
        the exterior multipole solve outside a star-shaped surface, adaptive in the degree
        until two successive degrees agree to ``solver_tol``; ``"sources"``: the general
        solver (fundamental solutions inside any smooth closed surface, on the double Fourier
        sphere), adaptive in its resolution ``N`` the same way, the independent second method
        for every smooth shape; ``"panels"``: flat panels on a :class:`MeshShape` (the
        polyhedron is the body), refined within its faces and extrapolated (Richardson with
        the observed order); ``"auto"``: Lamb for an ellipsoid, the star solve for a
        near-spherical body, the sources for a :class:`SurfaceShape`, the panels for a mesh.
    solver_tol : float, optional
        Relative accuracy of the matrix (max-norm over its largest entry) the solve must reach;
        default ``1e-12`` for the spectral solves and ``1e-2`` for the panel solve (whose
        estimate, the size of the Richardson correction, is conservative: the errors measured
        on the icosahedron are 5 to 15 times smaller).
    max_degree : int
        The largest multipole degree ``L`` tried (``(L + 1)^2`` unknowns); ``SolverError`` if
        ``solver_tol`` is not reached below it.
    max_resolution : int
        The largest resolution ``N`` of the source solve (``2N (N - 1)`` nodes, ``N^2 / 4``
        sources); ``SolverError`` if ``solver_tol`` is not reached below it.
    max_panels : int
        The most panels of the panel solve (a dense ``N x N`` system): the mesh's faces are cut
        into four while they number at most ``max_panels``, and at least twice (a mesh of at
        most ``max_panels / 16`` faces); ``SolverError`` otherwise.
    return_info : bool
        Also return what the solve did: ``method``, ``n`` (the degree or the resolution),
        ``estimate``, ``tol``, ``tried`` (every ``(n, estimate)`` compared with the one below),
        and for the panels ``order`` (the observed order of convergence in the panel size).

    Returns
    -------
    ndarray, shape (6, 6)
        Symmetric positive semi-definite (and ``info``, a dict, with ``return_info``).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import spatial
    >>> m = spatial.added_mass(spatial.EllipsoidShape(), [1.0, 1.0, 1.0])
    >>> bool(np.allclose(m, np.diag([2 * np.pi / 3] * 3 + [0.0] * 3), atol=1e-15))
    True
    """
    a, rho, method, tol, deg, want_info = _inputs(
        shape, s, fluid_density, method, solver_tol, max_degree, return_info
    )
    res = _ranges.integer(max_resolution, "max_resolution")
    panels = _ranges.integer(max_panels, "max_panels")
    m, info = _solve(shape, a, rho, method, tol, deg, res, panels)
    return (m, info) if want_info else m


def lamb_coefficients(ratio: float) -> tuple[float, float, float]:
    """Lamb's coefficients ``(k1, k2, k')`` of a prolate spheroid with axis ratio ``ratio``
    [Lamb, § 373]: the added mass along and across the axis over the displaced mass, and about
    a transverse axis over the displaced fluid's moment of inertia.

    Example
    -------
    >>> from swimrs import spatial
    >>> [round(k, 5) for k in spatial.lamb_coefficients(2.0)]
    [0.21002, 0.70421, 0.23942]
    """
    r = _ranges.real(ratio, "ratio.prolate", "ratio")
    return _core.spatial_lamb(r)


@overload
def added_mass_derivatives(
    shape: SpatialShape,
    s: ArrayLike | None = ...,
    fluid_density: float = ...,
    *,
    method: str = ...,
    solver_tol: float = ...,
    max_degree: int = ...,
    max_resolution: int = ...,
    return_info: Literal[False] = ...,
) -> NDArray[np.float64]: ...
@overload
def added_mass_derivatives(
    shape: SpatialShape,
    s: ArrayLike | None = ...,
    fluid_density: float = ...,
    *,
    method: str = ...,
    solver_tol: float = ...,
    max_degree: int = ...,
    max_resolution: int = ...,
    return_info: Literal[True],
) -> tuple[NDArray[np.float64], dict[str, Any]]: ...
def added_mass_derivatives(
    shape: SpatialShape,
    s: ArrayLike | None = None,
    fluid_density: float = 1.0,
    *,
    method: str = "auto",
    solver_tol: float = 1e-12,
    max_degree: int = 40,
    max_resolution: int = 80,
    return_info: bool = False,
) -> NDArray[np.float64] | tuple[NDArray[np.float64], dict[str, Any]]:
    """Exact shape derivatives of :func:`added_mass`: ``(n_params, 6, 6)``, ``[j]`` along
    ``s_j`` (the ellipsoid's semi-axes, or the near-spherical amplitudes, the frame's origin
    moving with the centre of mass).

    ``"lamb"`` differentiates Lamb's formulas by dual numbers through Carlson's ``R_D``; the
    star solve differentiates its discrete least-squares solution exactly at each degree
    (one QR per degree) and raises the degree until the matrix and its derivatives both agree
    between two successive degrees to ``solver_tol`` (``info["estimate"]``, each relative to
    its own largest entry), or raises ``SolverError``. The derivatives converge at the
    matrix's rate with a larger constant: modes of degree 8 need ``max_degree`` about 60 for
    ``solver_tol = 1e-10``, where the matrix needs 40. ``"sources"`` differentiates the source
    solve the same way, its sources frozen (so they are exact for the discrete solve and
    converge to the true derivatives), the nodes moving with the family (adaptive in
    the resolution up to ``max_resolution``): the independent second method.

    Parameters
    ----------
    shape, s, fluid_density, method, solver_tol, max_degree, max_resolution, return_info
        As :func:`added_mass` (a :class:`SurfaceShape` or :class:`MeshShape` has no parameters).

    Returns
    -------
    ndarray, shape (n_params, 6, 6)
        Each slice symmetric (and ``info`` with ``return_info``).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import spatial
    >>> d = spatial.added_mass_derivatives(spatial.EllipsoidShape(), [1.0, 1.0, 1.0])
    >>> # m_x is homogeneous of degree 3 in the semi-axes: sum_j a_j dm_x/da_j = 3 m_x = 2 pi
    >>> bool(abs(d[:, 0, 0].sum() - 2 * np.pi) < 1e-14), d.shape
    (True, (3, 6, 6))
    """
    a, rho, method, tol, deg, want_info = _inputs(
        shape, s, fluid_density, method, solver_tol, max_degree, return_info
    )
    if isinstance(shape, (SurfaceShape, MeshShape)):
        raise _arrays.InputError(
            f"a {type(shape).__name__} has no parameters, so no shape derivatives; use "
            "EllipsoidShape or SphericalShape"
        )
    if method == "panels":
        raise _arrays.InputError("method='panels' is for a MeshShape, which has no derivatives")
    if method == "sources":
        res = _ranges.integer(max_resolution, "max_resolution")
        kind = "ellipsoid" if isinstance(shape, EllipsoidShape) else "spherical"
        modes, eps = (shape.modes, shape.eps) if isinstance(shape, SphericalShape) else ([], 0.0)
        _, d, core = _core.spatial_sources_jacobian(kind, modes, eps, a.tolist(), rho, tol, res)
        out = np.asarray(d)
        return (out, dict(core)) if want_info else out
    if isinstance(shape, SphericalShape):
        if method == "lamb":
            raise _arrays.InputError("method='lamb' is for EllipsoidShape; use 'star' or 'auto'")
        kind, modes, eps = "spherical", shape.modes, shape.eps
    elif isinstance(shape, EllipsoidShape):
        kind, modes, eps = ("ellipsoid" if method == "star" else "lamb"), [], 0.0
    else:
        raise _arrays.InputError(
            f"shape must be an EllipsoidShape or a SphericalShape, got {_arrays.describe(shape)}"
        )
    _, d, core_info = _core.spatial_added_mass_jacobian(kind, modes, eps, a.tolist(), rho, tol, deg)
    info = (
        dict(core_info)
        if core_info is not None
        else {"method": "lamb", "n": 0, "estimate": 0.0, "tol": tol, "tried": []}
    )
    out = np.asarray(d)
    return (out, info) if want_info else out


@overload
def added_mass_hessian(
    shape: SpatialShape,
    s: ArrayLike | None = ...,
    fluid_density: float = ...,
    *,
    method: str = ...,
    solver_tol: float | None = ...,
    max_degree: int = ...,
    return_info: Literal[False] = ...,
) -> NDArray[np.float64]: ...
@overload
def added_mass_hessian(
    shape: SpatialShape,
    s: ArrayLike | None = ...,
    fluid_density: float = ...,
    *,
    method: str = ...,
    solver_tol: float | None = ...,
    max_degree: int = ...,
    return_info: Literal[True],
) -> tuple[NDArray[np.float64], dict[str, Any]]: ...
def added_mass_hessian(
    shape: SpatialShape,
    s: ArrayLike | None = None,
    fluid_density: float = 1.0,
    *,
    method: str = "auto",
    solver_tol: float | None = None,
    max_degree: int = 40,
    return_info: bool = False,
) -> NDArray[np.float64] | tuple[NDArray[np.float64], dict[str, Any]]:
    """Exact second shape derivatives of :func:`added_mass`: ``(n_params, n_params, 6, 6)``,
    ``[i, j]`` along ``s_i`` and ``s_j``.

    ``"lamb"`` (an ellipsoid's default): Lamb's formulas through Carlson's ``R_D`` on nested
    dual numbers, exact. ``"star"``: the multipole solve differentiated twice (the normal
    equations of its least squares, every node's geometry and the data to second order, about
    the moving centre of mass for a near-spherical body), exact for the discrete solve; the
    degree rises until the matrix and both its derivatives agree between two successive degrees
    to ``solver_tol`` (``info["estimate"]``; each derivative relative to the larger of its
    largest entry and the matrix's times the parameters' scale).

    Parameters
    ----------
    As :func:`added_mass_derivatives` (``method`` is ``"auto"``, ``"lamb"`` or ``"star"``).

    Returns
    -------
    ndarray, shape (n_params, n_params, 6, 6)
        Symmetric in ``(i, j)`` and in the last two axes (and ``info`` with ``return_info``).

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import spatial
    >>> h = spatial.added_mass_hessian(spatial.EllipsoidShape(), [1.0, 1.0, 1.0])
    >>> # m_x is homogeneous of degree 3: sum_ij a_i a_j d2m_x/da_i da_j = 6 m_x = 4 pi
    >>> bool(abs(h[:, :, 0, 0].sum() - 4 * np.pi) < 1e-13), h.shape
    (True, (3, 3, 6, 6))
    """
    a, rho, method, tol, deg, want_info = _inputs(
        shape, s, fluid_density, method, solver_tol, max_degree, return_info
    )
    if isinstance(shape, (SurfaceShape, MeshShape)):
        raise _arrays.InputError(
            f"a {type(shape).__name__} has no parameters, so no shape derivatives; use "
            "EllipsoidShape or SphericalShape"
        )
    if method in ("sources", "panels"):
        raise _arrays.InputError(
            f"method={method!r} has no second derivatives; use 'lamb' or 'star' ('auto')"
        )
    if isinstance(shape, SphericalShape):
        if method == "lamb":
            raise _arrays.InputError("method='lamb' is for EllipsoidShape; use 'star' or 'auto'")
        kind, modes, eps = "spherical", shape.modes, shape.eps
    else:
        kind, modes, eps = ("ellipsoid" if method == "star" else "lamb"), [], 0.0
    _, _, h, core_info = _core.spatial_added_mass_hessian(
        kind, modes, eps, a.tolist(), rho, tol, deg
    )
    info = (
        dict(core_info)
        if core_info is not None
        else {"method": "lamb", "n": 0, "estimate": 0.0, "tol": tol, "tried": []}
    )
    out = np.asarray(h)
    return (out, info) if want_info else out
