//! Geometry of swimming: exact shape derivatives of the local connection and its curvature.
//!
//! The mass matrices of the conformal family are computed with dual numbers through the same
//! generic spectral code, so `dA/ds` is exact: with `A = M_r^-1 N`,
//! `d_k A = M_r^-1 (d_k N - d_k M_r A)`. The curvature is the paper's
//! `F_ij = d_i A_j - d_j A_i - [A_i, A_j]` (section *Curvature of the connection*), with `A_i`
//! the column `i` of `A` read as an element `(v1, v2, w)` of se(2) and the matrix commutator
//! `[(v, w), (v', w')] = (w J v' - w' J v, 0)`, `J (v1, v2) = (-v2, v1)`.

use crate::dual::{Dual, HyperDual};
use crate::error::{Error, Result};
use crate::fluid::{spectral, SolverKind};
use crate::model::{BodyModel, Swimmer};
use crate::scalar::Scalar;
use crate::shape::conformal::ConformalMap;
use crate::shape::Shape;
use nalgebra::{DMatrix, Matrix3};

impl Swimmer {
    /// The full mass form over any scalar (conformal family, spectral solver).
    pub fn conformal_form<T: Scalar>(&self, s: &[T]) -> Result<Vec<T>> {
        let f = match (&self.shape, self.solver) {
            (Shape::Conformal(f), SolverKind::Spectral) => f,
            _ => {
                return Err(Error::Input(
                    "exact shape derivatives are available for the conformal family with the \
                     spectral solver (boundary-integral derivatives are not built yet)"
                        .into(),
                ))
            }
        };
        let values: Vec<f64> = s.iter().map(|v| v.value()).collect();
        self.shape.validate(&values)?;
        let d = 3 + f.n_params();
        let mut out = vec![T::zero(); d * d];
        f.add_body_form(s, self.mass, self.body == BodyModel::Transported, &mut out);
        let g = spectral::neumann_coefficients(&ConformalMap::new(s, f.normalize_area));
        g.add_energy_form(self.rho, &mut out);
        Ok(out)
    }

    /// `A(s)` (3 x n) and its derivatives `d_k A` (n of them, each 3 x n), exact.
    pub fn connection_derivatives(&self, s: &[f64]) -> Result<(DMatrix<f64>, Vec<DMatrix<f64>>)> {
        let n = self.n_params();
        let d = 3 + n;
        let mut a = DMatrix::zeros(3, n);
        let mut da = Vec::with_capacity(n);
        for k in 0..n {
            let sk: Vec<Dual> = (0..n)
                .map(|j| Dual {
                    v: s[j],
                    d: if j == k { 1.0 } else { 0.0 },
                })
                .collect();
            let form = self.conformal_form(&sk)?;
            let mr = Matrix3::from_fn(|i, j| form[i * d + j].v);
            let dmr = Matrix3::from_fn(|i, j| form[i * d + j].d);
            let nn = DMatrix::from_fn(3, n, |i, j| form[i * d + 3 + j].v);
            let dn = DMatrix::from_fn(3, n, |i, j| form[i * d + 3 + j].d);
            let inv = mr.try_inverse().ok_or_else(|| {
                Error::Solver("M_r is singular; the connection is undefined".into())
            })?;
            let inv = DMatrix::from_fn(3, 3, |i, j| inv[(i, j)]);
            let dmr = DMatrix::from_fn(3, 3, |i, j| dmr[(i, j)]);
            if k == 0 {
                a = &inv * &nn;
            }
            da.push(&inv * (dn - dmr * &a));
        }
        Ok((a, da))
    }

    /// Second derivatives `d_k d_l A` (n x n of them, each 3 x n), exact (hyper-dual numbers):
    /// `d_kl A = M_r^-1 (d_kl N - d_kl M_r A - d_k M_r d_l A - d_l M_r d_k A)`.
    pub fn connection_second_derivatives(&self, s: &[f64]) -> Result<Vec<DMatrix<f64>>> {
        let n = self.n_params();
        let d = 3 + n;
        let (a, da) = self.connection_derivatives(s)?;
        let mut out = vec![DMatrix::zeros(3, n); n * n];
        for k in 0..n {
            for l in k..n {
                let sk: Vec<HyperDual> = (0..n)
                    .map(|j| HyperDual {
                        v: s[j],
                        a: if j == k { 1.0 } else { 0.0 },
                        b: if j == l { 1.0 } else { 0.0 },
                        c: 0.0,
                    })
                    .collect();
                let form = self.conformal_form(&sk)?;
                let m3 = |f: &dyn Fn(&HyperDual) -> f64| {
                    DMatrix::from_fn(3, 3, |i, j| f(&form[i * d + j]))
                };
                let n3 = |f: &dyn Fn(&HyperDual) -> f64| {
                    DMatrix::from_fn(3, n, |i, j| f(&form[i * d + 3 + j]))
                };
                let inv = m3(&|h| h.v)
                    .try_inverse()
                    .ok_or_else(|| Error::Solver("M_r is singular".into()))?;
                let rhs = n3(&|h| h.c)
                    - m3(&|h| h.c) * &a
                    - m3(&|h| h.a) * &da[l]
                    - m3(&|h| h.b) * &da[k];
                let v = inv * rhs;
                out[k * n + l] = v.clone();
                out[l * n + k] = v;
            }
        }
        Ok(out)
    }

    /// The curvature `F[c][i][j]` (3 x n x n, row-major) of eq. (Curvature of the connection).
    pub fn curvature(&self, s: &[f64]) -> Result<Vec<f64>> {
        let n = self.n_params();
        let (a, da) = self.connection_derivatives(s)?;
        let mut f = vec![0.0; 3 * n * n];
        for i in 0..n {
            for j in 0..n {
                let br = bracket(&col(&a, i), &col(&a, j));
                for c in 0..3 {
                    // d_i A_j - d_j A_i - [A_i, A_j]
                    f[(c * n + i) * n + j] = da[i][(c, j)] - da[j][(c, i)] - br[c];
                }
            }
        }
        Ok(f)
    }
}

fn col(a: &DMatrix<f64>, i: usize) -> [f64; 3] {
    [a[(0, i)], a[(1, i)], a[(2, i)]]
}

/// The se(2) bracket in coordinates `(v1, v2, w)`.
pub fn bracket(x: &[f64; 3], y: &[f64; 3]) -> [f64; 3] {
    [-x[2] * y[1] + y[2] * x[1], x[2] * y[0] - y[2] * x[0], 0.0]
}
