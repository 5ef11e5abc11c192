//! Dual and hyper-dual numbers: exact first and second derivatives through generic code.
//!
//! A [`Dual`] `v + d e` with `e^2 = 0` carries one directional derivative; a [`HyperDual`]
//! `v + a e1 + b e2 + c e1 e2` with `e1^2 = e2^2 = 0` carries two first derivatives and the mixed
//! second derivative. [`Duals`] and [`Hypers`] carry every direction at once (the `N` first
//! derivatives, and the `N (N + 1) / 2` second ones), so that one pass through generic code
//! replaces a pass per direction or pair; their arithmetic is that of [`Dual`] and
//! [`HyperDual`] operation for operation, so the results agree bitwise. All implement
//! [`Scalar`], so the spectral solver and the body integrals, written once over a `Scalar`,
//! give the derivatives of the mass matrices with respect to the shape exactly (to rounding),
//! with no step size to choose.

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

/// `+=`, `-=`, `*=` from `+`, `-`, `*`, for a type with optional generics:
/// `assign_ops!(Dual)`, `assign_ops!([const N: usize] Duals<N>)`.
macro_rules! assign_ops {
    ([$($g:tt)*] $t:ty) => {
        impl<$($g)*> AddAssign for $t {
            #[inline]
            fn add_assign(&mut self, o: Self) {
                *self = *self + o;
            }
        }
        impl<$($g)*> SubAssign for $t {
            #[inline]
            fn sub_assign(&mut self, o: Self) {
                *self = *self - o;
            }
        }
        impl<$($g)*> MulAssign for $t {
            #[inline]
            fn mul_assign(&mut self, o: Self) {
                *self = *self * o;
            }
        }
    };
    ($t:ty) => {
        assign_ops!([] $t);
    };
}

/// `sqrt` and its first two derivatives at `v`, for the second-order chain rule of
/// [`HyperDual`] and [`Hypers`].
#[inline]
fn sqrt_taylor(v: f64) -> (f64, f64, f64) {
    let r = v.sqrt();
    (r, 0.5 / r, -0.25 / (r * v))
}

/// `ln` and its first two derivatives at `v` (as [`sqrt_taylor`]).
#[inline]
fn ln_taylor(v: f64) -> (f64, f64, f64) {
    (v.ln(), 1.0 / v, -1.0 / (v * v))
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
        let (f0, f1, f2) = sqrt_taylor(self.v);
        self.chain(f0, f1, f2)
    }
    fn ln(self) -> Self {
        let (f0, f1, f2) = ln_taylor(self.v);
        self.chain(f0, f1, f2)
    }
}

/// `v + sum_k d_k e_k`, `e_k e_l = 0`: the value and its `N` first derivatives in one number,
/// so that one pass through generic code gives every first derivative (instead of `N` passes
/// of [`Dual`], each repeating the value's square roots and logarithms).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Duals<const N: usize> {
    /// Value.
    pub v: f64,
    /// Derivatives along the `N` directions.
    pub d: [f64; N],
}

impl<const N: usize> Add for Duals<N> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Duals {
            v: self.v + o.v,
            d: std::array::from_fn(|k| self.d[k] + o.d[k]),
        }
    }
}
impl<const N: usize> Sub for Duals<N> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Duals {
            v: self.v - o.v,
            d: std::array::from_fn(|k| self.d[k] - o.d[k]),
        }
    }
}
// the product and quotient rules: sums inside a product are the point
#[allow(clippy::suspicious_arithmetic_impl)]
impl<const N: usize> Mul for Duals<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Duals {
            v: self.v * o.v,
            d: std::array::from_fn(|k| self.d[k] * o.v + self.v * o.d[k]),
        }
    }
}
// the product and quotient rules: sums inside a product are the point
#[allow(clippy::suspicious_arithmetic_impl)]
impl<const N: usize> Div for Duals<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let q = self.v / o.v;
        Duals {
            v: q,
            d: std::array::from_fn(|k| (self.d[k] - q * o.d[k]) / o.v),
        }
    }
}
impl<const N: usize> Neg for Duals<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Duals {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}
assign_ops!([const N: usize] Duals<N>);

