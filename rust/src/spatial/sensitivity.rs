//! Exact first shape derivatives of the star-shaped solve.
//!
//! At a degree `L` the solve is the weighted least-squares problem `min |A c - b|` (rows
//! carrying `sqrt(w / |N|)`, see [`super::star`]). Its solution moves with the shape as
//! `dc = (A^T A)^-1 (dA^T (b - A c) + A^T (db - dA c))`, the first term through the residual
//! and `R^-1 R^-T` of the QR factor already made, the second a least-squares solve with the
//! same factor: the derivative of the discrete solution, exact to rounding, for one QR.
//!
//! The nodes sit at fixed parameter angles, so only `r`, `r_theta`, `r_phi` move:
//! `dx = dr e_r`, `dN = 2 r dr e_r - (dr r_theta + r dr_theta) e_theta - (dr r_phi + r dr_phi)
//! / sin theta e_phi`, and each multipole's normal derivative `r^-(l+2) E` with
//! `E = -(l+1) r^2 Y - r r_theta Y_theta - r r_phi Y_phi / sin^2 theta` moves by
//! `-(l+2) (dr / r) r^-(l+2) E + r^-(l+2) dE`. The form `K_ij = -rho sum phi_i g_j w` then moves
//! by `dphi = -(l+1) (dr / r) phi_lm + Y r^-(l+1) dc` and `dg`.
//!
//! The degree is raised as for the form itself until both the form and its derivatives agree
//! between two successive degrees to the tolerance (each relative to its own largest entry).

use super::harmonics::real_harmonics;
use super::rigid::{cross, dot, norm, M6};
use super::star::{difference, grid, ladder, rings_for, Grid, Info, Node, Scaled, Star};
use crate::error::{Error, Result};
use crate::memory;
use faer::linalg::solvers::SolveLstsq;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, Par};

/// A star-shaped surface with parameters: `(r, r_theta, r_phi)` moves with each.
pub trait Varying: Star {
    /// The number of parameters.
    fn n_params(&self) -> usize;
    /// `d(r, r_theta, r_phi) / dp_j` at `(theta, phi)`.
    fn radius_derivative(&self, theta: f64, phi: f64, j: usize) -> (f64, f64, f64);
    /// How far the surface moves per unit parameter (relative to its size): the derivatives'
    /// accuracy is judged against the form's largest entry times this, where they are smaller
    /// (a derivative that vanishes exactly must not be asked for digits of rounding noise).
    fn param_scale(&self) -> f64 {
        1.0
    }
    /// `d^2 (r, r_theta, r_phi) / dp_i dp_j` at `(theta, phi)`, or `None` for a family that
    /// does not give its second derivatives.
    fn radius_second_derivative(
        &self,
        _theta: f64,
        _phi: f64,
        _i: usize,
        _j: usize,
    ) -> Option<(f64, f64, f64)> {
        None
    }
}

/// How a node moves with one parameter: its point and its area-weighted normal.
#[derive(Clone, Copy, Debug)]
pub struct NodeTangent {
    /// `dx / dp_j`.
    pub x: [f64; 3],
    /// `dN / dp_j`.
    pub n: [f64; 3],
}

/// The Neumann data's derivative: `(node, its tangent, j, out)`.
pub type Tangents<'a> = &'a (dyn Fn(&Node, &NodeTangent, usize, &mut [f64]) + Sync);

/// A form and its derivative along each parameter, each `k x k` row-major.
pub type FormJacobian = (Vec<f64>, Vec<Vec<f64>>);

/// What the solve is for: `k` columns of Neumann data `value(node, out)` and their
/// derivatives, in a fluid of density `rho`.
pub struct Data<'a> {
    /// Columns of data.
    pub k: usize,
    /// Fluid density.
    pub rho: f64,
    /// The data at a node.
    pub value: &'a dyn Fn(&Node, &mut [f64]),
    /// Their derivatives.
    pub tangent: Tangents<'a>,
}

/// `(e_r, e_theta, e_phi)` at `(theta, phi)`.
pub(super) fn frame(theta: f64, phi: f64) -> [[f64; 3]; 3] {
    let (s, c) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    [[s * cp, s * sp, c], [c * cp, c * sp, -s], [-sp, cp, 0.0]]
}

/// The undifferentiated pieces of a solve at degree `lmax` on the grid `g`: the weighted
/// multipole matrix `A`, the multipoles' potentials at the nodes, the weighted data `b`, the
/// data times the quadrature weights, and the data themselves (`k` columns).
pub(super) struct Base {
    pub(super) a: Mat<f64>,
    pub(super) vals: Mat<f64>,
    pub(super) b: Mat<f64>,
    pub(super) gw: Mat<f64>,
    pub(super) values: Mat<f64>,
}

