//! Dual and hyper-dual numbers: exact first and second derivatives through generic code.
//!
//! A [`Dual`] `v + d e` with `e^2 = 0` carries one directional derivative; a [`HyperDual`]
//! `v + a e1 + b e2 + c e1 e2` with `e1^2 = e2^2 = 0` carries two first derivatives and the mixed
//! second derivative. Both implement [`Scalar`], so the spectral solver and the body integrals,
//! written once over a `Scalar`, give the derivatives of the mass matrices with respect to the
//! shape exactly (to rounding), with no step size to choose.

use crate::scalar::Scalar;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// `v + d e`, `e^2 = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual {
    /// Value.
    pub v: f64,
    /// Derivative.
    pub d: f64,
}

/// `v + a e1 + b e2 + c e1 e2`, `e1^2 = e2^2 = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HyperDual {
    /// Value.
    pub v: f64,
    /// Derivative along the first direction.
    pub a: f64,
    /// Derivative along the second direction.
    pub b: f64,
    /// Mixed second derivative.
    pub c: f64,
}

macro_rules! assign_ops {
    ($t:ty) => {
        impl AddAssign for $t {
            #[inline]
            fn add_assign(&mut self, o: Self) {
                *self = *self + o;
            }
        }
        impl SubAssign for $t {
            #[inline]
            fn sub_assign(&mut self, o: Self) {
                *self = *self - o;
            }
        }
        impl MulAssign for $t {
            #[inline]
            fn mul_assign(&mut self, o: Self) {
                *self = *self * o;
            }
        }
    };
}

impl Add for Dual {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Dual {
            v: self.v + o.v,
            d: self.d + o.d,
        }
    }
}
impl Sub for Dual {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Dual {
            v: self.v - o.v,
            d: self.d - o.d,
        }
    }
}
impl Mul for Dual {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Dual {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
        }
    }
}
impl Div for Dual {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let q = self.v / o.v;
        Dual {
            v: q,
            d: (self.d - q * o.d) / o.v,
        }
    }
}
impl Neg for Dual {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Dual {
            v: -self.v,
            d: -self.d,
        }
    }
}
assign_ops!(Dual);

impl Scalar for Dual {
    fn from_f64(x: f64) -> Self {
        Dual { v: x, d: 0.0 }
    }
    fn value(self) -> f64 {
        self.v
    }
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        Dual {
            v: r,
            d: self.d / (2.0 * r),
        }
    }
    fn ln(self) -> Self {
        Dual {
            v: self.v.ln(),
            d: self.d / self.v,
        }
    }
}

impl Add for HyperDual {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        HyperDual {
            v: self.v + o.v,
            a: self.a + o.a,
            b: self.b + o.b,
            c: self.c + o.c,
        }
    }
}
impl Sub for HyperDual {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        HyperDual {
            v: self.v - o.v,
            a: self.a - o.a,
            b: self.b - o.b,
            c: self.c - o.c,
        }
    }
}
impl Mul for HyperDual {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        HyperDual {
            v: self.v * o.v,
            a: self.a * o.v + self.v * o.a,
            b: self.b * o.v + self.v * o.b,
            c: self.c * o.v + self.a * o.b + self.b * o.a + self.v * o.c,
        }
    }
}
impl HyperDual {
    /// `f(self)` for a scalar function with value `f0`, first and second derivatives `f1`, `f2`.
    #[inline]
    fn chain(self, f0: f64, f1: f64, f2: f64) -> Self {
        HyperDual {
            v: f0,
            a: f1 * self.a,
            b: f1 * self.b,
            c: f1 * self.c + f2 * self.a * self.b,
        }
    }
}
impl Div for HyperDual {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = o.chain(1.0 / o.v, -1.0 / (o.v * o.v), 2.0 / (o.v * o.v * o.v));
        self * inv
    }
}
impl Neg for HyperDual {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        HyperDual {
            v: -self.v,
            a: -self.a,
            b: -self.b,
            c: -self.c,
        }
    }
}
assign_ops!(HyperDual);

impl Scalar for HyperDual {
    fn from_f64(x: f64) -> Self {
        HyperDual {
            v: x,
            a: 0.0,
            b: 0.0,
            c: 0.0,
        }
    }
    fn value(self) -> f64 {
        self.v
    }
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        self.chain(r, 0.5 / r, -0.25 / (r * self.v))
    }
    fn ln(self) -> Self {
        self.chain(self.v.ln(), 1.0 / self.v, -1.0 / (self.v * self.v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f<T: Scalar>(x: T) -> T {
        // f(x) = sqrt(1 + x^2) / (2 - x)
        (T::one() + x * x).sqrt() / (T::from_f64(2.0) - x)
    }

    #[test]
    fn derivatives_of_a_rational_square_root() {
        let x = 0.7f64;
        let h = 1e-5;
        let fd1 = (f(x + h) - f(x - h)) / (2.0 * h);
        let fd2 = (f(x + h) - 2.0 * f(x) + f(x - h)) / (h * h);
        let d = f(Dual { v: x, d: 1.0 });
        assert!((d.v - f(x)).abs() < 1e-15 && (d.d - fd1).abs() < 1e-9);
        let hd = f(HyperDual {
            v: x,
            a: 1.0,
            b: 1.0,
            c: 0.0,
        });
        assert!((hd.a - fd1).abs() < 1e-9 && (hd.b - fd1).abs() < 1e-9);
        assert!((hd.c - fd2).abs() < 1e-5, "{} {}", hd.c, fd2);
    }
}
