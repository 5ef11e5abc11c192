//! Exact gradients of a stroke's net motion with respect to its Fourier coefficients: forward
//! sensitivities of eqs. (3.44), Ham_reconstr integrated beside the motion by the same integrator.
//!
//! The stroke is a truncated Fourier series, linear in its coefficients
//! `theta = (mean, cos_1..cos_H, sin_1..sin_H)` (each `n` entries): `s(t) = B(t) theta`,
//! `s'(t) = B'(t) theta`. The state is the pose and the impulse, `q = (d1, d2, phi, p)` (the shape
//! is the gait's), with `xi = M_r^-1(s) p - A(s) s'` and
//!
//! ```text
//! (d1', d2') = R(phi)(xi_1, xi_2),  phi' = xi_3,
//! p1' = xi_3 p2,  p2' = -xi_3 p1,  p3' = xi_2 p1 - xi_1 p2.
//! ```
//!
//! The sensitivities `J = dq/dtheta` (6 x P) obey `J' = (dF/dq) J + dF/dtheta`, with
//! `dxi/dtheta_j = sum_k (d_k M_r^-1 p - d_k A s') B_kj - A B'_j` from the exact shape
//! derivatives of `A` and `M_r^-1` ([`RigidJet`]).

use crate::error::{Error, Result};
use crate::integrate::System;
use crate::model::Swimmer;
use crate::paper::ClosedForm;
use nalgebra::{DMatrix, Matrix3, Vector3};

pub mod local;
pub use local::{along_chain, along_stroke, local_model, AlongStroke, ChainLocal, Local};
use std::f64::consts::PI;

/// `A(s)` (3 x n), `M_r^-1(s)` and their first shape derivatives.
pub struct Jet {
    /// `A`.
    pub a: DMatrix<f64>,
    /// `M_r^-1`.
    pub minv: Matrix3<f64>,
    /// `d_k A`.
    pub da: Vec<DMatrix<f64>>,
    /// `d_k M_r^-1`.
    pub dminv: Vec<Matrix3<f64>>,
}

/// A model with exact first shape derivatives of its connection and inverse rigid mass matrix.
pub trait RigidJet: Sync {
    /// Number of shape parameters.
    fn n_params(&self) -> usize;
    /// The jet at `s`.
    fn jet(&self, s: &[f64]) -> Result<Jet>;
    /// The jet at `s = s(t)` of the stroke being integrated (a model along the stroke reads
    /// `t`; the default solves at `s`).
    fn jet_at(&self, _t: f64, s: &[f64]) -> Result<Jet> {
        self.jet(s)
    }
}

pub(crate) fn mat3(m: &DMatrix<f64>) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| m[(i, j)])
}

impl RigidJet for Swimmer {
    fn n_params(&self) -> usize {
        crate::dynamics::Dynamics::n_params(self)
    }

    fn jet(&self, s: &[f64]) -> Result<Jet> {
        let t = crate::mass::rigid_taylor(self, s, 1)?;
        Ok(Jet {
            minv: mat3(&t.minv),
            dminv: t.dminv.iter().map(mat3).collect(),
            a: t.a,
            da: t.da,
        })
    }
}

impl RigidJet for crate::mass::chain::ChainModel {
    fn n_params(&self) -> usize {
        crate::mass::chain::ChainModel::n_params(self)
    }

    /// From the chain's exact first derivatives: `d M_r^-1 = -M_r^-1 dM_r M_r^-1`.
    fn jet(&self, s: &[f64]) -> Result<Jet> {
        let n = crate::mass::chain::ChainModel::n_params(self);
        let d = 3 + n;
        let (full, d1, info) = self.mass_form_derivatives(s)?;
        let (a, da) = self.connection_derivatives_from(&full, &d1, info)?;
        let minv = Matrix3::from_fn(|i, j| full[i * d + j])
            .try_inverse()
            .ok_or_else(|| Error::Solver("M_r of the chain is singular at this shape".into()))?;
        Ok(Jet {
            a: DMatrix::from_row_slice(3, n, &a),
            minv,
            da: da
                .iter()
                .map(|x| DMatrix::from_row_slice(3, n, x))
                .collect(),
            dminv: d1
                .iter()
                .map(|dq| -minv * Matrix3::from_fn(|i, j| dq[i * d + j]) * minv)
                .collect(),
        })
    }
}

