//! The flow at one instant of a motion: the pressure on the body by the unsteady Bernoulli
//! equation, the force and torque it exerts, and the body's kinematics from the equations of
//! motion.
//!
//! Inertial frame, body-frame components throughout. The potential is `psi = sum_q u_q psi_q`
//! with `u = (xi, s')`; at the boundary nodes `x(sigma_j)` ([`crate::fluid::flow`]) with `U_b`
//! the lab velocity of the boundary point in body components,
//!
//! `p / rho = -(d/dt) psi_b + psi_n^2 / 2 + psi_tau (U_b . tau) - psi_tau^2 / 2`,
//!
//! `psi_n = U_b . n` (the Neumann condition), `psi_tau` the tangential derivative of the boundary
//! potential (spectral), `(d/dt) psi_b = sum_q (u'_q psi_q + u_q (d psi_q / ds) . s')` with
//! `u' = (xi', s'')`. Nothing is differenced in time: `xi'` comes from eq. (3.44)
//! (Ham_reconstr) through [`crate::flow::kinematics`], the shape rates of the potentials are exact. Force and
//! torque about the body frame's origin are `F = -\oint p n ds`, `tau = -\oint p (x x n) ds` by the
//! trapezoid rule (spectrally accurate).
//!
//! **Resolution** (the one policy of [`crate::fluid::resolution`]): a level of `N` nodes is
//! compared with the level on `N/2` nodes; the estimate is the larger of their force-and-torque
//! difference relative to `\oint |p| ds` and the upper-wavenumber tail of the boundary data the
//! field is made of ([`crate::quadrature::fourier::upper_tail`], at least the rounding floor
//! `8 N eps` of a spectral derivative). `N` doubles, within the swimmer's largest `N`, until the
//! estimate meets the tolerance, or the solve fails with the same `SolverError` as the mass
//! matrices'. A fixed `N` is evaluated once, its estimate reported.

use super::kinematics::Motion;
use crate::error::{Error, Result};
use crate::fluid::flow::{boundary_flow, BoundaryFlow};
use crate::fluid::resolution::{self, Measured, Resolution, SolverInfo};
use crate::limits::boundary_nodes;
use crate::model::Swimmer;
use crate::quadrature::fourier;
use crate::scalar::Cx;
use crate::shape::Shape;
use std::f64::consts::PI;

/// One level of the boundary quadrature: the boundary data combined for the motion.
#[derive(Clone, Debug)]
pub struct Level {
    /// Number of nodes.
    pub n: usize,
    /// The boundary flow the level is made of.
    pub flow: BoundaryFlow,
    /// Unit tangent `x' / |x'|`.
    pub tau: Vec<Cx<f64>>,
    /// Lab velocity of the boundary points, body components.
    pub ub: Vec<Cx<f64>>,
    /// `U_b . (-i x')`: the normal velocity times the speed.
    pub g: Vec<f64>,
    /// Its rate `(d/dt) g` at fixed `sigma`.
    pub dg: Vec<f64>,
    /// Boundary potential.
    pub psi: Vec<f64>,
    /// Tangential derivative of the potential.
    pub psi_t: Vec<f64>,
    /// Normal derivative of the potential (the Neumann data).
    pub psi_n: Vec<f64>,
    /// `(d/dt) psi_b` at fixed `sigma`.
    pub dpsi: Vec<f64>,
    /// Pressure `p - p_inf` at the nodes.
    pub p: Vec<f64>,
    /// Force on the body, body frame.
    pub force_b: Cx<f64>,
    /// Torque about the body frame's origin.
    pub torque: f64,
    /// `\oint |p| ds`, the scale of the estimate.
    pub scale: f64,
}

