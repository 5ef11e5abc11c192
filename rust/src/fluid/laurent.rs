//! Laurent polynomials `sum_n w_n z^n` with finitely many terms, over any [`Scalar`].
//!
//! On the unit circle `conj(z) = 1/z`, so the Neumann data of the conformal family are Laurent
//! polynomials whose coefficients are polynomials in the shape coefficients `c_k`. Products are
//! exact convolutions: no sampling, no FFT aliasing, and the same code runs on dual numbers.

use crate::scalar::{Cx, Scalar};

/// `sum_{j} coef[j] z^(lo + j)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Laurent<T> {
    /// Lowest power of `z` stored.
    pub lo: i32,
    /// Coefficients from power `lo` upwards.
    pub coef: Vec<Cx<T>>,
}

impl<T: Scalar> Laurent<T> {
    /// The constant `a`.
    pub fn constant(a: Cx<T>) -> Self {
        Laurent {
            lo: 0,
            coef: vec![a],
        }
    }

    /// The monomial `a z^n`.
    pub fn monomial(a: Cx<T>, n: i32) -> Self {
        Laurent {
            lo: n,
            coef: vec![a],
        }
    }

    /// Highest power stored.
    pub fn hi(&self) -> i32 {
        self.lo + self.coef.len() as i32 - 1
    }

    /// Coefficient of `z^n` (zero outside the stored range).
    pub fn at(&self, n: i32) -> Cx<T> {
        let j = n - self.lo;
        if j < 0 || j as usize >= self.coef.len() {
            Cx::zero()
        } else {
            self.coef[j as usize]
        }
    }

    /// `self + other`.
    pub fn add(&self, other: &Self) -> Self {
        let lo = self.lo.min(other.lo);
        let hi = self.hi().max(other.hi());
        let coef = (lo..=hi).map(|n| self.at(n) + other.at(n)).collect();
        Laurent { lo, coef }
    }

    /// `a * self` for a complex constant `a`.
    pub fn scale(&self, a: Cx<T>) -> Self {
        Laurent {
            lo: self.lo,
            coef: self.coef.iter().map(|&w| w * a).collect(),
        }
    }

    /// The product, by exact convolution of the coefficient arrays.
    pub fn mul(&self, other: &Self) -> Self {
        let mut coef = vec![Cx::zero(); self.coef.len() + other.coef.len() - 1];
        for (i, &a) in self.coef.iter().enumerate() {
            for (j, &b) in other.coef.iter().enumerate() {
                coef[i + j] += a * b;
            }
        }
        Laurent {
            lo: self.lo + other.lo,
            coef,
        }
    }

    /// The function `conj(self(z))` on the unit circle, written again as a Laurent polynomial:
    /// `conj(sum w_n z^n) = sum conj(w_n) z^-n` when `|z| = 1`.
    pub fn conj_on_circle(&self) -> Self {
        Laurent {
            lo: -self.hi(),
            coef: self.coef.iter().rev().map(|w| w.conj()).collect(),
        }
    }

    /// Fourier coefficient `g_n`, `n >= 0`, of the real function `Re(self(e^{i sigma}))`:
    /// `g_n = (w_n + conj(w_-n)) / 2`; the negative ones are `g_-n = conj(g_n)`.
    pub fn real_part_coefficient(&self, n: i32) -> Cx<T> {
        let half = T::from_f64(0.5);
        (self.at(n) + self.at(-n).conj()).scale(half)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(p: &Laurent<f64>, z: Cx<f64>) -> Cx<f64> {
        let mut acc = Cx::zero();
        for (j, &w) in p.coef.iter().enumerate() {
            let n = p.lo + j as i32;
            let r = z.abs().powi(n);
            let t = z.im.atan2(z.re) * n as f64;
            acc += w * Cx::new(r * t.cos(), r * t.sin());
        }
        acc
    }

    #[test]
    fn product_and_conjugate_agree_with_pointwise_values() {
        let p = Laurent {
            lo: -2,
            coef: vec![
                Cx::new(0.3, -0.1),
                Cx::new(0.0, 0.2),
                Cx::new(1.0, 0.0),
                Cx::new(0.5, 0.5),
            ],
        };
        let q = Laurent {
            lo: -1,
            coef: vec![Cx::new(-0.7, 0.4), Cx::new(0.25, 0.0)],
        };
        let pq = p.mul(&q);
        let pc = p.conj_on_circle();
        for k in 0..7 {
            let z = Cx::cis(0.9 * k as f64 + 0.1);
            let d = eval(&pq, z) - eval(&p, z) * eval(&q, z);
            assert!(d.norm_sqr() < 1e-28);
            let d = eval(&pc, z) - eval(&p, z).conj();
            assert!(d.norm_sqr() < 1e-28);
        }
        // Re(p) at sigma: sum over n of g_n e^{i n sigma}
        let sigma: f64 = 0.77;
        let mut re = p.real_part_coefficient(0).re;
        for n in 1..=3 {
            re += 2.0 * (p.real_part_coefficient(n) * Cx::cis(n as f64 * sigma)).re;
        }
        assert!((re - eval(&p, Cx::cis(sigma)).re).abs() < 1e-14);
    }
}
