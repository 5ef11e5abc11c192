//! Rigid bodies in SE(3) and Kirchhoff's equations \[Lamb, § 124\], \[Leonard\].
//!
//! A pose is a unit quaternion `q = (w, x, y, z)` (body to space) and a position `X`. The
//! body-frame velocity is `xi = (V, Omega)`, the body-frame impulse `mu = (P, Pi) = M xi` with
//! the 6x6 mass matrix `M` (body + fluid, about the body frame's origin). Kirchhoff's equations
//! `P' = P x Omega`, `Pi' = Pi x Omega + P x V` say that the spatial impulse
//! `(R P, R Pi + X x R P)` is constant; `q' = q (0, Omega) / 2`, `X' = R V` reconstruct the
//! motion. The state is `(mu, q, X)`, 13 numbers.
//!
//! The energy `mu . M^-1 mu / 2`, the Casimirs `|P|^2`, `P . Pi` and `|q|^2` are quadratic
//! invariants of this vector field, so the Gauss–Legendre integrator ([`super::gauss`]) keeps
//! them to rounding.

use crate::error::{Error, Result};

/// A vector of `R^3`.
pub type V3 = [f64; 3];
/// A 6x6 matrix, row-major.
pub type M6 = [[f64; 6]; 6];

/// `a x b`.
#[inline]
pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `a . b`.
#[inline]
pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `|a|`.
#[inline]
pub fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// The rotation matrix of the quaternion `q` (normalised on the fly), row-major.
pub fn rotation(q: [f64; 4]) -> [[f64; 3]; 3] {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let [w, x, y, z] = [q[0] / n, q[1] / n, q[2] / n, q[3] / n];
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// `R v`.
#[inline]
pub fn apply(r: &[[f64; 3]; 3], v: V3) -> V3 {
    [dot(r[0], v), dot(r[1], v), dot(r[2], v)]
}

/// `q (0, w) / 2`: the quaternion's rate for the body angular velocity `w`.
#[inline]
pub fn quaternion_rate(q: [f64; 4], w: V3) -> [f64; 4] {
    [
        0.5 * (-q[1] * w[0] - q[2] * w[1] - q[3] * w[2]),
        0.5 * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]),
        0.5 * (q[0] * w[1] + q[3] * w[0] - q[1] * w[2]),
        0.5 * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]),
    ]
}

/// The body-frame rates of Kirchhoff's equations: `(P x Omega, Pi x Omega + P x V)`
/// (`ad*_xi mu` in the sign convention of the module).
#[inline]
pub fn coadjoint(mu: &[f64], xi: &[f64]) -> [f64; 6] {
    let (p, pi) = ([mu[0], mu[1], mu[2]], [mu[3], mu[4], mu[5]]);
    let (v, w) = ([xi[0], xi[1], xi[2]], [xi[3], xi[4], xi[5]]);
    let a = cross(p, w);
    let b = cross(pi, w);
    let c = cross(p, v);
    [a[0], a[1], a[2], b[0] + c[0], b[1] + c[1], b[2] + c[2]]
}