impl RigidJet for ClosedForm {
    fn n_params(&self) -> usize {
        self.n
    }

    /// `M_r = M0 + sum_l s_l M1_l` and `A = C s` are affine: `d_l M_r^-1 = -M_r^-1 M1_l M_r^-1`
    /// and `d_l A = C_l`.
    fn jet(&self, s: &[f64]) -> Result<Jet> {
        if self.printed.is_some() {
            return Err(Error::Input(
                "the printed fields have no connection to differentiate; use the derived \
                 closed form (printed=False)"
                    .into(),
            ));
        }
        self.shape.validate(s)?;
        let n = self.n;
        let minv = self.mr(s).try_inverse().ok_or_else(|| {
            Error::Solver("M_r of the closed form is singular at this shape".into())
        })?;
        let a = DMatrix::from_row_slice(3, n, &self.connection(s));
        let m1 = |l: usize| Matrix3::from_fn(|i, j| self.m1[9 * l + 3 * i + j]);
        let dminv = (0..n).map(|l| -minv * m1(l) * minv).collect();
        let da = (0..n)
            .map(|l| DMatrix::from_fn(3, n, |i, j| self.c[(i * n + j) * n + l]))
            .collect();
        Ok(Jet { a, minv, da, dminv })
    }
}

/// A closed stroke `s(t) = mean + sum_h cos_h cos(h w t) + sin_h sin(h w t)`, `w = 2 pi / T`,
/// as the linear map of its coefficients.
#[derive(Clone, Debug)]
pub struct FourierStroke {
    /// Shape parameters `n`.
    pub n: usize,
    /// Harmonics `H`.
    pub harmonics: usize,
    /// Period `T`.
    pub period: f64,
    /// Coefficients `(mean, cos_1..cos_H, sin_1..sin_H)`, `n (1 + 2H)` entries.
    pub theta: Vec<f64>,
}

impl FourierStroke {
    /// Checks the sizes and values.
    pub fn new(n: usize, harmonics: usize, period: f64, theta: Vec<f64>) -> Result<Self> {
        if !(period.is_finite() && period > 0.0) {
            return Err(Error::Input(format!(
                "period={period} must be finite and > 0"
            )));
        }
        if theta.len() != n * (1 + 2 * harmonics) {
            return Err(Error::Input(format!(
                "a stroke of {n} parameters and {harmonics} harmonics has {} coefficients, got {}",
                n * (1 + 2 * harmonics),
                theta.len()
            )));
        }
        crate::error::require_finite("Fourier coefficients", &theta)?;
        Ok(FourierStroke {
            n,
            harmonics,
            period,
            theta,
        })
    }

    /// Number of coefficients `P`.
    pub fn n_coefficients(&self) -> usize {
        self.theta.len()
    }

    /// The basis at `t`: `b[c]` and `db[c]` multiply coefficient block `c` (0: mean, then the
    /// cosines, then the sines).
    fn basis(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let w = 2.0 * PI / self.period;
        let h = self.harmonics;
        let (mut b, mut db) = (vec![0.0; 1 + 2 * h], vec![0.0; 1 + 2 * h]);
        b[0] = 1.0;
        for k in 1..=h {
            let (sn, cs) = (k as f64 * w * t).sin_cos();
            let kw = k as f64 * w;
            b[k] = cs;
            db[k] = -kw * sn;
            b[h + k] = sn;
            db[h + k] = kw * cs;
        }
        (b, db)
    }