impl Level {
    /// The level on `n` nodes for the motion `m` in a fluid of density `rho`.
    pub fn new(shape: &Shape, m: &Motion, rho: f64, n: usize) -> Result<Self> {
        let flow = boundary_flow(shape, &m.s, &m.s_dot, n)?;
        let (u, du) = (m.u(), m.du());
        let comb = |fields: &[Vec<f64>], w: &[f64]| -> Vec<f64> {
            (0..n)
                .map(|j| w.iter().zip(fields).map(|(a, f)| a * f[j]).sum())
                .collect()
        };
        let add = |a: Vec<f64>, b: Vec<f64>| -> Vec<f64> {
            a.iter().zip(&b).map(|(x, y)| x + y).collect()
        };
        let speed: Vec<f64> = flow.dx.iter().map(|d| d.abs()).collect();
        let tau: Vec<Cx<f64>> = flow
            .dx
            .iter()
            .zip(&speed)
            .map(|(d, s)| d.scale(1.0 / s))
            .collect();
        let ub: Vec<Cx<f64>> = (0..n)
            .map(|j| {
                u.iter()
                    .zip(&flow.velocity)
                    .fold(Cx::real(0.0), |a, (uq, v)| a + v[j].scale(*uq))
            })
            .collect();
        let g = comb(&flow.data, &u);
        let dg = add(comb(&flow.data, &du), comb(&flow.ddata, &u));
        let psi = comb(&flow.psi, &u);
        let psi_s = fourier::derivative(&psi);
        let psi_t: Vec<f64> = psi_s.iter().zip(&speed).map(|(a, s)| a / s).collect();
        let psi_n: Vec<f64> = g.iter().zip(&speed).map(|(a, s)| a / s).collect();
        let dpsi = add(comb(&flow.psi, &du), comb(&flow.dpsi, &u));
        let p: Vec<f64> = (0..n)
            .map(|j| {
                let ut = (tau[j].conj() * ub[j]).re;
                rho * (-dpsi[j] + 0.5 * psi_n[j] * psi_n[j] + psi_t[j] * ut
                    - 0.5 * psi_t[j] * psi_t[j])
            })
            .collect();
        let w = 2.0 * PI / n as f64;
        let mut force_b = Cx::real(0.0);
        let (mut torque, mut scale) = (0.0, 0.0);
        for j in 0..n {
            force_b += flow.dx[j].mul_i().scale(w * p[j]);
            torque -= w * p[j] * (flow.x[j].conj() * (-flow.dx[j].mul_i())).im;
            scale += w * p[j].abs() * speed[j];
        }
        Ok(Level {
            n,
            flow,
            tau,
            ub,
            g,
            dg,
            psi,
            psi_t,
            psi_n,
            dpsi,
            p,
            force_b,
            torque,
            scale,
        })
    }

    /// The complex velocity `u - i v = conj(tau) (psi_tau + i psi_n)` at the nodes.
    pub fn complex_velocity(&self) -> Vec<Cx<f64>> {
        (0..self.n)
            .map(|j| self.tau[j].conj() * Cx::new(self.psi_t[j], self.psi_n[j]))
            .collect()
    }

    /// The net flux `\oint U_b . n ds` (the rate of change of the area).
    pub fn net_flux(&self) -> f64 {
        fourier::integral(&self.g)
    }

    /// How well the nodes resolve the boundary data of the field (complex velocity and
    /// potential), at least the rounding floor of [`Level::rounding`].
    pub fn tail(&self) -> f64 {
        let psi: Vec<Cx<f64>> = self.psi.iter().map(|&v| Cx::real(v)).collect();
        fourier::upper_tail(&self.complex_velocity())
            .max(fourier::upper_tail(&psi))
            .max(self.rounding())
    }

    /// The rounding floor `8 N eps` of the spectral derivative on `N` nodes: no `N` verifies a
    /// smaller error.
    pub fn rounding(&self) -> f64 {
        8.0 * self.n as f64 * f64::EPSILON
    }

    /// `(|F - F'| + |tau - tau'|) / \oint |p'| ds` against a finer level.
    pub fn difference(&self, fine: &Level) -> f64 {
        let df = (self.force_b - fine.force_b).abs() + (self.torque - fine.torque).abs();
        df / fine.scale.max(1e-300)
    }
}