/// [`Base`]: rows scaled by `sqrt(w / |N|)`, the multipole `r^-(l+2) E` with
/// `E = -(l+1) r^2 Y - r r_theta Y_theta - r r_phi Y_phi / sin^2 theta` (module docs).
pub(super) fn base(
    g: &Grid,
    lmax: usize,
    k: usize,
    data: &dyn Fn(&Node, &mut [f64]),
) -> Result<Base> {
    let (q, p) = (g.nodes.len(), (lmax + 1) * (lmax + 1));
    let mut a = memory::mat("the multipole matrix", q, p, |_, _| 0.0)?;
    let mut vals = memory::mat("the multipole potentials", q, p, |_, _| 0.0)?;
    let mut b = Mat::<f64>::zeros(q, k);
    let mut gw = Mat::<f64>::zeros(q, k);
    let mut values = Mat::<f64>::zeros(q, k);
    let (mut y, mut yt, mut yp) = (vec![0.0; p], vec![0.0; p], vec![0.0; p]);
    let mut col = vec![0.0; k];
    for iq in 0..q {
        if iq % g.per_ring == 0 {
            crate::cancel::check()?;
        }
        let (pt, dpt) = &g.rings[iq / g.per_ring];
        real_harmonics(lmax, g.polar[iq][4], pt, dpt, &mut y, &mut yt, &mut yp);
        let (node, [r, rt, rps, th, _]) = (&g.nodes[iq], g.polar[iq]);
        let s = th.sin();
        let scale = (node.w / norm(node.n)).sqrt();
        let mut rl = 1.0 / r; // r^-(l+1)
        for l in 0..=lmax {
            let lf = l as f64;
            for i in l * l..(l + 1) * (l + 1) {
                let e = -(lf + 1.0) * r * r * y[i] - r * rt * yt[i] - r * rps * yp[i] / s;
                a[(iq, i)] = rl / r * e * scale;
                vals[(iq, i)] = rl * y[i];
            }
            rl /= r;
        }
        data(node, &mut col);
        for j in 0..k {
            b[(iq, j)] = col[j] * scale;
            gw[(iq, j)] = col[j] * node.w;
            values[(iq, j)] = col[j];
        }
    }
    Ok(Base {
        a,
        vals,
        b,
        gw,
        values,
    })
}

