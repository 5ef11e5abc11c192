"""The NumPy/SciPy code a user would write for the 3-D added mass of a near-spherical body:
exterior multipoles ``r^-(l+1) Y_lm`` fitted to the Neumann data by dense least squares
(``numpy.linalg.lstsq``) on a Gauss–Legendre x equispaced grid, with SciPy's spherical
harmonics (``scipy.special.sph_harm_y``, complex, with the Condon–Shortley phase: a convention
independent of swimrs' own real harmonics). A second, independent implementation of swimrs'
star-shaped solve, for the benchmark and the tests.
"""

from __future__ import annotations

import numpy as np
from scipy.special import sph_harm_y


def real_harmonics(lmax: int, th: np.ndarray, ph: np.ndarray):
    """Real orthonormal ``Y_lm`` (no Condon–Shortley phase) for ``l <= lmax`` and their
    ``theta``, ``phi`` derivatives: three arrays ``((lmax+1)^2, len(th))`` in swimrs' order
    ``l^2 + l + m``."""
    ls, ms = [], []
    for lv in range(lmax + 1):
        for mv in range(-lv, lv + 1):
            ls.append(lv)
            ms.append(mv)
    ls, ms = np.array(ls), np.array(ms)
    y, dy = sph_harm_y(ls[:, None], np.abs(ms)[:, None], th[None, :], ph[None, :], diff_n=1)
    sign = ((-1.0) ** np.abs(ms))[:, None] * np.where(ms == 0, 1.0, np.sqrt(2.0))[:, None]
    pick = (ms >= 0)[:, None]

    def part(z):
        return sign * np.where(pick, z.real, z.imag)

    return part(y), part(dy[..., 0]), part(dy[..., 1])


def star_radius(modes, eps, s, th, ph):
    """``r, r_theta, r_phi`` of ``r = 1 + eps sum s_j Y_j``."""
    lmax = max(lv for lv, _ in modes)
    y, yt, yp = real_harmonics(lmax, th, ph)
    idx = [lv * lv + lv + mv for lv, mv in modes]
    c = eps * np.asarray(s, float)
    return 1.0 + c @ y[idx], c @ yt[idx], c @ yp[idx]


def grid(lmax: int):
    nt = -(-3 * (lmax + 1) // 2) + 2
    x, w = np.polynomial.legendre.leggauss(nt)
    nph = 2 * nt
    th, ph = np.meshgrid(np.arccos(x), 2 * np.pi * np.arange(nph) / nph, indexing="ij")
    wt = np.outer(w, np.full(nph, 2 * np.pi / nph))
    return th.ravel(), ph.ravel(), wt.ravel()


def centre(modes, eps, s, n: int = 64):
    """Volume and centre of mass of the uniform solid, by a fine product grid."""
    x, w = np.polynomial.legendre.leggauss(n)
    th, ph = np.meshgrid(np.arccos(x), 2 * np.pi * np.arange(2 * n) / (2 * n), indexing="ij")
    wt = np.outer(w, np.full(2 * n, np.pi / n)).ravel()
    th, ph = th.ravel(), ph.ravel()
    r = star_radius(modes, eps, s, th, ph)[0]
    e = np.stack([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)], 1)
    v = np.sum(wt * r**3 / 3)
    return v, (wt * r**4 / 4) @ e / v


def added_mass(modes, eps, s, lmax: int, rho: float = 1.0, centre_at=None) -> np.ndarray:
    """The (6, 6) added mass about ``centre_at`` (default the centre of mass) at degree
    ``lmax``."""
    th, ph, w = grid(lmax)
    r, rt, rp = star_radius(modes, eps, s, th, ph)
    st, ct, sp, cp = np.sin(th), np.cos(th), np.sin(ph), np.cos(ph)
    er = np.stack([st * cp, st * sp, ct], 1)
    et = np.stack([ct * cp, ct * sp, -st], 1)
    ep = np.stack([-sp, cp, 0 * sp], 1)
    nvec = (r**2)[:, None] * er - (r * rt)[:, None] * et - (r * rp / st)[:, None] * ep
    x = r[:, None] * er
    c = centre(modes, eps, s)[1] if centre_at is None else np.asarray(centre_at, float)
    nn = np.linalg.norm(nvec, axis=1)
    y, yt, yp = real_harmonics(lmax, th, ph)
    lv = np.concatenate([np.full(2 * k + 1, k) for k in range(lmax + 1)])[:, None]
    dn = r ** (-(lv + 2)) * (-(lv + 1) * r**2 * y - r * rt * yt - r * (rp / st) * yp / st)
    val = r ** (-(lv + 1)) * y
    g = np.concatenate([nvec, np.cross(x - c, nvec)], 1)
    sw = np.sqrt(w / nn)
    coef, *_ = np.linalg.lstsq(dn.T * sw[:, None], g * sw[:, None], rcond=None)
    phi = val.T @ coef
    k = -rho * (phi * w[:, None]).T @ g
    return 0.5 * (k + k.T)


