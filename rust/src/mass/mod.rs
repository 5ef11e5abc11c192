//! The mass stage: from a shape to the mass matrices of eq. (3.38), kinetic_energy1 and to what the
//! motion and the geometry need of them.
//!
//! `T = (1/2) (xi^T M_r xi + 2 xi^T N s' + s'^T M_d s')` over the body-frame velocity
//! `xi = (d1*', d2*', theta')` and the shape velocity `s'` is the sum of the body's
//! kinetic-energy form ([`body`]) and the fluid's ([`fluid`]: through the swimmer's exterior
//! solver, at the resolution its error estimate chooses). This module splits the blocks, makes
//! the one solve with `M_r` that the connection `A = M_r^-1 N` (eq. (3.40), Ham1) and the body
//! velocity `xi = M_r^-1 (p - N s')` need ([`Rigid`]), and gives the added mass of a static curve.
//! [`taylor`] carries `A` and `M_r^-1` with their exact shape derivatives.

pub mod body;
pub mod chain;
pub mod fluid;
pub mod jets;
pub mod local;
pub mod multi;
pub mod taylor;

pub use body::add_body_form;
pub(crate) use body::body_rows;
pub(crate) use fluid::{add_fluid_form, allow_flux, bie_level, boundary_fields, fluid_rows};
pub use fluid::{fluid_form, margin, mass_form_derivatives, rigid_rows_jet, rigid_rows_to};
pub use taylor::rigid_taylor;

use crate::error::{require_finite_result, Error, Result};
use crate::fluid::resolution::{Resolution, SolverInfo};
use crate::fluid::{Monopole, SolverKind};
use crate::model::{BodyModel, Swimmer};
use crate::shape::{Curve, Shape};
use nalgebra::{DMatrix, Matrix3, Vector3};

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

    /// The blocks `(M_r, N, M_d)` row-major: 9, `3 n` and `n^2` values.
    pub fn blocks(&self) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        split(&self.full, self.n)
    }
}

/// Splits a row-major `(3 + n)^2` form into the row-major blocks `M_r`, `N`, `M_d`.
pub fn split(full: &[f64], n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let d = 3 + n;
    let (mut mr, mut nn, mut md) = (
        Vec::with_capacity(9),
        Vec::with_capacity(3 * n),
        Vec::with_capacity(n * n),
    );
    for i in 0..d {
        for j in 0..d {
            let v = full[i * d + j];
            match (i < 3, j < 3) {
                (true, true) => mr.push(v),
                (true, false) => nn.push(v),
                (false, false) => md.push(v),
                (false, true) => {}
            }
        }
    }
    (mr, nn, md)
}

/// `M_r` and `N` at one shape, with the factorisation every use of `M_r^-1` goes through.
#[derive(Clone, Debug)]
pub struct Rigid {
    /// `M_r`.
    pub mr: Matrix3<f64>,
    /// `N`, row-major `3 x n`.
    pub coupling: Vec<f64>,
    /// Number of shape parameters.
    pub n: usize,
    chol: nalgebra::Cholesky<f64, nalgebra::U3>,
    /// What the exterior solve did.
    pub info: SolverInfo,
}

impl Rigid {
    /// From the rigid rows of a full form (row-major `(3 + n)^2`). Fails unless `M_r` is
    /// symmetric positive definite.
    pub fn new(full: &[f64], n: usize, info: SolverInfo) -> Result<Self> {
        let d = 3 + n;
        let mr = Matrix3::from_fn(|i, j| full[i * d + j]);
        let chol = mr.cholesky().ok_or_else(|| {
            Error::Solver(format!(
                "M_r is not positive definite (eigenvalues {:?}); the connection is undefined",
                mr.symmetric_eigenvalues().as_slice()
            ))
        })?;
        let coupling = (0..3)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| full[i * d + 3 + j])
            .collect();
        Ok(Rigid {
            mr,
            coupling,
            n,
            chol,
            info,
        })
    }

    /// `M_r^-1 v`.
    pub fn solve(&self, v: Vector3<f64>) -> Vector3<f64> {
        self.chol.solve(&v)
    }

    /// `N u`.
    pub fn coupling_times(&self, u: &[f64]) -> Vector3<f64> {
        let n = self.n;
        Vector3::from_fn(|i, _| (0..n).map(|j| self.coupling[i * n + j] * u[j]).sum())
    }

    /// The local connection `A = M_r^-1 N` (eq. (3.40), Ham1), row-major `3 x n`, into `out`.
    pub fn connection_into(&self, out: &mut [f64]) {
        let n = self.n;
        for j in 0..n {
            let col = Vector3::from_fn(|i, _| self.coupling[i * n + j]);
            let x = self.solve(col);
            for i in 0..3 {
                out[i * n + j] = x[i];
            }
        }
    }

    /// The two parts of the body velocity `xi = M_r^-1 p - A s'` (eq. (3.44), Ham_reconstr): the
    /// impulse-driven `M_r^-1 p` and the geometric `-M_r^-1 N s'`.
    pub fn velocity_parts(&self, p: &[f64], u: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        let dynamic = self.solve(Vector3::new(p[0], p[1], p[2]));
        let geometric = -self.solve(self.coupling_times(u));
        (dynamic, geometric)
    }
}

