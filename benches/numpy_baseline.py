"""NumPy baselines: the mass matrices as a careful NumPy user would compute them.

Vectorised over the batch (in chunks, to bound memory), FFT for the conformal family, a batched
Nyström boundary integral solve (Kress quadrature, ``numpy.linalg.solve``) for the radial family.
They compute the same quantities as swimrs — the benchmark checks that they agree.
"""

from __future__ import annotations

import numpy as np


def conformal_mass(s: np.ndarray, mass: float, rho: float, chunk: int = 10_000) -> np.ndarray:
    """Full mass matrices ``(k, 3+2m, 3+2m)`` of the conformal family (paper's body model)."""
    k_all, n = s.shape
    m = n // 2
    big_n = 1 << int(np.ceil(np.log2(2 * (m + 1) + 2)))  # no aliasing: |freq| <= m + 1
    sig = 2 * np.pi * np.arange(big_n) / big_n
    z = np.exp(1j * sig)
    kk = np.arange(1, m + 1)
    zmk = z[None, :] ** (-kk[:, None])  # (m, N): z^-k
    fine = np.exp(1j * np.outer(kk, 2 * np.pi * np.arange(64 * (m + 1)) / (64 * (m + 1))))
    out = np.empty((k_all, 3 + n, 3 + n))
    for a in range(0, k_all, chunk):
        c = s[a : a + chunk, 0::2] + 1j * s[a : a + chunk, 1::2]  # (k, m)
        t_norm = np.abs((c * kk) @ fine).max(axis=1)
        if np.any(t_norm >= 1):
            raise ValueError("inadmissible shape")
        p = z + c @ zmk  # (k, N)
        q = z - (c * kk) @ zmk  # z phi'
        v = np.empty((len(c), 3 + n, big_n), complex)
        v[:, 0] = 1
        v[:, 1] = 1j
        v[:, 2] = 1j * p
        v[:, 3::2] = zmk
        v[:, 4::2] = 1j * zmk
        g = np.real(np.conj(v) * q[:, None, :])
        gn = np.fft.rfft(g, axis=-1)[..., 1 : big_n // 2] / big_n
        w = 4 * np.pi * rho / np.arange(1, big_n // 2)
        kf = np.einsum("kin,kjn,n->kij", gn, np.conj(gn), w).real
        rho0 = mass / np.pi
        kf[:, 0, 0] += mass
        kf[:, 1, 1] += mass
        kf[:, 2, 2] += rho0 * (np.pi / 2 + np.pi * np.sum(np.abs(c) ** 2 / (kk + 1), axis=1))
        b = np.repeat(rho0 * np.pi / (kk + 1), 2)
        kf[:, 3:, 3:] += np.diag(b)
        out[a : a + chunk] = kf
    return out


def _kress_weights(n: int) -> np.ndarray:
    h = n // 2
    t = 2 * np.pi * np.arange(n) / n
    mm = np.arange(1, h)
    return -(2 * np.pi / h) * (np.cos(np.outer(t, mm)) / mm).sum(axis=1) - np.pi / h**2 * np.cos(
        h * t
    )


def radial_mass(
    s: np.ndarray, modes, eps: float, mass: float, rho: float, n: int = 128, chunk: int = 256
) -> np.ndarray:
    """Full mass matrices of a radial family by a batched Nyström solve (drop-monopole policy)."""
    k_all, npar = s.shape
    t = 2 * np.pi * np.arange(n) / n
    w = 2 * np.pi / n
    kind = np.array([1.0 if m[0] == "cos" else 0.0 for m in modes])
    wav = np.array([m[1] for m in modes], dtype=float)
    f = np.where(kind[:, None] == 1, np.cos(np.outer(wav, t)), np.sin(np.outer(wav, t)))
    f1 = np.where(
        kind[:, None] == 1,
        -wav[:, None] * np.sin(np.outer(wav, t)),
        wav[:, None] * np.cos(np.outer(wav, t)),
    )
    f2 = -(wav[:, None] ** 2) * f
    e = np.exp(1j * t)
    r = _kress_weights(n)
    ii, jj = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    rw = r[(ii - jj) % n]
    off = ii != jj
    sin2 = np.where(off, 4 * np.sin(np.pi * (ii - jj) / n) ** 2, 1.0)
    out = np.empty((k_all, 3 + npar, 3 + npar))
    for a in range(0, k_all, chunk):
        sc = s[a : a + chunk]
        kb = len(sc)
        big_f = 1 + eps * sc @ f
        df = eps * sc @ f1
        ddf = eps * sc @ f2
        area = 0.5 * w * np.sum(big_f**2, axis=1)
        xcm = w * np.sum(big_f**3 / 3 * e, axis=1) / area
        darea = w * eps * np.einsum("kj,qj->kq", big_f, f)
        dmom = w * eps * np.einsum("kj,qj->kq", big_f**2 * e, f)
        dxcm = (dmom - xcm[:, None] * darea) / area[:, None]
        x = big_f * e - xcm[:, None]
        dx = e * (df + 1j * big_f)
        ddx = e * (ddf - big_f + 2j * df)
        speed = np.abs(dx)
        nrm = -1j * dx / speed
        vel = np.empty((kb, 3 + npar, n), complex)
        vel[:, 0], vel[:, 1], vel[:, 2] = 1, 1j, 1j * x
        vel[:, 3:] = eps * f[None] * e - dxcm[:, :, None]
        g = np.real(np.conj(vel) * nrm[:, None, :])
        flux = w * np.sum(g * speed[:, None, :], axis=2)
        d = x[:, :, None] - x[:, None, :]
        d2 = np.where(off, np.abs(d) ** 2, 1.0)
        diag = np.real(np.conj(ddx) * (-1j * dx)) / (4 * np.pi * speed**2)
        kdl = np.real(np.conj(d) * nrm[:, None, :]) * speed[:, None, :] / (2 * np.pi * d2)
        kdl = np.where(off, kdl, 0) + np.einsum("ki,ij->kij", diag, np.eye(n))
        kadj = -np.real(np.conj(d) * nrm[:, :, None]) * speed[:, None, :] / (2 * np.pi * d2)
        kadj = np.where(off, kadj, 0) + np.einsum("ki,ij->kij", diag, np.eye(n))
        # equilibrium density: (1/2 + K') omega = 0, sum w speed omega = 1 (bordered system)
        bord = np.zeros((kb, n + 1, n + 1))
        bord[:, :n, :n] = 0.5 * np.eye(n) + w * kadj
        bord[:, :n, n] = 1
        bord[:, n, :n] = w * speed
        rhs = np.zeros((kb, n + 1, 1))
        rhs[:, n] = 1
        omega = np.linalg.solve(bord, rhs)[:, :n, 0]
        g = g - flux[:, :, None] * omega[:, None, :]
        logd = np.log(np.where(off[None], np.abs(d) ** 2, 1.0) / sin2)
        smooth = np.where(off[None], logd, np.einsum("ki,ij->kij", np.log(speed**2), np.eye(n)))
        sl = -(rw[None] + w * smooth) * speed[:, None, :] / (4 * np.pi)
        amat = 0.5 * np.eye(n) - w * kdl
        psi = np.linalg.solve(amat, -sl @ np.transpose(g, (0, 2, 1)))  # (k, n, q)
        kf = -rho * w * np.einsum("kjp,kqj,kj->kpq", psi, g, speed)
        kf = 0.5 * (kf + np.transpose(kf, (0, 2, 1)))
        # body: diag(M, M, I) and the radial-transport shape block (swimrs' documented convention)
        dens = mass / area
        kf[:, 0, 0] += mass
        kf[:, 1, 1] += mass
        kf[:, 2, 2] += dens * w * np.sum(big_f**4 / 4, axis=1) - mass * np.abs(xcm) ** 2
        fe = eps * f
        gram = w * np.einsum("kj,aj,bj->kab", big_f**2 / 4, fe, fe)
        mean = w * np.einsum("kj,aj->ka", big_f**2 / 3 * e, fe) / area[:, None]
        vbar = np.real(mean[:, :, None] * np.conj(mean[:, None, :]))
        kf[:, 3:, 3:] += dens[:, None, None] * gram - mass * vbar
        out[a : a + chunk] = kf
    return out


def links_added_mass(
    at: np.ndarray, angle: np.ndarray, a: float, b: float, rho: float, n: int = 256
) -> np.ndarray:
    """The (3K, 3K) added mass of K ellipses (semi-axes a, b in their frames, placed at ``at``
    (K,) complex with orientations ``angle``) in one fluid, about the origin: a dense Nyström
    solve on n nodes per ellipse (Kress's splitting on each ellipse's own block, the trapezoid
    rule between ellipses), ``numpy.linalg.solve``."""
    k = len(at)
    t = 2 * np.pi * np.arange(n) / n
    w = 2 * np.pi / n
    rot = np.exp(1j * np.asarray(angle))[:, None]
    x = (at[:, None] + rot * (a * np.cos(t) + 1j * b * np.sin(t))).ravel()
    dx = (rot * (-a * np.sin(t) + 1j * b * np.cos(t))).ravel()
    ddx = (rot * (-a * np.cos(t) - 1j * b * np.sin(t))).ravel()
    speed = np.abs(dx)
    nrm = -1j * dx / speed
    big = k * n
    comp = np.repeat(np.arange(k), n)
    same = comp[:, None] == comp[None, :]
    ii, jj = np.meshgrid(np.arange(big), np.arange(big), indexing="ij")
    off = ii != jj
    d = x[:, None] - x[None, :]
    d2 = np.where(off, np.abs(d) ** 2, 1.0)
    diag = np.real(np.conj(ddx) * (-1j * dx)) / (4 * np.pi * speed**2)
    kdl = np.real(np.conj(d) * nrm[None, :]) * speed[None, :] / (2 * np.pi * d2)
    kdl = np.where(off, kdl, 0) + np.diag(diag)
    r = _kress_weights(n)
    rw = r[(ii - jj) % n]
    sin2 = np.where(off & same, 4 * np.sin(np.pi * (ii - jj) / n) ** 2, 1.0)
    logd = np.where(same, np.log(d2 / sin2), np.log(d2))
    logd = np.where(off, logd, np.log(speed**2)[:, None] * np.eye(big))
    sl = np.where(same, -(rw + w * logd), -w * logd) * speed[None, :] / (4 * np.pi)
    vel = np.zeros((3 * k, big), complex)
    for c in range(k):
        on = comp == c
        vel[3 * c, on], vel[3 * c + 1, on], vel[3 * c + 2, on] = 1, 1j, 1j * x[on]
    g = np.real(np.conj(vel) * nrm[None, :])
    psi = np.linalg.solve(0.5 * np.eye(big) - w * kdl, -sl @ g.T)
    m = -rho * w * np.einsum("jp,qj,j->pq", psi, g, speed)
    return 0.5 * (m + m.T)
