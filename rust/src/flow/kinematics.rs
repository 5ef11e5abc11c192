//! The body's motion at an instant, from the equations of motion, and the rate of change of the
//! body's own momentum (what the pressure force must equal).
//!
//! From eq. (3.44) (Ham_reconstr): `xi = M_r^-1 (p - N s')` and, differentiating,
//! `xi' = M_r^-1 (p' - M_r' xi - N' s' - N s'')` with `p' = (xi_3 p2, -xi_3 p1, xi_2 p1 - xi_1 p2)`
//! ([`crate::dynamics::reconstruction`]) and `M_r' = (dM_r/ds) . s'`, `N' = (dN/ds) . s'` the exact
//! shape derivatives of the rigid rows ([`crate::mass`]).

use crate::dynamics::{body_velocity, reconstruction};
use crate::error::{require_finite, require_len, Result};
use crate::fluid::implicit::RowJets;
use crate::model::Swimmer;
use nalgebra::{Matrix3, Vector3};

/// The instantaneous motion of the body.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// Shape `s`.
    pub s: Vec<f64>,
    /// Shape velocity `s'`.
    pub s_dot: Vec<f64>,
    /// Shape acceleration `s''`.
    pub s_ddot: Vec<f64>,
    /// Body-frame velocity `(d1*', d2*', theta')`.
    pub xi: [f64; 3],
    /// Its time derivative (of the body-frame components).
    pub xi_dot: [f64; 3],
    /// `(d1, d2, theta)`: the body frame in the lab.
    pub pose: [f64; 3],
}

impl Motion {
    /// `u = (xi, s')`.
    pub fn u(&self) -> Vec<f64> {
        self.xi.iter().chain(&self.s_dot).copied().collect()
    }

    /// `u' = (xi', s'')`.
    pub fn du(&self) -> Vec<f64> {
        self.xi_dot.iter().chain(&self.s_ddot).copied().collect()
    }

    /// The shape's motion at `pose` with the body at rest (`xi`, `xi_dot` still to be filled),
    /// checked for `n` shape parameters, with a finite impulse `p`.
    pub fn checked(
        (s, s_dot, s_ddot): (&[f64], &[f64], &[f64]),
        pose: [f64; 3],
        p: [f64; 3],
        n: usize,
    ) -> Result<Self> {
        let m = Motion {
            s: s.to_vec(),
            s_dot: s_dot.to_vec(),
            s_ddot: s_ddot.to_vec(),
            xi: [0.0; 3],
            xi_dot: [0.0; 3],
            pose,
        };
        m.check(n)?;
        require_finite("impulse", &p)?;
        Ok(m)
    }

    /// Checks the lengths (`n` shape parameters) and that every entry is finite.
    pub fn check(&self, n: usize) -> Result<()> {
        for (name, v) in [
            ("s", &self.s),
            ("s_dot", &self.s_dot),
            ("s_ddot", &self.s_ddot),
        ] {
            require_len(name, v, n)?;
            require_finite(name, v)?;
        }
        require_finite("xi", &self.xi)?;
        require_finite("xi_dot", &self.xi_dot)?;
        require_finite("pose", &self.pose)
    }
}

fn split(j: &RowJets, n: usize) -> (Matrix3<f64>, Vec<f64>) {
    let d = 3 + n;
    let mr = Matrix3::from_fn(|r, c| j.value[r * d + c]);
    let nn = (0..3 * n)
        .map(|k| j.value[(k / n) * d + 3 + k % n])
        .collect();
    (mr, nn)
}

/// `sum_k w_k d_k rows` (3 x d, row-major) and that times `u`.
fn rate_times(j: &RowJets, w: &[f64], u: &[f64]) -> Vector3<f64> {
    let d = j.d;
    let mut out = Vector3::zeros();
    for (k, wk) in w.iter().enumerate() {
        for r in 0..3 {
            out[r] += wk * (0..d).map(|c| j.d1[k][r * d + c] * u[c]).sum::<f64>();
        }
    }
    out
}