/// Writes the body + fluid form into `out` (row-major `(3 + n)^2`); with `rigid_only` only
/// the rows and columns of the rigid velocities carry the fluid (`M_d` is the body's).
fn form_into(sw: &Swimmer, s: &[f64], out: &mut [f64], rigid_only: bool) -> Result<SolverInfo> {
    sw.shape.validate(s)?;
    out.fill(0.0);
    add_body_form(sw, s, out);
    let (_, info) = add_fluid_form(sw, s, out, rigid_only)?;
    require_finite_result("the mass matrix", out)?;
    Ok(info)
}

/// Writes the full mass matrix (row-major `(3 + n)^2`, eq. (3.38), kinetic_energy1) into `out`.
pub fn mass_form_into(sw: &Swimmer, s: &[f64], out: &mut [f64]) -> Result<SolverInfo> {
    form_into(sw, s, out, false)
}

/// Writes `M_r` and `N` into the rigid rows and columns of `out`, which is all the motion
/// needs; the Nyström solvers skip the shape block `M_d` (left as the body's).
pub fn rigid_form_into(sw: &Swimmer, s: &[f64], out: &mut [f64]) -> Result<SolverInfo> {
    form_into(sw, s, out, true)
}

/// The mass matrices at one shape (eq. (3.38), kinetic_energy1).
pub fn mass_matrices(sw: &Swimmer, s: &[f64]) -> Result<MassMatrices> {
    let d = 3 + sw.n_params();
    let mut full = vec![0.0; d * d];
    mass_form_into(sw, s, &mut full)?;
    Ok(MassMatrices::new(sw.n_params(), full))
}

/// What the exterior solve of the mass matrices at `s` does: method, nodes, estimated error.
pub fn solver_info(sw: &Swimmer, s: &[f64]) -> Result<SolverInfo> {
    let d = 3 + sw.n_params();
    mass_form_into(sw, s, &mut vec![0.0; d * d])
}

/// `M_r` and `N` at `s`, factored once.
pub fn rigid(sw: &Swimmer, s: &[f64]) -> Result<Rigid> {
    let n = sw.n_params();
    let d = 3 + n;
    let mut full = vec![0.0; d * d];
    let info = rigid_form_into(sw, s, &mut full)?;
    Rigid::new(&full, n, info)
}

/// The local connection `A(s) = M_r^-1 N` (3 x n, row-major).
pub fn connection(sw: &Swimmer, s: &[f64]) -> Result<Vec<f64>> {
    let mut a = vec![0.0; 3 * sw.n_params()];
    connection_into(sw, s, &mut a)?;
    Ok(a)
}

/// Writes the local connection `A(s) = M_r^-1 N` (3 x n, row-major) into `out`.
pub fn connection_into(sw: &Swimmer, s: &[f64], out: &mut [f64]) -> Result<()> {
    rigid(sw, s)?.connection_into(out);
    require_finite_result("the connection", out)
}

/// The fluid added-mass matrix (row-major 3 x 3) of a static closed curve about the origin of
/// its coordinates, with what the solve did.
pub fn added_mass(
    curve: Curve,
    rho: f64,
    resolution: Resolution,
    tol: f64,
) -> Result<(Vec<f64>, SolverInfo)> {
    let sw = Swimmer::new(
        Shape::Curve(curve),
        1.0,
        rho,
        BodyModel::Paper,
        SolverKind::Bie.name(),
        resolution,
        Monopole::Error,
        tol,
    )?;
    let mut form = vec![0.0; 9];
    let (_, info) = add_fluid_form(&sw, &[], &mut form, false)?;
    Ok((form, info))
}

#[cfg(test)]
mod tests;
