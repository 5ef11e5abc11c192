//! Carlson's symmetric elliptic integral `R_D`, written over a [`Scalar`] so that dual numbers
//! carry exact derivatives through it \[Carlson\].
//!
//! `R_D(x, y, z) = (3/2) int_0^inf dt / ((t + x)^(1/2) (t + y)^(1/2) (t + z)^(3/2))`, computed by
//! the duplication theorem and the fifth-order series of Carlson (1995), eqs. (2.28)–(2.31): the
//! relative error of the series is below `3 r` with `r = 2^-53`. The loop count is decided on
//! the values alone, so a dual number follows the same arithmetic and its derivative parts are
//! the derivatives of the same convergent expression.

use crate::scalar::Scalar;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// Carlson's `r`: the series' relative error is below `3 r` once the arguments agree to
/// `(r / 4)^(1/6)`.
const R: f64 = 1.1102230246251565e-16;

#[inline]
fn k<T: Scalar>(c: f64) -> T {
    T::from_f64(c)
}

/// `R_D(x, y, z)` for `x, y >= 0` (at most one zero) and `z > 0`; the caller checks the domain.
pub fn rd<T: Scalar>(x: T, y: T, z: T) -> T {
    let (mut x, mut y, mut z) = (x, y, z);
    let a0 = (x + y + z * k(3.0)) * k(0.2);
    let mut a = a0;
    let spread = [x, y, z]
        .iter()
        .map(|v| (a0.value() - v.value()).abs())
        .fold(0.0_f64, f64::max);
    let q = (R / 4.0).powf(-1.0 / 6.0) * spread;
    let mut scale = 1.0;
    let mut sum = T::zero();
    // each step divides the spread by 4: 60 steps take any double's spread below its mean
    // (the cap guards a mean that underflowed to zero)
    let mut steps = 0;
    while scale * q >= a.value().abs() && steps < 60 {
        steps += 1;
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lam = sx * sy + sx * sz + sy * sz;
        sum += k::<T>(scale) / (sz * (z + lam));
        scale *= 0.25;
        x = (x + lam) * k(0.25);
        y = (y + lam) * k(0.25);
        z = (z + lam) * k(0.25);
        a = (a + lam) * k(0.25);
    }
    let xx = (a - x) / a;
    let yy = (a - y) / a;
    let zz = -(xx + yy) * k(1.0 / 3.0);
    let xy = xx * yy;
    let z2 = zz * zz;
    let e2 = xy - z2 * k(6.0);
    let e3 = (xy * k(3.0) - z2 * k(8.0)) * zz;
    let e4 = (xy - z2) * z2 * k(3.0);
    let e5 = xy * z2 * zz;
    let series = k::<T>(1.0) - e2 * k(3.0 / 14.0) + e3 * k(1.0 / 6.0) + e2 * e2 * k(9.0 / 88.0)
        - e4 * k(3.0 / 22.0)
        - e2 * e3 * k(9.0 / 52.0)
        + e5 * k(3.0 / 26.0);
    k::<T>(scale) * series / (a * a.sqrt()) + sum * k(3.0)
}

/// `int_0^inf dt / ((t + x)^(1/2) (t + y)^(3/2) (t + z)^(3/2)) = -(4/3) dR_D(x, y, z)/dy`, with
/// the derivative carried by a [`Tangent`] (no difference of nearly equal `R_D`, so exact also
/// at `y = z`).
pub fn rd_dy<T: Scalar>(x: T, y: T, z: T) -> T {
    let seed = |v: T, d: f64| Tangent { v, d: k(d) };
    rd(seed(x, 0.0), seed(y, 1.0), seed(z, 0.0)).d * k(-4.0 / 3.0)
}

/// `v + d e` with `e^2 = 0` over any [`Scalar`]: one more derivative on top of those `T`
/// carries (the house's [`crate::dual`] types are over `f64` only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tangent<T> {
    /// Value.
    pub v: T,
    /// Derivative.
    pub d: T,
}

