//! Truncated univariate Taylor series: exact higher derivatives along one direction through
//! generic code.
//!
//! A [`Series`] of order `k` holds `c_0 + c_1 t + ... + c_k t^k`, the Taylor coefficients of a
//! function of one variable `t` about `t = 0`. It implements [`Scalar`], so the exterior solvers
//! and the body integrals, written once over a `Scalar`, evaluated at `s + t u` give the Taylor
//! coefficients of their results along the direction `u` to order `k` at once (Griewank and
//! Walther, *Evaluating Derivatives*, 2nd ed., SIAM 2008, ch. 13: the propagation rules below
//! are their Table 13.1/13.2). Multivariate Taylor coefficients follow from enough directions
//! ([`crate::mass::jets`]).
//!
//! The order is a runtime value (at most [`MAX_SERIES_ORDER`]), so one instantiation of the
//! generic solvers serves every order; constants have order 0 and an operation's result has the
//! larger order of its operands (coefficients above a series' order are kept zero).

use crate::scalar::Scalar;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// The highest order a [`Series`] carries (the bracket depths of `crate::limits::MAX_ORDER`).
pub const MAX_SERIES_ORDER: usize = crate::limits::MAX_ORDER;
const LEN: usize = MAX_SERIES_ORDER + 1;

/// `sum_{j <= k} c_j t^j`, truncated at order `k`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Series {
    /// Coefficients; zero above `k`.
    pub c: [f64; LEN],
    /// Order.
    pub k: u8,
}

impl Series {
    /// `v + t d` truncated at order `k` (`k <= MAX_SERIES_ORDER`): a seeded variable.
    pub fn variable(v: f64, d: f64, k: usize) -> Self {
        let mut c = [0.0; LEN];
        c[0] = v;
        if k >= 1 {
            c[1] = d;
        }
        Series {
            c,
            k: k.min(MAX_SERIES_ORDER) as u8,
        }
    }

    #[inline]
    fn order(self, o: Self) -> usize {
        self.k.max(o.k) as usize
    }
}

impl Add for Series {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        let k = self.order(o);
        for j in 0..=k {
            self.c[j] += o.c[j];
        }
        self.k = k as u8;
        self
    }
}

impl Sub for Series {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        let k = self.order(o);
        for j in 0..=k {
            self.c[j] -= o.c[j];
        }
        self.k = k as u8;
        self
    }
}

impl Mul for Series {
    type Output = Self;
    /// The Cauchy product.
    #[inline]
    fn mul(self, o: Self) -> Self {
        if self.k == 0 {
            return o.scale(self.c[0]);
        }
        if o.k == 0 {
            return self.scale(o.c[0]);
        }
        let k = self.order(o);
        let mut c = [0.0; LEN];
        for (i, ci) in c.iter_mut().enumerate().take(k + 1) {
            let mut acc = 0.0;
            for j in 0..=i {
                acc += self.c[j] * o.c[i - j];
            }
            *ci = acc;
        }
        Series { c, k: k as u8 }
    }
}

impl Div for Series {
    type Output = Self;
    /// `q = a / b` from `b q = a`: `q_i = (a_i - sum_{j=1}^{i} b_j q_{i-j}) / b_0`.
    #[inline]
    fn div(self, o: Self) -> Self {
        if o.k == 0 {
            return self.scale(1.0 / o.c[0]);
        }
        let k = self.order(o);
        let mut q = [0.0; LEN];
        let inv = 1.0 / o.c[0];
        for i in 0..=k {
            let mut acc = self.c[i];
            for j in 1..=i {
                acc -= o.c[j] * q[i - j];
            }
            q[i] = acc * inv;
        }
        Series { c: q, k: k as u8 }
    }
}

impl Neg for Series {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.scale(-1.0)
    }
}

impl Series {
    #[inline]
    fn scale(mut self, a: f64) -> Self {
        for j in 0..=self.k as usize {
            self.c[j] *= a;
        }
        self
    }
}

impl AddAssign for Series {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl SubAssign for Series {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl MulAssign for Series {
    #[inline]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

impl Scalar for Series {
    fn from_f64(x: f64) -> Self {
        Series::variable(x, 0.0, 0)
    }
    fn value(self) -> f64 {
        self.c[0]
    }
    /// `r = sqrt(a)` from `r r = a`: `r_i = (a_i - sum_{j=1}^{i-1} r_j r_{i-j}) / (2 r_0)`.
    fn sqrt(self) -> Self {
        let k = self.k as usize;
        let mut r = [0.0; LEN];
        r[0] = self.c[0].sqrt();
        let inv = 0.5 / r[0];
        for i in 1..=k {
            let mut acc = self.c[i];
            for j in 1..i {
                acc -= r[j] * r[i - j];
            }
            r[i] = acc * inv;
        }
        Series { c: r, k: self.k }
    }
    /// `l = ln a` from `a l' = a'`: `l_i = (a_i - (1/i) sum_{j=1}^{i-1} j l_j a_{i-j}) / a_0`.
    fn ln(self) -> Self {
        let k = self.k as usize;
        let mut l = [0.0; LEN];
        l[0] = self.c[0].ln();
        let inv = 1.0 / self.c[0];
        for i in 1..=k {
            let mut acc = 0.0;
            for j in 1..i {
                acc += j as f64 * l[j] * self.c[i - j];
            }
            l[i] = (self.c[i] - acc / i as f64) * inv;
        }
        Series { c: l, k: self.k }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &[f64], b: &[f64], tol: f64) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= tol * (1.0 + y.abs()), "{a:?} vs {b:?}");
        }
    }

    #[test]
    fn elementary_functions_match_their_known_series() {
        // t about 0 shifted: x = 2 + t
        let x = Series::variable(2.0, 1.0, 7);
        // ln(2 + t) = ln 2 + sum (-1)^{j+1} t^j / (j 2^j)
        let want: Vec<f64> = (0..8)
            .map(|j| {
                if j == 0 {
                    2f64.ln()
                } else {
                    let s = if j % 2 == 1 { 1.0 } else { -1.0 };
                    s / (j as f64 * 2f64.powi(j))
                }
            })
            .collect();
        close(&x.ln().c, &want, 1e-15);
        // 1 / (2 + t) = sum (-1)^j t^j / 2^{j+1}
        let one = Series::from_f64(1.0);
        let want: Vec<f64> = (0..8).map(|j| (-1f64).powi(j) / 2f64.powi(j + 1)).collect();
        close(&(one / x).c, &want, 1e-15);
        // sqrt(x)^2 = x, (x * x) / x = x
        let r = x.sqrt();
        close(&(r * r).c, &x.c, 1e-15);
        close(&((x * x) / x).c, &x.c, 1e-15);
        // the binomial series of sqrt(4 + t) = 2 sqrt(1 + t/4): c_2 = 2 (-1/8) / 16
        let y = Series::variable(4.0, 1.0, 3).sqrt();
        close(&y.c[..3], &[2.0, 0.25, -1.0 / 64.0], 1e-15);
    }

    #[test]
    fn orders_combine_and_stay_truncated() {
        let a = Series::variable(1.0, 1.0, 2);
        let b = Series::variable(1.0, 1.0, 5);
        let p = a * b; // (1 + t)^2 to order 5
        assert_eq!(p.k, 5);
        close(&p.c[..4], &[1.0, 2.0, 1.0, 0.0], 0.0);
        let c = Series::from_f64(3.0) * a;
        assert_eq!(c.k, 2);
        assert_eq!(c.c[3], 0.0);
    }
}
