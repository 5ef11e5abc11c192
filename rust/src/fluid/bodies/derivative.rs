//! Exact derivatives of the many-body added mass under rigid motions of the bodies.
//!
//! When every body moves rigidly (node velocity `u = v + i w x`, normal turning as `dn = i w n`)
//! each body's own blocks of the Nyström system are unchanged: they depend on differences of its
//! own nodes and on its normals only through invariants. Only the blocks between two bodies move:
//! with `d = x_i - y_j`, `dd = u_i - u_j`,
//!
//! `A_ij = -c (d.n_j) |y_j'| / r^2`: `dA_ij = -c |y_j'| ((dd.n_j + d.dn_j) / r^2 - 2 (d.n_j)(d.dd) / r^4)`,
//! `S_ij = -w log(r^2) |y_j'| / (4 pi)`: `dS_ij = -w |y_j'| (d.dd) / (2 pi r^2)`,
//!
//! and the rigid fields' data `g = V.n` change as `dg = V.dn + dV.n` (`dV = i u` for the
//! rotation). Then, with the one factorisation of `A` (implicit differentiation),
//! `A dpsi = d(rhs) - dA psi` and `dK = -rho \oint (dpsi g + psi dg) ds`: the derivative of the
//! discrete form itself (the nodes ride with their bodies), exact to rounding.

use super::system::{assemble, symmetrise, Assembled, Component, WHAT};
use crate::error::{require_finite_result, Result};
use crate::fluid::dense::{parallelism, Lu};
use crate::scalar::Cx;
use faer::Mat;
use std::f64::consts::PI;

/// A rigid motion of one component: node velocity `v + i w x`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Translation part.
    pub v: Cx<f64>,
    /// Angular velocity (about the coordinates' origin).
    pub w: f64,
}

/// The form `(3K, 3K)` and its derivatives along `motions[q]` (one motion per component; the
/// wall, if any, must not move), each symmetrised and row-major.
pub fn form_derivatives(
    parts: &[Component],
    rho: f64,
    motions: &[Vec<Motion>],
) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    let (sys, lu, psi) = factored(parts)?;
    let nf = 3 * sys.bodies.len();
    let mut value = sys.energy(&psi, &sys.data, rho);
    symmetrise(&mut value, nf);
    let mut out = Vec::with_capacity(motions.len());
    for motion in motions {
        crate::cancel::check()?;
        let (r, ddata) = potential_rate(&sys, &lu, &psi, motion);
        let mut dk = sys.energy(&r, &sys.data, rho);
        let dk2 = sys.energy(&psi, &ddata, rho);
        for (a, b) in dk.iter_mut().zip(&dk2) {
            *a += b;
        }
        symmetrise(&mut dk, nf);
        out.push(dk);
    }
    require_finite_result("the many-body added mass", &value)?;
    for d in &out {
        require_finite_result("the many-body added mass's derivative", d)?;
    }
    Ok((value, out))
}

/// The system on the components, its one factorisation and the rigid fields' potentials
/// (one column per field, every node); the system's matrix is moved into the factorisation.
pub(in crate::fluid) fn factored(parts: &[Component]) -> Result<(Assembled<'_>, Lu, Mat<f64>)> {
    let mut sys = assemble(parts)?;
    let total = sys.a.nrows();
    let a = std::mem::replace(&mut sys.a, Mat::new());
    let lu = Lu::new(a, parallelism(total), WHAT)?;
    let mut psi = sys.rhs.clone();
    lu.solve(&mut psi);
    Ok((sys, lu, psi))
}

