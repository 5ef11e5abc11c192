"""Shape families: the paper's conformal family, the Mason–Burdick radial family [MB], static
curves.

Every family maps real shape parameters ``s`` (shape ``(n_params,)``) to a closed boundary in the
body frame and knows its admissible set; outside it, methods raise :class:`swimrs.ShapeError`
with the measured norm (conformal) or the minimum radius (radial).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _arrays, _core, _ranges
from ._display import short, summary_html

#: Largest number of complex coefficients ``m`` of the conformal family (the core's limit).
MAX_COEFFICIENTS = int(_core.LIMITS["max_coefficients"])
#: Largest wavenumber of a radial mode.
MAX_WAVENUMBER = int(_core.LIMITS["max_wavenumber"])
#: Largest number of points :meth:`Shape.boundary` returns.
MAX_BOUNDARY_POINTS = int(_core.LIMITS["max_samples"])


class Shape:
    """Common interface of the shape families (do not instantiate directly).

    Example
    -------
    >>> import swimrs
    >>> isinstance(swimrs.ConformalShape(1), swimrs.Shape)
    True
    >>> swimrs.RadialShape.mason_burdick(0.1).boundary([0, 0, 0], 4).round(12)
    array([ 1.+0.j,  0.+1.j, -1.+0.j, -0.-1.j])
    """

    _core: _core.Shape

    @property
    def n_params(self) -> int:
        """Number of real shape parameters ``n``."""
        return self._core.n_params

    def _s(self, s: Any) -> NDArray[np.float64]:
        if s is None and self.n_params == 0:
            return np.zeros(0)
        a, batched = _arrays.shape_params(s, self.n_params)
        if batched:
            raise _arrays.InputError(f"s must be one shape of shape ({self.n_params},)")
        return a

    def validate(self, s: ArrayLike) -> None:
        """Raise :class:`swimrs.ShapeError` unless ``s`` (shape ``(n,)``) is admissible."""
        self._core.validate(self._s(s))

    def is_admissible(self, s: ArrayLike) -> bool:
        """True when ``s`` lies in the admissible set (never raises for finite ``s``)."""
        try:
            self.validate(s)
        except _core.ShapeError:
            return False
        return True

    def boundary(self, s: ArrayLike | None = None, n: int = 256) -> NDArray[np.complex128]:
        """Boundary of the body at shape ``s``.

        Parameters
        ----------
        s : (n_params,) float array
            Shape parameters (omit for a static curve).
        n : int
            Number of points, equispaced in the family's boundary parameter (3 to 2**20).

        Returns
        -------
        (n,) complex array
            Boundary points ``x + iy`` in the body frame, counter-clockwise.
        """
        count = _ranges.integer(n, "n.curve")
        _arrays.check_output(2 * count, f"{count} boundary points")
        return self._core.boundary(self._s(s), count)

    def area(self, s: ArrayLike | None = None) -> float:
        """Area of the body at shape ``s``."""
        return self._core.area(self._s(s))

    def centroid(self, s: ArrayLike | None = None) -> complex:
        """Area centroid ``x + iy`` of the body region (see the family's notes)."""
        x, y = self._core.centroid(self._s(s))
        return complex(x, y)

    def _rows(self) -> list[tuple[str, Any]]:
        """``(name, value)`` pairs of the notebook summary (:meth:`_repr_html_`)."""
        return [("n_params", self.n_params)]

    def _repr_html_(self) -> str:
        """A summary table of the family for Jupyter."""
        return summary_html(type(self).__name__, [(k, short(v, 120)) for k, v in self._rows()])


class ConformalShape(Shape):
    r"""The paper's conformal family, eqs. (3.4), external_conformal_map and (deformation).

    :math:`\phi(z) = \lambda\, (z + \sum_{k=1}^m c_k z^{-k})` maps the outside of the unit
    disk onto the fluid, :math:`\chi(z) = \lambda\, (z + \sum_k c_k \bar z^k)` the disk onto
    the body. Real parameters :math:`s = (a_1, b_1, \dots, a_m, b_m)` with
    :math:`c_k = a_k + i b_k`; admissible while the T-norm
    :math:`\sup_\sigma |\sum_k k c_k e^{i k \sigma}| < 1` (the paper's set :math:`D`).

    Parameters
    ----------
    m : int
        Number of complex coefficients (1 to 64).
    normalize_area : bool
        ``False`` (default) is the paper's map, :math:`\lambda = 1`; the area is
        :math:`\pi (1 - \sum_k k |c_k|^2)`. ``True`` scales by
        :math:`\lambda = (1 - \sum_k k |c_k|^2)^{-1/2}` so the area stays :math:`\pi` and shape
        changes carry no net flux.

    Notes
    -----
    The centre of mass of the body (its mass carried from the uniform disk by ``chi``) is at the
    origin; :meth:`centroid` is the area centroid of :math:`\chi(D)`, which differs at
    :math:`O(|c|^2)`. To leading order in :math:`c`,

    .. math::

       |\chi(e^{i\sigma})| = 1 + \sum_k \bigl(a_k \cos (k+1)\sigma + b_k \sin (k+1)\sigma\bigr):

    the Mason–Burdick shape with amplitude :math:`\varepsilon` is
    :math:`a_1 = \varepsilon s_1,\ a_2 = \varepsilon s_2,\ b_2 = \varepsilon s_3` (the paper's
    :math:`2\varepsilon` is a slip).

    Example
    -------
    >>> import swimrs
    >>> shape = swimrs.ConformalShape(m=2)
    >>> shape.n_params
    4
    >>> round(shape.area([0.2, 0.0, 0.0, 0.0]), 6)  # pi (1 - sum k |c_k|^2)
    3.015929
    >>> shape.is_admissible([0.9, 0.0, 0.3, 0.0])
    False
    """

    def __init__(self, m: int, normalize_area: bool = False) -> None:
        self.m = _ranges.integer(m, "m")
        self.normalize_area = _arrays.boolean(normalize_area, "normalize_area")
        self._core = _core.Shape.conformal(self.m, self.normalize_area)

    def __reduce__(self) -> Any:
        return (ConformalShape, (self.m, self.normalize_area))

    def t_norm(self, s: ArrayLike) -> float:
        r"""The T-norm :math:`\sup_\sigma |\sum_k k c_k e^{i k \sigma}|` of ``s`` (admissible
        below 1)."""
        return self._core.t_norm(self._s(s))

    def coefficients(self, s: ArrayLike) -> NDArray[np.complex128]:
        """The complex coefficients :math:`c_k = a_k + i b_k`, shape ``(m,)``."""
        a = _arrays.finite(self._s(s), "shape parameter s")
        return np.asarray(a[0::2] + 1j * a[1::2], dtype=np.complex128)

    @staticmethod
    def from_mason_burdick(s: ArrayLike, eps: float) -> NDArray[np.float64]:
        """Conformal parameters ``(a_1, b_1, a_2, b_2)`` with the Mason–Burdick boundary of
        amplitude ``eps`` to first order: ``(eps s_1, 0, eps s_2, eps s_3)``; works on ``(3,)``
        or ``(k, 3)``."""
        a = _arrays.finite(_arrays.real_array(s, "s", (1, 2)), "s")
        if a.shape[-1] != 3:
            raise _arrays.InputError(f"s must have 3 entries per shape, got shape {a.shape}")
        e = _ranges.real(eps, "eps.conversion", "eps")
        out = np.zeros(a.shape[:-1] + (4,))
        out[..., 0] = e * a[..., 0]
        out[..., 2] = e * a[..., 1]
        out[..., 3] = e * a[..., 2]
        return out

    def _rows(self) -> list[tuple[str, Any]]:
        return [
            ("m", self.m),
            ("n_params", self.n_params),
            ("normalize_area", self.normalize_area),
            ("parameters", "(a_1, b_1, ..., a_m, b_m), c_k = a_k + i b_k"),
        ]

    def __repr__(self) -> str:
        return f"ConformalShape(m={self.m}, normalize_area={self.normalize_area})"


#: Modes a :class:`RadialShape`'s ``repr`` lists in full.
REPR_MODES = 8


class RadialShape(Shape):
    r"""Radial family :math:`r = F(\sigma, s) = 1 + \varepsilon \sum_j s_j f_j(\sigma)`
    (eq. (3.48), real_deformation).

    The body has uniform density in the current region and the body frame sits at its centre of
    mass, so :meth:`boundary` returns :math:`F e^{i\sigma} - x_\mathrm{cm}(s)`; :meth:`centroid`
    returns :math:`x_\mathrm{cm}(s)`, the centre in the family's own polar coordinates.
    Admissible while :math:`\min F > 0`.

    Parameters
    ----------
    modes : sequence of (str, int)
        One ``("cos", k)`` (``0 <= k <= 512``) or ``("sin", k)`` (``1 <= k <= 512``) per shape
        parameter.
    eps : float
        Amplitude scale, ``> 0``.

    Example
    -------
    >>> import swimrs
    >>> shape = swimrs.RadialShape.mason_burdick(eps=0.1)
    >>> shape.n_params, shape.modes
    (3, [('cos', 2), ('cos', 3), ('sin', 3)])
    >>> round(shape.min_radius([1.0, 1.0, 1.0]), 4)
    0.7689
    """

    def __init__(self, modes: Sequence[tuple[str, int]], eps: float) -> None:
        try:
            pairs = [(kind, k) for kind, k in modes]
        except (TypeError, ValueError) as e:
            raise _arrays.InputError(f"modes must be (kind, k) pairs: {e}") from None
        parsed = [(str(kind), _ranges.integer(k, "k", "mode wavenumber k")) for kind, k in pairs]
        self.modes = parsed
        self.eps = _ranges.scale(eps, "eps")
        self._core = _core.Shape.radial(self.modes, self.eps)

    def __reduce__(self) -> Any:
        return (RadialShape, (self.modes, self.eps))

    @classmethod
    def mason_burdick(cls, eps: float = 0.1) -> RadialShape:
        r"""The Mason–Burdick swimmer: modes :math:`(\cos 2\sigma, \cos 3\sigma, \sin 3\sigma)`."""
        return cls([("cos", 2), ("cos", 3), ("sin", 3)], eps)

    def min_radius(self, s: ArrayLike) -> float:
        r"""The smallest radius, :math:`\min_\sigma F(\sigma, s)` (admissible above 0)."""
        return self._core.min_radius(self._s(s))

    def _rows(self) -> list[tuple[str, Any]]:
        modes = ", ".join(f"{kind} {k}σ" for kind, k in self.modes)
        return [("modes", modes), ("eps", self.eps), ("n_params", self.n_params)]

    def __repr__(self) -> str:
        if len(self.modes) <= REPR_MODES:
            modes = repr(self.modes)
        else:  # a long family: its first modes and their number
            head = ", ".join(repr(m) for m in self.modes[:3])
            modes = f"[{head}, ... {len(self.modes)} modes]"
        return f"RadialShape(modes={modes}, eps={self.eps!r})"


class SwimrsWarning(UserWarning):
    """A result that is computed but deserves a look (for example samples that do not resolve a
    curve declared smooth).

    Example
    -------
    >>> import warnings, numpy as np, swimrs
    >>> t = 2 * np.pi * np.arange(16) / 16
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter('always')
    ...     _ = swimrs.CurveShape(np.sign(np.cos(t)) + 1j * np.sin(t))
    >>> w[0].category.__name__
    'SwimrsWarning'
    """


#: ``data_tail`` above which a smooth curve's samples are reported as under-resolved.
DATA_TAIL_WARN = 1e-6


def closed_samples(points: ArrayLike, name: str = "points") -> NDArray[np.complex128]:
    """Curve samples without a repeated closing point: ``linspace(0, 2 pi, n)`` with the endpoint
    repeats the first point; it is dropped with a :class:`SwimrsWarning`."""
    p = _arrays.points(points, name)
    if len(p) > 3:
        scale = float(np.abs(p).max())
        if abs(p[-1] - p[0]) <= 1e-12 * max(scale, 1e-300):
            warnings.warn(
                f"the last of the {len(p)} {name} repeats the first (a closed linspace with its "
                "endpoint?); it is dropped, the samples must be distinct",
                SwimrsWarning,
                stacklevel=3,
            )
            p = p[:-1]
    return p


class CurveShape(Shape):
    """A static closed curve (no shape parameters), given by samples.

    Without ``corners`` the samples are read as equispaced values of a smooth periodic
    parametrisation and the curve is their trigonometric interpolant, so the boundary integral
    solver converges spectrally. With ``corners`` the curve is made of arcs between the corner
    samples (straight for two points, cubic splines otherwise) and the solver's nodes are graded
    towards the corners (Kress's sigmoidal substitution), which restores fast convergence. Clockwise
    samples are reversed. As a swimmer's body the curve is recentred at its area centroid (the
    centre of mass of a uniform body).

    Parameters
    ----------
    points : (N,) complex array or (N, 2) float array
        Boundary samples (8 to 8192 for a smooth curve, 3 or more with corners). A repeated
        closing point is dropped with a :class:`SwimrsWarning`.
    corners : sequence of int, optional
        Indices of the samples that are corners.

    Warns
    -----
    SwimrsWarning
        When samples declared smooth do not resolve the curve (their trigonometric interpolation
        coefficients in the top half of the wavenumbers exceed ``1e-6`` of the largest,
        :attr:`data_tail`): the results are those of the interpolant, wiggles included — declare
        the corners or give more samples.

    Example
    -------
    >>> import numpy as np, swimrs
    >>> t = 2 * np.pi * np.arange(64) / 64
    >>> ellipse = swimrs.CurveShape(2 * np.cos(t) + 1j * np.sin(t))
    >>> round(ellipse.area(), 10) == round(2 * np.pi, 10)
    True
    >>> square = swimrs.CurveShape.polygon([1 - 1j, 1 + 1j, -1 + 1j, -1 - 1j])
    >>> square.corners
    [0, 1, 2, 3]
    """

    def __init__(self, points: ArrayLike, corners: Sequence[int] | None = None) -> None:
        self.points = closed_samples(points)
        if corners is None:
            self.corners: list[int] | None = None
        else:
            try:
                last = len(self.points) - 1
                self.corners = [_arrays.integer(c, "corner index", 0, last) for c in corners]
            except TypeError:
                raise _arrays.InputError(
                    f"corners must be a list of indices, got {corners!r}"
                ) from None
        self._core = _core.Shape.curve(self.points, True, self.corners)
        self._analytic: str | None = None
        if self.data_tail > DATA_TAIL_WARN:
            warnings.warn(
                f"the {len(self.points)} samples do not resolve the curve as a smooth one: its "
                f"trigonometric interpolation coefficients in the top half of the wavenumbers "
                f"reach {self.data_tail:.1e} of the largest (a corner, or too few points?); "
                "results are those of the interpolant — declare corners=... or use "
                "CurveShape.polygon",
                SwimrsWarning,
                stacklevel=2,
            )

    @classmethod
    def polygon(cls, vertices: Any) -> CurveShape:
        """The polygon with these vertices ((N,) complex or (N, 2) float, N >= 3, either
        orientation): straight edges, every vertex a corner."""
        v = closed_samples(vertices, "vertices")
        return cls(v, corners=range(len(v)))

    @classmethod
    def circle(cls, r: float, centre: complex | Sequence[float] = 0) -> CurveShape:
        """The circle of radius ``r`` about ``centre`` (complex, or ``(x, y)``).

        Exact: the curve is the trigonometric interpolant of 16 samples of
        ``centre + r e^{it}``, which is the circle itself (to rounding)."""
        return cls.ellipse(r, r, centre)

    @classmethod
    def ellipse(
        cls, a: float, b: float, centre: complex | Sequence[float] = 0, angle: float = 0.0
    ) -> CurveShape:
        """The ellipse of semi-axes ``a`` (along the direction ``angle``, in radians from the
        x-axis) and ``b`` about ``centre`` (complex, or ``(x, y)``).

        Exact: ``centre + e^{i angle} (a cos t + i b sin t)`` has bandwidth one, so the
        trigonometric interpolant of its 16 samples is the ellipse (to rounding), and the
        solver's nodes are equispaced in ``t`` (denser at the ends of the major axis).

        >>> import numpy as np, swimrs
        >>> e = swimrs.CurveShape.ellipse(2.0, 0.5, centre=(1, -1), angle=np.pi / 6)
        >>> bool(abs(e.area() - np.pi) < 1e-13)
        True
        """
        a = _ranges.real(a, "length", "a")
        b = _ranges.real(b, "length", "b")
        phi = _ranges.real(angle, "angle")
        c = _arrays.point(centre, "centre")
        t = 2 * np.pi * np.arange(16) / 16
        pts = c + np.exp(1j * phi) * (a * np.cos(t) + 1j * b * np.sin(t))
        shape = cls(pts)
        shape._analytic = f"ellipse(a={a!r}, b={b!r}, centre={c!r}, angle={phi!r})"
        if a == b:
            shape._analytic = f"circle(r={a!r}, centre={c!r})"
        return shape

    @property
    def data_tail(self) -> float:
        """How well the samples of a smooth curve resolve it: the largest trigonometric
        interpolation coefficient in the top half of the wavenumbers over the largest one (about
        1e-16 for smooth, well-sampled data; 0 with corners)."""
        return self._core.data_tail

    def __reduce__(self) -> Any:
        return (CurveShape, (self.points, self.corners))

    def _rows(self) -> list[tuple[str, Any]]:
        return [
            ("points", len(self.points)),
            ("corners", "none (smooth)" if self.corners is None else len(self.corners)),
            ("area", self.area()),
            ("data_tail", self.data_tail),
        ]

    def __repr__(self) -> str:
        if self._analytic is not None:
            return f"CurveShape.{self._analytic}"
        c = "" if self.corners is None else f", {len(self.corners)} corners"
        return f"CurveShape(<{len(self.points)} points{c}>)"
