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
    let (dpsi, _) = potential_rate(&sys, &lu, &psi, &m.rate)?;
    let mut out = vec![0.0; nf];
    for (f, &k) in sys.bodies.iter().enumerate() {
        crate::cancel::check()?;
        let nd = &sys.nodes[k];
        let n = nd.b.len();
        let (_, phi_u) = boundary_potential(&sys, &psi, &m.w, f);
        let rate = riding_rate(&sys, (&psi, &dpsi), (&m.w, &m.dw), f);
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

/// `(d/dt) psi_b = sum_c (w'_c psi_c + w_c dpsi_c)` at body `f`'s nodes: the rate of the
/// boundary potential riding with the nodes.
fn riding_rate(
    sys: &super::system::Assembled<'_>,
    (psi, dpsi): (&Mat<f64>, &Mat<f64>),
    (w, dw): (&[f64], &[f64]),
    f: usize,
) -> Vec<f64> {
    let (o, nd) = (sys.offsets[sys.bodies[f]], &sys.nodes[sys.bodies[f]]);
    let at = |j: usize, x: &Mat<f64>, w: &[f64]| -> f64 {
        (0..w.len()).map(|c| w[c] * x[(o + j, c)]).sum()
    };
    (0..nd.b.len())
        .map(|j| at(j, psi, dw) + at(j, dpsi, w))
        .collect()
}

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
/// velocities `w` (`3K`), as parts for the resolution's comparison: the values `(re, im)` per
/// point (zero inside a body), a mask (1 inside a body, else 0), the potential `phi` and the
/// stream function `psi` (`W = phi + i psi`, `W(inf) = 0`) and, given the rates `(w', m)` of
/// [`BodiesMotion`], `d phi / dt` at the fixed lab points. On a curve (or within `1e-13` of its
/// size from a node) the values are the boundary data there; the stream function is unknown
/// there (its constant on each body is not computed): `NaN`.
///
/// `W` is single-valued (zero circulation and flux), so it is a sum of one Cauchy integral per
/// body like `W'`, of its boundary values `phi + i int (U.n) ds`; the unknown constant of the
/// stream function on each body does not contribute outside it. At a fixed lab point
/// `dW/dt` is analytic and decays too; on the boundary it is the rate riding with the node less
/// `W' U` (`U` the node's velocity): `(d/dt) phi_b + i int (d/dt)(U.n) ds - W' U`.
pub fn body_field(
    parts: &[Component],
    w: &[f64],
    rates: Option<(&[f64], &[Motion])>,
    points: &[Cx<f64>],
) -> Result<Vec<Vec<f64>>> {
    if parts.iter().any(|p| p.wall) {
        return Err(Error::Input(
            "the field around bodies in a container is not provided".into(),
        ));
    }
    let nf = 3 * parts.len();
    if w.len() != nf || rates.is_some_and(|(dw, m)| dw.len() != nf || m.len() != parts.len()) {
        return Err(Error::Input(format!(
            "the velocities of {} bodies need 3 entries each (and as many rates), got {}",
            parts.len(),
            w.len()
        )));
    }
    let (sys, lu, psi) = factored(parts)?;
    let dpsi = rates
        .map(|(_, m)| potential_rate(&sys, &lu, &psi, m).map(|(r, _)| r))
        .transpose()?;
    let np = points.len();
    let columns = if rates.is_some() { 3 } else { 2 };
    let mut sum = vec![vec![Cx::zero(); np]; columns];
    let mut on_boundary: Vec<Option<Vec<Cx<f64>>>> = vec![None; np];
    for f in 0..sys.bodies.len() {
        crate::cancel::check()?;
        let nd = &sys.nodes[sys.bodies[f]];
        let n = nd.b.len();
        let (phi, phi_u) = boundary_potential(&sys, &psi, w, f);
        let (v, om) = (Cx::new(w[3 * f], w[3 * f + 1]), w[3 * f + 2]);
        let ub: Vec<Cx<f64>> = nd.b.x.iter().map(|x| v + x.mul_i().scale(om)).collect();
        // u - i v on the boundary: conj(tau) (psi_tau + i psi_n)
        let h: Vec<Cx<f64>> = (0..n)
            .map(|j| {
                let sp = nd.speed[j];
                if sp == 0.0 {
                    return Cx::zero();
                }
                let tau = nd.b.dx[j].scale(1.0 / sp);
                tau.conj() * Cx::new(phi_u[j] / sp, ub[j].dot(nd.normal[j]))
            })
            .collect();
        // the stream function along the boundary: int (U.n) ds in the nodes' parameter
        let flux: Vec<f64> = (0..n)
            .map(|j| ub[j].dot(nd.normal[j]) * nd.speed[j])
            .collect();
        let stream = periodic_integral(&flux);
        let mut data = vec![
            h.clone(),
            (0..n)
                .map(|j| Cx::new(phi[j], stream[j]))
                .collect::<Vec<_>>(),
        ];
        if let (Some((dw, m)), Some(dpsi)) = (rates, &dpsi) {
            let rate = riding_rate(&sys, (&psi, dpsi), (w, dw), f);
            let (dv, dom, rel) = (Cx::new(dw[3 * f], dw[3 * f + 1]), dw[3 * f + 2], m[f]);
            // (d/dt)(U.n) riding with the node: U' = v' + i w' x + i w x_rel', n' = i w_rel n
            let dflux: Vec<f64> = (0..n)
                .map(|j| {
                    let (x, nrm) = (nd.b.x[j], nd.normal[j]);
                    let x_rel = rel.v + x.mul_i().scale(rel.w);
                    let du = dv + x.mul_i().scale(dom) + x_rel.mul_i().scale(om);
                    (du.dot(nrm) + ub[j].dot(nrm.mul_i().scale(rel.w))) * nd.speed[j]
                })
                .collect();
            let dstream = periodic_integral(&dflux);
            data.push(
                (0..n)
                    .map(|j| Cx::new(rate[j], dstream[j]) - h[j] * ub[j])
                    .collect(),
            );
        }
        let size = nd.b.x.iter().fold(0.0f64, |a, x| a.max(x.abs())).max(1.0);
        // the curve and the data on at least FIELD_NODES nodes (their trigonometric
        // interpolants: no information added), so that a thin link's interior reference point
        // and the barycentric sums are resolved at every level of the estimate
        // FIELD_NODES <= MAX_BOUNDARY
        let m = (2 * n)
            .next_power_of_two()
            .clamp(FIELD_NODES, crate::limits::MAX_BOUNDARY)
            .max(n);
        let (xu, dxu) = (
            fourier::upsample(&nd.b.x, m),
            fourier::upsample(&nd.b.dx, m),
        );
        let inside = area_centroid(&xu);
        let up: Vec<Vec<Cx<f64>>> = data.iter().map(|d| fourier::upsample(d, m)).collect();
        let ex = Exterior::new(&xu, &dxu, &up, inside)?;
        let vals = ex.eval(points)?;
        for (c, col) in vals.iter().enumerate() {
            for (acc, val) in sum[c].iter_mut().zip(col) {
                *acc += *val - ex.h_inf[c];
            }
        }
        // on this body's curve the values are the boundary data themselves (the whole field
        // there, not this body's share of it): the velocity, potential and rate exactly; the
        // stream function only up to the body's unknown constant
        for (p, on) in ex.on_curve(points).into_iter().enumerate() {
            let (j, d) = crate::shape::nearest_node(&nd.b.x, points[p]);
            if on || d <= 1e-13 * size {
                let at = |c: usize| if on { vals[c][p] } else { data[c][j] };
                on_boundary[p] = Some((0..columns).map(at).collect());
            }
        }
    }
    let mut out = vec![
        vec![0.0; 2 * np],
        vec![0.0; np],
        vec![0.0; np],
        vec![0.0; np],
    ];
    if rates.is_some() {
        out.push(vec![0.0; np]);
    }
    for p in 0..np {
        let here: Vec<Cx<f64>> = match &on_boundary[p] {
            Some(b) => b.clone(),
            None => sum.iter().map(|col| col[p]).collect(),
        };
        let (z, potential) = (here[0], here[1]);
        let rate = if rates.is_some() { here[2].re } else { 0.0 };
        let finite = [z.re, z.im, potential.re, potential.im, rate];
        if finite.iter().all(|v| v.is_finite()) {
            // u + i v
            out[0][2 * p] = z.re;
            out[0][2 * p + 1] = -z.im;
            out[2][p] = potential.re;
            out[3][p] = potential.im;
            if rates.is_some() {
                out[4][p] = rate;
            }
            if on_boundary[p].is_some() {
                // on a curve the stream function is not known: NaN, which the resolution's
                // comparison passes over
                out[3][p] = f64::NAN;
            }
        } else {
            out[1][p] = 1.0;
        }
    }
    Ok(out)
}

/// `int_0^sigma v` of real periodic samples whose mean is (to rounding) zero: the mean, the
/// trapezoid rule's flux, is removed so that the integral is periodic.
fn periodic_integral(v: &[f64]) -> Vec<f64> {
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let centred: Vec<f64> = v.iter().map(|x| x - mean).collect();
    fourier::cumulative(&centred)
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