impl<const N: usize> Scalar for Duals<N> {
    fn from_f64(x: f64) -> Self {
        Duals { v: x, d: [0.0; N] }
    }
    fn value(self) -> f64 {
        self.v
    }
    // as Dual's, operation for operation (bitwise the same derivatives)
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        Duals {
            v: r,
            d: self.d.map(|x| x / (2.0 * r)),
        }
    }
    fn ln(self) -> Self {
        Duals {
            v: self.v.ln(),
            d: self.d.map(|x| x / self.v),
        }
    }
}

/// `v`, the `N` first derivatives `d_k` and the `H = N (N + 1) / 2` second derivatives
/// `h_kl`, `k <= l` (row by row of the upper triangle, [`Hypers::pair`]), in one number: one
/// pass through generic code instead of the `N (N + 1) / 2` passes of [`HyperDual`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hypers<const N: usize, const H: usize> {
    /// Value.
    pub v: f64,
    /// First derivatives.
    pub d: [f64; N],
    /// Second derivatives `d_k d_l`, `k <= l`.
    pub h: [f64; H],
}

/// The index of the pair `(k, l)`, `k <= l`, of `n` directions in the upper triangle taken row
/// by row: the order of [`Hypers::h`].
pub const fn pair_index(k: usize, l: usize, n: usize) -> usize {
    k * n - k * (k + 1) / 2 + l
}

impl<const N: usize, const H: usize> Hypers<N, H> {
    /// The pairs `(k, l)`, `k <= l`, in the order of [`Hypers::h`].
    pub const PAIRS: [(usize, usize); H] = Self::pairs();

    /// The pairs, computed (`H` must be `N (N + 1) / 2`: checked when compiled).
    const fn pairs() -> [(usize, usize); H] {
        assert!(H == N * (N + 1) / 2, "H must be N (N + 1) / 2");
        let mut out = [(0, 0); H];
        let (mut k, mut l, mut i) = (0, 0, 0);
        while i < H {
            out[i] = (k, l);
            i += 1;
            l += 1;
            if l == N {
                k += 1;
                l = k;
            }
        }
        out
    }

    /// The index of `(k, l)` (`k <= l`) in [`Hypers::h`].
    pub const fn pair(k: usize, l: usize) -> usize {
        pair_index(k, l, N)
    }

    /// `f(self)` for a scalar function with value `f0` and derivatives `f1`, `f2`.
    #[inline]
    fn chain(self, f0: f64, f1: f64, f2: f64) -> Self {
        let p = Self::PAIRS;
        Hypers {
            v: f0,
            d: self.d.map(|x| f1 * x),
            h: std::array::from_fn(|i| {
                let (k, l) = p[i];
                f1 * self.h[i] + f2 * self.d[k] * self.d[l]
            }),
        }
    }
}

impl<const N: usize, const H: usize> Add for Hypers<N, H> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Hypers {
            v: self.v + o.v,
            d: std::array::from_fn(|k| self.d[k] + o.d[k]),
            h: std::array::from_fn(|i| self.h[i] + o.h[i]),
        }
    }
}
impl<const N: usize, const H: usize> Sub for Hypers<N, H> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Hypers {
            v: self.v - o.v,
            d: std::array::from_fn(|k| self.d[k] - o.d[k]),
            h: std::array::from_fn(|i| self.h[i] - o.h[i]),
        }
    }
}
// the product and quotient rules: sums inside a product are the point
#[allow(clippy::suspicious_arithmetic_impl)]
impl<const N: usize, const H: usize> Mul for Hypers<N, H> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let p = Self::PAIRS;
        Hypers {
            v: self.v * o.v,
            d: std::array::from_fn(|k| self.d[k] * o.v + self.v * o.d[k]),
            h: std::array::from_fn(|i| {
                let (k, l) = p[i];
                self.h[i] * o.v + self.d[k] * o.d[l] + self.d[l] * o.d[k] + self.v * o.h[i]
            }),
        }
    }
}
impl<const N: usize, const H: usize> Div for Hypers<N, H> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = o.chain(1.0 / o.v, -1.0 / (o.v * o.v), 2.0 / (o.v * o.v * o.v));
        self * inv
    }
}
impl<const N: usize, const H: usize> Neg for Hypers<N, H> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Hypers {
            v: -self.v,
            d: self.d.map(|x| -x),
            h: self.h.map(|x| -x),
        }
    }
}
assign_ops!([const N: usize, const H: usize] Hypers<N, H>);