/// The form at degree `lmax` and its exact derivative along every parameter of `surface`.
pub fn jacobian_at(surface: &dyn Varying, lmax: usize, problem: &Data<'_>) -> Result<FormJacobian> {
    let (k, rho, data, tangent) = (problem.k, problem.rho, problem.value, problem.tangent);
    let g = grid(surface, rings_for(lmax), lmax);
    let (q, p, np) = (g.nodes.len(), (lmax + 1) * (lmax + 1), surface.n_params());
    // the matrix, its QR (a copy and its blocks), the potentials and one derivative matrix;
    // the data columns (data, residual, weighted data and their derivatives)
    let bytes = (5 * q * p + 12 * q * k + 4 * p * k) * 8;
    let _hold = memory::reserve_sized(
        "the derivative of the star-shaped 3-D solve",
        &format!("at degree L={lmax} ({q} nodes, {p} multipoles)"),
        bytes,
        "lower max_degree or relax solver_tol",
    )?;
    let Base {
        a,
        vals,
        b,
        gw,
        values,
    } = base(&g, lmax, k, data)?;
    let (mut y, mut yt, mut yp) = (vec![0.0; p], vec![0.0; p], vec![0.0; p]);
    let harmonics = |iq: usize, y: &mut [f64], yt: &mut [f64], yp: &mut [f64]| {
        let (pt, dpt) = &g.rings[iq / g.per_ring];
        real_harmonics(lmax, g.polar[iq][4], pt, dpt, y, yt, yp);
    };
    let qr = a.qr();
    let c = qr.solve_lstsq(&b);
    let res = &b - &a * &c;
    let phi = &vals * &c;
    // (l + 1) c_lm, for the potentials' radial derivative
    let lc = Mat::<f64>::from_fn(p, k, |i, j| (((i as f64).sqrt().floor()) + 1.0) * c[(i, j)]);
    let vlc = &vals * &lc;
    let form = contract(rho, &phi, &gw);
    let r_factor = qr.thin_R();
    let mut da = memory::mat("the multipole matrix's derivative", q, p, |_, _| 0.0)?;
    let (mut db, mut dgw) = (Mat::<f64>::zeros(q, k), Mat::<f64>::zeros(q, k));
    let mut dr_r = vec![0.0; q];
    let mut dcol = vec![0.0; k];
    let mut out = Vec::with_capacity(np);
    for jp in 0..np {
        for iq in 0..q {
            if iq % g.per_ring == 0 {
                crate::cancel::check()?;
            }
            harmonics(iq, &mut y, &mut yt, &mut yp);
            let (node, [r, rt, rps, th, ph]) = (&g.nodes[iq], g.polar[iq]);
            let s = th.sin();
            let (dr, drt, drp) = surface.radius_derivative(th, ph, jp);
            let drps = drp / s;
            let [er, et, ep] = frame(th, ph);
            let dn: [f64; 3] = std::array::from_fn(|i| {
                2.0 * r * dr * er[i] - (dr * rt + r * drt) * et[i] - (dr * rps + r * drps) * ep[i]
            });
            let nn = norm(node.n);
            let scale = (node.w / nn).sqrt();
            let dscale = -0.5 * scale * dot(node.n, dn) / (nn * nn);
            dr_r[iq] = dr / r;
            let mut rl = 1.0 / r;
            for l in 0..=lmax {
                let lf = l as f64;
                for i in l * l..(l + 1) * (l + 1) {
                    let e = -(lf + 1.0) * r * r * y[i] - r * rt * yt[i] - r * rps * yp[i] / s;
                    let de = -(lf + 1.0) * 2.0 * r * dr * y[i]
                        - (dr * rt + r * drt) * yt[i]
                        - (dr * rps + r * drps) * yp[i] / s;
                    let m = rl / r;
                    let dm = -(lf + 2.0) * dr / r * m * e + m * de;
                    da[(iq, i)] = dm * scale + m * e * dscale;
                }
                rl /= r;
            }
            let t = NodeTangent {
                x: er.map(|e| dr * e),
                n: dn,
            };
            tangent(node, &t, jp, &mut dcol);
            for j in 0..k {
                db[(iq, j)] = dcol[j] * scale + values[(iq, j)] * dscale;
                dgw[(iq, j)] = dcol[j] * node.w;
            }
        }
        // dc = (A^T A)^-1 dA^T res + A^+ (db - dA c)
        let mut x2 = da.transpose() * &res;
        solve_lower_triangular_in_place(r_factor.transpose(), x2.as_mut(), Par::Seq);
        solve_upper_triangular_in_place(r_factor, x2.as_mut(), Par::Seq);
        let u = &db - &da * &c;
        let dc = qr.solve_lstsq(&u) + x2;
        let vdc = &vals * &dc;
        let dphi = Mat::<f64>::from_fn(q, k, |iq, i| vdc[(iq, i)] - dr_r[iq] * vlc[(iq, i)]);
        let mut d = contract(rho, &dphi, &gw);
        for (x, v) in d.iter_mut().zip(contract(rho, &phi, &dgw)) {
            *x += v;
        }
        out.push(d);
    }
    let all = form.iter().chain(out.iter().flatten());
    if all.into_iter().any(|v| !v.is_finite()) {
        return Err(Error::Solver(format!(
            "the derivative of the star-shaped 3-D solve at degree L={lmax} is not finite"
        )));
    }
    Ok((form, out))
}

/// `-rho sum_q phi_qi g_qj`, `k x k` row-major.
pub(super) fn contract(rho: f64, phi: &Mat<f64>, g: &Mat<f64>) -> Vec<f64> {
    let m = phi.transpose() * g;
    let k = phi.ncols();
    (0..k * k).map(|x| -rho * m[(x / k, x % k)]).collect()
}

/// `(a + a^T) / 2` of a `k x k` form.
pub(super) fn symmetric(f: &[f64], k: usize) -> Vec<f64> {
    (0..k * k)
        .map(|x| 0.5 * (f[x] + f[(x % k) * k + x / k]))
        .collect()
}