/// The inverse of a symmetric positive-definite 6x6 matrix by Cholesky; `Error::Input` if it is
/// not symmetric positive definite (`what` names it).
pub fn spd_inverse(m: &M6, what: &str) -> Result<M6> {
    let mut l = [[0.0; 6]; 6];
    let scale = (0..6).map(|i| m[i][i].abs()).fold(0.0_f64, f64::max);
    for i in 0..6 {
        for j in 0..6 {
            if !m[i][j].is_finite()
                || (m[i][j] - m[j][i]).abs() > 1e-12 * scale.max(f64::MIN_POSITIVE)
            {
                return Err(Error::Input(format!(
                    "{what} must be finite and symmetric; entry ({i}, {j}) is {} against {}",
                    m[i][j], m[j][i]
                )));
            }
        }
    }
    for j in 0..6 {
        let mut d = m[j][j];
        for k in 0..j {
            d -= l[j][k] * l[j][k];
        }
        if !(d > 1e-14 * scale) {
            return Err(Error::Input(format!(
                "{what} must be positive definite; its pivot {j} is {d:e} (largest diagonal {scale:e})"
            )));
        }
        l[j][j] = d.sqrt();
        for i in j + 1..6 {
            let mut s = m[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            l[i][j] = s / l[j][j];
        }
    }
    let mut inv = [[0.0; 6]; 6];
    for col in 0..6 {
        let mut y = [0.0; 6];
        for i in 0..6 {
            let mut s = if i == col { 1.0 } else { 0.0 };
            for k in 0..i {
                s -= l[i][k] * y[k];
            }
            y[i] = s / l[i][i];
        }
        for i in (0..6).rev() {
            let mut s = y[i];
            for k in i + 1..6 {
                s -= l[k][i] * inv[k][col];
            }
            inv[i][col] = s / l[i][i];
        }
    }
    Ok(inv)
}

/// `M x` for a 6x6 `M`.
#[inline]
pub fn mul6(m: &M6, x: &[f64]) -> [f64; 6] {
    let mut out = [0.0; 6];
    for i in 0..6 {
        out[i] = (0..6).map(|j| m[i][j] * x[j]).sum();
    }
    out
}

/// Kirchhoff's equations for one rigid body with mass matrix `M` (body + fluid).
#[derive(Clone, Debug)]
pub struct Kirchhoff {
    /// `M^-1`.
    pub inverse: M6,
}

impl Kirchhoff {
    /// The body with mass matrix `m` (symmetric positive definite).
    pub fn new(m: &M6) -> Result<Self> {
        Ok(Kirchhoff {
            inverse: spd_inverse(m, "the mass matrix")?,
        })
    }

    /// The rate of the state `y = (mu, q, X)` into `dy`.
    pub fn rate(&self, y: &[f64], dy: &mut [f64]) {
        let xi = mul6(&self.inverse, &y[..6]);
        rate_with(y, &xi, dy);
    }

    /// The kinetic energy `mu . M^-1 mu / 2`.
    pub fn energy(&self, mu: &[f64]) -> f64 {
        0.5 * dot6(mu, &mul6(&self.inverse, mu))
    }
}

/// `mu . nu` in `R^6`.
#[inline]
pub fn dot6(a: &[f64], b: &[f64]) -> f64 {
    (0..6).map(|i| a[i] * b[i]).sum()
}

/// The rate of `(mu, q, X)` for the body velocity `xi`: Kirchhoff's equations and the
/// reconstruction `q' = q (0, Omega) / 2`, `X' = R(q) V`.
pub fn rate_with(y: &[f64], xi: &[f64], dy: &mut [f64]) {
    let mu_rate = coadjoint(&y[..6], xi);
    dy[..6].copy_from_slice(&mu_rate);
    let q = [y[6], y[7], y[8], y[9]];
    dy[6..10].copy_from_slice(&quaternion_rate(q, [xi[3], xi[4], xi[5]]));
    let r = rotation(q);
    dy[10..13].copy_from_slice(&apply(&r, [xi[0], xi[1], xi[2]]));
}

/// The invariants of a state `(mu, q, X)`: `[|P|^2, P . Pi, |q|^2]` and the spatial impulse
/// `(R P, R Pi + X x R P)`.
pub fn invariants(y: &[f64]) -> ([f64; 3], [f64; 6]) {
    let (p, pi) = ([y[0], y[1], y[2]], [y[3], y[4], y[5]]);
    let q = [y[6], y[7], y[8], y[9]];
    let r = rotation(q);
    let (rp, rpi) = (apply(&r, p), apply(&r, pi));
    let xrp = cross([y[10], y[11], y[12]], rp);
    let qq = q.iter().map(|v| v * v).sum();
    (
        [dot(p, p), dot(p, pi), qq],
        [
            rp[0],
            rp[1],
            rp[2],
            rpi[0] + xrp[0],
            rpi[1] + xrp[1],
            rpi[2] + xrp[2],
        ],
    )
}
