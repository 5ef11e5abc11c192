//! First shape derivatives of the source solve ([`super::sources`]): exact for the discrete
//! solve with its sources frozen, converging to the true derivatives with the resolution.
//!
//! At a resolution the sources `y_s` are held fixed (any sources inside the body represent the
//! same exterior field, so the exact solution's derivative does not depend on them) and the
//! nodes move with the family, `dx_k = dX/ds_j` at the node's fixed `(u, v)`. The area vector
//! `a = w X_v x X_u` moves by `w (dX_v x X_u + X_v x dX_u)`, the Fourier derivatives of `dX`
//! on the same continued grid. With `t = x - y_s`, `rho = |t|`, `alpha = |a|` the row entries
//! `A = -(t . a) alpha^-1/2 rho^-3` and the data `b = (a, x x a) alpha^-1/2` move by
//!
//! `dA = -(dx . a + t . da) alpha^-1/2 rho^-3 + (t . a) rho^-3 alpha^-1/2 (dalpha / (2 alpha)
//!   + 3 (t . dx) / rho^2)`, `dalpha = a . da / alpha`,
//!
//! and the strengths by `dq = (A^T A)^-1 dA^T (b - A q) + A^+ (db - dA q)`, the first term
//! through the QR's `R^-1 R^-T`, the second a least-squares solve with the same factor, as in
//! [`super::sensitivity`]. The form `K_ij = -rho_f sum_k phi_i(x_k) G_j(k)`
//! (`G = (a, x x a)`) moves by `dphi = sum_s dq_s / rho - q_s (t . dx) / rho^3` and `dG`.

use super::rigid::{cross, dot, M6};
use super::sources::{adapt, fit, grid_parameters, sample, unit_length, Parametric, Rung};
use super::spectral;
use super::star::{difference, Info};
use crate::error::{Error, Result};
use crate::memory;
use faer::linalg::solvers::SolveLstsq;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, Par};

/// A closed surface `X(u, v; s)` with parameters.
pub trait SurfaceFamily: Parametric {
    /// The number of parameters.
    fn n_params(&self) -> usize;
    /// `dX / ds_j` at the points `(u_k, v_k)`.
    fn point_derivatives(&self, u: &[f64], v: &[f64], j: usize) -> Result<Vec<[f64; 3]>>;
    /// How far the surface moves per unit parameter, relative to its size (as
    /// [`super::sensitivity::Varying::param_scale`]).
    fn param_scale(&self) -> f64 {
        1.0
    }
}

impl SurfaceFamily for super::sources::EllipsoidMap {
    fn n_params(&self) -> usize {
        3
    }
    fn point_derivatives(&self, u: &[f64], v: &[f64], j: usize) -> Result<Vec<[f64; 3]>> {
        Ok(u.iter()
            .zip(v)
            .map(|(&u, &v)| {
                let e = [v.sin() * u.cos(), v.sin() * u.sin(), v.cos()];
                std::array::from_fn(|i| if i == j { e[i] } else { 0.0 })
            })
            .collect())
    }
}

/// A varying star-shaped surface about its moving centre of mass: `X = r e_r - c(s)`,
/// `dX/ds_j = dr_j e_r - dc_j`.
pub struct VaryingStarMap<'a> {
    /// The surface.
    pub surface: &'a dyn super::sensitivity::Varying,
    /// The centre subtracted.
    pub centre: [f64; 3],
    /// Its derivative along each parameter.
    pub dcentre: Vec<[f64; 3]>,
}

impl Parametric for VaryingStarMap<'_> {
    fn points(&self, u: &[f64], v: &[f64]) -> Result<Vec<[f64; 3]>> {
        super::sources::StarMap {
            surface: self.surface,
            centre: self.centre,
        }
        .points(u, v)
    }
}

impl SurfaceFamily for VaryingStarMap<'_> {
    fn n_params(&self) -> usize {
        self.surface.n_params()
    }
    fn point_derivatives(&self, u: &[f64], v: &[f64], j: usize) -> Result<Vec<[f64; 3]>> {
        let dc = self.dcentre[j];
        Ok(u.iter()
            .zip(v)
            .map(|(&u, &v)| {
                let dr = self.surface.radius_derivative(v, u, j).0;
                let e = [v.sin() * u.cos(), v.sin() * u.sin(), v.cos()];
                std::array::from_fn(|i| dr * e[i] - dc[i])
            })
            .collect())
    }
    fn param_scale(&self) -> f64 {
        self.surface.param_scale()
    }
}

