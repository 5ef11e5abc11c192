//! Exact second shape derivatives of the star-shaped solve: the Hessian of the added mass.
//!
//! At a degree `L` the multipole coefficients solve `min |A c - b|`; differentiating the
//! normal equations `A^T (A c - b) = 0` twice along `p_i`, `p_j`:
//! `c_ij = A^+ (b_ij - A_ij c - A_i c_j - A_j c_i)
//!       + (A^T A)^-1 (A_ij^T r - A_i^T e_j - A_j^T e_i)` with the residual `r = b - A c` and
//! `e_j = A_j c + A c_j - b_j`, by the one QR of [`super::sensitivity`]. Every entry of `A`,
//! `b` and the weights is a product of the node's `r, r_theta, r_phi` (and their first and
//! second derivatives, [`Varying::radius_second_derivative`]) with fixed harmonics: the
//! multipole `r^-(l+2) E` with `E = -(l+1) r^2 Y - r r_theta Y_theta - r r_phi Y_phi / sin^2`,
//! the row scale `sqrt(w) (N . N)^-1/4`, the area-weighted normal
//! `N = r^2 e_r - r r_theta e_theta - r r_phi / sin theta e_phi`, and the data; they are
//! differentiated twice by the product rule. The potentials `phi = r^-(l+1) Y c` and the form
//! `K = -rho sum phi g w` follow: `K_ij = -rho (phi_ij g + phi_i g_j + phi_j g_i + phi g_ij) w`.
//! Exact to rounding for the discrete solve; the degree is raised until the form, its first and
//! its second derivatives agree between two successive degrees to the tolerance.

use super::harmonics::real_harmonics;
use super::rigid::{cross, dot, M6};
use super::sensitivity::{base, contract, frame, symmetric, Base, Data, NodeTangent, Varying};
use super::star::{difference, grid, ladder, rings_for, Info, Node, Scaled};
use crate::error::{Error, Result};
use crate::memory;
use faer::linalg::solvers::SolveLstsq;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, Par};

/// The data's second derivative: `(node, t_i, t_j, t_ij, i, j, out)` with `t_ij` the second
/// derivative of the point and of the area-weighted normal.
pub type SecondTangents<'a> =
    &'a (dyn Fn(&Node, &NodeTangent, &NodeTangent, &NodeTangent, usize, usize, &mut [f64]) + Sync);

/// A form, its first derivatives (`[i]`) and its second (`[i n + j]`), each `k x k`.
pub type FormHessian = (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>);

/// A node's first-order motion along one parameter.
#[derive(Clone, Copy)]
struct Move {
    dr: f64,
    drt: f64,
    drps: f64,
    /// `dN`.
    dn: [f64; 3],
    /// `d(N . N)`.
    ds: f64,
}

fn motion(surface: &dyn Varying, polar: &[f64; 5], n: [f64; 3], j: usize) -> Move {
    let [r, rt, rps, th, ph] = *polar;
    let (dr, drt, drp) = surface.radius_derivative(th, ph, j);
    let drps = drp / th.sin();
    let [er, et, ep] = frame(th, ph);
    let dn = std::array::from_fn(|i| {
        2.0 * r * dr * er[i] - (dr * rt + r * drt) * et[i] - (dr * rps + r * drps) * ep[i]
    });
    Move {
        dr,
        drt,
        drps,
        dn,
        ds: 2.0 * dot(n, dn),
    }
}

/// `R^-1 R^-T x` in place: `(A^T A)^-1 x` by the QR's factor.
fn normal_solve(r: faer::MatRef<'_, f64>, x: &mut Mat<f64>) {
    solve_lower_triangular_in_place(r.transpose(), x.as_mut(), Par::Seq);
    solve_upper_triangular_in_place(r, x.as_mut(), Par::Seq);
}

