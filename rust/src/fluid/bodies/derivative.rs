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
//! discrete form itself (the nodes ride with their bodies), exact to rounding. Second
//! derivatives along a pair of directions differentiate the same identities once more
//! ([`Acceleration`]; `A psi_ab = -(S g)_ab - A_a psi_b - A_b psi_a - A_ab psi`), with the
//! same factorisation.

use super::system::{assemble, own_block, symmetrise, Assembled, Component, WHAT};
use crate::error::{require_finite_result, Error, Result};
use crate::fluid::dense::{parallelism, Lu};
use crate::memory;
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

/// The second-order part of the bodies' path along a pair of directions `(a, b)`, for one
/// component placed at `x = q + e^{i phi} X`: `q_ab`, `phi_ab` and the pose origin `q`. With the
/// first-order motions `w_a`, `w_b`: `x_ab = q_ab + (i phi_ab - w_a w_b)(x - q)` and
/// `n_ab = (i phi_ab - w_a w_b) n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Acceleration {
    /// The pose origin `q`.
    pub at: Cx<f64>,
    /// `q_ab`.
    pub ddq: Cx<f64>,
    /// `phi_ab`.
    pub ddphi: f64,
}

/// A pair of directions `(a, b)` (indices into the motions) and each component's
/// [`Acceleration`] along it.
#[derive(Clone, Debug, PartialEq)]
pub struct Pair {
    /// The first direction.
    pub a: usize,
    /// The second direction.
    pub b: usize,
    /// One per component.
    pub accel: Vec<Acceleration>,
}

/// The form `(3K, 3K)`, its derivatives along `motions[q]` (one motion per component; the
/// wall, if any, must not move) and its second derivatives along each of `pairs`, each
/// symmetrised and row-major: `K_ab = -rho \oint (psi_ab g + psi_a g_b + psi_b g_a + psi g_ab)`.
pub fn form_derivatives(
    parts: &[Component],
    rho: f64,
    motions: &[Vec<Motion>],
    pairs: &[Pair],
) -> Result<FormJets> {
    let k = parts.len();
    if let Some(m) = motions.iter().find(|m| m.len() != k) {
        return Err(Error::Input(format!(
            "a motion of {k} components needs {k} rigid motions, got {}",
            m.len()
        )));
    }
    if let Some(p) = pairs
        .iter()
        .find(|p| p.a >= motions.len() || p.b >= motions.len() || p.accel.len() != k)
    {
        return Err(Error::Input(format!(
            "a pair of directions ({}, {}) needs indices below {} and {k} accelerations, got {}",
            p.a,
            p.b,
            motions.len(),
            p.accel.len()
        )));
    }
    let (sys, lu, psi) = factored(parts)?;
    let nf = 3 * sys.bodies.len();
    // the first rates are kept for the pairs: one (total x 3K) matrix per direction
    let _mem = if pairs.is_empty() {
        None
    } else {
        let total = psi.nrows();
        let bytes = (motions.len() * total * nf + pairs.len() * nf * nf) * 8;
        Some(memory::reserve(
            "the many-body second derivatives",
            total,
            bytes,
        )?)
    };
    let mut value = sys.energy(&psi, &sys.data, rho);
    symmetrise(&mut value, nf);
    let mut first = Vec::with_capacity(if pairs.is_empty() { 0 } else { motions.len() });
    let mut out = Vec::with_capacity(motions.len());
    for motion in motions {
        crate::cancel::check()?;
        let rates = Rates::new(&sys, motion);
        let r = rate_solve(&sys, &lu, &psi, &rates)?;
        let mut dk = sys.energy(&r, &sys.data, rho);
        add(&mut dk, &sys.energy(&psi, &rates.ddata, rho));
        symmetrise(&mut dk, nf);
        out.push(dk);
        if !pairs.is_empty() {
            first.push((rates, r));
        }
    }
    let mut second = Vec::with_capacity(pairs.len());
    for pair in pairs {
        crate::cancel::check()?;
        let (ra, pa) = &first[pair.a];
        let (rb, pb) = &first[pair.b];
        let (wa, wb) = (&motions[pair.a], &motions[pair.b]);
        let (r, ddata) = second_rate(&sys, &lu, &psi, (ra, pa, wa), (rb, pb, wb), &pair.accel)?;
        let mut dk = sys.energy(&r, &sys.data, rho);
        add(&mut dk, &sys.energy(pa, &rb.ddata, rho));
        add(&mut dk, &sys.energy(pb, &ra.ddata, rho));
        add(&mut dk, &sys.energy(&psi, &ddata, rho));
        symmetrise(&mut dk, nf);
        second.push(dk);
    }
    require_finite_result("the many-body added mass", &value)?;
    for d in out.iter().chain(&second) {
        require_finite_result("the many-body added mass's derivative", d)?;
    }
    Ok((value, out, second))
}

