//! The conformal shape family of the paper (eqs. external_conformal_map, deformation).
//!
//! `phi(z) = lambda (z + sum_{k=1..m} c_k z^-k)` maps `|z| >= 1` onto the fluid and
//! `chi(z) = lambda (z + sum c_k conj(z)^k)` maps the unit disk onto the body. The real shape
//! parameters are `s = (a_1, b_1, ..., a_m, b_m)` with `c_k = a_k + i b_k`. The paper's map is
//! `lambda = 1`; with `normalize_area` the factor `lambda = (1 - sum k |c_k|^2)^(-1/2)` keeps the
//! body's area at `pi`. Admissible shapes form the paper's set D: the T-norm
//! `sup_sigma |sum_k k c_k e^{i k sigma}|` must stay below 1.

use crate::error::{require_finite, require_len, Error, Result};
use crate::scalar::{Cx, Scalar};
use std::f64::consts::PI;

/// The conformal family with `m` complex coefficients.
#[derive(Clone, Debug, PartialEq)]
pub struct Conformal {
    /// Number of complex coefficients `c_1..c_m`.
    pub m: usize,
    /// Scale the map so that the body's area stays `pi`.
    pub normalize_area: bool,
}

/// The map `phi` at one shape, with the derivatives of its scale factor.
#[derive(Clone, Debug)]
pub struct ConformalMap<T> {
    /// `c_1..c_m`.
    pub c: Vec<Cx<T>>,
    /// Scale factor `lambda` (1 for the paper's map).
    pub lambda: T,
    /// `d lambda / d s_j` for each real parameter, in the order of `s`.
    pub dlambda: Vec<T>,
}

impl<T: Scalar> ConformalMap<T> {
    /// `c` and `lambda` for the real parameters `s = (a_1, b_1, ...)`.
    pub fn new(s: &[T], normalize_area: bool) -> Self {
        let m = s.len() / 2;
        let c: Vec<Cx<T>> = (0..m).map(|k| Cx::new(s[2 * k], s[2 * k + 1])).collect();
        if !normalize_area {
            return ConformalMap {
                c,
                lambda: T::one(),
                dlambda: vec![T::zero(); 2 * m],
            };
        }
        // lambda = (1 - S)^(-1/2), S = sum k |c_k|^2, d lambda / d a_k = lambda^3 k a_k.
        let mut sum = T::zero();
        for (k, ck) in c.iter().enumerate() {
            sum += T::from_f64((k + 1) as f64) * ck.norm_sqr();
        }
        let lambda = T::one() / (T::one() - sum).sqrt();
        let l3 = lambda * lambda * lambda;
        let dlambda = (0..2 * m)
            .map(|j| l3 * T::from_f64((j / 2 + 1) as f64) * s[j])
            .collect();
        ConformalMap { c, lambda, dlambda }
    }
}

impl Conformal {
    /// The family with `m >= 1` coefficients.
    pub fn new(m: usize, normalize_area: bool) -> Result<Self> {
        if m == 0 || m > 64 {
            return Err(Error::Input(format!(
                "the number of conformal coefficients m={m} must be in 1..=64"
            )));
        }
        Ok(Conformal { m, normalize_area })
    }

    /// Number of real shape parameters, `2 m`.
    pub fn n_params(&self) -> usize {
        2 * self.m
    }

    /// The T-norm `sup_sigma |sum_k k c_k e^{i k sigma}|` (the paper's norm of the space T).
    pub fn t_norm(&self, s: &[f64]) -> f64 {
        let c: Vec<Cx<f64>> = (0..self.m).map(|k| Cx::new(s[2 * k], s[2 * k + 1])).collect();
        let f = |sigma: f64| -> f64 {
            let mut acc = Cx::zero();
            for (k, &ck) in c.iter().enumerate() {
                let kk = (k + 1) as f64;
                acc += (ck * Cx::cis(kk * sigma)).scale(kk);
            }
            -acc.abs()
        };
        -crate::shape::minimize_periodic(f, self.m)
    }

    /// Checks length, finiteness and admissibility of `s`.
    pub fn validate(&self, s: &[f64]) -> Result<()> {
        require_len("shape parameter s", s, self.n_params())?;
        require_finite("shape parameter s", s)?;
        let t = self.t_norm(s);
        if t >= 1.0 || !t.is_finite() {
            return Err(Error::Shape(format!(
                "shape parameter s={} leaves the admissible set of the conformal family: \
                 T-norm sup|sum k c_k e^(ik sigma)| = {t:.6} must be < 1",
                crate::shape::fmt_vec(s)
            )));
        }
        Ok(())
    }

    /// The boundary point `phi(e^{i sigma})`, and its first and second `sigma`-derivatives.
    pub fn boundary_point(&self, s: &[f64], sigma: f64) -> [Cx<f64>; 3] {
        let map = ConformalMap::new(s, self.normalize_area);
        let z = Cx::cis(sigma);
        let mut x = z;
        let mut dx = z.mul_i();
        let mut ddx = -z;
        for (k, &ck) in map.c.iter().enumerate() {
            let kk = (k + 1) as f64;
            let w = ck * Cx::cis(-kk * sigma);
            x += w;
            dx += w.mul_i().scale(-kk);
            ddx += w.scale(-kk * kk);
        }
        let l = map.lambda;
        [x.scale(l), dx.scale(l), ddx.scale(l)]
    }

