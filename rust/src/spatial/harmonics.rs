//! Real spherical harmonics.
//!
//! `Y_lm` are the real orthonormal harmonics on the unit sphere without the Condon–Shortley
//! phase: `Y_l0 = P_l0(cos theta)`, `Y_lm = sqrt(2) P_lm(cos theta) cos(m phi)` and
//! `Y_l,-m = sqrt(2) P_lm(cos theta) sin(m phi)` for `m > 0`, with the normalised associated
//! Legendre functions `P_lm = sqrt((2l+1)/(4 pi) (l-m)!/(l+m)!) P_l^m` computed by the stable
//! three-term recurrence in `l` \[Holmes–Featherstone\]. They are stored at
//! `index(l, m) = l^2 + l + m`.

use std::f64::consts::PI;

/// The storage index of `Y_lm`, `|m| <= l`.
#[inline]
pub fn index(l: usize, m: i64) -> usize {
    (l * l + l).wrapping_add_signed(m as isize)
}

/// The normalised `P_lm(x)` and `dP_lm/dtheta` for `0 <= m <= l <= lmax` at `x = cos theta`,
/// `s = sin theta > 0`, stored at `l (l + 1) / 2 + m`.
pub fn legendre(lmax: usize, x: f64, s: f64, p: &mut [f64], dp: &mut [f64]) {
    let at = |l: usize, m: usize| l * (l + 1) / 2 + m;
    let mut pmm = (0.25 / PI).sqrt();
    for m in 0..=lmax {
        if m > 0 {
            pmm *= ((2 * m + 1) as f64 / (2 * m) as f64).sqrt() * s;
        }
        p[at(m, m)] = pmm;
        if m < lmax {
            p[at(m + 1, m)] = ((2 * m + 3) as f64).sqrt() * x * pmm;
        }
        for l in m + 2..=lmax {
            let (lf, mf) = (l as f64, m as f64);
            let a = ((4.0 * lf * lf - 1.0) / (lf * lf - mf * mf)).sqrt();
            let b = (((lf - 1.0) * (lf - 1.0) - mf * mf) / (4.0 * (lf - 1.0) * (lf - 1.0) - 1.0))
                .sqrt();
            p[at(l, m)] = a * (x * p[at(l - 1, m)] - b * p[at(l - 2, m)]);
        }
    }
    for m in 0..=lmax {
        for l in m..=lmax {
            let (lf, mf) = (l as f64, m as f64);
            let below = if l > m {
                ((2.0 * lf + 1.0) / (2.0 * lf - 1.0) * (lf * lf - mf * mf)).sqrt() * p[at(l - 1, m)]
            } else {
                0.0
            };
            dp[at(l, m)] = (lf * x * p[at(l, m)] - below) / s;
        }
    }
}

/// `Y_lm`, `dY_lm/dtheta` and `dY_lm/dphi` for `l <= lmax` at `(theta, phi)` (`0 < theta < pi`),
/// each of length `(lmax + 1)^2`, from the Legendre tables `p`, `dp` of [`legendre`] at theta.
pub fn real_harmonics(
    lmax: usize,
    phi: f64,
    p: &[f64],
    dp: &[f64],
    y: &mut [f64],
    yt: &mut [f64],
    yp: &mut [f64],
) {
    let r2 = std::f64::consts::SQRT_2;
    for l in 0..=lmax {
        let base = l * (l + 1) / 2;
        let c = l * l + l;
        y[c] = p[base];
        yt[c] = dp[base];
        yp[c] = 0.0;
        for m in 1..=l {
            let (sn, cs) = (m as f64 * phi).sin_cos();
            let mf = m as f64;
            let (pv, dv) = (r2 * p[base + m], r2 * dp[base + m]);
            y[c + m] = pv * cs;
            yt[c + m] = dv * cs;
            yp[c + m] = -mf * pv * sn;
            y[c - m] = pv * sn;
            yt[c - m] = dv * sn;
            yp[c - m] = mf * pv * cs;
        }
    }
}