/// The form, its first derivatives and its second derivatives along the pairs
/// ([`form_derivatives`]).
pub type FormJets = (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>);

/// Per component, the rigid fields' data (or a rate of it): `[field][q][node]`.
type Data = Vec<Vec<Vec<f64>>>;

/// The pairs `(x_a, n_b)`, `(x_b, n_a)` of one component's nodes (see [`rigid_data_rate`]).
type Cross<'a> = [(&'a [Cx<f64>], &'a [Cx<f64>]); 2];

/// `a += b` elementwise.
fn add(a: &mut [f64], b: &[f64]) {
    for (a, b) in a.iter_mut().zip(b) {
        *a += b;
    }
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
) -> Result<(Mat<f64>, Data)> {
    let rates = Rates::new(sys, motion);
    let r = rate_solve(sys, lu, psi, &rates)?;
    Ok((r, rates.ddata))
}

/// Every component's node velocities `u = v + i w x`, normal rates `dn = i w n` and rigid
/// data rates `dg` under one motion per component.
struct Rates {
    u: Vec<Vec<Cx<f64>>>,
    dn: Vec<Vec<Cx<f64>>>,
    ddata: Vec<Vec<Vec<f64>>>,
}

impl Rates {
    fn new(sys: &Assembled<'_>, motion: &[Motion]) -> Self {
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
        let ddata = sys
            .bodies
            .iter()
            .map(|&k| {
                let nd = &sys.nodes[k];
                rigid_data_rate(&nd.b.x, &nd.normal, &dn[k], &u[k], None)
            })
            .collect();
        Rates { u, dn, ddata }
    }
}

/// The rigid fields' data `V.n` (`V = 1, i, i x`) differentiated: `V.dn + dV.n` with
/// `dV = (0, 0, i dx)`; for a second derivative (`dn = n_ab`, `dx = x_ab`) `cross` adds
/// `dV_a.n_b + dV_b.n_a`, given as the pairs `(x_a, n_b)` and `(x_b, n_a)`.
fn rigid_data_rate(
    x: &[Cx<f64>],
    normal: &[Cx<f64>],
    dn: &[Cx<f64>],
    dx: &[Cx<f64>],
    cross: Option<Cross<'_>>,
) -> Vec<Vec<f64>> {
    let (one, i) = (Cx::real(1.0), Cx::i());
    let n = x.len();
    vec![
        (0..n).map(|j| one.dot(dn[j])).collect(),
        (0..n).map(|j| i.dot(dn[j])).collect(),
        (0..n)
            .map(|j| {
                let mut v = x[j].mul_i().dot(dn[j]) + dx[j].mul_i().dot(normal[j]);
                if let Some(c) = &cross {
                    for (ux, nn) in c {
                        v += ux[j].mul_i().dot(nn[j]);
                    }
                }
                v
            })
            .collect(),
    ]
}