impl<const N: usize, const H: usize> Scalar for Hypers<N, H> {
    fn from_f64(x: f64) -> Self {
        Hypers {
            v: x,
            d: [0.0; N],
            h: [0.0; H],
        }
    }
    fn value(self) -> f64 {
        self.v
    }
    fn sqrt(self) -> Self {
        let (f0, f1, f2) = sqrt_taylor(self.v);
        self.chain(f0, f1, f2)
    }
    fn ln(self) -> Self {
        let (f0, f1, f2) = ln_taylor(self.v);
        self.chain(f0, f1, f2)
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

    fn g<T: Scalar>(x: &[T]) -> T {
        // g = sqrt(1 + x0^2 x1) ln(3 + x2) / (2 - x0 x2)
        (T::one() + x[0] * x[0] * x[1]).sqrt() * (T::from_f64(3.0) + x[2]).ln()
            / (T::from_f64(2.0) - x[0] * x[2])
    }

    #[test]
    fn one_multi_direction_pass_equals_the_passes_per_direction() {
        let x = [0.4, -0.3, 0.7];
        let seed = |k: usize| -> [Dual; 3] {
            std::array::from_fn(|j| Dual {
                v: x[j],
                d: if j == k { 1.0 } else { 0.0 },
            })
        };
        let multi = g(&std::array::from_fn::<_, 3, _>(|j| Duals::<3> {
            v: x[j],
            d: std::array::from_fn(|k| if j == k { 1.0 } else { 0.0 }),
        }));
        let hyper = g(&std::array::from_fn::<_, 3, _>(|j| Hypers::<3, 6> {
            v: x[j],
            d: std::array::from_fn(|k| if j == k { 1.0 } else { 0.0 }),
            h: [0.0; 6],
        }));
        assert_eq!(Hypers::<3, 6>::PAIRS[Hypers::<3, 6>::pair(1, 2)], (1, 2));
        for k in 0..3 {
            let one = g(&seed(k));
            assert!((multi.d[k] - one.d).abs() <= 1e-15 * one.d.abs().max(1.0));
            assert!((hyper.d[k] - one.d).abs() <= 1e-15 * one.d.abs().max(1.0));
            for l in k..3 {
                let hd = g(&std::array::from_fn::<_, 3, _>(|j| HyperDual {
                    v: x[j],
                    a: if j == k { 1.0 } else { 0.0 },
                    b: if j == l { 1.0 } else { 0.0 },
                    c: 0.0,
                }));
                let got = hyper.h[Hypers::<3, 6>::pair(k, l)];
                assert!((got - hd.c).abs() <= 1e-14 * hd.c.abs().max(1.0), "{k}{l}");
                // and against central differences of the exact first derivative
                let h = 1e-6;
                let mut xp = x;
                xp[l] += h;
                let mut xm = x;
                xm[l] -= h;
                let dk = |y: [f64; 3]| {
                    g(&std::array::from_fn::<_, 3, _>(|j| Dual {
                        v: y[j],
                        d: if j == k { 1.0 } else { 0.0 },
                    }))
                    .d
                };
                let fd = (dk(xp) - dk(xm)) / (2.0 * h);
                assert!((got - fd).abs() < 1e-8, "{k}{l}: {got} vs {fd}");
            }
        }
        assert!((multi.v - g(&x)).abs() < 1e-15 && (hyper.v - g(&x)).abs() < 1e-15);
    }
}