/// The flow at one instant: the motion, the accepted level and what the quadrature did.
#[derive(Clone, Debug)]
pub struct Instant {
    /// The motion at the instant.
    pub motion: Motion,
    /// Fluid density.
    pub rho: f64,
    /// The accepted level.
    pub level: Level,
    /// What the resolution did (`estimate` the error estimate of the force, torque and field
    /// data).
    pub info: SolverInfo,
}

/// Checks the flow's tolerance.
pub fn check_tol(tol: f64) -> Result<f64> {
    let (lo, hi) = crate::limits::FLOW_TOL;
    if tol.is_finite() && (lo..=hi).contains(&tol) {
        Ok(tol)
    } else {
        Err(Error::Input(format!(
            "tol={tol} must be in [{lo:e}, {hi:e}] (relative accuracy of the boundary quadrature)"
        )))
    }
}

/// The node count the adaptive quadrature starts from: four times the Laurent bandwidth, as a
/// power of two, for the conformal family; the exterior solver's otherwise.
fn start_nodes(sw: &Swimmer, s: &[f64], max: usize) -> Result<usize> {
    let n = match &sw.shape {
        Shape::Conformal(f) => (8 * (f.m + 2)).next_power_of_two().max(32),
        _ => {
            let n = crate::mass::solver_info(sw, s)?.n;
            (n + n % 2).clamp(32, (max / 2).max(32))
        }
    };
    Ok(2 * n)
}

/// Refuses a level whose force, torque or estimate is not finite (an overflow of the motion's
/// scale), as the adaptive path does by never accepting a non-finite estimate.
fn check_finite(level: &Level, estimate: f64) -> Result<()> {
    let f = level.force_b;
    if [f.re, f.im, level.torque, level.scale, estimate]
        .iter()
        .all(|v| v.is_finite())
    {
        return Ok(());
    }
    Err(Error::Solver(format!(
        "the pressure on {} nodes is not finite (force ({:.3e}, {:.3e}), torque {:.3e}, \
         estimate {:.3e}): the motion's velocities overflow float64 in the pressure; reduce \
         xi, s_dot or their rates",
        level.n, f.re, f.im, level.torque, estimate
    )))
}

/// The largest `N` the flow and the field refine to: the swimmer's `max_boundary`, or the default
/// cap when its own solve uses a fixed `n_boundary`.
pub(crate) fn max_nodes(sw: &Swimmer) -> usize {
    match sw.resolution {
        Resolution::Auto { max } => max,
        Resolution::Fixed(_) => resolution::DEFAULT_MAX,
    }
}

/// The flow at the instant `motion` of swimmer `sw`: the quadrature adapts until its estimate
/// meets `tol` (within the swimmer's largest `N`), or uses `n_boundary` nodes (the one rule of
/// [`crate::limits::boundary_nodes`]) and reports the estimate against the level on half (or twice) the nodes.
pub fn instant(sw: &Swimmer, motion: Motion, tol: f64, n_boundary: Option<i64>) -> Result<Instant> {
    let tol = check_tol(tol)?;
    motion.check(sw.n_params())?;
    let shape = &sw.shape;
    if let Some(n) = n_boundary {
        let n = boundary_nodes("n_boundary", n)?;
        let level = Level::new(shape, &motion, sw.rho, n)?;
        let half = n / 2 - (n / 2) % 2;
        let estimate = if half >= 8 {
            Level::new(shape, &motion, sw.rho, half)?.difference(&level)
        } else {
            level.difference(&Level::new(shape, &motion, sw.rho, 2 * n)?)
        }
        .max(level.tail());
        check_finite(&level, estimate)?;
        let info = SolverInfo {
            method: "boundary quadrature",
            n,
            estimate,
            tol,
            strip: None,
            tried: vec![(n, estimate)],
        };
        return Ok(Instant {
            motion,
            rho: sw.rho,
            level,
            info,
        });
    }
    let max = max_nodes(sw);
    let first = start_nodes(sw, &motion.s, max)?.min(max);
    let mut previous: Option<Level> = None;
    let (level, info) = resolution::adapt(
        Resolution::Auto { max },
        tol,
        first,
        None,
        1.0,
        "boundary quadrature",
        || crate::mass::margin(sw, &motion.s),
        |n| {
            let coarse = match previous.take() {
                Some(l) if l.n == n / 2 => l,
                _ => Level::new(shape, &motion, sw.rho, n / 2)?,
            };
            let fine = Level::new(shape, &motion, sw.rho, n)?;
            let err = coarse.difference(&fine).max(fine.tail());
            check_finite(&fine, err)?;
            let m = Measured {
                rounding: fine.rounding(),
                ..Measured::half(err)
            };
            previous = Some(fine.clone());
            Ok((fine, m))
        },
    )
    .map_err(|e| match e {
        // the flow's tolerance is its own `tol`, not the mass matrices' `solver_tol`
        Error::Solver(m) => Error::Solver(
            m.replace(
                "the exterior solve",
                "the boundary quadrature of the pressure",
            )
            .replace("solver_tol", "tol"),
        ),
        other => other,
    })?;
    Ok(Instant {
        motion,
        rho: sw.rho,
        level,
        info,
    })
}

