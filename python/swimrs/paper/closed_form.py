r"""The paper's closed-form small-:math:`\varepsilon` model, derived symbolically and evaluated
in Rust.

Zoppello & Cardin print the control system of the Mason–Burdick swimmer (eqs. (4.8), control_eq,
control_eq2 for :math:`p^* = 0`; control_eq_p, control_eq_p2 for :math:`p^* \ne 0`) with
:math:`\mu = 2\pi\rho / (M + \pi\rho)`. :class:`ClosedFormModel` builds the same system from
what the paper's equations of motion (Ham_reconstr) imply for the radial family
:math:`r = 1 + \varepsilon \sum_j s_j f_j(\sigma)` (modes of wavenumber :math:`\ge 2`), body
frame at the centre of mass:

- :math:`M_r(s) = \mathrm{diag}(M + \pi\rho, M + \pi\rho, M/2) + \varepsilon M_1(s)
  + O(\varepsilon^2)`,
- :math:`N(s) = \varepsilon^2 N_2(s) + O(\varepsilon^3)` and
  :math:`A = M_r^{-1} N = \varepsilon^2 M_r(0)^{-1} N_2(s) + O(\varepsilon^3)`,

by a perturbation expansion of the exterior Neumann problem about the unit circle, done exactly
in sympy with Laurent polynomials in :math:`z = e^{i\sigma}` (:func:`derive`). For the
Mason–Burdick modes :math:`(\cos 2\sigma, \cos 3\sigma, \sin 3\sigma)` the result is

.. math::

   N_2 = \pi\rho \begin{pmatrix} -2 s_2 & 0 & 0 \\ -2 s_3 & 0 & 0 \\ 0 & -s_3 & s_2
   \end{pmatrix},

so the body velocity :math:`\xi = -A \dot s` is
:math:`\varepsilon^2 \bigl(\mu s_2 \dot s_1,\ \mu s_3 \dot s_1,\ (2\pi\rho / M)(s_3 \dot s_2 -
s_2 \dot s_3)\bigr)`.

Differences from the printed fields (``printed=True`` keeps them exactly as printed):

1. Translation rows. Printed :math:`-(1-\mu) s_2, -(1-\mu) s_3` for :math:`u_1`,
   :math:`-s_1` (x) for :math:`u_2` and :math:`-s_1` (y) for :math:`u_3`; derived
   :math:`\mu s_2, \mu s_3` and :math:`0, 0`. The difference is exactly
   :math:`-\varepsilon^2\, \partial x_\mathrm{cm} / \partial s_j` with
   :math:`x_\mathrm{cm} = \varepsilon^2 (s_1 s_2 + i s_1 s_3)` the centre of mass in the polar
   coordinates of the family: the printed translations are those of the centre of the
   reference circle, not of the centre of mass the paper says it uses. In vacuum
   (:math:`\rho = 0`) the printed fields move the centre of mass, which momentum conservation
   forbids. Both are related by the gauge change of eq. (2.19), gauge_equations, so closed
   strokes give the same net motion to leading order.
2. Rotation rows agree: :math:`\pm (2\pi\rho / M)\, s_3, s_2`.
3. Impulse rows as printed contradict Ham_reconstr: in :math:`g_1` the :math:`p_3` row should
   be :math:`-(1-\mu)(s_3 p_1 - s_2 p_2)` (printed :math:`+`), in :math:`g_3`
   :math:`-s_1 p_1` (printed :math:`-s_1 p_2`), and in the drift the :math:`p_2` row should be
   :math:`-(M^{-1} p)_3\, p_1` (printed :math:`+`).
4. :math:`\varepsilon^2` also multiplies the shape rows in the printed fields
   (:math:`\dot s_i = \varepsilon^2 u_i`); read literally the body would move at O(1) per unit
   shape rate. The printed model is simulated with :math:`\dot s = u`, the only reading
   consistent with the paper's :math:`\varepsilon^2` scaling.
5. The paper's map from :math:`s` to the conformal coefficients
   (:math:`a_1 = 2 \varepsilon s_1`, ...) has a factor 2 too many:
   :math:`|\chi|^2 = 1 + 2 \sum_k \bigl(a_k \cos (k+1)\sigma + b_k \sin (k+1)\sigma\bigr) + \dots`.

Example
-------
>>> import numpy as np
>>> from swimrs import gaits, paper
>>> cf = paper.ClosedFormModel(mass=1.0, fluid_density=1.0, eps=0.1)
>>> cf.connection(np.zeros(3)).shape
(3, 3)
>>> tr = cf.simulate(gaits.Circle((0, 1), 1.0, 2 * np.pi, 3), 2 * np.pi)
>>> bool(tr.net_motion()[0][0] < 0)
True
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np
import sympy as sp
from numpy.typing import NDArray

from .. import _arrays, _core, _ranges
from ..control.symbolic import SymbolicSystem
from ..model import Model, impulse_free
from ..shapes import RadialShape

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "ClosedFormModel",
    "MASON_BURDICK",
    "printed_fields",
    "derive",
]

MASON_BURDICK = (("cos", 2), ("cos", 3), ("sin", 3))

z = sp.Symbol("z")
M, rho, eps = sp.symbols("M rho epsilon", positive=True)


# --- Laurent polynomials in z = e^{i sigma}, as {power: coefficient} ---------------------------
def _coeffs(expr: sp.Expr) -> dict[int, sp.Expr]:
    out: dict[int, sp.Expr] = {}
    for term in sp.Add.make_args(sp.expand(expr)):
        power, coef = 0, sp.Integer(1)
        for f in sp.Mul.make_args(term):
            base, ex = f.as_base_exp()
            if base == z:
                power += int(ex)
            else:
                coef *= f
        out[power] = out.get(power, 0) + coef
    return {k: v for k, v in out.items() if sp.simplify(v) != 0}


def _poly(c: dict[int, sp.Expr]) -> sp.Expr:
    return sp.Add(*[v * z**k for k, v in c.items()])


def _dsigma(expr: sp.Expr) -> sp.Expr:
    return _poly({n: sp.I * n * v for n, v in _coeffs(expr).items()})


def _integral(expr: sp.Expr) -> sp.Expr:
    """``int_0^{2 pi} expr dsigma``."""
    return 2 * sp.pi * _coeffs(expr).get(0, 0)


def _re(expr: sp.Expr) -> sp.Expr:
    c = _coeffs(expr)
    out: dict[int, sp.Expr] = {}
    for n, v in c.items():
        out[n] = out.get(n, 0) + v / 2
        out[-n] = out.get(-n, 0) + sp.conjugate(v) / 2
    return _poly(out)


def _potential(data: sp.Expr) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Decaying harmonic ``psi`` with ``d psi / dr = data`` on ``r = 1`` (``n = 0`` dropped):
    ``psi``, ``d^2 psi / dr^2`` and ``d psi / d sigma`` on ``r = 1``."""
    c = _coeffs(data)
    psi = {n: -v / abs(n) for n, v in c.items() if n != 0}
    prr = {n: -(abs(n) + 1) * v for n, v in c.items() if n != 0}
    return _poly(psi), _poly(prr), _dsigma(_poly(psi))