fn rows_times(j: &RowJets, u: &[f64]) -> Vector3<f64> {
    let d = j.d;
    Vector3::from_fn(|r, _| (0..d).map(|c| j.value[r * d + c] * u[c]).sum())
}

/// The motion at an instant of a free swimmer with impulse `p` (body frame), shape `s`, shape
/// velocity `s_dot` and acceleration `s_ddot`, at `pose` (eq. (3.44), Ham_reconstr).
pub fn kinematics(
    sw: &Swimmer,
    s: &[f64],
    s_dot: &[f64],
    s_ddot: &[f64],
    p: [f64; 3],
    pose: [f64; 3],
) -> Result<Motion> {
    let m = Motion::checked((s, s_dot, s_ddot), pose, p, sw.n_params())?;
    kinematics_from(&crate::mass::rigid_rows_jet(sw, s)?, m, p)
}

/// [`kinematics`] from the rigid rows `j` (value and first shape derivatives) at the shape of
/// `m` (checked), whose `xi` and `xi_dot` it fills.
pub fn kinematics_from(j: &RowJets, mut m: Motion, p: [f64; 3]) -> Result<Motion> {
    let (s_dot, s_ddot) = (m.s_dot.as_slice(), m.s_ddot.as_slice());
    let n = j.d - 3;
    let (mr, nn) = split(j, n);
    let n_times = |v: &[f64]| Vector3::from_fn(|r, _| (0..n).map(|k| nn[r * n + k] * v[k]).sum());
    let xi = body_velocity(&mr, &n_times(s_dot), &p)?;
    // p' from the reconstruction equation's impulse rows
    let mut q = vec![0.0; 6 + n];
    q[3..6].copy_from_slice(&p);
    let mut dq = vec![0.0; 6 + n];
    reconstruction(&q, &xi, s_dot, &mut dq);
    // (M_r' xi + N' s') = (d rows / ds . s') (xi, s')
    let u: Vec<f64> = xi.iter().chain(s_dot).copied().collect();
    let rhs = Vector3::new(dq[3], dq[4], dq[5]) - rate_times(j, s_dot, &u) - n_times(s_ddot);
    let xi_dot = body_velocity(&mr, &Vector3::zeros(), rhs.as_slice())?;
    m.xi = [xi[0], xi[1], xi[2]];
    m.xi_dot = [xi_dot[0], xi_dot[1], xi_dot[2]];
    Ok(m)
}

/// The rate of change of the body's own momentum, linear (lab frame) and angular about the
/// centre of mass: `P = B (xi, s')` with `B` the body's rigid rows, `P' = B u' + (dB/ds . s') u`,
/// the linear part turned to the lab, `R(theta) (P'_lin + theta' J P_lin)`. Along every motion of
/// the equations of motion this equals the pressure force and torque.
pub fn body_momentum_rate(sw: &Swimmer, m: &Motion) -> Result<[f64; 3]> {
    m.check(sw.n_params())?;
    Ok(body_momentum_rate_from(
        &crate::mass::body_rows(sw, &m.s, 1)?,
        m,
    ))
}

/// [`body_momentum_rate`] from the body's rows `j` (value and first shape derivatives), the
/// angular part about the body frame's origin `O` as it stands: `L_O'` (add `v_O x P` for the
/// torque about a moving `O` that is not the centre of mass).
pub fn body_momentum_rate_from(j: &RowJets, m: &Motion) -> [f64; 3] {
    let (u, du) = (m.u(), m.du());
    let mom = rows_times(j, &u);
    let dmom = rows_times(j, &du) + rate_times(j, &m.s_dot, &u);
    let lin = crate::scalar::Cx::new(dmom[0], dmom[1])
        + crate::scalar::Cx::new(mom[0], mom[1])
            .mul_i()
            .scale(m.xi[2]);
    let lab = lin * crate::scalar::Cx::cis(m.pose[2]);
    [lab.re, lab.im, dmom[2]]
}
