//! `A(s) = M_r^-1 N` and `M_r(s)^-1` with their exact first and second shape derivatives.
//!
//! From the rigid rows of the mass form and their derivatives ([`RowJets`]: dual and hyper-dual
//! numbers through the spectral solver, implicit differentiation through the Nyström solvers):
//!
//! `d_k A = M^-1 (d_k N - d_k M A)`,
//! `d_kl A = M^-1 (d_kl N - d_kl M A - d_k M d_l A - d_l M d_k A)`,
//! `d_k M^-1 = -M^-1 d_k M M^-1`,
//! `d_kl M^-1 = M^-1 (d_k M M^-1 d_l M + d_l M M^-1 d_k M - d_kl M) M^-1`.
//!
//! This is what the curvature of the connection and the control vector fields' brackets need.

use super::{body_rows, fluid_rows, Swimmer};
use crate::error::{Error, Result};
use crate::fluid::implicit::RowJets;
use crate::fluid::resolution::SolverInfo;
use nalgebra::DMatrix;

/// `A(s)`, `M_r(s)^-1` and their first and second shape derivatives (`d[k]`, `d2[k * n + l]`;
/// empty beyond the order asked for).
#[derive(Clone, Debug)]
pub struct RigidTaylor {
    /// `A` (3 x n).
    pub a: DMatrix<f64>,
    /// `M_r^-1` (3 x 3).
    pub minv: DMatrix<f64>,
    /// `d_k A`.
    pub da: Vec<DMatrix<f64>>,
    /// `d_k M_r^-1`.
    pub dminv: Vec<DMatrix<f64>>,
    /// `d_k d_l A`.
    pub d2a: Vec<DMatrix<f64>>,
    /// `d_k d_l M_r^-1`.
    pub d2minv: Vec<DMatrix<f64>>,
    /// What the exterior solve did.
    pub info: SolverInfo,
}

/// `M_r` (3 x 3) and `N` (3 x n) of rigid rows of width `3 + n`.
fn blocks(rows: &[f64], n: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let d = 3 + n;
    (
        DMatrix::from_fn(3, 3, |i, j| rows[i * d + j]),
        DMatrix::from_fn(3, n, |i, j| rows[i * d + 3 + j]),
    )
}

impl RigidTaylor {
    /// From the rigid rows of the full form (body + fluid) and their derivatives.
    pub fn from_rows(rows: &RowJets, n: usize, info: SolverInfo) -> Result<Self> {
        let (m, nn) = blocks(&rows.value, n);
        let minv = m
            .clone()
            .try_inverse()
            .ok_or_else(|| Error::Solver("M_r is singular; the connection is undefined".into()))?;
        let a = &minv * nn;
        let mut t = RigidTaylor {
            a,
            minv,
            da: vec![],
            dminv: vec![],
            d2a: vec![],
            d2minv: vec![],
            info,
        };
        let first: Vec<(DMatrix<f64>, DMatrix<f64>)> =
            rows.d1.iter().map(|r| blocks(r, n)).collect();
        for (dm, dn) in &first {
            t.da.push(&t.minv * (dn - dm * &t.a));
            t.dminv.push(-(&t.minv * dm * &t.minv));
        }
        if !rows.d2.is_empty() {
            t.d2a = vec![DMatrix::zeros(3, n); n * n];
            t.d2minv = vec![DMatrix::zeros(3, 3); n * n];
            for k in 0..n {
                for l in k..n {
                    let (dmkl, dnkl) = blocks(&rows.d2[k * n + l], n);
                    let (dmk, dml) = (&first[k].0, &first[l].0);
                    let v = &t.minv * (dnkl - &dmkl * &t.a - dmk * &t.da[l] - dml * &t.da[k]);
                    let w = &t.minv * (dmk * &t.minv * dml + dml * &t.minv * dmk - dmkl) * &t.minv;
                    t.d2a[k * n + l] = v.clone();
                    t.d2a[l * n + k] = v;
                    t.d2minv[k * n + l] = w.clone();
                    t.d2minv[l * n + k] = w;
                }
            }
        }
        Ok(t)
    }
}

/// Taylor data of `A(s)` and `M_r(s)^-1` at `s` to order `order <= 2`, exact: what the
/// curvature and the control vector fields and their brackets need.
pub fn rigid_taylor(sw: &Swimmer, s: &[f64], order: usize) -> Result<RigidTaylor> {
    if order > 2 {
        return Err(Error::Input(format!(
            "order={order}: exact shape derivatives are built to order 2"
        )));
    }
    sw.shape.validate(s)?;
    let n = sw.n_params();
    let (mut rows, info) = fluid_rows(sw, s, order)?;
    rows.add(&body_rows(sw, s, order)?);
    RigidTaylor::from_rows(&rows, n, info)
}