impl<T: Scalar> Add for Tangent<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Tangent {
            v: self.v + o.v,
            d: self.d + o.d,
        }
    }
}
impl<T: Scalar> Sub for Tangent<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Tangent {
            v: self.v - o.v,
            d: self.d - o.d,
        }
    }
}
impl<T: Scalar> Mul for Tangent<T> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Tangent {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
        }
    }
}
impl<T: Scalar> Div for Tangent<T> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let q = self.v / o.v;
        Tangent {
            v: q,
            d: (self.d - q * o.d) / o.v,
        }
    }
}
impl<T: Scalar> Neg for Tangent<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Tangent {
            v: -self.v,
            d: -self.d,
        }
    }
}
impl<T: Scalar> AddAssign for Tangent<T> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<T: Scalar> SubAssign for Tangent<T> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl<T: Scalar> MulAssign for Tangent<T> {
    #[inline]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

impl<T: Scalar> Scalar for Tangent<T> {
    #[inline]
    fn from_f64(x: f64) -> Self {
        Tangent {
            v: T::from_f64(x),
            d: T::zero(),
        }
    }
    #[inline]
    fn value(self) -> f64 {
        self.v.value()
    }
    #[inline]
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        Tangent {
            v: r,
            d: self.d / (r * T::from_f64(2.0)),
        }
    }
    #[inline]
    fn ln(self) -> Self {
        Tangent {
            v: self.v.ln(),
            d: self.d / self.v,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `int_0^inf` of `(t+x)^-p (t+y)^-q (t+z)^-r` by Gauss–Legendre on `t = u^2/(1-u)^2`-type
    /// panels: an independent evaluation for the tests.
    fn by_quadrature(x: f64, y: f64, z: f64, p: f64, q: f64, r: f64) -> f64 {
        // t = tan(theta)^2 maps [0, pi/2) onto [0, inf); dt = 2 tan / cos^2 dtheta
        let n = 4000;
        let (lo, hi) = (0.0_f64, std::f64::consts::FRAC_PI_2);
        let h = (hi - lo) / n as f64;
        let g = [
            -0.906179845938664,
            -0.5384693101056831,
            0.0,
            0.5384693101056831,
            0.906179845938664,
        ];
        let w = [
            0.2369268850561891,
            0.4786286704993665,
            0.5688888888888889,
            0.4786286704993665,
            0.2369268850561891,
        ];
        let mut s = 0.0;
        for i in 0..n {
            let c = lo + (i as f64 + 0.5) * h;
            for (gi, wi) in g.iter().zip(w) {
                let th: f64 = c + 0.5 * h * gi;
                let t = th.tan().powi(2);
                let dt = 2.0 * th.tan() / th.cos().powi(2);
                s += 0.5 * h * wi * dt * (t + x).powf(-p) * (t + y).powf(-q) * (t + z).powf(-r);
            }
        }
        s
    }

    #[test]
    fn rd_matches_carlsons_table_and_the_sphere() {
        // Carlson (1995), the test values of section 3
        assert!((rd(0.0, 2.0, 1.0) - 1.797_210_352_103_388_3).abs() < 1e-15);
        assert!((rd(2.0, 3.0, 4.0) - 0.165_105_272_942_61).abs() < 1e-14);
        for x in [0.25_f64, 1.0, 7.0] {
            assert!((rd(x, x, x) - x.powf(-1.5)).abs() < 1e-15 * x.powf(-1.5));
        }
    }

    #[test]
    fn rd_and_its_y_derivative_match_quadrature() {
        for (x, y, z) in [(1.0, 2.0, 3.0), (4.0, 1.0, 1.0), (0.3, 0.3, 2.0)] {
            let q = 1.5 * by_quadrature(x, y, z, 0.5, 0.5, 1.5);
            assert!((rd(x, y, z) - q).abs() < 1e-12 * q, "{x} {y} {z}");
            let q = by_quadrature(x, y, z, 0.5, 1.5, 1.5);
            assert!((rd_dy(x, y, z) - q).abs() < 1e-12 * q, "{x} {y} {z}");
        }
    }
}
