//! The mass matrices of the paper's kinetic energy (eq. kinetic_energy1).
//!
//! `T = (1/2) (xi^T M_r xi + 2 xi^T N s' + s'^T M_d s')` over the body-frame velocity
//! `xi = (d1*', d2*', theta')` and the shape velocity `s'`: the sum of the body's and the fluid's
//! kinetic-energy forms, split into blocks.

use crate::error::{Error, Result};
use nalgebra::{DMatrix, Matrix3};

/// The full `(3 + n) x (3 + n)` mass matrix and its blocks.
#[derive(Clone, Debug, PartialEq)]
pub struct MassMatrices {
    /// Number of shape parameters `n`.
    pub n: usize,
    /// Row-major full matrix of size `(3 + n)^2`.
    pub full: Vec<f64>,
}

impl MassMatrices {
    /// From a row-major `(3 + n)^2` form.
    pub fn new(n: usize, full: Vec<f64>) -> Self {
        debug_assert_eq!(full.len(), (3 + n) * (3 + n));
        MassMatrices { n, full }
    }

    fn at(&self, i: usize, j: usize) -> f64 {
        self.full[i * (3 + self.n) + j]
    }

    /// `M_r` (3 x 3).
    pub fn mr(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| self.at(i, j))
    }

    /// `N` (3 x n).
    pub fn coupling(&self) -> DMatrix<f64> {
        DMatrix::from_fn(3, self.n, |i, j| self.at(i, 3 + j))
    }

    /// `M_d` (n x n).
    pub fn md(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.n, self.n, |i, j| self.at(3 + i, 3 + j))
    }

    /// The local connection `A = M_r^-1 N` (3 x n), eq. (Ham1): `xi = M_r^-1 p - A s'`.
    pub fn connection(&self) -> Result<DMatrix<f64>> {
        let lu = self.mr().lu();
        let n = self.coupling();
        let mut a = DMatrix::zeros(3, self.n);
        for j in 0..self.n {
            let col = nalgebra::Vector3::new(n[(0, j)], n[(1, j)], n[(2, j)]);
            let x = lu.solve(&col).ok_or_else(|| {
                Error::Solver("M_r is singular; the connection is undefined".into())
            })?;
            a.set_column(j, &x);
        }
        Ok(a)
    }
}

/// `a + b`, entrywise, for two forms of equal size.
pub fn add_forms(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + y).collect()
}
