"""The one table of argument ranges: every number the public API takes, checked once, here.

Each entry of :data:`RANGES` is the admissible range of one argument (or of one meaning of a
name: the ``order`` of a Fourier stroke is not the ``order`` of a derivative). The entries the
core also knows are read from its table, ``_core.LIMITS`` (node counts, family sizes, physical
scales, tolerances), so the Python check and the core's own typed errors can never disagree.
Public functions call :func:`real`, :func:`integer` or :func:`scale` with a key of the table;
index arguments whose range follows from the data (a corner index, the ``k`` of a result) are
checked where the data is, by :func:`swimrs._arrays.integer`. ``docs/limits.md`` prints the
table.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from . import _arrays, _core

__all__ = ["RANGES", "Range", "integer", "real", "scale"]

_L = _core.LIMITS
TINY = _arrays.TINY
HUGE = _arrays.HUGE
I63 = 2**63 - 1


@dataclass(frozen=True)
class Range:
    """``[low, high]`` (``(low, high]`` with ``open_low``) of one argument; ``what`` says what
    the number is, for the documentation."""

    low: float | int | None
    high: float | int | None
    what: str
    open_low: bool = False
    open_high: bool = False
    integer: bool = False
    #: Why the range is what it is, appended to the error message.
    note: str = ""


def _i(low: int | None, high: int | None, what: str) -> Range:
    return Range(low, high, what, integer=True)


def _r(
    low: float | None,
    high: float | None,
    what: str,
    open_low: bool = False,
    open_high: bool = False,
    note: str = "",
) -> Range:
    return Range(low, high, what, open_low=open_low, open_high=open_high, note=note)


#: Every range, by argument (``name`` or ``name.context``).
RANGES: dict[str, Range] = {
    # physical scales (the core's table)
    "mass": _r(TINY, HUGE, "body mass"),
    "fluid_density": _r(TINY, HUGE, "fluid density (0 allowed: no fluid)"),
    "eps": _r(TINY, HUGE, "amplitude of the radial modes"),
    "period": _r(TINY, HUGE, "period of a stroke"),
    "period.trajectory": _r(0.0, HUGE, "period a trajectory is cut into", open_low=True),
    "period.design": _r(1e-6, 1e6, "period of a designed stroke"),
    "t_end": _r(0.0, HUGE, "end time of a simulation", open_low=True),
    "t_end.plan": _r(1e-6, 1e6, "duration of a planned motion"),
    "step": _r(0.0, HUGE, "fixed step of an explicit integrator", open_low=True),
    "phase": _r(-HUGE, HUGE, "phase of a stroke"),
    "radius": _r(0.0, HUGE, "radius or semi-axis of a stroke", open_low=True),
    "eps.conversion": _r(-HUGE, HUGE, "amplitude of a coefficient conversion"),
    # families and discretisations (the core's table)
    "m": _i(1, int(_L["max_coefficients"]), "number of Laurent coefficients"),
    "k": _i(0, int(_L["max_wavenumber"]), "wavenumber of a radial mode"),
    "n.curve": _i(3, int(_L["max_samples"]), "boundary points sampled from a shape"),
    "n_boundary": _i(
        int(_L["min_boundary_nodes"]),
        int(_L["max_boundary_nodes"]),
        "fixed boundary nodes (rounded up to a multiple of 8)",
    ),
    "max_boundary": _i(
        int(_L["min_boundary_nodes"]),
        int(_L["max_boundary_nodes"]),
        "largest boundary nodes of the adaptive solve (rounded down to a multiple of 8)",
    ),
    "n_params": _i(0, 10_000, "number of shape parameters"),
    "n_params.circle": _i(2, 10_000, "number of shape parameters of a circular stroke"),
    "n_params.strategy": _i(1, 10_000, "shape parameters of a generated stroke"),
    # tolerances (the core's table where the core has one)
    "solver_tol": _r(
        float(_L["min_solver_tol"]), 1.0, "relative error of the mass matrices", open_high=True
    ),
    "tol.flow": _r(
        float(_L["min_flow_tol"]), float(_L["max_flow_tol"]), "accuracy of the boundary quadrature"
    ),
    "rtol": _r(1e-16, 1.0, "relative tolerance of the integrator"),
    "atol": _r(
        0.0,
        HUGE,
        "absolute tolerance of the integrator",
        open_low=True,
        note="pure relative control cannot resolve state entries that stay at 0, such as the "
        "impulse of a geometric run; use a tiny atol instead",
    ),
    "rtol.quadrature": _r(1e-15, 1e-2, "relative tolerance of an adaptive quadrature"),
    "tol.plan": _r(1e-14, 1e-4, "distance to the target a plan must reach"),
    "tol.rank": _r(
        0.0, 1.0, "relative singular-value threshold of the rank", open_low=True, open_high=True
    ),
    "max_steps": _i(1, 10**9, "most integrator steps"),
    # orders
    "order.solver_info": _i(0, 7, "derivative order whose solve is reported"),
    "order.curvature": _i(0, 1, "derivatives of the curvature"),
    "order.connection": _i(1, 7, "derivatives of the connection"),
    "order.chain_connection": _i(1, 2, "derivatives of a chain's connection"),
    "order.fourier": _i(1, 16, "Fourier harmonics of a designed stroke"),
    "order.expansion": _i(2, 3, "order of the small-stroke expansion"),
    "panels": _i(1, 10_000, "Gauss panels per period"),
    "nodes": _i(2, 200, "Gauss nodes per panel"),
    # optimisation and sampling
    "maxiter.optimize": _i(1, 100_000, "iterations of the gait optimiser"),
    "maxiter.plan": _i(1, 10_000, "iterations of the planner"),
    "n_starts": _i(1, 1000, "starts of the gait optimiser"),
    "margin.strategy": _r(
        0.0, 1.0, "fraction of the admissible set a draw keeps free", open_high=True
    ),
    "max_radius": _r(0.0, HUGE, "largest amplitude of a generated stroke", open_low=True),
    "max_harmonics": _i(1, 16, "most harmonics of a generated Fourier stroke"),
    "max_modes": _i(1, 64, "most modes of a generated radial shape"),
    "max_wavenumber": _i(0, int(_L["max_wavenumber"]), "largest wavenumber of a generated mode"),
    "margin": _r(
        0.0, 1.0, "fraction of the admissible set kept free", open_low=True, open_high=True
    ),
    "seed": _i(0, I63, "random seed"),
    "seed.scan": _i(0, 2**64 - 1, "seed of a state scan"),
    "n.scan": _i(1, I63, "states of a scan"),
    "chunk": _i(1, 10**7, "states per chunk of a scan"),
    "most_singular": _i(0, 10**6, "most singular states a scan keeps"),
    "quantile": _r(0.0, 1.0, "quantile of a scan statistic"),
    # figures
    "fps": _i(1, 100, "frames per second"),
    "frames": _i(1, 10_000, "frames of an animation"),
    "grid": _i(16, 256, "field grid points per side of an animation"),
    "n.field": _i(20, 400, "field grid points per side of a flow figure"),
    "reach": _r(1.2, 20.0, "extent of a flow figure in body radii"),
    "extent": _r(0.0, HUGE, "half-width of a map's slice", open_low=True),
    "n.map": _i(3, 401, "grid points per side of a map"),
    "outlines": _i(0, 1000, "body outlines drawn along a path"),
    # many bodies and chains
    "length": _r(TINY, HUGE, "a length (semi-axis, radius, link length)"),
    "angle": _r(-1e6, 1e6, "an angle in radians"),
    "aspect": _r(0.0, 1.0, "minor over major axis of a link", open_low=True),
    "separation": _r(0.0, HUGE, "gap between the tips of neighbouring links", open_low=True),
    "n_links": _i(2, 64, "links of a chain"),
    "margin.chain": _r(0.0, HUGE, "smallest gap allowed between two links"),
    "link_mass": _r(TINY, HUGE, "mass of one link"),
    # three dimensions (swimrs.spatial)
    "max_degree": _i(
        int(_L["min_degree_3d"]),
        int(_L["max_degree_3d"]),
        "largest multipole degree of the 3-D solve",
    ),
    "max_resolution": _i(
        int(_L["min_resolution_3d"]),
        int(_L["max_resolution_3d"]),
        "largest resolution N of the 3-D source solve (2N x (N + 1) nodes, N^2/4 sources)",
    ),
    "max_panels": _i(
        int(_L["min_panels"]),
        int(_L["max_panels"]),
        "most panels of the 3-D panel solve on a mesh (a dense N x N system)",
    ),
    "level.mesh": _i(0, 5, "times a geodesic mesh's faces are cut into four"),
    "l.spatial": _i(0, int(_L["max_mode_degree_3d"]), "degree l of a spherical-harmonic mode"),
    "n_modes.spatial": _i(1, int(_L["max_modes_3d"]), "modes of a near-spherical family"),
    "depth.spatial": _i(1, 2, "bracket depth of the 3-D swimmer (exact first derivatives)"),
    "ratio.prolate": _r(1.0, HUGE, "axis ratio of a prolate spheroid"),
    "n.surface": _i(4, 400, "surface grid points per direction of a 3-D figure"),
}


def _entry(key: str) -> Range:
    try:
        return RANGES[key]
    except KeyError:  # a programming error, never a user's
        raise KeyError(f"no range {key!r} in swimrs._ranges.RANGES") from None


def real(x: Any, key: str, name: str | None = None) -> float:
    """``x`` as a float in the range ``RANGES[key]``; messages call it ``name`` (default: the
    key up to its dot)."""
    r = _entry(key)
    label = name or key.split(".")[0]
    try:
        return _arrays.real(x, label, r.low, r.high, open_low=r.open_low, open_high=r.open_high)
    except _arrays.InputError as e:
        if r.note:
            raise _arrays.InputError(f"{e} ({r.note})") from None
        raise


def integer(x: Any, key: str, name: str | None = None) -> int:
    """``x`` as an int in the range ``RANGES[key]``."""
    r = _entry(key)
    label = name or key.split(".")[0]
    low = None if r.low is None else int(r.low)
    high = None if r.high is None else int(r.high)
    return _arrays.integer(x, label, low, high)


def scale(x: Any, key: str, zero: bool = False) -> float:
    """A positive physical scale in ``RANGES[key]`` (``[TINY, HUGE]``), or 0 with ``zero``."""
    r = _entry(key)
    low = TINY if r.low is None else float(r.low)
    high = HUGE if r.high is None else float(r.high)
    return _arrays.scale(x, key.split(".")[0], zero=zero, low=low, high=high)


def _show(x: float | int | None) -> str:
    if x is None:
        return "—"
    if isinstance(x, int) and x in (2**63 - 1, 2**64 - 1):
        return f"2^{x.bit_length()} − 1"
    if isinstance(x, int):
        return f"{x:,}".replace(",", " ") if abs(x) >= 10_000 else str(x)
    return f"{x:g}"


def markdown() -> str:
    """The table as the Markdown of ``docs/limits.md`` (a test compares the page with it)."""
    rows = [
        "| argument | range | type | what |",
        "|---|---|---|---|",
    ]
    for key, r in RANGES.items():
        left = "(" if r.open_low else "["
        right = ")" if r.open_high else "]"
        kind = "int" if r.integer else "float"
        rows.append(
            f"| `{key}` | {left}{_show(r.low)}, {_show(r.high)}{right} | {kind} | {r.what} |"
        )
    return "\n".join(rows) + "\n"
