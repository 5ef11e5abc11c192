//! The pressure on bodies moving rigidly in one fluid, the force and torque on each, and the
//! velocity they give the fluid at points.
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
//!
//! **Field.** With zero circulation and zero flux around every body the complex velocity
//! `u - i v = W'` is single-valued and analytic in the fluid and decays at infinity, so Cauchy's
//! formula on the fluid region gives `W'(x) = -sum_k (1/2 pi i) \oint_k W'(y) / (y - x) dy`, a sum
//! of one Cauchy integral per body of its boundary values `conj(tau) (psi_tau + i psi_n)`.
//! Each is evaluated by [`crate::fluid::field::Exterior`] (barycentric far away, Helsing–Ojala
//! panels near the curve), whose value is `h_inf` plus that integral for any smooth boundary
//! data: the sum subtracts each `h_inf`.

use super::derivative::{factored, potential_rate, Motion};
use super::system::Component;
use crate::error::{require_finite_result, Error, Result};
use crate::fluid::field::Exterior;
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
    let (sys, lu, psi) = factored(parts)?;
    let (dpsi, _) = potential_rate(&sys, &lu, &psi, &m.rate);
    let mut out = vec![0.0; nf];
    for (f, &k) in sys.bodies.iter().enumerate() {
        crate::cancel::check()?;
        let (o, nd) = (sys.offsets[k], &sys.nodes[k]);
        let n = nd.b.len();
        let at = |j: usize, x: &Mat<f64>, w: &[f64]| -> f64 {
            (0..nf).map(|c| w[c] * x[(o + j, c)]).sum()
        };
        let (_, phi_u) = boundary_potential(&sys, &psi, &m.w, f);
        let rate: Vec<f64> = (0..n)
            .map(|j| at(j, &psi, &m.dw) + at(j, &dpsi, &m.w))
            .collect();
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

/// The fewest nodes per body the field's Cauchy integrals run on.
const FIELD_NODES: usize = 1024;

/// The boundary potential `psi = sum_c w_c psi_c` of body `f` and its parameter derivative.
fn boundary_potential(
    sys: &super::system::Assembled<'_>,
    psi: &Mat<f64>,
    w: &[f64],
    f: usize,
) -> (Vec<f64>, Vec<f64>) {
    let (o, nd) = (sys.offsets[sys.bodies[f]], &sys.nodes[sys.bodies[f]]);
    let nf = w.len();
    let phi: Vec<f64> = (0..nd.b.len())
        .map(|j| (0..nf).map(|c| w[c] * psi[(o + j, c)]).sum())
        .collect();
    let phi_u = fourier::derivative(&phi);
    (phi, phi_u)
}

/// The fluid velocity `u + i v` (frame components) at `points` while the bodies move with the
/// velocities `w` (`3K`), as two parts for the resolution's comparison: the values
/// `(re, im)` per point (zero inside a body) and a mask (1 inside a body, else 0). A point
/// within `1e-13` of the curve's size from a node takes the boundary value there.
pub fn body_field(parts: &[Component], w: &[f64], points: &[Cx<f64>]) -> Result<Vec<Vec<f64>>> {
    if parts.iter().any(|p| p.wall) {
        return Err(Error::Input(
            "the field around bodies in a container is not provided".into(),
        ));
    }
    let nf = 3 * parts.len();
    if w.len() != nf {
        return Err(Error::Input(format!(
            "the velocities of {} bodies need 3 entries each, got {}",
            parts.len(),
            w.len()
        )));
    }
    let (sys, _, psi) = factored(parts)?;
    let np = points.len();
    let mut sum = vec![Cx::zero(); np];
    let mut on_boundary: Vec<Option<Cx<f64>>> = vec![None; np];
    for f in 0..sys.bodies.len() {
        crate::cancel::check()?;
        let nd = &sys.nodes[sys.bodies[f]];
        let (_, phi_u) = boundary_potential(&sys, &psi, w, f);
        let (v, om) = (Cx::new(w[3 * f], w[3 * f + 1]), w[3 * f + 2]);
        // u - i v on the boundary: conj(tau) (psi_tau + i psi_n)
        let h: Vec<Cx<f64>> = (0..nd.b.len())
            .map(|j| {
                let sp = nd.speed[j];
                if sp == 0.0 {
                    return Cx::zero();
                }
                let tau = nd.b.dx[j].scale(1.0 / sp);
                let pn = (v + nd.b.x[j].mul_i().scale(om)).dot(nd.normal[j]);
                tau.conj() * Cx::new(phi_u[j] / sp, pn)
            })
            .collect();
        let size = nd.b.x.iter().fold(0.0f64, |a, x| a.max(x.abs())).max(1.0);
        // the curve and the data on at least FIELD_NODES nodes (their trigonometric
        // interpolants: no information added), so that a thin link's interior reference point
        // and the barycentric sums are resolved at every level of the estimate
        // FIELD_NODES <= MAX_BOUNDARY
        let m = (2 * h.len())
            .next_power_of_two()
            .clamp(FIELD_NODES, crate::limits::MAX_BOUNDARY)
            .max(h.len());
        let (xu, dxu) = (
            fourier::upsample(&nd.b.x, m),
            fourier::upsample(&nd.b.dx, m),
        );
        let inside = area_centroid(&xu);
        let ex = Exterior::new(&xu, &dxu, &[fourier::upsample(&h, m)], inside)?;
        let vals = ex.eval(points)?.swap_remove(0);
        for (p, (acc, val)) in sum.iter_mut().zip(vals).enumerate() {
            let (j, d) = crate::shape::nearest_node(&nd.b.x, points[p]);
            if d <= 1e-13 * size {
                on_boundary[p] = Some(h[j]);
            }
            *acc += val - ex.h_inf[0];
        }
    }
    let mut values = vec![0.0; 2 * np];
    let mut mask = vec![0.0; np];
    for p in 0..np {
        let z = on_boundary[p].unwrap_or(sum[p]);
        if z.re.is_finite() && z.im.is_finite() {
            // u + i v
            values[2 * p] = z.re;
            values[2 * p + 1] = -z.im;
        } else {
            mask[p] = 1.0;
        }
    }
    Ok(vec![values, mask])
}

/// The area centroid of the polygon through `x` (the shoelace formula; inside a convex body,
/// wherever its nodes cluster).
fn area_centroid(x: &[Cx<f64>]) -> Cx<f64> {
    let n = x.len();
    let (mut area, mut c) = (0.0, Cx::zero());
    for j in 0..n {
        let (a, b) = (x[j], x[(j + 1) % n]);
        let cross = a.re * b.im - b.re * a.im;
        area += cross;
        c += (a + b).scale(cross);
    }
    c.scale(1.0 / (3.0 * area))
}
