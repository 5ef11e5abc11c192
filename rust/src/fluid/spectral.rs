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

/// Fourier coefficients `g_{q,n}`, `n = 0..=m+1`, of the Neumann data of the `3 + 2m` unit
/// generalized velocities `(x, y, rotation, a_1, b_1, ..., a_m, b_m)`, stored flat.
#[derive(Clone, Debug)]
pub struct NeumannData<T> {
    /// Coefficients per field, `m + 2`.
    pub stride: usize,
    /// `g[q * stride + n]`.
    pub g: Vec<Cx<T>>,
}

impl<T: Scalar> NeumannData<T> {
    /// Number of fields, `3 + 2m`.
    pub fn fields(&self) -> usize {
        self.g.len() / self.stride
    }

    /// Coefficients `g_{q,0..=m+1}` of field `q`.
    pub fn field(&self, q: usize) -> &[Cx<T>] {
        &self.g[q * self.stride..(q + 1) * self.stride]
    }

    /// Net flux `\oint V.n ds = 2 pi g_0` of each field (the rate of change of the body's area).
    pub fn flux(&self) -> Vec<T> {
        (0..self.fields())
            .map(|q| self.g[q * self.stride].re * T::from_f64(2.0 * PI))
            .collect()
    }

    /// Adds the fluid kinetic-energy form `K` (row-major, density `rho`) to `out`; the `n = 0`
    /// (monopole) terms are excluded: `K_ij = 4 pi rho sum_{n>=1} Re(g_{i,n} conj g_{j,n}) / n`.
    pub fn add_energy_form(&self, rho: f64, out: &mut [T]) {
        let dim = self.fields();
        let s = self.stride;
        let mut weights = [T::zero(); 66];
        for (n, w) in weights.iter_mut().enumerate().take(s).skip(1) {
            *w = T::from_f64(4.0 * PI * rho / n as f64);
        }
        for i in 0..dim {
            let gi = &self.g[i * s..(i + 1) * s];
            for j in 0..=i {
                let gj = &self.g[j * s..(j + 1) * s];
                let mut acc = T::zero();
                for n in 1..s {
                    acc += weights[n] * gi[n].dot(gj[n]);
                }
                out[i * dim + j] += acc;
                if i != j {
                    out[j * dim + i] += acc;
                }
            }
        }
    }

    /// Coefficients of the Neumann data of the combined velocity `sum_q u_q V_q`.
    pub fn combine(&self, u: &[T]) -> Vec<Cx<T>> {
        (0..self.stride)
            .map(|n| {
                let mut acc = Cx::zero();
                for (q, &uq) in u.iter().enumerate() {
                    acc += self.g[q * self.stride + n].scale(uq);
                }
                acc
            })
            .collect()
    }
}

/// The Neumann coefficients of the conformal map `map`.
///
/// With `Q = z phi'` and `P = z + sum c_k z^-k`, the products `conj(V) Q` are `Q` (x), `-i Q` (y),
/// `-i lambda conj(P) Q` (rotation) and `conj(own) z^k Q + dlambda_j conj(P) Q` (shape `j`, with
/// `own = lambda` or `i lambda`): one convolution and shifts of `Q`. `g_n = (w_n + conj w_-n)/2`.
pub fn neumann_coefficients<T: Scalar>(map: &ConformalMap<T>) -> NeumannData<T> {
    let m = map.c.len();
    let lambda = Cx::real(map.lambda);
    // P = z + sum c_k z^-k,  Q = z phi' = lambda (z - sum k c_k z^-k)
    let mut p = Laurent {
        lo: -(m as i32),
        coef: vec![Cx::zero(); m + 2],
    };
    let mut q = p.clone();
    p.coef[m + 1] = Cx::real(T::one());
    q.coef[m + 1] = lambda;
    for (k, &ck) in map.c.iter().enumerate() {
        let idx = m - 1 - k; // power -(k+1)
        p.coef[idx] = ck;
        q.coef[idx] = -(ck.scale(T::from_f64((k + 1) as f64)) * lambda);
    }
    // conj(P) Q, where conj(P) has the coefficient conj(p_{-e}) at power e
    let pq = Laurent {
        lo: -(m as i32) - 1,
        coef: {
            let mut c = vec![Cx::zero(); 2 * m + 3];
            for (a, &pa) in p.coef.iter().enumerate() {
                let pc = pa.conj();
                for (b, &qb) in q.coef.iter().enumerate() {
                    // power of conj(P) term: -(a - m); of Q term: b - m
                    c[(m + 1 - a) + b] += pc * qb;
                }
            }
            c
        },
    };
    let stride = m + 2;
    let half = T::from_f64(0.5);
    let mut g = vec![Cx::zero(); (3 + 2 * m) * stride];
    // g_n = (w_n + conj w_-n) / 2 of w = a Q z^-shift + b conj(P) Q, for n = 0..stride
    let mut put = |field: usize, a: Cx<T>, shift: i32, b: Option<Cx<T>>| {
        for n in 0..stride as i32 {
            let w = |n: i32| {
                let mut v = a * q.at(n - shift);
                if let Some(b) = b {
                    v += b * pq.at(n);
                }
                v
            };
            g[field * stride + n as usize] = (w(n) + w(-n).conj()).scale(half);
        }
    };
    let one = Cx::real(T::one());
    put(0, one, 0, None);
    put(1, Cx::new(T::zero(), -T::one()), 0, None);
    put(2, Cx::zero(), 0, Some(Cx::new(T::zero(), -map.lambda)));
    for j in 0..2 * m {
        let k = (j / 2 + 1) as i32;
        let own_conj = if j % 2 == 0 {
            lambda
        } else {
            Cx::new(T::zero(), -map.lambda)
        };
        let dl = Cx::real(map.dlambda[j]);
        put(3 + j, own_conj, k, Some(dl));
    }
    NeumannData { stride, g }
}

/// The potential `xi(z) = -2 sum_{n>=1} Re(conj(g_n) z^-n) / n` at a point `|z| >= 1` of the
/// conformal plane, for Neumann coefficients `g` of one combined velocity.
pub fn potential_at(g: &[Cx<f64>], z: Cx<f64>) -> f64 {
    let zinv = Cx::real(1.0).quot(z);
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
        let mut k = vec![0.0; 25];
        g.add_energy_form(1.0, &mut k);
        let (a, b) = (1.0 + c, 1.0 - c);
        assert!((k[0] - PI * b * b).abs() < 1e-14);
        assert!((k[6] - PI * a * a).abs() < 1e-14);
        assert!((k[12] - PI * (a * a - b * b).powi(2) / 8.0).abs() < 1e-14);
        let fl = g.flux();
        assert!(fl[..3].iter().all(|f| f.abs() < 1e-15), "{fl:?}");
        // d(area)/d a_1 = -2 pi a_1
        assert!((fl[3] + 2.0 * PI * c).abs() < 1e-14);
    }
}