/// The rate of the rigid fields' potentials `dpsi` (one column per field, every node, riding
/// with its body) and of their Neumann data `dg` when the components move by `motion` (one per
/// component), from the factored system: `A dpsi = d(rhs) - dA psi`.
pub(in crate::fluid) fn potential_rate(
    sys: &Assembled<'_>,
    lu: &Lu,
    psi: &Mat<f64>,
    motion: &[Motion],
) -> (Mat<f64>, Vec<Vec<Vec<f64>>>) {
    let total = psi.nrows();
    let nf = 3 * sys.bodies.len();
    // node velocities and normal rates of every component
    let u: Vec<Vec<Cx<f64>>> = sys
        .nodes
        .iter()
        .zip(motion)
        .map(|(nd, m)| nd.b.x.iter().map(|x| m.v + x.mul_i().scale(m.w)).collect())
        .collect();
    let dn: Vec<Vec<Cx<f64>>> = sys
        .nodes
        .iter()
        .zip(motion)
        .map(|(nd, m)| nd.normal.iter().map(|n| n.mul_i().scale(m.w)).collect())
        .collect();
    // the data's derivative: V.dn + dV.n with V = 1, i, i x and dV = 0, 0, i u
    let ddata: Vec<Vec<Vec<f64>>> = sys
        .bodies
        .iter()
        .map(|&k| {
            let nd = &sys.nodes[k];
            let (one, i) = (Cx::real(1.0), Cx::i());
            let n = nd.b.len();
            vec![
                (0..n).map(|j| one.dot(dn[k][j])).collect(),
                (0..n).map(|j| i.dot(dn[k][j])).collect(),
                (0..n)
                    .map(|j| nd.b.x[j].mul_i().dot(dn[k][j]) + u[k][j].mul_i().dot(nd.normal[j]))
                    .collect(),
            ]
        })
        .collect();
    // r = d(rhs) - dA psi, rhs = -S g
    let mut r = Mat::<f64>::zeros(total, nf);
    for (ka, pa) in sys.nodes.iter().enumerate() {
        let oa = sys.offsets[ka];
        let na = pa.b.len();
        if let Some(f) = sys.bodies.iter().position(|&k| k == ka) {
            // the own block: S fixed, the data moves
            let sl = &sys.self_sl[ka];
            for q in 0..3 {
                for i in 0..na {
                    let s: f64 = (0..na).map(|j| sl[i * na + j] * ddata[f][q][j]).sum();
                    r[(oa + i, 3 * f + q)] -= s;
                }
            }
        }
        for (kb, pb) in sys.nodes.iter().enumerate() {
            if kb == ka {
                continue;
            }
            let (ob, nb) = (sys.offsets[kb], pb.b.len());
            let c = pb.w / (2.0 * PI);
            let field = sys.bodies.iter().position(|&k| k == kb);
            for i in 0..na {
                let (xi, ui) = (pa.b.x[i], u[ka][i]);
                let mut acc = vec![0.0; nf];
                let mut srow = [0.0; 3];
                for j in 0..nb {
                    let d = xi - pb.b.x[j];
                    let dd = ui - u[kb][j];
                    let r2 = d.norm_sqr();
                    let (dnj, ddot) = (d.dot(pb.normal[j]), d.dot(dd));
                    let da = -c
                        * pb.speed[j]
                        * ((dd.dot(pb.normal[j]) + d.dot(dn[kb][j])) / r2
                            - 2.0 * dnj * ddot / (r2 * r2));
                    for (p, acc) in acc.iter_mut().enumerate() {
                        *acc += da * psi[(ob + j, p)];
                    }
                    if let Some(f) = field {
                        let s = -pb.w * r2.ln() / (4.0 * PI) * pb.speed[j];
                        let ds = -pb.w * pb.speed[j] * ddot / (2.0 * PI * r2);
                        for (q, srow) in srow.iter_mut().enumerate() {
                            *srow += ds * sys.data[f][q][j] + s * ddata[f][q][j];
                        }
                    }
                }
                for (p, acc) in acc.iter().enumerate() {
                    r[(oa + i, p)] -= acc;
                }
                if let Some(f) = field {
                    for (q, srow) in srow.iter().enumerate() {
                        r[(oa + i, 3 * f + q)] -= srow;
                    }
                }
            }
        }
    }
    lu.solve(&mut r);
    (r, ddata)
}