/// The form at degree `lmax`, its first and its second derivatives (module docs).
pub fn hessian_at(
    surface: &dyn Varying,
    lmax: usize,
    problem: &Data<'_>,
    second: SecondTangents<'_>,
) -> Result<FormHessian> {
    let (k, rho, data, tangent) = (problem.k, problem.rho, problem.value, problem.tangent);
    let g = grid(surface, rings_for(lmax), lmax);
    let (q, p, np) = (g.nodes.len(), (lmax + 1) * (lmax + 1), surface.n_params());
    let bytes = ((4 + np) * q * p + (10 + 8 * np) * q * k + (4 + 2 * np) * p * k) * 8;
    let _hold = memory::reserve_sized(
        "the second derivative of the star-shaped 3-D solve",
        &format!("at degree L={lmax} ({q} nodes, {p} multipoles, {np} parameters)"),
        bytes,
        "lower max_degree, use fewer modes, or relax solver_tol",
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
    let degree = |i: usize| (i as f64).sqrt().floor();
    let qr = a.qr();
    let c = qr.solve_lstsq(&b);
    let res = &b - &a * &c;
    let phi = &vals * &c;
    let weigh = |x: &Mat<f64>, f: &dyn Fn(f64) -> f64| {
        Mat::<f64>::from_fn(p, x.ncols(), |i, j| f(degree(i)) * x[(i, j)])
    };
    let vlc1 = &vals * weigh(&c, &|l| l + 1.0);
    let vlc2 = &vals * weigh(&c, &|l| (l + 1.0) * (l + 2.0));
    let form = contract(rho, &phi, &gw);
    let rf = qr.thin_R();
    // first order, kept per parameter for the pairs
    let mut da_all: Vec<Mat<f64>> = Vec::with_capacity(np);
    let (mut dc_all, mut e_all, mut dphi_all, mut dgw_all, mut dcol_all, mut vldc_all) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    let mut jac = Vec::with_capacity(np);
    let mut dcol = vec![0.0; k];
    for jp in 0..np {
        let mut da = memory::mat("the multipole matrix's derivative", q, p, |_, _| 0.0)?;
        let (mut db, mut dgw, mut dvals) = (
            Mat::<f64>::zeros(q, k),
            Mat::<f64>::zeros(q, k),
            Mat::<f64>::zeros(q, k),
        );
        let mut dr_r = vec![0.0; q];
        for iq in 0..q {
            if iq % g.per_ring == 0 {
                crate::cancel::check()?;
            }
            harmonics(iq, &mut y, &mut yt, &mut yp);
            let (node, pol) = (&g.nodes[iq], g.polar[iq]);
            let [r, rt, rps, th, ph] = pol;
            let s = th.sin();
            let mv = motion(surface, &pol, node.n, jp);
            let nn2 = dot(node.n, node.n);
            let scale = (node.w / nn2.sqrt()).sqrt();
            let dscale = -0.25 * scale * mv.ds / nn2;
            dr_r[iq] = mv.dr / r;
            let mut rl = 1.0 / r;
            for l in 0..=lmax {
                let lf = l as f64;
                for i in l * l..(l + 1) * (l + 1) {
                    let e = -(lf + 1.0) * r * r * y[i] - r * rt * yt[i] - r * rps * yp[i] / s;
                    let de = -(lf + 1.0) * 2.0 * r * mv.dr * y[i]
                        - (mv.dr * rt + r * mv.drt) * yt[i]
                        - (mv.dr * rps + r * mv.drps) * yp[i] / s;
                    let m = rl / r;
                    let dm = -(lf + 2.0) * mv.dr / r * m;
                    da[(iq, i)] = (dm * e + m * de) * scale + m * e * dscale;
                }
                rl /= r;
            }
            let er = frame(th, ph)[0];
            let t = NodeTangent {
                x: er.map(|e| mv.dr * e),
                n: mv.dn,
            };
            tangent(node, &t, jp, &mut dcol);
            for j in 0..k {
                db[(iq, j)] = dcol[j] * scale + values[(iq, j)] * dscale;
                dgw[(iq, j)] = dcol[j] * node.w;
                dvals[(iq, j)] = dcol[j];
            }
        }
        let mut x2 = da.transpose() * &res;
        normal_solve(rf, &mut x2);
        let dc = qr.solve_lstsq(&(&db - &da * &c)) + x2;
        let e = &da * &c + &a * &dc - &db;
        let vdc = &vals * &dc;
        let dphi = Mat::<f64>::from_fn(q, k, |iq, i| vdc[(iq, i)] - dr_r[iq] * vlc1[(iq, i)]);
        let mut d = contract(rho, &dphi, &gw);
        for (x, v) in d.iter_mut().zip(contract(rho, &phi, &dgw)) {
            *x += v;
        }
        jac.push(d);
        vldc_all.push(&vals * weigh(&dc, &|l| l + 1.0));
        da_all.push(da);
        dc_all.push(dc);
        e_all.push(e);
        dphi_all.push(dphi);
        dgw_all.push(dgw);
        dcol_all.push(dvals);
    }
    let mut hess = vec![vec![]; np * np];
    let mut d2col = vec![0.0; k];
    let (mut dcol_i, mut dcol_j) = (vec![0.0; k], vec![0.0; k]);
    for ip in 0..np {
        for jp in ip..np {
            let mut d2a =
                memory::mat("the multipole matrix's second derivative", q, p, |_, _| 0.0)?;
            let (mut d2b, mut d2gw) = (Mat::<f64>::zeros(q, k), Mat::<f64>::zeros(q, k));
            let (mut drdr, mut d2r_r) = (vec![0.0; q], vec![0.0; q]);
            let (mut dri, mut drj) = (vec![0.0; q], vec![0.0; q]);
            for iq in 0..q {
                if iq % g.per_ring == 0 {
                    crate::cancel::check()?;
                }
                harmonics(iq, &mut y, &mut yt, &mut yp);
                let (node, pol) = (&g.nodes[iq], g.polar[iq]);
                let [r, rt, rps, th, ph] = pol;
                let s = th.sin();
                let (mi, mj) = (
                    motion(surface, &pol, node.n, ip),
                    motion(surface, &pol, node.n, jp),
                );
                let Some((d2r, d2rt, d2rp)) = surface.radius_second_derivative(th, ph, ip, jp)
                else {
                    return Err(Error::Input(
                        "this family gives no second shape derivatives of its surface".into(),
                    ));
                };
                let d2rps = d2rp / s;
                let [er, et, ep] = frame(th, ph);
                let d2n: [f64; 3] = std::array::from_fn(|x| {
                    (2.0 * mi.dr * mj.dr + 2.0 * r * d2r) * er[x]
                        - (d2r * rt + mi.dr * mj.drt + mj.dr * mi.drt + r * d2rt) * et[x]
                        - (d2r * rps + mi.dr * mj.drps + mj.dr * mi.drps + r * d2rps) * ep[x]
                });
                let nn2 = dot(node.n, node.n);
                let d2s = 2.0 * (dot(mi.dn, mj.dn) + dot(node.n, d2n));
                let scale = (node.w / nn2.sqrt()).sqrt();
                let (dsi, dsj) = (-0.25 * scale * mi.ds / nn2, -0.25 * scale * mj.ds / nn2);
                let d2sc = scale * (5.0 / 16.0 * mi.ds * mj.ds / (nn2 * nn2) - 0.25 * d2s / nn2);
                (dri[iq], drj[iq]) = (mi.dr / r, mj.dr / r);
                drdr[iq] = mi.dr * mj.dr / (r * r);
                d2r_r[iq] = d2r / r;
                let mut rl = 1.0 / r;
                for l in 0..=lmax {
                    let lf = l as f64;
                    for i in l * l..(l + 1) * (l + 1) {
                        let (yy, yyt, yyp) = (y[i], yt[i], yp[i] / s);
                        let e = -(lf + 1.0) * r * r * yy - r * rt * yyt - r * rps * yyp;
                        let de = |m: &Move| {
                            -(lf + 1.0) * 2.0 * r * m.dr * yy
                                - (m.dr * rt + r * m.drt) * yyt
                                - (m.dr * rps + r * m.drps) * yyp
                        };
                        let (dei, dej) = (de(&mi), de(&mj));
                        let d2e = -(lf + 1.0) * (2.0 * mi.dr * mj.dr + 2.0 * r * d2r) * yy
                            - (d2r * rt + mi.dr * mj.drt + mj.dr * mi.drt + r * d2rt) * yyt
                            - (d2r * rps + mi.dr * mj.drps + mj.dr * mi.drps + r * d2rps) * yyp;
                        let m = rl / r;
                        let (dmi, dmj) = (-(lf + 2.0) * mi.dr / r * m, -(lf + 2.0) * mj.dr / r * m);
                        let d2m = m
                            * ((lf + 2.0) * (lf + 3.0) * mi.dr * mj.dr / (r * r)
                                - (lf + 2.0) * d2r / r);
                        d2a[(iq, i)] = (d2m * e + m * d2e + dmi * dej + dmj * dei) * scale
                            + (dmi * e + m * dei) * dsj
                            + (dmj * e + m * dej) * dsi
                            + m * e * d2sc;
                    }
                    rl /= r;
                }
                let ti = NodeTangent {
                    x: er.map(|e| mi.dr * e),
                    n: mi.dn,
                };
                let tj = NodeTangent {
                    x: er.map(|e| mj.dr * e),
                    n: mj.dn,
                };
                let tij = NodeTangent {
                    x: er.map(|e| d2r * e),
                    n: d2n,
                };
                second(node, &ti, &tj, &tij, ip, jp, &mut d2col);
                for j in 0..k {
                    dcol_i[j] = dcol_all[ip][(iq, j)];
                    dcol_j[j] = dcol_all[jp][(iq, j)];
                    d2b[(iq, j)] = d2col[j] * scale
                        + dcol_i[j] * dsj
                        + dcol_j[j] * dsi
                        + values[(iq, j)] * d2sc;
                    d2gw[(iq, j)] = d2col[j] * node.w;
                }
            }
            let (dai, daj) = (&da_all[ip], &da_all[jp]);
            let (dci, dcj) = (&dc_all[ip], &dc_all[jp]);
            let u = &d2b - &d2a * &c - dai * dcj - daj * dci;
            let mut x2 = d2a.transpose() * &res
                - dai.transpose() * &e_all[jp]
                - daj.transpose() * &e_all[ip];
            normal_solve(rf, &mut x2);
            let cij = qr.solve_lstsq(&u) + x2;
            let vc = &vals * &cij;
            let (vi, vj) = (&vldc_all[ip], &vldc_all[jp]);
            let d2phi = Mat::<f64>::from_fn(q, k, |iq, x| {
                vc[(iq, x)] + drdr[iq] * vlc2[(iq, x)]
                    - d2r_r[iq] * vlc1[(iq, x)]
                    - dri[iq] * vj[(iq, x)]
                    - drj[iq] * vi[(iq, x)]
            });
            let mut h = contract(rho, &d2phi, &gw);
            let terms = [
                contract(rho, &dphi_all[ip], &dgw_all[jp]),
                contract(rho, &dphi_all[jp], &dgw_all[ip]),
                contract(rho, &phi, &d2gw),
            ];
            for t in &terms {
                for (x, v) in h.iter_mut().zip(t) {
                    *x += v;
                }
            }
            hess[jp * np + ip] = h.clone();
            hess[ip * np + jp] = h;
        }
    }
    let all = form
        .iter()
        .chain(jac.iter().flatten())
        .chain(hess.iter().flatten());
    if all.into_iter().any(|v| !v.is_finite()) {
        return Err(Error::Solver(format!(
            "the second derivative of the star-shaped 3-D solve at degree L={lmax} is not finite"
        )));
    }
    Ok((form, jac, hess))
}

/// The adaptive form and its two derivatives: degrees from `max(start, band + 4)` until the
/// form, the first derivatives (relative to the larger of their largest entry and the form's
/// times [`Varying::param_scale`]) and the second (the same with its square) agree between two
/// successive degrees to `tol`.
pub fn adaptive_hessian(
    surface: &dyn Varying,
    start: usize,
    max: usize,
    tol: f64,
    problem: &Data<'_>,
    second: SecondTangents<'_>,
) -> Result<(FormHessian, Info)> {
    let k = problem.k;
    let mut tried = vec![];
    let mut prev: Option<FormHessian> = None;
    let largest = |x: &[Vec<f64>]| x.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
    let apart = |x: &[Vec<f64>], y: &[Vec<f64>]| {
        x.iter()
            .zip(y)
            .flat_map(|(a, b)| a.iter().zip(b))
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()))
    };
    for l in ladder(start.max(surface.band() + 4), max) {
        let (f, d, h) = hessian_at(surface, l, problem, second)?;
        let Some((pf, pd, ph)) = &prev else {
            prev = Some((f, d, h));
            continue;
        };
        let big_f = f.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let ps = surface.param_scale();
        let big_d = largest(&d).max(big_f * ps).max(f64::MIN_POSITIVE);
        let big_h = largest(&h).max(big_f * ps * ps).max(f64::MIN_POSITIVE);
        let e = difference(&f, pf, k)
            .max(apart(&d, pd) / big_d)
            .max(apart(&h, ph) / big_h);
        tried.push((l, e));
        if e <= tol {
            let sym = |x: &[Vec<f64>]| x.iter().map(|v| symmetric(v, k)).collect();
            let info = Info {
                method: "star",
                n: l,
                estimate: e,
                tol,
                tried,
            };
            return Ok(((symmetric(&f, k), sym(&d), sym(&h)), info));
        }
        prev = Some((f, d, h));
    }
    let last = tried.last().map_or(f64::NAN, |t| t.1);
    Err(Error::Solver(format!(
        "the second derivative of the star-shaped 3-D solve did not reach solver_tol={tol:e}: at \
         degree L={max} two successive degrees differ by {last:e}; raise max_degree (at most {}) \
         or relax solver_tol",
        crate::limits::MAX_DEGREE_3D
    )))
}

