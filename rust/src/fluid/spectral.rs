//! Exact exterior Neumann solve for the conformal family.
//!
//! In the conformal variable `xi = psi o phi` the Neumann data on `|z| = 1` are
//! `d xi / dr = Re(conj(V) z phi'(z))`, where `V` is the velocity of the boundary point for a unit
//! generalized velocity: `1` (x), `i` (y), `i phi` (rotation), `d phi / d s_j` (shape). All are
//! Laurent polynomials, so their Fourier coefficients `g_n` are exact finite convolutions. The
//! decaying harmonic function with these data is `xi = sum_{n != 0} -(g_n/|n|) r^-|n| e^{i n sigma}`
//! and the fluid kinetic-energy form is `K_ij = 2 pi rho sum_{n != 0} g_{i,n} conj(g_{j,n}) / |n|`.
//! `g_0` is the net flux `/ 2 pi`; it is never part of `K` (see [`super::Monopole`]).

use super::laurent::Laurent;
use crate::scalar::{Cx, Scalar};
use crate::shape::conformal::ConformalMap;
use std::f64::consts::PI;

/// Fourier coefficients `g[q][n]`, `n = 0..=m+1`, of the Neumann data of the `3 + 2m` unit
/// generalized velocities `(x, y, rotation, a_1, b_1, ..., a_m, b_m)`.
pub fn neumann_coefficients<T: Scalar>(map: &ConformalMap<T>) -> Vec<Vec<Cx<T>>> {
    let m = map.c.len();
    let lambda = Cx::real(map.lambda);
    // P = z + sum c_k z^-k,  z phi' = lambda (z - sum k c_k z^-k)
    let mut p = Laurent {
        lo: -(m as i32),
        coef: vec![Cx::zero(); m + 2],
    };
    let mut zdphi = p.clone();
    p.coef[m + 1] = Cx::real(T::one());
    zdphi.coef[m + 1] = lambda;
    for (k, &ck) in map.c.iter().enumerate() {
        let idx = m - 1 - k; // power -(k+1)
        p.coef[idx] = ck;
        zdphi.coef[idx] = -(ck.scale(T::from_f64((k + 1) as f64)) * lambda);
    }
    let mut fields: Vec<Laurent<T>> = Vec::with_capacity(3 + 2 * m);
    fields.push(Laurent::constant(Cx::real(T::one())));
    fields.push(Laurent::constant(Cx::i()));
    fields.push(p.scale(Cx::new(T::zero(), map.lambda)));
    for j in 0..2 * m {
        let k = (j / 2 + 1) as i32;
        let own = if j % 2 == 0 { lambda } else { lambda.mul_i() };
        let mut v = Laurent::monomial(own, -k);
        if map.dlambda[j] != T::zero() {
            v = v.add(&p.scale(Cx::real(map.dlambda[j])));
        }
        fields.push(v);
    }
    let nmax = m as i32 + 1;
    fields
        .iter()
        .map(|v| {
            let w = v.conj_on_circle().mul(&zdphi);
            (0..=nmax).map(|n| w.real_part_coefficient(n)).collect()
        })
        .collect()
}

/// The fluid kinetic-energy form `K` (row-major) from the Neumann coefficients, density `rho`;
/// the `n = 0` (monopole) terms are excluded.
pub fn energy_form<T: Scalar>(g: &[Vec<Cx<T>>], rho: f64) -> Vec<T> {
    let dim = g.len();
    let mut form = vec![T::zero(); dim * dim];
    let weights: Vec<T> = (0..g.first().map_or(0, |r| r.len()))
        .map(|n| {
            if n == 0 {
                T::zero()
            } else {
                T::from_f64(4.0 * PI * rho / n as f64)
            }
        })
        .collect();
    for i in 0..dim {
        for j in 0..=i {
            let mut acc = T::zero();
            for (n, w) in weights.iter().enumerate().skip(1) {
                acc += *w * g[i][n].dot(g[j][n]);
            }
            form[i * dim + j] = acc;
            form[j * dim + i] = acc;
        }
    }
    form
}

/// Net flux `\oint V.n ds = 2 pi g_0` of each field (the rate of change of the body's area).
pub fn flux<T: Scalar>(g: &[Vec<Cx<T>>]) -> Vec<T> {
    g.iter().map(|r| r[0].re * T::from_f64(2.0 * PI)).collect()
}

/// The potential `xi(z) = -2 sum_{n>=1} Re(conj(g_n) z^-n) / n` at a point `|z| >= 1` of the
/// conformal plane, for Neumann coefficients `g` of one combined velocity.
pub fn potential_at(g: &[Cx<f64>], z: Cx<f64>) -> f64 {
    let zinv = Cx::real(1.0).div(z);
    let mut zp = zinv;
    let mut acc = 0.0;
    for (n, gn) in g.iter().enumerate().skip(1) {
        acc -= 2.0 * (gn.conj() * zp).re / n as f64;
        zp = zp * zinv;
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ellipse_added_masses() {
        // phi = z + c/z: ellipse with semi-axes 1 + c (x) and 1 - c (y)
        let c = 0.4;
        let map = ConformalMap::new(&[c, 0.0], false);
        let g = neumann_coefficients(&map);
        let k = energy_form(&g, 1.0);
        let (a, b) = (1.0 + c, 1.0 - c);
        assert!((k[0] - PI * b * b).abs() < 1e-14);
        assert!((k[6] - PI * a * a).abs() < 1e-14);
        assert!((k[12] - PI * (a * a - b * b).powi(2) / 8.0).abs() < 1e-14);
        let fl = flux(&g);
        assert!(fl[..3].iter().all(|f| f.abs() < 1e-15), "{fl:?}");
        // d(area)/d a_1 = -2 pi a_1
        assert!((flux(&g)[3] + 2.0 * PI * c).abs() < 1e-14);
    }
}