class Cached:
    """The same solve with the harmonics on the grid computed once per degree (what a user
    who calls it many times would write): the shape enters through ``r`` only. ``locked(s)``
    gives ``M_r`` (body + fluid) and ``N`` for the uniform body of mass ``mass`` at its centre
    of mass, with the shape data ``(eps Y_j e_r - dc/ds_j) . n``."""

    def __init__(self, modes, eps, lmax, mass=1.0, rho=1.0):
        self.modes, self.eps, self.lmax, self.mass, self.rho = modes, eps, lmax, mass, rho
        self.th, self.ph, self.w = grid(lmax)
        self.y, self.yt, self.yp = real_harmonics(lmax, self.th, self.ph)
        self.lv = np.concatenate([np.full(2 * k + 1, k) for k in range(lmax + 1)])[:, None]
        self.idx = [lv * lv + lv + mv for lv, mv in modes]
        st, ct, sp, cp = np.sin(self.th), np.cos(self.th), np.sin(self.ph), np.cos(self.ph)
        self.st = st
        self.er = np.stack([st * cp, st * sp, ct], 1)
        self.et = np.stack([ct * cp, ct * sp, -st], 1)
        self.ep = np.stack([-sp, cp, 0 * sp], 1)
        # a fine grid for the moments
        x, w = np.polynomial.legendre.leggauss(48)
        th, ph = np.meshgrid(np.arccos(x), np.pi * np.arange(96) / 48, indexing="ij")
        self.mw = np.outer(w, np.full(96, np.pi / 48)).ravel()
        th, ph = th.ravel(), ph.ravel()
        self.me = np.stack([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)], 1)
        self.my = real_harmonics(max(lv for lv, _ in modes), th, ph)[0][self.idx]

    def moments(self, s):
        c = self.eps * np.asarray(s, float)
        r = 1 + c @ self.my
        w, e = self.mw, self.me
        v = np.sum(w * r**3 / 3)
        cen = (w * r**4 / 4) @ e / v
        io = np.einsum("q,qi,qj->ij", w * r**5 / 5, e, e)
        inertia = (np.trace(io) * np.eye(3) - io) / v - (cen @ cen * np.eye(3) - np.outer(cen, cen))
        dv = (w * r**2 * self.eps * self.my).sum(1)
        dc = ((w * r**3 * self.eps * self.my) @ e - np.outer(dv, cen)) / v
        return v, cen, inertia, dc

    def locked(self, s):
        c = self.eps * np.asarray(s, float)
        r = 1 + c @ self.y[self.idx]
        rt, rp = c @ self.yt[self.idx], c @ self.yp[self.idx]
        nvec = (r**2)[:, None] * self.er - (r * rt)[:, None] * self.et
        nvec -= (r * rp / self.st)[:, None] * self.ep
        x = r[:, None] * self.er
        _, cen, inertia, dc = self.moments(s)
        nn = np.linalg.norm(nvec, axis=1)
        lv = self.lv
        dn = r ** (-(lv + 2)) * (
            -(lv + 1) * r**2 * self.y - r * rt * self.yt - r * (rp / self.st) * self.yp / self.st
        )
        val = r ** (-(lv + 1)) * self.y
        shape = self.eps * self.y[self.idx].T * (nvec * self.er).sum(1)[:, None] - nvec @ dc.T
        g = np.concatenate([nvec, np.cross(x - cen, nvec), shape], 1)
        sw = np.sqrt(self.w / nn)
        coef, *_ = np.linalg.lstsq(dn.T * sw[:, None], g * sw[:, None], rcond=None)
        k = -self.rho * ((val.T @ coef) * self.w[:, None]).T @ g
        k = 0.5 * (k + k.T)
        m = k[:6, :6].copy()
        m[:3, :3] += self.mass * np.eye(3)
        m[3:, 3:] += self.mass * inertia
        return m, k[:6, 6:]


def fibonacci(m: int):
    """``m`` Fibonacci points ``(u, v)`` of the parameter sphere."""
    t = np.arange(m) + 0.5
    return (np.pi * (1 + 5**0.5) * t) % (2 * np.pi), np.arccos(1 - 2 * t / m)