/// `(Y_lm, dY_lm/dtheta, dY_lm/dphi)` of one harmonic at `(theta, phi)`, `0 < theta < pi`, by
/// the recurrences of [`legendre`] for the one order `|m|` (`O(l)` work, the same values).
pub fn single(l: usize, m: i64, theta: f64, phi: f64) -> (f64, f64, f64) {
    let (s, x) = theta.sin_cos();
    let am = m.unsigned_abs() as usize;
    let mut pmm = (0.25 / PI).sqrt();
    for k in 1..=am {
        pmm *= ((2 * k + 1) as f64 / (2 * k) as f64).sqrt() * s;
    }
    // (P_{l-1,m}, P_lm) by the recurrence in l
    let (mut below, mut p) = (0.0, pmm);
    if l > am {
        below = pmm;
        p = ((2 * am + 3) as f64).sqrt() * x * pmm;
        let mf = am as f64;
        for k in am + 2..=l {
            let lf = k as f64;
            let a = ((4.0 * lf * lf - 1.0) / (lf * lf - mf * mf)).sqrt();
            let b = (((lf - 1.0) * (lf - 1.0) - mf * mf) / (4.0 * (lf - 1.0) * (lf - 1.0) - 1.0))
                .sqrt();
            let next = a * (x * p - b * below);
            below = p;
            p = next;
        }
    }
    let (lf, mf) = (l as f64, am as f64);
    let lower = if l > am {
        ((2.0 * lf + 1.0) / (2.0 * lf - 1.0) * (lf * lf - mf * mf)).sqrt() * below
    } else {
        0.0
    };
    let dp = (lf * x * p - lower) / s;
    if am == 0 {
        return (p, dp, 0.0);
    }
    let r2 = std::f64::consts::SQRT_2;
    let (sn, cs) = (mf * phi).sin_cos();
    let (pv, dv) = (r2 * p, r2 * dp);
    if m > 0 {
        (pv * cs, dv * cs, -mf * pv * sn)
    } else {
        (pv * sn, dv * sn, mf * pv * cs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::legendre::gauss_legendre;

    #[test]
    fn one_harmonic_is_the_tables_entry() {
        let lmax = 12;
        let half = (lmax + 1) * (lmax + 2) / 2;
        let n = (lmax + 1) * (lmax + 1);
        let (mut p, mut dp) = (vec![0.0; half], vec![0.0; half]);
        let (mut y, mut yt, mut yp) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (th, ph) in [(0.3, 1.1), (1.7, -2.0), (3.0, 0.4)] {
            legendre(lmax, f64::cos(th), f64::sin(th), &mut p, &mut dp);
            real_harmonics(lmax, ph, &p, &dp, &mut y, &mut yt, &mut yp);
            for l in 0..=lmax {
                for m in -(l as i64)..=l as i64 {
                    let (a, b, c) = single(l, m, th, ph);
                    let i = index(l, m);
                    assert!(
                        (a - y[i]).abs() < 1e-14 && (b - yt[i]).abs() < 1e-12,
                        "{l} {m}"
                    );
                    assert!((c - yp[i]).abs() < 1e-13, "{l} {m}");
                }
            }
        }
    }

    #[test]
    fn the_harmonics_are_orthonormal_on_the_gauss_grid() {
        let lmax = 6;
        let nt = lmax + 2;
        let nph = 2 * lmax + 2;
        let (xs, ws) = gauss_legendre(nt);
        let n = (lmax + 1) * (lmax + 1);
        let mut gram = vec![0.0; n * n];
        let (mut p, mut dp) = (
            vec![0.0; (lmax + 1) * (lmax + 2) / 2],
            vec![0.0; (lmax + 1) * (lmax + 2) / 2],
        );
        let (mut y, mut yt, mut yp) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (x, w) in xs.iter().zip(&ws) {
            legendre(lmax, *x, (1.0 - x * x).sqrt(), &mut p, &mut dp);
            for k in 0..nph {
                let phi = 2.0 * PI * k as f64 / nph as f64;
                real_harmonics(lmax, phi, &p, &dp, &mut y, &mut yt, &mut yp);
                for i in 0..n {
                    for j in 0..n {
                        gram[i * n + j] += w * 2.0 * PI / nph as f64 * y[i] * y[j];
                    }
                }
            }
        }
        for i in 0..n {
            for j in 0..n {
                let e = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (gram[i * n + j] - e).abs() < 1e-13,
                    "{i} {j} {}",
                    gram[i * n + j]
                );
            }
        }
    }

    #[test]
    fn derivatives_match_differences() {
        let lmax = 9;
        let n = (lmax + 1) * (lmax + 1);
        let m = (lmax + 1) * (lmax + 2) / 2;
        let eval = |th: f64, ph: f64| {
            let (mut p, mut dp) = (vec![0.0; m], vec![0.0; m]);
            let (mut y, mut yt, mut yp) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            legendre(lmax, th.cos(), th.sin(), &mut p, &mut dp);
            real_harmonics(lmax, ph, &p, &dp, &mut y, &mut yt, &mut yp);
            (y, yt, yp)
        };
        let (th, ph, h) = (0.7, 1.3, 1e-5);
        let (_, yt, yp) = eval(th, ph);
        let (a, _, _) = eval(th + h, ph);
        let (b, _, _) = eval(th - h, ph);
        let (c, _, _) = eval(th, ph + h);
        let (d, _, _) = eval(th, ph - h);
        for i in 0..n {
            assert!((yt[i] - (a[i] - b[i]) / (2.0 * h)).abs() < 1e-8, "{i}");
            assert!((yp[i] - (c[i] - d[i]) / (2.0 * h)).abs() < 1e-8, "{i}");
        }
        // Y_10 = sqrt(3 / 4 pi) cos theta, Y_11 = sqrt(3 / 4 pi) sin theta cos phi
        let (y, _, _) = eval(th, ph);
        let k = (3.0 / (4.0 * PI)).sqrt();
        assert!((y[index(1, 0)] - k * th.cos()).abs() < 1e-15);
        assert!((y[index(1, 1)] - k * th.sin() * ph.cos()).abs() < 1e-15);
        assert!((y[index(1, -1)] - k * th.sin() * ph.sin()).abs() < 1e-15);
    }
}
