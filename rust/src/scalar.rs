//! Scalars and complex numbers over them.
//!
//! The spectral solver and the body integrals are written once over a [`Scalar`], so that the
//! same code runs on `f64` and, for exact shape derivatives of the connection and its curvature,
//! on dual numbers. [`Cx`] is a complex number with components of any scalar type; only the
//! operations the Laurent arithmetic needs are provided.

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real scalar: `f64`, or a number type that carries derivatives along.
pub trait Scalar:
    Copy
    + Debug
    + Send
    + Sync
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// The constant `x`.
    fn from_f64(x: f64) -> Self;
    /// The plain value (the real part of a dual number), used for tests and admissibility.
    fn value(self) -> f64;
    /// The square root.
    fn sqrt(self) -> Self;
    /// The natural logarithm.
    fn ln(self) -> Self;
    /// Zero.
    fn zero() -> Self {
        Self::from_f64(0.0)
    }
    /// One.
    fn one() -> Self {
        Self::from_f64(1.0)
    }
}

impl Scalar for f64 {
    #[inline]
    fn from_f64(x: f64) -> Self {
        x
    }
    #[inline]
    fn value(self) -> f64 {
        self
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn ln(self) -> Self {
        f64::ln(self)
    }
}

/// A complex number `re + i im` over a scalar type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cx<T> {
    /// Real part.
    pub re: T,
    /// Imaginary part.
    pub im: T,
}

impl<T: Scalar> Cx<T> {
    /// `re + i im`.
    #[inline]
    pub fn new(re: T, im: T) -> Self {
        Cx { re, im }
    }
    /// Zero.
    #[inline]
    pub fn zero() -> Self {
        Cx::new(T::zero(), T::zero())
    }
    /// The real number `re`.
    #[inline]
    pub fn real(re: T) -> Self {
        Cx::new(re, T::zero())
    }
    /// The imaginary unit.
    #[inline]
    pub fn i() -> Self {
        Cx::new(T::zero(), T::one())
    }
    /// Complex conjugate.
    #[inline]
    pub fn conj(self) -> Self {
        Cx::new(self.re, -self.im)
    }
    /// `i * self`.
    #[inline]
    pub fn mul_i(self) -> Self {
        Cx::new(-self.im, self.re)
    }
    /// Multiplication by a real scalar.
    #[inline]
    pub fn scale(self, k: T) -> Self {
        Cx::new(self.re * k, self.im * k)
    }
    /// `|self|^2`.
    #[inline]
    pub fn norm_sqr(self) -> T {
        self.re * self.re + self.im * self.im
    }
    /// `Re(self * conj(other))`, the Euclidean inner product of the two plane vectors.
    #[inline]
    pub fn dot(self, other: Self) -> T {
        self.re * other.re + self.im * other.im
    }
}

impl<T: Scalar> Cx<T> {
    /// `e^{i t}` for a constant angle `t`.
    #[inline]
    pub fn cis_const(t: f64) -> Self {
        Cx::new(T::from_f64(t.cos()), T::from_f64(t.sin()))
    }
}

impl Cx<f64> {
    /// `e^{i t}`.
    #[inline]
    pub fn cis(t: f64) -> Self {
        Cx::new(t.cos(), t.sin())
    }
    /// Modulus.
    #[inline]
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
    /// `self / other`.
    #[inline]
    pub fn quot(self, other: Self) -> Self {
        let d = other.norm_sqr();
        Cx::new(
            (self.re * other.re + self.im * other.im) / d,
            (self.im * other.re - self.re * other.im) / d,
        )
    }
}

impl<T: Scalar> Add for Cx<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Cx::new(self.re + o.re, self.im + o.im)
    }
}

impl<T: Scalar> Sub for Cx<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Cx::new(self.re - o.re, self.im - o.im)
    }
}

impl<T: Scalar> Mul for Cx<T> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Cx::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}

impl<T: Scalar> Neg for Cx<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Cx::new(-self.re, -self.im)
    }
}

impl<T: Scalar> AddAssign for Cx<T> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.re += o.re;
        self.im += o.im;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn complex_arithmetic_matches_hand_values() {
        let a = Cx::new(1.0, 2.0);
        let b = Cx::new(-3.0, 0.5);
        assert_eq!(a * b, Cx::new(-4.0, -5.5));
        assert_eq!(a.mul_i(), Cx::new(-2.0, 1.0));
        assert_eq!(a.dot(b), -2.0);
        let q = (a * b).quot(b);
        assert!((q - a).norm_sqr() < 1e-30);
    }
}
