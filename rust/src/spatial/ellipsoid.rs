//! Ellipsoids: Lamb's added masses through Carlson's `R_D` \[Lamb, §§ 114–115, 373\].
//!
//! For semi-axes `a, b, c` along the body axes `x, y, z`, with
//! `Delta = sqrt((a^2 + l)(b^2 + l)(c^2 + l))`,
//! `alpha_0 = abc int_0^inf dl / ((a^2 + l) Delta) = (2/3) abc R_D(b^2, c^2, a^2)` (and `beta_0`,
//! `gamma_0` by cycling the axes), the translational added mass is `m_x = rho V alpha_0 / (2 -
//! alpha_0)`. For the rotation about `x` Lamb's `(rho V / 5) (b^2 - c^2)^2 (gamma_0 - beta_0) /
//! (2 (b^2 - c^2) + (b^2 + c^2)(beta_0 - gamma_0))` is written with
//! `gamma_0 - beta_0 = (b^2 - c^2) J_x`, `J_x = abc int_0^inf dl / ((b^2 + l)(c^2 + l) Delta)`:
//! `m_rot,x = (rho V / 5) (b^2 - c^2)^2 J_x / (2 - (b^2 + c^2) J_x)`, which has no `0/0` at
//! `b = c` (a spheroid about its axis: zero). `J_x` is `-(4/3) dR_D/dy` ([`super::carlson::rd_dy`]).
//! All of it is generic over a [`Scalar`], so dual numbers give exact derivatives in `a, b, c`.

use super::carlson::{rd, rd_dy, Tangent};
use crate::dual::Dual;
use crate::error::{Error, Result};
use crate::scalar::Scalar;

/// `(alpha_0, beta_0, gamma_0)` and `(J_x, J_y, J_z)` of the ellipsoid with semi-axes `axes`.
pub fn lamb_integrals<T: Scalar>(axes: [T; 3]) -> ([T; 3], [T; 3]) {
    let [a, b, c] = axes;
    let abc = a * b * c;
    let (a2, b2, c2) = (a * a, b * b, c * c);
    let two3 = T::from_f64(2.0 / 3.0);
    let alpha = [
        two3 * abc * rd(b2, c2, a2),
        two3 * abc * rd(c2, a2, b2),
        two3 * abc * rd(a2, b2, c2),
    ];
    let j = [
        abc * rd_dy(a2, b2, c2),
        abc * rd_dy(b2, c2, a2),
        abc * rd_dy(c2, a2, b2),
    ];
    (alpha, j)
}

/// The smallest and largest semi-axis (`rho a^5` stays a finite double).
pub const AXIS_RANGE: (f64, f64) = (1e-30, 1e30);

/// Checks that the semi-axes are finite, positive and in [`AXIS_RANGE`].
pub fn check_axes(axes: &[f64]) -> Result<[f64; 3]> {
    if axes.len() != 3 {
        return Err(Error::Input(format!(
            "an ellipsoid has 3 semi-axes, got {}",
            axes.len()
        )));
    }
    for (i, &a) in axes.iter().enumerate() {
        if !(a.is_finite() && a > 0.0) {
            return Err(Error::Shape(format!(
                "semi-axis {i} is {a}; semi-axes must be finite and > 0"
            )));
        }
        if !(AXIS_RANGE.0..=AXIS_RANGE.1).contains(&a) {
            return Err(Error::Shape(format!(
                "semi-axis {i} is {a:e}; semi-axes must be in [{:e}, {:e}] (the rotational added \
                 mass grows as the fifth power of the size)",
                AXIS_RANGE.0, AXIS_RANGE.1
            )));
        }
    }
    Ok([axes[0], axes[1], axes[2]])
}

/// The fluid's added mass of the ellipsoid about its centre, in its axes:
/// `(m_x, m_y, m_z, m_rot,x, m_rot,y, m_rot,z)`; the 6x6 tensor is diagonal.
pub fn added_mass<T: Scalar>(axes: [T; 3], rho: f64) -> [T; 6] {
    let [a, b, c] = axes;
    let (alpha, j) = lamb_integrals(axes);
    let v = T::from_f64(4.0 * std::f64::consts::PI / 3.0 * rho) * a * b * c;
    let two = T::from_f64(2.0);
    let sq = [a * a, b * b, c * c];
    let mut out = [T::zero(); 6];
    for i in 0..3 {
        out[i] = v * alpha[i] / (two - alpha[i]);
        let (p, q) = (sq[(i + 1) % 3], sq[(i + 2) % 3]);
        let d = p - q;
        out[3 + i] = v * T::from_f64(0.2) * d * d * j[i] / (two - (p + q) * j[i]);
    }
    out
}

/// `d(added mass)/d(semi-axis j)` for `j = 0, 1, 2`, exact (dual numbers through Carlson).
pub fn added_mass_jacobian(axes: [f64; 3], rho: f64) -> [[f64; 6]; 3] {
    std::array::from_fn(|j| {
        let dual = std::array::from_fn(|i| Dual {
            v: axes[i],
            d: if i == j { 1.0 } else { 0.0 },
        });
        added_mass(dual, rho).map(|x| x.d)
    })
}

/// `d^2(added mass) / d(semi-axis i) d(semi-axis j)`, `[i][j]`, exact: a [`Tangent`] over
/// dual numbers through Carlson's `R_D` (one derivative each).
pub fn added_mass_hessian(axes: [f64; 3], rho: f64) -> [[[f64; 6]; 3]; 3] {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let x = std::array::from_fn(|k| Tangent {
                v: Dual {
                    v: axes[k],
                    d: if k == j { 1.0 } else { 0.0 },
                },
                d: Dual {
                    v: if k == i { 1.0 } else { 0.0 },
                    d: 0.0,
                },
            });
            added_mass(x, rho).map(|t| t.d.d)
        })
    })
}

/// The uniform solid ellipsoid's own mass matrix `(M, M, M, I_x, I_y, I_z)`,
/// `I_x = M (b^2 + c^2) / 5`.
pub fn body_mass<T: Scalar>(axes: [T; 3], mass: f64) -> [T; 6] {
    let sq = [axes[0] * axes[0], axes[1] * axes[1], axes[2] * axes[2]];
    let m = T::from_f64(mass);
    let mut out = [m; 6];
    for i in 0..3 {
        out[3 + i] = m * T::from_f64(0.2) * (sq[(i + 1) % 3] + sq[(i + 2) % 3]);
    }
    out
}

/// Lamb's coefficients `(k1, k2, k')` of the prolate spheroid with axis ratio `ratio >= 1`
/// (axis along `x`): the added masses along and across the axis and about a transverse axis,
/// each over the displaced fluid's mass (moment of inertia for `k'`, `rho V (a^2 + b^2) / 5`).
pub fn lamb_coefficients(ratio: f64) -> Result<[f64; 3]> {
    if !(ratio.is_finite() && ratio >= 1.0) {
        return Err(Error::Input(format!(
            "ratio={ratio}: a prolate spheroid's axis ratio must be finite and >= 1"
        )));
    }
    let axes = [ratio, 1.0, 1.0];
    let m = added_mass(axes, 1.0);
    let v = 4.0 * std::f64::consts::PI / 3.0 * ratio;
    Ok([m[0] / v, m[1] / v, m[4] / (v * (ratio * ratio + 1.0) / 5.0)])
}