def _mode(kind: str, k: int) -> sp.Expr:
    return (z**k + z**-k) / 2 if kind == "cos" else (z**k - z**-k) / (2 * sp.I)


@lru_cache(maxsize=8)
def derive(
    modes: tuple[tuple[str, int], ...] = MASON_BURDICK,
) -> tuple[tuple[sp.Symbol, ...], sp.Matrix, sp.Matrix]:
    """Leading-order mass matrix and coupling of the radial family with these modes.

    Returns
    -------
    s : tuple of sympy symbols
    M1 : sympy 3x3 matrix
        First-order fluid ``M_r``: ``M_r = diag(M + pi rho, M + pi rho, M/2) + eps M1``.
    N2 : sympy 3xn matrix
        ``N = eps^2 N2 + O(eps^3)``.

    Example
    -------
    >>> from swimrs import paper
    >>> s, M1, N2 = paper.derive()  # the Mason-Burdick modes (cached)
    >>> len(s), M1.shape, N2.shape
    (3, (3, 3), (3, 3))
    """
    if any(k < 2 for _, k in modes):
        raise _arrays.InputError("the closed form is derived for modes of wavenumber >= 2")
    s = sp.symbols(f"s1:{len(modes) + 1}", real=True)
    fj = [_mode(kind, k) for kind, k in modes]
    f = sp.Add(*[si * fi for si, fi in zip(s, fj, strict=True)])
    df = _dsigma(f)
    cos1, sin1 = (z + 1 / z) / 2, (z - 1 / z) / (2 * sp.I)
    # (V.n) ds / dsigma = zeroth + eps * first for x and y translation
    flux_rigid = [(cos1, f * cos1 + df * sin1), (sin1, f * sin1 - df * cos1)]
    # centre of mass x_cm = eps^2 X2 (modes k >= 2 have no first-order shift)
    x2 = _integral(f**2 * z) / sp.pi
    m1 = sp.zeros(3, 3)
    for a, psi0 in enumerate([-cos1, -sin1]):
        dr0, drr0, ds0 = -psi0, 2 * psi0, _dsigma(psi0)
        a0, a1 = flux_rigid[a]
        psi1 = _potential(a1 - (f * drr0 + f * dr0 - df * ds0))[0]
        for b, (b0, b1) in enumerate(flux_rigid):
            m1[a, b] = -rho * _integral(psi0 * b1 + (f * dr0 + psi1) * b0)
    n2 = sp.zeros(3, len(modes))
    for j, fjj in enumerate(fj):
        psi1, prr1, psig1 = _potential(fjj)
        shift = -_re(sp.conjugate(sp.diff(x2, s[j])) * z)
        psi2 = _potential(shift - f * prr1 + df * psig1)[0]
        trace2 = f * fjj + psi2
        for a, (a0, a1) in enumerate(flux_rigid):
            n2[a, j] = -rho * _integral(psi1 * a1 + trace2 * a0)
        n2[2, j] = rho * _integral(psi1 * df)
    return s, m1.applyfunc(sp.simplify), n2.applyfunc(sp.simplify)