    /// Velocity of the boundary point at `sigma` for a unit rate of each shape parameter:
    /// `d phi / d a_k = dlambda/da_k P + lambda z^-k`, `d phi / d b_k = ... + i lambda z^-k`,
    /// with `P = z + sum c_k z^-k`.
    pub fn shape_velocities(&self, s: &[f64], sigma: f64) -> Vec<Cx<f64>> {
        let map = ConformalMap::new(s, self.normalize_area);
        let z = Cx::cis(sigma);
        let mut p = z;
        for (k, &ck) in map.c.iter().enumerate() {
            p += ck * Cx::cis(-((k + 1) as f64) * sigma);
        }
        (0..self.n_params())
            .map(|j| {
                let k = (j / 2 + 1) as f64;
                let zk = Cx::cis(-k * sigma).scale(map.lambda);
                let own = if j % 2 == 0 { zk } else { zk.mul_i() };
                p.scale(map.dlambda[j]) + own
            })
            .collect()
    }

    /// Area of the body, `pi lambda^2 (1 - sum k |c_k|^2)`.
    pub fn area(&self, s: &[f64]) -> f64 {
        let map = ConformalMap::new(s, self.normalize_area);
        let sum: f64 = map
            .c
            .iter()
            .enumerate()
            .map(|(k, ck)| (k + 1) as f64 * ck.norm_sqr())
            .sum();
        PI * map.lambda * map.lambda * (1.0 - sum)
    }

    /// Kinetic-energy form of the body over the generalized velocity `(xi, s')`, row-major of
    /// size `(3 + 2m)^2`, for the body's mass carried from the uniform disk by `chi`
    /// (density `rho_0 = M / pi` in the disk).
    ///
    /// Every material velocity is a combination of the disk functions `1`, `z`, `conj(z)^k`,
    /// orthogonal in `L^2(D)` with squared norms `pi`, `pi/2`, `pi/(k+1)`; the form is their
    /// Gram matrix. `transported = false` is the paper's body model (its Koenig argument): the
    /// coupling `L` between rotation and deformation is set to zero.
    pub fn body_form<T: Scalar>(&self, s: &[T], mass: f64, transported: bool) -> Vec<T> {
        let m = self.m;
        let map = ConformalMap::new(s, self.normalize_area);
        let dim = 3 + 2 * m;
        // Coefficients of each velocity field on the basis (1, z, conj z^1, ..., conj z^m).
        let nb = 2 + m;
        let mut coef = vec![Cx::<T>::zero(); dim * nb];
        coef[0] = Cx::real(T::one());
        coef[nb] = Cx::i();
        let il = Cx::new(T::zero(), map.lambda);
        coef[2 * nb + 1] = il;
        for k in 0..m {
            coef[2 * nb + 2 + k] = il * map.c[k];
        }
        for j in 0..2 * m {
            let row = (3 + j) * nb;
            let dl = map.dlambda[j];
            coef[row + 1] = Cx::real(dl);
            for k in 0..m {
                coef[row + 2 + k] = map.c[k].scale(dl);
            }
            let own = if j % 2 == 0 {
                Cx::real(map.lambda)
            } else {
                Cx::new(T::zero(), map.lambda)
            };
            coef[row + 2 + j / 2] += own;
        }
        let rho0 = mass / PI;
        let weight: Vec<T> = (0..nb)
            .map(|b| match b {
                0 => T::from_f64(rho0 * PI),
                1 => T::from_f64(rho0 * PI / 2.0),
                _ => T::from_f64(rho0 * PI / b as f64),
            })
            .collect();
        let mut form = vec![T::zero(); dim * dim];
        for i in 0..dim {
            for j in 0..=i {
                let mut acc = T::zero();
                for b in 0..nb {
                    acc += weight[b] * coef[i * nb + b].dot(coef[j * nb + b]);
                }
                form[i * dim + j] = acc;
                form[j * dim + i] = acc;
            }
        }
        if !transported {
            for j in 3..dim {
                form[2 * dim + j] = T::zero();
                form[j * dim + 2] = T::zero();
            }
        }
        form
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_norm_of_single_coefficient_is_k_times_modulus() {
        let f = Conformal::new(3, false).unwrap();
        let s = [0.0, 0.0, 0.0, 0.0, 0.1, -0.2];
        let t = f.t_norm(&s);
        let want = 3.0 * (0.01f64 + 0.04).sqrt();
        assert!((t - want).abs() < 1e-12, "{t} vs {want}");
        assert!(f.validate(&[0.0, 0.0, 0.0, 0.0, 0.3, 0.2]).is_err());
    }

    #[test]
    fn normalized_area_is_pi() {
        let f = Conformal::new(2, true).unwrap();
        let s = [0.2, -0.1, 0.05, 0.1];
        assert!((f.area(&s) - PI).abs() < 1e-14);
    }

    #[test]
    fn body_inertia_matches_closed_form() {
        let f = Conformal::new(2, false).unwrap();
        let s = [0.2, -0.1, 0.05, 0.1];
        let form = f.body_form(&s, 2.0, true);
        let rho0 = 2.0 / PI;
        let i = rho0 * (PI / 2.0 + PI * (0.05 / 2.0 + 0.0125 / 3.0));
        assert!((form[2 * 7 + 2] - i).abs() < 1e-14);
        assert!((form[0] - 2.0).abs() < 1e-14);
        // B = rho0 pi / (k + 1) for a_k and b_k
        assert!((form[3 * 7 + 3] - rho0 * PI / 2.0).abs() < 1e-14);
        assert!((form[6 * 7 + 6] - rho0 * PI / 3.0).abs() < 1e-14);
        // L = rho0 pi sum Im(conj c_k c_k') / (k+1): d/d b_1 gives rho0 pi a_1 / 2
        assert!((form[2 * 7 + 4] - rho0 * PI * 0.2 / 2.0).abs() < 1e-14);
    }
}