def sources_added_mass(points, n: int, rho: float = 1.0) -> np.ndarray:
    """The 6x6 added mass about the origin of the closed surface ``points(u, v) -> (k, 3)`` by
    fundamental solutions at resolution ``n``, the way a NumPy user would write it: FFT
    derivatives on the double Fourier sphere, ``n^2 / 4`` sources at Fibonacci points moved in
    by ``0.8 / kappa`` (``kappa`` the largest principal curvature, from the same FFTs),
    ``numpy.linalg.lstsq`` for the strengths."""
    nu = 2 * n
    u = np.pi * np.arange(nu) / n
    v = np.pi * np.arange(n + 1) / n
    uu, vv = np.meshgrid(u, v, indexing="ij")
    x = points(uu.ravel(), vv.ravel()).reshape(nu, n + 1, 3)
    d = np.concatenate([x, x[np.roll(np.arange(nu), -n), n - 1 : 0 : -1]], axis=1)
    f = np.fft.fft2(d, axes=(0, 1))
    k = np.fft.fftfreq(nu, 1 / nu)
    k[n] = 0

    def deriv(a: int, b: int) -> np.ndarray:
        mult = (1j * k[:, None, None]) ** a * (1j * k[None, :, None]) ** b
        return np.real(np.fft.ifft2(mult * f, axes=(0, 1)))

    xu, xv, xuu, xuv, xvv = deriv(1, 0), deriv(0, 1), deriv(2, 0), deriv(1, 1), deriv(0, 2)
    c = np.cross(xv, xu)[:, 1:n]
    nh = c / np.linalg.norm(c, axis=-1, keepdims=True)
    kk = np.arange(1, n, 2)
    w = (4 / n) * np.sin(np.outer(v[1:n], kk)) @ (1 / kk) * (np.pi / n)
    a = c * w[None, :, None]
    pts = x[:, 1:n]
    vol = np.sum(pts * a) / 3
    if vol < 0:
        a, nh = -a, -nh
    ee, ff, gg = (np.sum(p * q, -1)[:, 1:n] for p, q in ((xu, xu), (xu, xv), (xv, xv)))
    e2, f2, g2 = (np.sum(p[:, 1:n] * nh, -1) for p in (xuu, xuv, xvv))
    det = ee * gg - ff**2
    h = -(e2 * gg - 2 * f2 * ff + g2 * ee) / (2 * det)
    kap = np.max(h + np.sqrt(np.maximum(h * h - (e2 * g2 - f2**2) / det, 0)))
    # sources: the interpolant of the grid at the Fibonacci points (trigonometric, by FFT)
    fu, fv = fibonacci(n * n // 4)
    ph = np.exp(1j * (np.outer(fu, k)))
    pv = np.exp(1j * (np.outer(fv, k)))
    coef = f / (nu * nu)
    p0 = np.real(np.einsum("ma,mb,abc->mc", ph, pv, coef))
    pu = np.real(np.einsum("ma,mb,abc->mc", 1j * k * ph, pv, coef))
    pvv = np.real(np.einsum("ma,mb,abc->mc", ph, 1j * k * pv, coef))
    ns = np.cross(pvv, pu) * np.sign(vol)
    ys = p0 - 0.8 / kap * ns / np.linalg.norm(ns, axis=-1, keepdims=True)
    xs, aa = pts.reshape(-1, 3), a.reshape(-1, 3)
    da = np.linalg.norm(aa, axis=1)
    un = aa / da[:, None]
    r = xs[:, None, :] - ys[None, :, :]
    dist = np.linalg.norm(r, axis=2)
    kmat = -np.einsum("ijk,ik->ij", r, un) / dist**3
    g = np.concatenate([un, np.cross(xs, un)], axis=1)
    sw = np.sqrt(da)[:, None]
    q = np.linalg.lstsq(kmat * sw, g * sw, rcond=None)[0]
    phi = (1 / dist) @ q
    m = -rho * (phi * da[:, None]).T @ g
    return 0.5 * (m + m.T)


def _panel_kernels(x: np.ndarray, tri: np.ndarray):
    """Solid angles and single-layer integrals of the flat triangles ``tri`` (N, 3, 3) seen
    from the points ``x`` (k, 3): two (k, N) arrays (van Oosterom–Strackee; Wilton et al.)."""
    a, b, c = (tri[None, :, i, :] - x[:, None, :] for i in range(3))
    la, lb, lc = (np.linalg.norm(v, axis=-1) for v in (a, b, c))
    num = np.einsum("kni,kni->kn", a, np.cross(b, c))
    den = la * lb * lc + (a * b).sum(-1) * lc + (a * c).sum(-1) * lb + (b * c).sum(-1) * la
    omega = np.where(np.abs(num) <= 1e-14 * la * lb * lc, 0.0, -2 * np.arctan2(num, den))
    e = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n = e / np.linalg.norm(e, axis=-1, keepdims=True)
    h = np.einsum("kni,ni->kn", x[:, None, :] - tri[None, :, 0, :], n)
    ah = np.abs(h)
    single = np.zeros_like(h)
    for k in range(3):
        p, q = tri[:, k], tri[:, (k + 1) % 3]
        t = (q - p) / np.linalg.norm(q - p, axis=-1, keepdims=True)
        u = np.cross(t, n)
        px, qx = p[None] - x[:, None], q[None] - x[:, None]
        pp = np.einsum("kni,ni->kn", px, u)
        sm, sp = np.einsum("kni,ni->kn", px, t), np.einsum("kni,ni->kn", qx, t)
        rm, rp = np.linalg.norm(px, axis=-1), np.linalg.norm(qx, axis=-1)
        r02 = pp * pp + h * h
        with np.errstate(divide="ignore", invalid="ignore"):
            log = np.where(
                sp + sm >= 0, np.log((rp + sp) / (rm + sm)), np.log((rm - sm) / (rp - sp))
            )
            at = np.arctan(pp * sp / (r02 + ah * rp)) - np.arctan(pp * sm / (r02 + ah * rm))
        live = np.abs(pp) > 1e-14 * np.linalg.norm(q - p, axis=-1)[None]
        single += np.where(live, pp * log - ah * at, 0.0)
    return omega, single


def panel_form(tri: np.ndarray, rho: float = 1.0, chunk: int = 256) -> np.ndarray:
    """The constant-panel collocation form of ``swimrs``'s panel solve on the triangles
    ``tri`` (N, 3, 3): ``(I/2 - D) phi = -S g``, ``M = -rho sum phi g A``, in NumPy."""
    n = len(tri)
    c = tri.mean(axis=1)
    e = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area = 0.5 * np.linalg.norm(e, axis=-1)
    nn = e / (2 * area[:, None])
    g = np.hstack([nn, np.cross(c, nn)])
    k = np.empty((n, n))
    rhs = np.empty((n, 6))
    for i0 in range(0, n, chunk):
        omega, single = _panel_kernels(c[i0 : i0 + chunk], tri)
        rows = np.arange(i0, min(i0 + chunk, n))
        omega[rows - i0, rows] = 0.0
        k[i0 : i0 + chunk] = -omega / (4 * np.pi)
        rhs[i0 : i0 + chunk] = -(single / (4 * np.pi)) @ g
    k[np.arange(n), np.arange(n)] += 0.5
    phi = np.linalg.solve(k, rhs)
    return -rho * phi.T @ (g * area[:, None])


def refine(tri: np.ndarray) -> np.ndarray:
    """Each triangle cut into four by its edges' midpoints."""
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    ab, bc, ca = (a + b) / 2, (b + c) / 2, (c + a) / 2
    return np.concatenate(
        [np.stack(t, axis=1) for t in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))]
    )


