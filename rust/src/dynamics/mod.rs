//! Equations of motion (the paper's eqs. Ham_reconstr / real_motion_eq) and their invariants.
//!
//! State `q = (d1, d2, theta, p1, p2, p3, s)`, control `u = s'`. With the body-frame velocity
//! `xi = M_r^-1 p - A(s) s'`:
//!
//! ```text
//! (d1', d2') = R(theta) (xi_1, xi_2),  theta' = xi_3,
//! p1' = xi_3 p2,  p2' = -xi_3 p1,  p3' = xi_2 p1 - xi_1 p2,  s' = u.
//! ```
//!
//! The spatial impulse `R(theta)(p1, p2)` and the angular impulse `p3 + d x R(theta)(p1, p2)`
//! are constant along every motion; with `p(0) = 0` the motion is purely geometric.

pub mod along;

use crate::error::{Error, Result};
use crate::gait::Stroke;
use crate::integrate::System;
use crate::model::Swimmer;
use nalgebra::{Matrix3, Vector3};

/// A control-affine swimmer model: `q' = F(q, u)`.
pub trait Dynamics: Sync {
    /// Number of shape parameters `n` (the state has `6 + n` entries).
    fn n_params(&self) -> usize;
    /// The two parts of the body-frame velocity `xi`: the impulse-driven `M_r^-1 p` (whose
    /// integral is the dynamic phase, eqs. theta_dyn_phase / state_dyn_phase) and the geometric
    /// `-A(s) s'`.
    fn velocity_parts(&self, q: &[f64], u: &[f64]) -> Result<(Vector3<f64>, Vector3<f64>)>;
    /// The same at time `t` of the stroke driving the motion: a model tabulated along the
    /// stroke ([`along::Tabulated`]) reads its mass matrices at `t`; the others ignore it.
    fn velocity_parts_at(
        &self,
        _t: f64,
        q: &[f64],
        u: &[f64],
    ) -> Result<(Vector3<f64>, Vector3<f64>)> {
        self.velocity_parts(q, u)
    }
    /// Writes `q'` given the two velocity parts (eq. Ham_reconstr; a model whose impulse rows
    /// differ, like the paper's printed fields, overrides this).
    fn rhs_from_parts(
        &self,
        q: &[f64],
        dynamic: &Vector3<f64>,
        geometric: &Vector3<f64>,
        u: &[f64],
        dq: &mut [f64],
    ) {
        reconstruction(q, &(dynamic + geometric), u, dq);
    }
    /// Writes `q'` for the state `q` and the shape rate `u` at time `t` of the stroke.
    fn state_rhs_at(&self, t: f64, q: &[f64], u: &[f64], dq: &mut [f64]) -> Result<()> {
        let (dynamic, geometric) = self.velocity_parts_at(t, q, u)?;
        self.rhs_from_parts(q, &dynamic, &geometric, u, dq);
        Ok(())
    }
}

/// The shape rate `u = s'(t)` of a stroke with `n` parameters.
fn shape_rate(stroke: &dyn Stroke, n: usize, t: f64) -> Result<Vec<f64>> {
    let mut s = vec![0.0; n];
    let mut u = vec![0.0; n];
    stroke.eval(t, &mut s, &mut u)?;
    if let Some(i) = (0..n).find(|&i| !(s[i].is_finite() && u[i].is_finite())) {
        return Err(Error::Input(format!(
            "the gait is not finite at t={t}: s[{i}]={}, s'[{i}]={}",
            s[i], u[i]
        )));
    }
    Ok(u)
}

/// Eq. (Ham_reconstr) given the body-frame velocity `xi`.
pub fn reconstruction(q: &[f64], xi: &Vector3<f64>, u: &[f64], dq: &mut [f64]) {
    let (sn, cs) = q[2].sin_cos();
    let (p1, p2) = (q[3], q[4]);
    dq[0] = cs * xi[0] - sn * xi[1];
    dq[1] = sn * xi[0] + cs * xi[1];
    dq[2] = xi[2];
    dq[3] = xi[2] * p2;
    dq[4] = -xi[2] * p1;
    dq[5] = xi[1] * p1 - xi[0] * p2;
    dq[6..].copy_from_slice(u);
}