/// `dpsi` with `A dpsi = d(rhs) - dA psi`, `rhs = -S g`, under the rates.
fn rate_solve(sys: &Assembled<'_>, lu: &Lu, psi: &Mat<f64>, rates: &Rates) -> Result<Mat<f64>> {
    let Rates { u, dn, ddata } = rates;
    let mut r = rate_rhs(sys, ddata, |ka, kb, i, field, acc, srow| {
        let (pa, pb) = (&sys.nodes[ka], &sys.nodes[kb]);
        let (ob, c) = (sys.offsets[kb], pb.w / (2.0 * PI));
        let (xi, ui) = (pa.b.x[i], u[ka][i]);
        for j in 0..pb.b.len() {
            let d = xi - pb.b.x[j];
            let dd = ui - u[kb][j];
            let r2 = d.norm_sqr();
            let (dnj, ddot) = (d.dot(pb.normal[j]), d.dot(dd));
            let da = -c
                * pb.speed[j]
                * ((dd.dot(pb.normal[j]) + d.dot(dn[kb][j])) / r2 - 2.0 * dnj * ddot / (r2 * r2));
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
    })?;
    lu.solve(&mut r);
    Ok(r)
}

/// The right-hand side `r` (every node, one column per field) of a rate solve: each body's own
/// (motion-invariant) block gives `-S_kk g'` (`g'` = `ddata`), and for each row `i` of a
/// component `ka` and each other component `kb`, `row(ka, kb, i, field, acc, srow)` sums that
/// row of the block into `acc` (subtracted from every field's column) and `srow` (subtracted
/// from the columns of `kb`'s own fields; `field` is `kb`'s body index, if it is a body). A
/// cancellation check every 64 rows.
fn rate_rhs(
    sys: &Assembled<'_>,
    ddata: &Data,
    mut row: impl FnMut(usize, usize, usize, Option<usize>, &mut [f64], &mut [f64; 3]),
) -> Result<Mat<f64>> {
    let total: usize = sys.nodes.iter().map(|nd| nd.b.len()).sum();
    let nf = 3 * sys.bodies.len();
    let mut r = Mat::<f64>::zeros(total, nf);
    let mut acc = vec![0.0; nf];
    for (ka, pa) in sys.nodes.iter().enumerate() {
        let oa = sys.offsets[ka];
        let na = pa.b.len();
        if let Some(f) = sys.bodies.iter().position(|&k| k == ka) {
            own_block(&mut r, &sys.self_sl[ka], oa, na, f, &ddata[f]);
        }
        for kb in (0..sys.nodes.len()).filter(|&kb| kb != ka) {
            let field = sys.bodies.iter().position(|&k| k == kb);
            for i in 0..na {
                if i % 64 == 0 {
                    crate::cancel::check()?;
                }
                acc.fill(0.0);
                let mut srow = [0.0; 3];
                row(ka, kb, i, field, &mut acc, &mut srow);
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
    Ok(r)
}

/// The second rate `psi_ab` along the pair and the data's `g_ab`, from the factored system:
/// `A psi_ab = -(S g)_ab - A_a psi_b - A_b psi_a - A_ab psi`, each kernel entry differentiated
/// twice through `P = d.n`, `Q = |d|^2` (`d = x_i - y_j`):
/// `(P/Q)_ab = P_ab/Q - (P_a Q_b + P_b Q_a)/Q^2 - P Q_ab/Q^2 + 2 P Q_a Q_b/Q^3`,
/// `(log Q)_ab = Q_ab/Q - Q_a Q_b/Q^2`.
fn second_rate(
    sys: &Assembled<'_>,
    lu: &Lu,
    psi: &Mat<f64>,
    (ra, pa, ma): (&Rates, &Mat<f64>, &[Motion]),
    (rb, pb, mb): (&Rates, &Mat<f64>, &[Motion]),
    accel: &[Acceleration],
) -> Result<(Mat<f64>, Data)> {
    // x_ab and n_ab of every node
    let factor: Vec<Cx<f64>> = accel
        .iter()
        .zip(ma.iter().zip(mb))
        .map(|(acc, (a, b))| Cx::new(-a.w * b.w, acc.ddphi))
        .collect();
    let xab: Vec<Vec<Cx<f64>>> = sys
        .nodes
        .iter()
        .enumerate()
        .map(|(k, nd)| {
            let acc = &accel[k];
            nd.b.x
                .iter()
                .map(|x| acc.ddq + factor[k] * (*x - acc.at))
                .collect()
        })
        .collect();
    let nab: Vec<Vec<Cx<f64>>> = sys
        .nodes
        .iter()
        .enumerate()
        .map(|(k, nd)| nd.normal.iter().map(|n| factor[k] * *n).collect())
        .collect();
    // g_ab = V.n_ab + V_a.n_b + V_b.n_a + V_ab.n
    let ddata: Data = sys
        .bodies
        .iter()
        .map(|&k| {
            let nd = &sys.nodes[k];
            let cross = [
                (ra.u[k].as_slice(), rb.dn[k].as_slice()),
                (rb.u[k].as_slice(), ra.dn[k].as_slice()),
            ];
            rigid_data_rate(&nd.b.x, &nd.normal, &nab[k], &xab[k], Some(cross))
        })
        .collect();
    let mut r = rate_rhs(sys, &ddata, |ka, kb, i, field, acc, srow| {
        let (qa, qb) = (&sys.nodes[ka], &sys.nodes[kb]);
        let (ob, c) = (sys.offsets[kb], qb.w / (2.0 * PI));
        for j in 0..qb.b.len() {
            let d = qa.b.x[i] - qb.b.x[j];
            let da = ra.u[ka][i] - ra.u[kb][j];
            let db = rb.u[ka][i] - rb.u[kb][j];
            let dab = xab[ka][i] - xab[kb][j];
            let (n, na_, nb_, nab_) = (qb.normal[j], ra.dn[kb][j], rb.dn[kb][j], nab[kb][j]);
            let p = d.dot(n);
            let p_a = da.dot(n) + d.dot(na_);
            let p_b = db.dot(n) + d.dot(nb_);
            let p_ab = dab.dot(n) + da.dot(nb_) + db.dot(na_) + d.dot(nab_);
            let q = d.norm_sqr();
            let (q_a, q_b) = (2.0 * d.dot(da), 2.0 * d.dot(db));
            let q_ab = 2.0 * (da.dot(db) + d.dot(dab));
            let (q2, q3) = (q * q, q * q * q);
            let k = -c * qb.speed[j];
            let a_a = k * (p_a / q - p * q_a / q2);
            let a_b = k * (p_b / q - p * q_b / q2);
            let a_ab = k
                * (p_ab / q - (p_a * q_b + p_b * q_a) / q2 - p * q_ab / q2
                    + 2.0 * p * q_a * q_b / q3);
            for (p, acc) in acc.iter_mut().enumerate() {
                *acc += a_a * pb[(ob + j, p)] + a_b * pa[(ob + j, p)] + a_ab * psi[(ob + j, p)];
            }
            if let Some(f) = field {
                let ks = -qb.w * qb.speed[j] / (4.0 * PI);
                let s = ks * q.ln();
                let (s_a, s_b) = (ks * q_a / q, ks * q_b / q);
                let s_ab = ks * (q_ab / q - q_a * q_b / q2);
                for (qq, srow) in srow.iter_mut().enumerate() {
                    *srow += s_ab * sys.data[f][qq][j]
                        + s_a * rb.ddata[f][qq][j]
                        + s_b * ra.ddata[f][qq][j]
                        + s * ddata[f][qq][j];
                }
            }
        }
    })?;
    lu.solve(&mut r);
    Ok((r, ddata))
}