/// A form and its derivative along each parameter, `6 x 6` row-major each.
pub type Jacobian = (Vec<f64>, Vec<Vec<f64>>);

/// `sum_k phi_ki G_kj`, `6 x 6` row-major, times `-rho`.
fn contract(rho: f64, phi: &Mat<f64>, g: &Mat<f64>) -> Vec<f64> {
    let m = phi.transpose() * g;
    (0..36).map(|x| -rho * m[(x / 6, x % 6)]).collect()
}

/// The form at resolution `n` and its exact derivative along every parameter, on the family
/// divided by `len`, and the map's Fourier tail.
pub fn jacobian_at(
    family: &dyn SurfaceFamily,
    n: usize,
    len: f64,
    rho: f64,
) -> Result<Rung<(Jacobian, f64)>> {
    let s = sample(family, n, len)?;
    // the fit reserves the matrix, its QR, and three more: potentials, dA, their motion
    let fitted = match fit(&s, len, 3)?.done() {
        Ok(f) => f,
        Err(rung) => return Ok(rung),
    };
    let (ys, a, qr, b, sol) = (&fitted.ys, &fitted.a, &fitted.qr, &fitted.b, &fitted.sol);
    let (q, m, np) = (s.x.len(), ys.len(), family.n_params());
    let alpha: Vec<f64> = s.a.iter().map(|a| dot(*a, *a).sqrt()).collect();
    let gcol = |k: usize| -> [f64; 6] {
        let r = cross(s.x[k], s.a[k]);
        [s.a[k][0], s.a[k][1], s.a[k][2], r[0], r[1], r[2]]
    };
    let big_g = Mat::<f64>::from_fn(q, 6, |k, j| gcol(k)[j]);
    let inv = memory::mat("the source potentials", q, m, |k, c| {
        let t: [f64; 3] = std::array::from_fn(|i| s.x[k][i] - ys[c][i]);
        1.0 / dot(t, t).sqrt()
    })?;
    let res = b - a * sol;
    let phi = &inv * sol;
    let form = contract(rho, &phi, &big_g);
    let r_factor = qr.thin_R();
    let (pu, pv) = grid_parameters(n);
    let nu = 2 * n;
    let d1 = spectral::diff1(nu);
    let mut out = Vec::with_capacity(np);
    for jp in 0..np {
        crate::cancel::check()?;
        let dx_grid: Vec<[f64; 3]> = family
            .point_derivatives(&pu, &pv, jp)?
            .iter()
            .map(|p| p.map(|c| c / len))
            .collect();
        let dd = spectral::continued(&dx_grid, n);
        let (dxu, dxv) = (
            spectral::apply(&d1, &dd, nu, true),
            spectral::apply(&d1, &dd, nu, false),
        );
        // per node: dx, da, dalpha
        let mut dx = Vec::with_capacity(q);
        let mut da = Vec::with_capacity(q);
        for i in 0..nu {
            for j in 1..n {
                let g = i * nu + j;
                let k = dx.len();
                let [xu, xv] = s.tangents[k];
                let (c1, c2) = (cross(dxv[g], xu), cross(xv, dxu[g]));
                dx.push(dd[g]);
                da.push(std::array::from_fn(|t| s.weights[k] * (c1[t] + c2[t])));
            }
        }
        let dalpha: Vec<f64> = (0..q).map(|k| dot(s.a[k], da[k]) / alpha[k]).collect();
        let d_entry = |k: usize, c: usize| {
            let t: [f64; 3] = std::array::from_fn(|i| s.x[k][i] - ys[c][i]);
            let r2 = dot(t, t);
            let r3 = r2 * r2.sqrt();
            let sa = alpha[k].sqrt();
            let ta = dot(t, s.a[k]);
            -(dot(dx[k], s.a[k]) + dot(t, da[k])) / (sa * r3)
                + ta / (sa * r3) * (0.5 * dalpha[k] / alpha[k] + 3.0 * dot(t, dx[k]) / r2)
        };
        let dg = |k: usize| -> [f64; 6] {
            let (u1, u2) = (cross(dx[k], s.a[k]), cross(s.x[k], da[k]));
            [
                da[k][0],
                da[k][1],
                da[k][2],
                u1[0] + u2[0],
                u1[1] + u2[1],
                u1[2] + u2[2],
            ]
        };
        let dam = memory::mat("the source matrix's derivative", q, m, d_entry)?;
        let db = Mat::<f64>::from_fn(q, 6, |k, j| {
            let sa = alpha[k].sqrt();
            dg(k)[j] / sa - 0.5 * gcol(k)[j] * dalpha[k] / (alpha[k] * sa)
        });
        let dbig = Mat::<f64>::from_fn(q, 6, |k, j| dg(k)[j]);
        // dq = (A^T A)^-1 dA^T res + A^+ (db - dA q)
        let mut x2 = dam.transpose() * &res;
        solve_lower_triangular_in_place(r_factor.transpose(), x2.as_mut(), Par::Seq);
        solve_upper_triangular_in_place(r_factor, x2.as_mut(), Par::Seq);
        let u = &db - &dam * sol;
        let dq = qr.solve_lstsq(&u) + x2;
        // dphi_k = sum_s dq_s / rho - q_s (t . dx) / rho^3
        let moved = memory::mat("the potentials' derivative", q, m, |k, c| {
            let t: [f64; 3] = std::array::from_fn(|i| s.x[k][i] - ys[c][i]);
            let r2 = dot(t, t);
            -dot(t, dx[k]) / (r2 * r2.sqrt())
        })?;
        let dphi = &inv * &dq + &moved * sol;
        let mut d = contract(rho, &dphi, &big_g);
        for (x, v) in d.iter_mut().zip(contract(rho, &phi, &dbig)) {
            *x += v;
        }
        out.push(d);
    }
    if form
        .iter()
        .chain(out.iter().flatten())
        .any(|v| !v.is_finite())
    {
        return Err(Error::Solver(format!(
            "the derivative of the 3-D source solve at resolution N={n} is not finite"
        )));
    }
    Ok(Rung::Done(((form, out), s.tail)))
}