/// `xi = M_r^-1 (p - N u)` (eq. Ham1, `A = M_r^-1 N`).
pub fn body_velocity(
    mr: &Matrix3<f64>,
    n_times_u: &Vector3<f64>,
    p: &[f64],
) -> Result<Vector3<f64>> {
    let rhs = Vector3::new(p[0], p[1], p[2]) - n_times_u;
    mr.lu()
        .solve(&rhs)
        .ok_or_else(|| Error::Solver("M_r is singular; the body velocity is undefined".into()))
}

impl Dynamics for Swimmer {
    fn n_params(&self) -> usize {
        Swimmer::n_params(self)
    }

    fn velocity_parts(&self, q: &[f64], u: &[f64]) -> Result<(Vector3<f64>, Vector3<f64>)> {
        Ok(crate::mass::rigid(self, &q[6..])?.velocity_parts(&q[3..6], u))
    }
}

impl Dynamics for crate::mass::chain::ChainModel {
    fn n_params(&self) -> usize {
        crate::mass::chain::ChainModel::n_params(self)
    }

    fn velocity_parts(&self, q: &[f64], u: &[f64]) -> Result<(Vector3<f64>, Vector3<f64>)> {
        Ok(self.rigid(&q[6..])?.velocity_parts(&q[3..6], u))
    }
}

/// A swimmer model driven by a stroke, as a first-order system for the integrators.
pub struct Driven<'a> {
    /// The model.
    pub model: &'a dyn Dynamics,
    /// The stroke giving `u = s'(t)`.
    pub stroke: &'a dyn Stroke,
}

impl System for Driven<'_> {
    fn dim(&self) -> usize {
        6 + self.model.n_params()
    }

    fn rhs(&self, t: f64, q: &[f64], dq: &mut [f64]) -> Result<()> {
        let u = shape_rate(self.stroke, self.model.n_params(), t)?;
        self.model.state_rhs_at(t, q, &u, dq)
    }
}

/// The motion with the dynamic and geometric phases integrated beside it: the state is
/// `q` followed by `(dynamic d1, d2, theta, geometric d1, d2, theta)`, fixed frame, whose rates
/// are `R(theta) M_r^-1 p` and `-R(theta) A s'` (eqs. theta_dyn_phase, state_dyn_phase).
pub struct PhaseSplit<'a> {
    /// The model.
    pub model: &'a dyn Dynamics,
    /// The stroke.
    pub stroke: &'a dyn Stroke,
}

impl System for PhaseSplit<'_> {
    fn dim(&self) -> usize {
        12 + self.model.n_params()
    }

    fn rhs(&self, t: f64, q: &[f64], dq: &mut [f64]) -> Result<()> {
        let n = self.model.n_params();
        let u = shape_rate(self.stroke, n, t)?;
        let core = 6 + n;
        // one evaluation of the mass matrices serves the motion and both phases
        let (dynamic, geometric) = self.model.velocity_parts_at(t, &q[..core], &u)?;
        self.model
            .rhs_from_parts(&q[..core], &dynamic, &geometric, &u, &mut dq[..core]);
        let (sn, cs) = q[2].sin_cos();
        for (k, v) in [dynamic, geometric].iter().enumerate() {
            let o = core + 3 * k;
            dq[o] = cs * v[0] - sn * v[1];
            dq[o + 1] = sn * v[0] + cs * v[1];
            dq[o + 2] = v[2];
        }
        Ok(())
    }
}

/// Spatial impulse `R(theta)(p1, p2)` and angular impulse `p3 + d x R(theta)(p1, p2)` of a state.
pub fn invariants(q: &[f64]) -> [f64; 3] {
    let (sn, cs) = q[2].sin_cos();
    let px = cs * q[3] - sn * q[4];
    let py = sn * q[3] + cs * q[4];
    [px, py, q[5] + q[0] * py - q[1] * px]
}
