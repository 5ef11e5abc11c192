//! The mass matrices of the paper's kinetic energy (eq. kinetic_energy1).
//!
//! `T = (1/2) (xi^T M_r xi + 2 xi^T N s' + s'^T M_d s')` over the body-frame velocity
//! `xi = (d1*', d2*', theta')` and the shape velocity `s'`: the sum of the body's and the fluid's
//! kinetic-energy forms, split into blocks.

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
}