/// The adaptive form and its derivatives: degrees from `max(start, band + 4)` until the form
/// and the derivatives (relative to the larger of their largest entry and the form's largest
/// times [`Varying::param_scale`]) agree between two successive degrees to `tol`.
/// `Info.estimate` is the larger of the two differences.
pub fn adaptive_jacobian(
    surface: &dyn Varying,
    start: usize,
    max: usize,
    tol: f64,
    problem: &Data<'_>,
) -> Result<(FormJacobian, Info)> {
    let k = problem.k;
    let mut tried = vec![];
    let mut prev: Option<FormJacobian> = None;
    for l in ladder(start.max(surface.band() + 4), max) {
        let (f, d) = jacobian_at(surface, l, problem)?;
        let Some((pf, pd)) = &prev else {
            prev = Some((f, d));
            continue;
        };
        let big_f = f.iter().map(|v| v.abs()).fold(0.0_f64, f64::max);
        let big = d
            .iter()
            .flatten()
            .map(|v| v.abs())
            .fold(big_f * surface.param_scale(), f64::max)
            .max(f64::MIN_POSITIVE);
        let dd = d
            .iter()
            .zip(pd)
            .flat_map(|(x, y)| x.iter().zip(y))
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
        let e = difference(&f, pf, k).max(dd / big);
        tried.push((l, e));
        if e <= tol {
            let d = d.iter().map(|x| symmetric(x, k)).collect();
            let info = Info {
                method: "star",
                n: l,
                estimate: e,
                tol,
                tried,
            };
            return Ok(((symmetric(&f, k), d), info));
        }
        prev = Some((f, d));
    }
    let last = tried.last().map_or(f64::NAN, |t| t.1);
    Err(Error::Solver(format!(
        "the derivative of the star-shaped 3-D solve did not reach solver_tol={tol:e}: at degree \
         L={max} two successive degrees differ by {last:e}; raise max_degree (at most {}) or \
         relax solver_tol",
        crate::limits::MAX_DEGREE_3D
    )))
}

/// A scaled surface's parameters are unscaled: its radius moves by `1 / len` of the original's.
impl<S: Varying + ?Sized> Varying for Scaled<'_, S> {
    fn n_params(&self) -> usize {
        self.surface.n_params()
    }
    fn radius_derivative(&self, theta: f64, phi: f64, j: usize) -> (f64, f64, f64) {
        let (r, rt, rp) = self.surface.radius_derivative(theta, phi, j);
        (r / self.len, rt / self.len, rp / self.len)
    }
    fn param_scale(&self) -> f64 {
        self.surface.param_scale() / self.len
    }
    fn radius_second_derivative(
        &self,
        theta: f64,
        phi: f64,
        i: usize,
        j: usize,
    ) -> Option<(f64, f64, f64)> {
        let (r, rt, rp) = self.surface.radius_second_derivative(theta, phi, i, j)?;
        Some((r / self.len, rt / self.len, rp / self.len))
    }
}

/// The 6x6 added mass about `centre` and its derivative along every parameter, the centre
/// moving by `dcentre[j]`: the rigid data `N`, `(x - c) x N` move by `dN`,
/// `(dx - dc) x N + (x - c) x dN`. Scaled as [`super::star::added_mass`].
pub fn added_mass_jacobian(
    surface: &dyn Varying,
    centre: [f64; 3],
    dcentre: &[[f64; 3]],
    rho: f64,
    tol: f64,
    max: usize,
) -> Result<(M6, Vec<M6>, Info)> {
    if dcentre.len() != surface.n_params() {
        return Err(Error::Input(format!(
            "{} centre derivatives for {} parameters",
            dcentre.len(),
            surface.n_params()
        )));
    }
    let len = super::star::unit_length(surface)?;
    let scaled = Scaled { surface, len };
    let c = centre.map(|v| v / len);
    let dc: Vec<[f64; 3]> = dcentre.iter().map(|d| d.map(|v| v / len)).collect();
    let data = super::star::rigid_data(c);
    let tangent = |node: &Node, t: &NodeTangent, j: usize, out: &mut [f64]| {
        let y = std::array::from_fn(|i| node.x[i] - c[i]);
        let dy = std::array::from_fn(|i| t.x[i] - dc[j][i]);
        let (u, v) = (cross(dy, node.n), cross(y, t.n));
        out[..3].copy_from_slice(&t.n);
        for i in 0..3 {
            out[3 + i] = u[i] + v[i];
        }
    };
    let problem = Data {
        k: 6,
        rho,
        value: &data,
        tangent: &tangent,
    };
    let ((f, d), info) = adaptive_jacobian(&scaled, 8, max, tol, &problem)?;
    let pow = |i: usize| if i < 3 { len } else { len * len };
    let back = |f: &[f64]| -> M6 {
        std::array::from_fn(|i| std::array::from_fn(|j| f[i * 6 + j] * len * pow(i) * pow(j)))
    };
    Ok((back(&f), d.iter().map(|x| back(x)).collect(), info))
}