impl Instant {
    /// `(F_x, F_y, torque)`: force in the lab frame, torque about the centre of mass.
    pub fn force(&self) -> [f64; 3] {
        let f = self.level.force_b * Cx::cis(self.motion.pose[2]);
        [f.re, f.im, self.level.torque]
    }

    /// Body-frame points to the lab or back.
    pub fn to_lab(&self, v: Cx<f64>) -> Cx<f64> {
        v * Cx::cis(self.motion.pose[2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::BodyModel;
    use crate::shape::Conformal;

    fn circle(rho: f64) -> Swimmer {
        let shape = Shape::Conformal(Conformal::new(1, false).unwrap());
        let res = Resolution::AUTO;
        Swimmer::new(
            shape,
            1.0,
            rho,
            BodyModel::Paper,
            "auto",
            res,
            crate::fluid::Monopole::Drop,
            1e-12,
        )
        .unwrap()
    }

    fn motion(xi: [f64; 3], xi_dot: [f64; 3], pose: [f64; 3]) -> Motion {
        Motion {
            s: vec![0.0; 2],
            s_dot: vec![0.0; 2],
            s_ddot: vec![0.0; 2],
            xi,
            xi_dot,
            pose,
        }
    }

    #[test]
    fn an_accelerating_circle_feels_its_added_mass() {
        // F = -rho pi a^2 U' (d'Alembert: no force at constant velocity), turned to the lab
        let (rho, th) = (0.8, 0.4);
        let f = instant(
            &circle(rho),
            motion([0.3, -0.2, 0.0], [1.0, 0.5, 0.0], [0.0, 0.0, th]),
            1e-12,
            None,
        )
        .unwrap();
        let want = Cx::new(1.0, 0.5) * Cx::cis(th);
        let got = f.force();
        assert!((got[0] + rho * PI * want.re).abs() < 1e-12, "{got:?}");
        assert!((got[1] + rho * PI * want.im).abs() < 1e-12, "{got:?}");
        assert!(got[2].abs() < 1e-13);
        assert!(f.info.estimate <= 1e-12);
    }

    #[test]
    fn a_fixed_resolution_reports_its_estimate_and_bad_counts_are_refused() {
        let sw = circle(1.0);
        let m = motion([1.0, 0.0, 0.0], [0.0; 3], [0.0; 3]);
        for (n, used) in [(16, 16), (20, 24), (50, 56)] {
            let f = instant(&sw, m.clone(), 1e-10, Some(n)).unwrap();
            assert!(f.level.n == used && f.info.estimate.is_finite());
        }
        for n in [8, -3, crate::limits::MAX_BOUNDARY as i64 + 2] {
            assert!(matches!(
                instant(&sw, m.clone(), 1e-10, Some(n)),
                Err(Error::Input(_))
            ));
        }
        assert!(matches!(instant(&sw, m, 1e-20, None), Err(Error::Input(_))));
    }
}
