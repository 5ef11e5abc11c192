//! The fluid of an articulated chain at an instant: its kinematics from the equations of
//! motion, the rate of change of the links' own momentum, and the pressure force and torque.
//!
//! The same equations as for one body ([`super::kinematics`]): `xi` and `xi'` from eq. (3.44)
//! (Ham_reconstr) with the chain's rigid rows and their exact shape derivatives
//! ([`crate::mass::chain::ChainModel::mass_form_derivatives`]); the links' momentum
//! `P = B (xi, s')` from the chain's body form `B` and its derivatives. The pressure on every
//! link is [`crate::fluid::bodies::pressure`]'s; the force on the chain is the sum over its links.
//!
//! **Torque.** About the body frame's origin `O`. When `O` moves and is not the centre of mass
//! (`frame = k`), `tau_O = L_O' + v_O x P`, which [`body_momentum_rate`] includes; for the
//! centre of mass (`frame = "centre"`) `v_O x P = 0`.

use super::kinematics::{body_momentum_rate_from, kinematics_from, Motion};
use crate::error::Result;
use crate::fluid::implicit::RowJets;
use crate::fluid::resolution::SolverInfo;
use crate::mass::chain::ChainModel;
use crate::scalar::Cx;

/// The chain's rows (value and first derivatives), full width.
fn jets(value: Vec<f64>, d1: Vec<Vec<f64>>, d: usize) -> RowJets {
    RowJets {
        d,
        value,
        d1,
        d2: Vec::new(),
    }
}

/// The motion at an instant of a free chain with impulse `p` (body frame), joint angles `s`,
/// their rates `s_dot` and accelerations `s_ddot`, at `pose`.
pub fn kinematics(
    model: &ChainModel,
    s: &[f64],
    s_dot: &[f64],
    s_ddot: &[f64],
    p: [f64; 3],
    pose: [f64; 3],
) -> Result<Motion> {
    let m = Motion::checked((s, s_dot, s_ddot), pose, p, model.n_params())?;
    let (full, d1, _) = model.mass_form_derivatives(s)?;
    kinematics_from(&jets(full, d1, 3 + model.n_params()), m, p)
}

/// The rate of change of the links' own momentum: linear (lab frame) and angular, the torque
/// about the body frame's origin it takes (`L_O' + v_O x P`). Along a motion of the equations it
/// equals [`pressure_force`].
pub fn body_momentum_rate(model: &ChainModel, m: &Motion) -> Result<[f64; 3]> {
    let n = model.n_params();
    m.check(n)?;
    let chain = &model.chain;
    let poses = chain.poses(&m.s);
    let d1 = (0..n)
        .map(|q| chain.body_form_derivative(&poses, q))
        .collect();
    let j = jets(chain.body_form(&poses), d1, 3 + n);
    let mut out = body_momentum_rate_from(&j, m);
    // v_O x P, P the links' linear momentum (body components)
    let u = m.u();
    let p: Vec<f64> = (0..2)
        .map(|r| (0..3 + n).map(|c| j.value[r * (3 + n) + c] * u[c]).sum())
        .collect();
    out[2] += m.xi[0] * p[1] - m.xi[1] * p[0];
    Ok(out)
}

/// `(F_x, F_y, torque)` of the fluid on the whole chain from the pressure on its links: force
/// in the lab frame, torque about the body frame's origin; the boundary quadrature held to
/// `tol`. Also the force and torque on each link (body-frame components) and what the solve did.
pub fn pressure_force(
    model: &ChainModel,
    m: &Motion,
    tol: f64,
) -> Result<([f64; 3], Vec<f64>, SolverInfo)> {
    m.check(model.n_params())?;
    let (links, info) = model.link_forces(&m.s, &m.u(), &m.du(), tol)?;
    let mut total = [0.0; 3];
    for f in links.chunks_exact(3) {
        for (t, v) in total.iter_mut().zip(f) {
            *t += v;
        }
    }
    let lab = Cx::new(total[0], total[1]) * Cx::cis(m.pose[2]);
    Ok(([lab.re, lab.im, total[2]], links, info))
}