/// The added mass about a moving centre, its first and second derivatives along every
/// parameter: `(M, dM[i], d2M[i n + j], info)`.
pub type AddedMassHessian = (M6, Vec<M6>, Vec<M6>, Info);

/// The 6x6 added mass about `centre`, moving by `dcentre[i]` and `d2centre[i][j]`, and its
/// first and second derivatives: the rigid data `N`, `(x - c) x N` move to second order by
/// `d2N`, `(d2x - d2c) x N + (dx_i - dc_i) x dN_j + (dx_j - dc_j) x dN_i + (x - c) x d2N`.
/// Scaled as [`super::star::added_mass`].
pub fn added_mass_hessian(
    surface: &dyn Varying,
    centre: [f64; 3],
    dcentre: &[[f64; 3]],
    d2centre: &[Vec<[f64; 3]>],
    rho: f64,
    tol: f64,
    max: usize,
) -> Result<AddedMassHessian> {
    let n = surface.n_params();
    if dcentre.len() != n || d2centre.len() != n || d2centre.iter().any(|x| x.len() != n) {
        return Err(Error::Input(format!(
            "the centre's derivatives must be given for the {n} parameters"
        )));
    }
    let len = super::star::unit_length(surface)?;
    let scaled = Scaled { surface, len };
    let c = centre.map(|v| v / len);
    let dc: Vec<[f64; 3]> = dcentre.iter().map(|d| d.map(|v| v / len)).collect();
    let d2c: Vec<Vec<[f64; 3]>> = d2centre
        .iter()
        .map(|r| r.iter().map(|d| d.map(|v| v / len)).collect())
        .collect();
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
    let second = |node: &Node,
                  ti: &NodeTangent,
                  tj: &NodeTangent,
                  tij: &NodeTangent,
                  i: usize,
                  j: usize,
                  out: &mut [f64]| {
        let y: [f64; 3] = std::array::from_fn(|x| node.x[x] - c[x]);
        let dyi: [f64; 3] = std::array::from_fn(|x| ti.x[x] - dc[i][x]);
        let dyj: [f64; 3] = std::array::from_fn(|x| tj.x[x] - dc[j][x]);
        let d2y: [f64; 3] = std::array::from_fn(|x| tij.x[x] - d2c[i][j][x]);
        let parts = [
            cross(d2y, node.n),
            cross(dyi, tj.n),
            cross(dyj, ti.n),
            cross(y, tij.n),
        ];
        out[..3].copy_from_slice(&tij.n);
        for x in 0..3 {
            out[3 + x] = parts.iter().map(|p| p[x]).sum();
        }
    };
    let problem = Data {
        k: 6,
        rho,
        value: &data,
        tangent: &tangent,
    };
    let ((f, d, h), info) = adaptive_hessian(&scaled, 8, max, tol, &problem, &second)?;
    let pow = |i: usize| if i < 3 { len } else { len * len };
    let back = |f: &[f64]| -> M6 {
        std::array::from_fn(|i| std::array::from_fn(|j| f[i * 6 + j] * len * pow(i) * pow(j)))
    };
    Ok((
        back(&f),
        d.iter().map(|x| back(x)).collect(),
        h.iter().map(|x| back(x)).collect(),
        info,
    ))
}