def mesh_added_mass(tri: np.ndarray, levels: int, rho: float = 1.0) -> np.ndarray:
    """The panel forms on ``levels`` refinements and Richardson's extrapolant of the last
    three with the observed order (in the Frobenius norm about the centroid, lengths in units
    of ``sqrt(area / 4 pi)``, as swimrs measures it)."""
    e = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    length = np.sqrt(0.5 * np.linalg.norm(e, axis=-1).sum() / (4 * np.pi))
    v6 = np.einsum("ni,ni->n", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])) / 6
    centroid = (v6[:, None] * tri.sum(axis=1) / 4).sum(0) / v6.sum() / length
    t = tri / length
    forms = []
    for _ in range(levels):
        forms.append(panel_form(t, 1.0))
        t = refine(t)
    cx = np.array(
        [
            [0, -centroid[2], centroid[1]],
            [centroid[2], 0, -centroid[0]],
            [-centroid[1], centroid[0], 0],
        ]
    )
    y = np.eye(6)
    y[:3, 3:] = cx
    a, b, c = forms[-3:]
    p = np.log2(np.linalg.norm(y.T @ (b - a) @ y) / np.linalg.norm(y.T @ (c - b) @ y))
    m = c + (c - b) / (2**p - 1)
    scale = np.array([length] * 3 + [length**2] * 3)
    m = rho * length * np.outer(scale, scale) * m
    return (m + m.T) / 2
