//! The pressure on bodies moving rigidly in one fluid, and the force and torque on each.
//!
//! Every body `k` moves with the rigid velocity `w_k = (v_x, v_y, omega)` (frame components,
//! rotation about the frame's origin), which changes at the rate `w'_k`; relative to the frame
//! the bodies' poses change by the rigid motions `m_k` (an articulated chain's joints at work).
//! The potential at the nodes is `psi = sum_c w_c psi_c` over the rigid fields `psi_c` of every
//! body, and the unsteady Bernoulli equation at a node riding with its body, as for one body
//! ([`crate::flow::instant`]), reads
//!
//! `p / rho = -(d/dt) psi_b + psi_n^2 / 2 + psi_tau (U_b . tau) - psi_tau^2 / 2`,
//!
//! with `U_b = v + i omega x` the node's velocity, `psi_n = U_b . n` (the Neumann data),
//! `psi_tau` the tangential derivative of the boundary potential (spectral, in the parameter of
//! the nodes) and `(d/dt) psi_b = sum_c (w'_c psi_c + w_c dpsi_c)`, `dpsi_c` the exact rate of
//! the discrete potentials under the motions `m` (`derivative::potential_rate`: the one
//! factorisation, nothing differenced in time). The force and torque about the origin are
//! `F_k = -\oint p n ds`, `tau_k = -\oint p (x x n) ds` over body `k`, by the trapezoid rule.

use super::derivative::{potential_rate, Motion};
use super::system::{assemble, Component, WHAT};
use crate::error::{require_finite_result, Error, Result};
use crate::fluid::dense::{parallelism, Lu};
use crate::quadrature::fourier;
use crate::scalar::Cx;
use faer::Mat;

/// How the bodies move at an instant (`K` bodies).
#[derive(Clone, Debug, PartialEq)]
pub struct BodiesMotion {
    /// `w_k = (v_x, v_y, omega)` of each body in turn (`3K`).
    pub w: Vec<f64>,
    /// Their rates `w'` (`3K`).
    pub dw: Vec<f64>,
    /// The rates of the bodies' poses relative to the frame (`K`).
    pub rate: Vec<Motion>,
}

/// `(F_x, F_y, tau)` of the fluid on each body in turn (`3K`, frame components, torque about
/// the origin) from the pressure, on the given components (bodies only, no container).
pub fn body_forces(parts: &[Component], rho: f64, m: &BodiesMotion) -> Result<Vec<f64>> {
    if parts.iter().any(|p| p.wall) {
        return Err(Error::Input(
            "the pressure on bodies in a container is not provided".into(),
        ));
    }
    let nf = 3 * parts.len();
    if m.w.len() != nf || m.dw.len() != nf || m.rate.len() != parts.len() {
        return Err(Error::Input(format!(
            "the motion of {} bodies needs 3 velocities and 3 rates per body and one pose \
             rate each, got {}, {} and {}",
            parts.len(),
            m.w.len(),
            m.dw.len(),
            m.rate.len()
        )));
    }
    let mut sys = assemble(parts)?;
    let total = sys.a.nrows();
    let a = std::mem::replace(&mut sys.a, Mat::new());
    let lu = Lu::new(a, parallelism(total), WHAT)?;
    let mut psi = sys.rhs.clone();
    lu.solve(&mut psi);
    let (dpsi, _) = potential_rate(&sys, &lu, &psi, &m.rate);
    let mut out = vec![0.0; nf];
    for (f, &k) in sys.bodies.iter().enumerate() {
        crate::cancel::check()?;
        let (o, nd) = (sys.offsets[k], &sys.nodes[k]);
        let n = nd.b.len();
        let at = |j: usize, x: &Mat<f64>, w: &[f64]| -> f64 {
            (0..nf).map(|c| w[c] * x[(o + j, c)]).sum()
        };
        let phi: Vec<f64> = (0..n).map(|j| at(j, &psi, &m.w)).collect();
        let rate: Vec<f64> = (0..n)
            .map(|j| at(j, &psi, &m.dw) + at(j, &dpsi, &m.w))
            .collect();
        let phi_u = fourier::derivative(&phi);
        let (v, om) = (Cx::new(m.w[3 * f], m.w[3 * f + 1]), m.w[3 * f + 2]);
        let mut acc = [0.0; 3];
        for j in 0..n {
            let (x, sp, nrm) = (nd.b.x[j], nd.speed[j], nd.normal[j]);
            if sp == 0.0 {
                continue; // a corner node of a graded mesh: zero weight
            }
            let tau = nd.b.dx[j].scale(1.0 / sp);
            let ub = v + x.mul_i().scale(om);
            let (pn, pt) = (ub.dot(nrm), phi_u[j] / sp);
            let p = rho * (-rate[j] + 0.5 * pn * pn + pt * ub.dot(tau) - 0.5 * pt * pt);
            let wt = nd.w * sp * p;
            acc[0] -= wt * nrm.re;
            acc[1] -= wt * nrm.im;
            acc[2] -= wt * (x.re * nrm.im - x.im * nrm.re);
        }
        out[3 * f..3 * f + 3].copy_from_slice(&acc);
    }
    require_finite_result("the pressure force on the bodies", &out)?;
    Ok(out)
}