def _mu() -> sp.Expr:
    return 2 * sp.pi * rho / (M + sp.pi * rho)


def printed_fields() -> tuple[sp.Matrix, list[sp.Matrix]]:
    """The Mason–Burdick fields exactly as printed in control_eq_p (body frame): drift ``f`` and
    ``g_1, g_2, g_3`` over ``(d1*', d2*', theta', p1', p2', p3', s1', s2', s3')``, with the
    printed ``eps^2`` on every row of ``g_i`` and ``Minv_p`` standing for :math:`M_r^{-1} p`.

    Example
    -------
    >>> from swimrs import paper
    >>> f, g = paper.printed_fields()
    >>> f.shape, len(g)
    ((9, 1), 3)
    """
    s1, s2, s3 = sp.symbols("s1:4", real=True)
    p1, p2, p3 = sp.symbols("p1:4", real=True)
    v1, v2, v3 = sp.symbols("Minv_p1:4", real=True)
    mu, k = _mu(), 2 * sp.pi * rho / M
    f = sp.Matrix([v1, v2, v3, v3 * p2, v3 * p1, v2 * p1 - v1 * p2, 0, 0, 0])
    g1 = sp.Matrix(
        [-(1 - mu) * s2, -(1 - mu) * s3, 0, 0, 0, -(1 - mu) * (s3 * p1 + s2 * p2), 1, 0, 0]
    )
    g2 = sp.Matrix([-s1, 0, k * s3, k * s3 * p2, -k * s3 * p1, s1 * p2, 0, 1, 0])
    g3 = sp.Matrix([0, -s1, -k * s2, -k * s2 * p2, k * s2 * p1, -s1 * p2, 0, 0, 1])
    return f, [eps**2 * g for g in (g1, g2, g3)]


#: ``impulse=`` of the control form, by whether the impulse is in the state.
IMPULSE_NAMES = {False: "zero", True: "free"}