/// `(a + a^T) / 2` of a 6x6 form scaled back by `len`: translation `len^3`, coupling `len^4`,
/// rotation `len^5`.
fn back(f: &[f64], len: f64) -> M6 {
    let pow = |i: usize| if i < 3 { len } else { len * len };
    std::array::from_fn(|i| {
        std::array::from_fn(|j| 0.5 * (f[i * 6 + j] + f[j * 6 + i]) * len * pow(i) * pow(j))
    })
}

/// The 6x6 added mass about the family's origin and its derivative along every parameter,
/// adaptive: resolutions until the matrix and its derivatives (relative to the larger of their
/// largest entry and the matrix's largest times [`SurfaceFamily::param_scale`]) agree between two
/// successive resolutions to `tol`.
pub fn added_mass_jacobian(
    family: &dyn SurfaceFamily,
    rho: f64,
    tol: f64,
    max: usize,
) -> Result<(M6, Vec<M6>, Info)> {
    let len = unit_length(family)?;
    let compare = |(f, d): &Jacobian, (pf, pd): &Jacobian| {
        let big_f = f.iter().map(|v| v.abs()).fold(0.0_f64, f64::max);
        let big = d
            .iter()
            .flatten()
            .map(|v| v.abs())
            .fold(big_f * family.param_scale() / len, f64::max)
            .max(f64::MIN_POSITIVE);
        let dd = d
            .iter()
            .zip(pd)
            .flat_map(|(x, y)| x.iter().zip(y))
            .fold(0.0_f64, |acc, (x, y)| acc.max((x - y).abs()));
        difference(f, pf, 6).max(dd / big)
    };
    let ((f, d), info) = adapt(
        "the derivative of the 3-D source solve",
        max,
        tol,
        |n| jacobian_at(family, n, len, rho),
        compare,
    )?;
    Ok((
        back(&f, len),
        d.iter().map(|x| back(x, len)).collect(),
        info,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::ellipsoid::added_mass_jacobian as lamb_jacobian;
    use crate::spatial::sources::EllipsoidMap;

    #[test]
    fn the_derivatives_along_the_semi_axes_match_lambs() {
        let axes = [1.3, 1.1, 1.0];
        let exact = lamb_jacobian(axes, 1.0);
        let (_, d, info) = added_mass_jacobian(&EllipsoidMap(axes), 1.0, 1e-6, 48).unwrap();
        assert_eq!(info.method, "sources");
        let big = exact.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
        for j in 0..3 {
            for i in 0..6 {
                assert!((d[j][i][i] - exact[j][i]).abs() < 1e-6 * big, "{j} {i}");
            }
        }
    }
}