    /// `s(t)` and `s'(t)`.
    pub fn eval(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let (b, db) = self.basis(t);
        let n = self.n;
        let (mut s, mut ds) = (vec![0.0; n], vec![0.0; n]);
        for (c, (bc, dbc)) in b.iter().zip(&db).enumerate() {
            for i in 0..n {
                s[i] += bc * self.theta[c * n + i];
                ds[i] += dbc * self.theta[c * n + i];
            }
        }
        (s, ds)
    }
}

/// The motion and its sensitivities: state `(q (6), J (6 x P) row-major)`.
pub struct Sensitivity<'a> {
    /// The model.
    pub model: &'a dyn RigidJet,
    /// The stroke.
    pub stroke: &'a FourierStroke,
}

impl System for Sensitivity<'_> {
    fn dim(&self) -> usize {
        6 + 6 * self.stroke.n_coefficients()
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<()> {
        let st = self.stroke;
        let (n, np) = (st.n, st.n_coefficients());
        let (s, ds) = st.eval(t);
        let (b, db) = st.basis(t);
        let jet = self.model.jet_at(t, &s)?;
        let p = Vector3::new(y[3], y[4], y[5]);
        let u = nalgebra::DVector::from_column_slice(&ds);
        let au = &jet.a * &u;
        let xi = jet.minv * p - Vector3::new(au[0], au[1], au[2]);
        let (sn, cs) = y[2].sin_cos();
        // q'
        dy[0] = cs * xi[0] - sn * xi[1];
        dy[1] = sn * xi[0] + cs * xi[1];
        dy[2] = xi[2];
        dy[3] = xi[2] * p[1];
        dy[4] = -xi[2] * p[0];
        dy[5] = xi[1] * p[0] - xi[0] * p[1];
        // dF/dxi (6 x 3) and the direct dF/dq (6 x 6)
        let f_xi = [
            [cs, -sn, 0.0],
            [sn, cs, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, p[1]],
            [0.0, 0.0, -p[0]],
            [-p[1], p[0], 0.0],
        ];
        let mut f_q = [[0.0; 6]; 6];
        f_q[0][2] = -sn * xi[0] - cs * xi[1];
        f_q[1][2] = cs * xi[0] - sn * xi[1];
        f_q[3][4] = xi[2];
        f_q[4][3] = -xi[2];
        f_q[5][3] = xi[1];
        f_q[5][4] = -xi[0];
        // through xi = M_r^-1 p: dF/dp += dF/dxi M_r^-1
        for r in 0..6 {
            for c in 0..3 {
                f_q[r][3 + c] += (0..3).map(|k| f_xi[r][k] * jet.minv[(k, c)]).sum::<f64>();
            }
        }
        // dxi/dtheta (3 x P): coefficient (block c, parameter i) moves s_i by b[c], s'_i by db[c]
        let mut xi_k = vec![Vector3::zeros(); n];
        for (k, xk) in xi_k.iter_mut().enumerate() {
            let dau = &jet.da[k] * &u;
            *xk = jet.dminv[k] * p - Vector3::new(dau[0], dau[1], dau[2]);
        }
        let j = &y[6..];
        let dj = &mut dy[6..];
        for col in 0..np {
            let (c, i) = (col / n, col % n);
            let dxi =
                xi_k[i] * b[c] - Vector3::new(jet.a[(0, i)], jet.a[(1, i)], jet.a[(2, i)]) * db[c];
            for r in 0..6 {
                let mut v = (0..3).map(|k| f_xi[r][k] * dxi[k]).sum::<f64>();
                for q in 0..6 {
                    v += f_q[r][q] * j[q * np + col];
                }
                dj[r * np + col] = v;
            }
        }
        Ok(())
    }
}

/// The initial state of [`Sensitivity`]: pose 0, impulse `p0`, zero sensitivities.
pub fn initial_state(p0: [f64; 3], n_coefficients: usize) -> Vec<f64> {
    let mut y = vec![0.0; 6 + 6 * n_coefficients];
    y[3..6].copy_from_slice(&p0);
    y
}