class ClosedFormModel(Model):
    """The paper's closed-form small-eps model, simulated through the same API as
    :class:`swimrs.Swimmer` (see the module notes for every difference from the printed fields).

    Parameters
    ----------
    mass : float
        Body mass ``M``, between ``1e-100`` and ``1e100``.
    fluid_density : float
        ``rho``: 0, or between ``1e-100`` and ``1e100``.
    eps : float
        Amplitude scale of the radial family, between ``1e-100`` and ``1e100``.
    modes : sequence of (str, int)
        Radial modes, wavenumbers >= 2 (default Mason–Burdick). The printed fields exist for the
        Mason–Burdick modes only.
    printed : bool
        ``False`` (default): derived from the equations of motion. ``True``: the vector fields as
        printed in the paper.

    Example
    -------
    >>> import numpy as np
    >>> from swimrs import gaits, paper
    >>> cf = paper.ClosedFormModel(mass=1.0, fluid_density=1.0, eps=0.1)
    >>> cf.n_params, cf.connection(np.zeros(3)).shape
    (3, (3, 3))
    >>> tr = cf.simulate(gaits.Circle((0, 1), 1.0, 2 * np.pi, 3), 2 * np.pi)
    >>> bool(tr.net_motion()[0][0] < 0)
    True
    """

    label = "the closed-form model"

    def __init__(
        self,
        mass: float = 1.0,
        fluid_density: float = 1.0,
        eps: float = 0.1,
        modes: Sequence[tuple[str, int]] = MASON_BURDICK,
        printed: bool = False,
    ) -> None:
        self.mass = _ranges.scale(mass, "mass")
        self.fluid_density = _ranges.scale(fluid_density, "fluid_density", zero=True)
        self.eps = _ranges.scale(eps, "eps")
        try:
            mode_list = list(modes)
        except TypeError:
            raise _arrays.InputError(
                f"modes must be a sequence of (kind, k) pairs, got {_arrays.describe(modes)}"
            ) from None
        self.shape = RadialShape(mode_list, self.eps)
        self.modes = tuple((str(k), int(w)) for k, w in self.shape.modes)
        self.printed = _arrays.boolean(printed, "printed")
        if self.printed and self.modes != MASON_BURDICK:
            raise _arrays.InputError("printed=True exists for the Mason-Burdick modes only")
        self.n_params = len(self.modes)
        sym, m1, n2 = derive(self.modes)
        subs = {M: self.mass, rho: self.fluid_density}
        n = self.n_params
        m0 = np.diag([self.mass + np.pi * self.fluid_density] * 2 + [self.mass / 2])
        m1_l = (
            np.array(
                [
                    [
                        [float(sp.diff(m1[i, j], sym[q]).subs(subs)) for j in range(3)]
                        for i in range(3)
                    ]
                    for q in range(n)
                ]
            )
            * self.eps
        )
        c = np.array(
            [
                [[float(sp.diff(n2[i, j], sym[q]).subs(subs)) for q in range(n)] for j in range(n)]
                for i in range(3)
            ]
        )
        c = np.einsum("ik,kjl->ijl", np.linalg.inv(m0), c) * self.eps**2
        self._m0, self._m1, self._c = m0, m1_l, c
        self._core = _core.ClosedForm(
            m0.ravel(),
            m1_l.reshape(-1),
            c.reshape(-1),
            self.shape._core,
            (self.eps, self.mass, self.fluid_density) if self.printed else None,
        )

    def mass_matrix(self, s: ArrayLike) -> NDArray[np.float64]:
        r"""The mass matrix :math:`M_r(s)` to first order in :math:`\varepsilon`, (3, 3)."""
        a = self._s(s)
        return np.asarray(self._m0 + np.einsum("l,lij->ij", a, self._m1), dtype=np.float64)

    def _s(self, s: Any) -> NDArray[np.float64]:
        """One shape ``(n,)``, finite and within ``+-1e100`` (the closed form is a polynomial of
        degree two at most, with no admissible set of its own to check: the bound keeps it
        finite)."""
        return _arrays.bounded(self.shape._s(s), "shape parameter s")

    def connection(self, s: ArrayLike) -> NDArray[np.float64]:
        r"""The derived leading-order connection :math:`A(s)` (3, n), with
        :math:`\xi = M_r^{-1} p - A \dot s`."""
        return np.asarray(self._core.connection(self._s(s)), dtype=np.float64)

    def connection_sympy(self) -> sp.Matrix:
        r"""The connection :math:`A(s) = \varepsilon^2 M_r(0)^{-1} N_2(s)` as a sympy matrix in
        ``s``, ``M``, ``rho``, ``eps``."""
        _, _, n2 = derive(self.modes)
        m0 = sp.diag(M + sp.pi * rho, M + sp.pi * rho, M / 2)
        return (eps**2 * m0.inv() * n2).applyfunc(sp.simplify)

    def curvature(self, s: ArrayLike) -> NDArray[np.float64]:
        r"""Curvature ``F[c, i, j]`` (3, n, n) of the derived connection,
        :math:`F_{ij} = \partial_i A_j - \partial_j A_i - [A_i, A_j]`, with the conventions of
        :meth:`swimrs.Swimmer.curvature`."""
        a = self._s(s)
        conn = np.einsum("ijl,l->ij", self._c, a)
        da = self._c  # d_l A[:, j] = C[:, j, l]
        f = np.transpose(da, (0, 2, 1)) - da  # F[c, i, j] = C[c, j, i] - C[c, i, j]
        v1, v2, w = conn
        br = np.zeros_like(f)
        br[0] = -np.outer(w, v2) + np.outer(v2, w)
        br[1] = np.outer(w, v1) - np.outer(v1, w)
        return np.asarray(f - br, dtype=np.float64)

    def curvature_sympy(self) -> list[sp.Matrix]:
        """The curvature of :meth:`connection_sympy` as three sympy n x n matrices."""
        a = self.connection_sympy()
        s = derive(self.modes)[0]
        n = self.n_params
        out = [sp.zeros(n, n) for _ in range(3)]
        for i in range(n):
            for j in range(n):
                x, y = a[:, i], a[:, j]
                br = [-x[2] * y[1] + y[2] * x[1], x[2] * y[0] - y[2] * x[0], 0]
                for c in range(3):
                    out[c][i, j] = sp.simplify(
                        sp.diff(a[c, j], s[i]) - sp.diff(a[c, i], s[j]) - br[c]
                    )
        return out

    def control_system(self, impulse: str = "free", symbolic: bool = False) -> SymbolicSystem:
        r"""The model as a :class:`swimrs.control.SymbolicSystem` (eqs. (4.9), control_eq2 /
        control_eq_p2: spatial-frame translations, state ``(d1, d2, theta, [p,] s)``).

        Derived (default): drift :math:`\xi = M_r(s)^{-1} p` and ``g_i`` from ``xi = -A_i`` through
        Ham_reconstr. ``printed=True``: the printed rows (translation rows rotated by
        ``R(theta)``), with ``s' = u`` as in :meth:`simulate`. ``symbolic=True`` keeps ``M``,
        ``rho``, ``eps`` as symbols (for exact brackets; not compilable).
        """
        free = impulse_free(impulse)
        key = (free, bool(_arrays.boolean(symbolic, "symbolic")))
        cache = self.__dict__.setdefault("_control_cache", {})
        if key not in cache:
            cache[key] = self._control_system(*key)
        out: SymbolicSystem = cache[key]
        return out

    def _control_system(self, free: bool, symbolic: bool) -> Any:
        s = list(derive(self.modes)[0])
        th = sp.Symbol("theta", real=True)
        d = list(sp.symbols("d1:3", real=True))
        p = list(sp.symbols("p1:4", real=True)) if free else [sp.Integer(0)] * 3
        _, m1, _ = derive(self.modes)
        mr = sp.diag(M + sp.pi * rho, M + sp.pi * rho, M / 2) + eps * m1
        v = mr.inv() * sp.Matrix(p) if free else sp.zeros(3, 1)
        c, sn = sp.cos(th), sp.sin(th)
        n = self.n_params

        def rows(xi: Any) -> list[Any]:
            out = [c * xi[0] - sn * xi[1], sn * xi[0] + c * xi[1], xi[2]]
            if free:
                out += [xi[2] * p[1], -xi[2] * p[0], xi[1] * p[0] - xi[0] * p[1]]
            return out

        if self.printed:
            fb, gb = printed_fields()
            minv = dict(zip(sp.symbols("Minv_p1:4", real=True), list(v), strict=True))
            zero_p = {} if free else dict(zip(sp.symbols("p1:4", real=True), [0] * 3, strict=True))
            drift = rows(fb.subs(minv)[:3])[:3] + list(fb.subs(minv)[3:6]) + [0] * n
            controls = []
            for i, g in enumerate(gb):
                g = g.subs(zero_p)
                body = rows(g[:3])[:3] + (list(g[3:6]) if free else [])
                controls.append(body + [int(j == i) for j in range(n)])
        else:
            a = self.connection_sympy()
            drift = rows(v) + [0] * n
            controls = [rows(-a[:, i]) + [int(j == i) for j in range(n)] for i in range(n)]
        states = d + [th] + (p if free else []) + s
        subs = {} if symbolic else {M: self.mass, rho: self.fluid_density, eps: self.eps}

        def num(f: Any) -> sp.Matrix:
            return sp.Matrix(f).subs(subs).applyfunc(sp.expand)

        return SymbolicSystem(
            states,
            [num(g) for g in controls],
            drift=num(drift) if free else None,
            shape=None if symbolic else self.shape,
            shape_offset=6 if free else 3,
            parameters=(M, rho, eps) if symbolic else (),
        )

    def __reduce__(self) -> Any:
        return (
            ClosedFormModel,
            (self.mass, self.fluid_density, self.eps, self.modes, self.printed),
        )

    def shape_metric(
        self, s: ArrayLike, order: int = 0, progress: bool | None = None
    ) -> NDArray[np.float64] | tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Not available: the paper's closed form gives ``M_r`` and ``N`` (the connection) but
        not the shape block ``M_d`` the metric needs; use :class:`swimrs.Swimmer`."""
        raise self._no_boundary("the shape metric (the paper's closed form has no shape block M_d)")

    def control_core(self, free: bool) -> tuple[_core.ControlSystem, bool]:
        """The compiled :meth:`control_system` (see :class:`swimrs.model.Model`); the printed
        impulse rows are not those of Ham_reconstr, so nothing is known conserved for them."""
        free_ = bool(_arrays.boolean(free, "free"))
        return self.control_system(IMPULSE_NAMES[free_]).core(), not self.printed

    def __repr__(self) -> str:
        return (
            f"ClosedFormModel(mass={self.mass}, fluid_density={self.fluid_density}, "
            f"eps={self.eps}, printed={self.printed})"
        )
