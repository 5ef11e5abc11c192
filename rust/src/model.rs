//! The full swimmer model: a shape family, a body model and an exterior solver.
//!
//! [`Swimmer`] holds the options; the mass stage ([`crate::mass`]) evaluates the mass matrices of
//! eq. (kinetic_energy1), the local connection `A = M_r^-1 N` of eq. (Ham1) and their exact
//! shape derivatives; this module adds the fluid potential on the boundary and in the field.

use crate::error::{require_finite, require_len, Error, Result};
use crate::fluid::resolution::{self, Resolution};
use crate::fluid::{bie, spectral, Family, Monopole, SolverKind};
use crate::scalar::Cx;
use crate::shape::conformal::ConformalMap;
use crate::shape::{BoundarySamples, Shape};

/// The body's kinetic energy model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyModel {
    /// The paper's: König decoupling, no rotation–deformation coupling (`L = 0`).
    Paper,
    /// The mass carried by `chi` keeps its angular momentum `L` (conformal family only).
    Transported,
}

impl BodyModel {
    /// Parses `"paper"` or `"transported"`.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "paper" => Ok(BodyModel::Paper),
            "transported" => Ok(BodyModel::Transported),
            _ => Err(Error::Input(format!(
                "unknown body model {name:?}; expected \"paper\" or \"transported\""
            ))),
        }
    }
}

/// Fewest boundary nodes of the Nyström solvers.
pub const MIN_BOUNDARY: usize = 16;
/// Most boundary nodes of the Nyström solvers.
pub const MAX_BOUNDARY: usize = crate::fluid::grid::MAX_NODES;

/// Most boundary nodes [`Swimmer::potential`] doubles to.
pub const FIELD_MAX_NODES: usize = 2048;

/// A swimmer: shape family, body mass `M`, fluid density `rho`, body model, exterior solver.
#[derive(Clone, Debug)]
pub struct Swimmer {
    /// The shape family.
    pub shape: Shape,
    /// Body mass `M > 0`.
    pub mass: f64,
    /// Fluid density `rho >= 0`.
    pub rho: f64,
    /// Body model.
    pub body: BodyModel,
    /// Exterior solver in use.
    pub solver: SolverKind,
    /// How the Nyström solvers choose their number of nodes.
    pub resolution: Resolution,
    /// Relative tolerance of the exterior solves.
    pub tol: f64,
    /// Net-flux policy for the shape rows.
    pub monopole: Monopole,
    /// The fluid form of a static curve (the same at every instant), made on first use.
    pub(crate) static_fluid: StaticFluid,
}

/// The once-computed fluid form and solver report of a static curve.
pub(crate) type StaticFluid = std::sync::Arc<std::sync::OnceLock<Result<FluidSolve>>>;

/// A fluid form with the fluxes and what the solve did.
pub(crate) type FluidSolve = (Vec<f64>, Vec<f64>, resolution::SolverInfo);

impl Swimmer {
    /// Checks every option. `Resolution::Fixed(n)` is rounded up to a multiple of 8 (the error
    /// estimate compares with the solves on every second and every fourth node).
    pub fn new(
        shape: Shape,
        mass: f64,
        rho: f64,
        body: BodyModel,
        solver: &str,
        resolution: Resolution,
        monopole: Monopole,
        tol: f64,
    ) -> Result<Self> {
        if !(mass.is_finite() && mass > 0.0) {
            return Err(Error::Input(format!("mass={mass} must be finite and > 0")));
        }
        if !(rho.is_finite() && rho >= 0.0) {
            return Err(Error::Input(format!(
                "fluid_density={rho} must be finite and >= 0"
            )));
        }
        let family = match shape {
            Shape::Conformal(_) => Family::Conformal,
            Shape::Radial(_) => Family::Radial,
            Shape::Curve(_) => Family::Curve,
        };
        if body == BodyModel::Transported && family != Family::Conformal {
            return Err(Error::Input(
                "body=\"transported\" is defined for the conformal family only (the radial family \
                 and curves have L = 0); use body=\"paper\""
                    .into(),
            ));
        }
        let solver = SolverKind::parse(solver, family)?;
        let resolution = match resolution {
            Resolution::Fixed(n) if !(MIN_BOUNDARY..=MAX_BOUNDARY).contains(&n) => {
                return Err(Error::Input(format!(
                    "n_boundary={n} must be between {MIN_BOUNDARY} and {MAX_BOUNDARY}"
                )))
            }
            Resolution::Fixed(n) => Resolution::Fixed(n.div_ceil(8) * 8),
            Resolution::Auto { max } if !(MIN_BOUNDARY..=MAX_BOUNDARY).contains(&max) => {
                return Err(Error::Input(format!(
                    "max_boundary={max} must be between {MIN_BOUNDARY} and {MAX_BOUNDARY}"
                )))
            }
            Resolution::Auto { max } => Resolution::Auto { max: max / 8 * 8 },
        };
        let tol = resolution::check_tol(tol)?;
        Ok(Swimmer {
            shape,
            mass,
            rho,
            body,
            solver,
            resolution,
            tol,
            monopole,
            static_fluid: Default::default(),
        })
    }

    /// Number of shape parameters.
    pub fn n_params(&self) -> usize {
        self.shape.n_params()
    }

    /// The fixed number of boundary nodes, if any.
    pub fn n_boundary(&self) -> Option<usize> {
        match self.resolution {
            Resolution::Fixed(n) => Some(n),
            Resolution::Auto { .. } => None,
        }
    }

    /// Fluid kinetic-energy form (density included) and the net flux of each field.
    pub fn fluid_form(&self, s: &[f64]) -> Result<(Vec<f64>, Vec<f64>)> {
        self.shape.validate(s)?;
        let d = 3 + self.n_params();
        let mut form = vec![0.0; d * d];
        let (flux, _) = self.add_fluid_form(s, &mut form, false)?;
        Ok((form, flux))
    }

    /// The fluid potential on the boundary for the generalized velocity
    /// `velocity = (d1*', d2*', theta', s')`: boundary points and potential values (at the
    /// nodes the Nyström solve chooses; 128 points for the spectral solver).
    pub fn boundary_potential(
        &self,
        s: &[f64],
        velocity: &[f64],
    ) -> Result<(Vec<Cx<f64>>, Vec<f64>)> {
        self.check_velocity(s, velocity)?;
        match (self.solver, &self.shape) {
            (SolverKind::Spectral, Shape::Conformal(f)) => {
                let n = self.n_boundary().unwrap_or(128);
                let g = self.spectral_data(f.normalize_area, s, velocity)?;
                let b = self.shape.samples(s, n);
                let psi = (0..n)
                    .map(|j| {
                        spectral::potential_at(
                            &g,
                            Cx::cis(2.0 * std::f64::consts::PI * j as f64 / n as f64),
                        )
                    })
                    .collect();
                Ok((b.x, psi))
            }
            _ => {
                let (b, sol) = self.bie_solution(s)?;
                let psi = (0..b.len())
                    .map(|j| velocity.iter().zip(&sol.psi).map(|(u, p)| u * p[j]).sum())
                    .collect();
                Ok((b.x, psi))
            }
        }
    }

    /// The fluid potential at field points (body frame), `NaN` inside the body: the zero-flux
    /// part (the source of an area change dropped, as in the mass matrices). The conformal
    /// family sums its Laurent series; the Nyström path evaluates Green's representation by the
    /// trapezoid rule and doubles `N` from the mass matrices' resolution until two levels agree
    /// to `max(solver_tol, 1e-11)` of the boundary potential (the field at points needs more
    /// nodes than the matrices); points too close to the boundary for that within
    /// [`FIELD_MAX_NODES`] nodes are an error (close evaluation: `swimrs.fluid`).
    pub fn potential(&self, s: &[f64], velocity: &[f64], points: &[Cx<f64>]) -> Result<Vec<f64>> {
        self.check_velocity(s, velocity)?;
        for p in points {
            require_finite("field point", &[p.re, p.im])?;
        }
        match (self.solver, &self.shape) {
            (SolverKind::Spectral, Shape::Conformal(f)) => {
                let g = self.spectral_data(f.normalize_area, s, velocity)?;
                let map = ConformalMap::new(s, f.normalize_area);
                let b = self.shape.samples(s, 512);
                points
                    .iter()
                    .map(|&p| {
                        Ok(match locate_conformal(&map, &b, p)? {
                            None => f64::NAN,
                            Some(z) => spectral::potential_at(&g, z),
                        })
                    })
                    .collect()
            }
            _ => {
                let field = |b: &BoundarySamples, sol: &bie::BieSolution| -> (Vec<f64>, f64) {
                    let n = b.len();
                    let comb = |fields: &Vec<Vec<f64>>| -> Vec<f64> {
                        (0..n)
                            .map(|j| velocity.iter().zip(fields).map(|(u, p)| u * p[j]).sum())
                            .collect()
                    };
                    let psi = comb(&sol.psi);
                    let size = psi.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                    (bie::potential_at(b, &psi, &comb(&sol.g), points), size)
                };
                let (b, sol) = self.bie_solution(s)?;
                let mut n = b.len();
                let (mut cur, _) = field(&b, &sol);
                let tol = self.tol.max(1e-11);
                loop {
                    if 2 * n > FIELD_MAX_NODES.max(n) {
                        return Err(Error::Solver(format!(
                            "the potential at the field points did not converge with {n}                              boundary nodes (a point too close to the boundary for the plain                              evaluation?); swimrs.fluid evaluates the field close to the boundary"
                        )));
                    }
                    let (b2, v2) = self.boundary_fields(s, 2 * n);
                    let par = crate::fluid::dense::parallelism(2 * n);
                    let sol2 = bie::solve(&b2, &v2, self.rho, self.allow_flux(), false, par)?;
                    let (next, size) = field(&b2, &sol2);
                    let agree = cur.iter().zip(&next).all(|(a, b)| {
                        (a.is_nan() && b.is_nan()) || (a - b).abs() <= tol * size.max(1e-300)
                    });
                    cur = next;
                    n *= 2;
                    if agree {
                        return Ok(cur);
                    }
                }
            }
        }
    }

    /// The conformal family's complex potential `W` and complex velocity `u - i v` at body-frame
    /// points for `velocity = (xi, s')`, from the Laurent series (see [`crate::fluid::field`]);
    /// `NaN` inside the body. Other families: an input error.
    pub fn laurent_field(
        &self,
        s: &[f64],
        velocity: &[f64],
        points: &[Cx<f64>],
    ) -> Result<Vec<(Cx<f64>, Cx<f64>)>> {
        self.check_velocity(s, velocity)?;
        for p in points {
            require_finite("field point", &[p.re, p.im])?;
        }
        let Shape::Conformal(f) = &self.shape else {
            return Err(Error::Input(
                "the Laurent-series field is defined for the conformal family only".into(),
            ));
        };
        let g = crate::fluid::field::conformal_coefficients(s, f.normalize_area, velocity);
        let map = ConformalMap::new(s, f.normalize_area);
        let b = self.shape.samples(s, 512);
        crate::fluid::field::laurent_field(&map, &g, points, |p| locate_conformal(&map, &b, p))
    }

    fn check_velocity(&self, s: &[f64], velocity: &[f64]) -> Result<()> {
        self.shape.validate(s)?;
        require_len("velocity (xi, s')", velocity, 3 + self.n_params())?;
        require_finite("velocity (xi, s')", velocity)
    }

    fn spectral_data(&self, normalize: bool, s: &[f64], velocity: &[f64]) -> Result<Vec<Cx<f64>>> {
        let g = spectral::neumann_coefficients(&ConformalMap::new(s, normalize));
        if self.monopole == Monopole::Error {
            if let Some(f) = g.flux().iter().find(|f| f.abs() > 1e-13) {
                return Err(crate::fluid::flux_error(*f));
            }
        }
        Ok(g.combine(velocity))
    }

    /// The general Nyström solution of every field at the resolution its estimate accepts.
    fn bie_solution(&self, s: &[f64]) -> Result<(BoundarySamples, bie::BieSolution)> {
        let d = 3 + self.n_params();
        let mut body = vec![0.0; d * d];
        self.add_body_form(s, &mut body);
        Ok(self.bie_level(s, &body, false)?.0)
    }

    /// The assembled boundary-integral system at shape `s` and `n` nodes (for inspection and
    /// benchmarks).
    pub fn bie_system(&self, s: &[f64], n: usize) -> Result<bie::BieSystem> {
        self.shape.validate(s)?;
        let (b, v) = self.boundary_fields(s, n);
        bie::assemble(
            &b,
            &v,
            self.monopole == Monopole::Drop,
            false,
            crate::fluid::dense::parallelism(n),
        )
    }
}

/// True when `p` is inside the closed polygon `x` (winding number).
fn winding(x: &[Cx<f64>], p: Cx<f64>) -> bool {
    let mut angle = 0.0;
    for j in 0..x.len() {
        let a = x[j] - p;
        let b = x[(j + 1) % x.len()] - p;
        angle += (a.conj() * b).im.atan2((a.conj() * b).re);
    }
    angle.abs() > std::f64::consts::PI
}

/// `z = phi^-1(p)` for a point of the fluid (or of the boundary), `None` inside the body. Far
/// from the boundary the winding number of the sampled boundary decides; close to it (where
/// the polygon and the curve differ) Newton's method from the nearest sample decides by `|z|`.
fn locate_conformal(
    map: &ConformalMap<f64>,
    b: &BoundarySamples,
    p: Cx<f64>,
) -> Result<Option<Cx<f64>>> {
    let n = b.x.len();
    let (j, best) = crate::fluid::field::nearest_node(&b.x, p);
    let spacing = b.dx[j].abs() * 2.0 * std::f64::consts::PI / n as f64;
    if best > 4.0 * spacing {
        return if winding(&b.x, p) {
            Ok(None)
        } else {
            invert_conformal(map, p).map(Some)
        };
    }
    // Newton from the nearest sample's preimage, pushed out by the distance
    let sigma = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
    let mut z = Cx::cis(sigma).scale(1.0 + best / b.dx[j].abs().max(1e-300));
    for _ in 0..60 {
        let (f, df) = conformal_eval(map, z);
        let step = (f - p).quot(df);
        z = z - step;
        if step.abs() < 1e-15 * z.abs().max(1.0) {
            return Ok(if z.abs() < 1.0 - 1e-13 { None } else { Some(z) });
        }
    }
    invert_conformal(map, p).map(Some)
}

/// `phi(z)` and `phi'(z)`.
fn conformal_eval(map: &ConformalMap<f64>, z: Cx<f64>) -> (Cx<f64>, Cx<f64>) {
    let zinv = Cx::real(1.0).quot(z);
    let mut f = z;
    let mut df = Cx::real(1.0);
    let mut zk = zinv;
    for (k, &c) in map.c.iter().enumerate() {
        let kk = (k + 1) as f64;
        f += c * zk;
        zk = zk * zinv;
        df += -(c * zk).scale(kk);
    }
    (f.scale(map.lambda), df.scale(map.lambda))
}

/// Solves `phi(z) = p` for `|z| >= 1` by Newton's method.
fn invert_conformal(map: &ConformalMap<f64>, p: Cx<f64>) -> Result<Cx<f64>> {
    let eval = |z: Cx<f64>| conformal_eval(map, z);
    let r = p.abs().max(1.0);
    for start in 0..8 {
        let mut z = if start == 0 {
            p.scale(1.0 / map.lambda)
        } else {
            Cx::cis(start as f64 * 0.785).scale(r.max(1.1))
        };
        if z.abs() < 1.0 {
            z = z.scale(1.05 / z.abs().max(1e-12));
        }
        for _ in 0..100 {
            let (f, df) = eval(z);
            let step = (f - p).quot(df);
            z = z - step;
            if step.abs() < 1e-15 * z.abs().max(1.0) {
                if z.abs() >= 1.0 - 1e-12 {
                    return Ok(z);
                }
                break;
            }
        }
    }
    Err(Error::Solver(format!(
        "could not invert the conformal map at the field point ({}, {})",
        p.re, p.im
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::{Conformal, Radial};

    fn swimmer(shape: Shape, solver: &str, n: Option<usize>) -> Swimmer {
        let res = n.map_or(Resolution::AUTO, Resolution::Fixed);
        Swimmer::new(
            shape,
            1.3,
            0.8,
            BodyModel::Paper,
            solver,
            res,
            Monopole::Drop,
            1e-12,
        )
        .unwrap()
    }

    #[test]
    fn spectral_and_boundary_integral_agree_on_every_block() {
        let shape = Shape::Conformal(Conformal::new(2, false).unwrap());
        let s = [0.12, -0.05, 0.08, 0.1];
        let a = swimmer(shape.clone(), "spectral", None)
            .mass_matrices(&s)
            .unwrap();
        let b = swimmer(shape, "bie", Some(128)).mass_matrices(&s).unwrap();
        let err = a
            .full
            .iter()
            .zip(&b.full)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-12, "max difference {err}");
    }

    #[test]
    fn rigid_rows_alone_equal_the_full_solve() {
        let shape = Shape::Radial(Radial::mason_burdick(0.2).unwrap());
        let sw = swimmer(shape, "auto", Some(96));
        let s = [0.6, -0.4, 0.9];
        let mut full = vec![0.0; 36];
        let mut rigid = vec![0.0; 36];
        sw.mass_form_into(&s, &mut full).unwrap();
        sw.rigid_form_into(&s, &mut rigid).unwrap();
        for i in 0..6 {
            for j in 0..6 {
                if i < 3 || j < 3 {
                    assert!(
                        (full[6 * i + j] - rigid[6 * i + j]).abs() < 1e-13,
                        "{i} {j}"
                    );
                }
            }
        }
    }

    #[test]
    fn normalized_family_has_no_flux() {
        let shape = Shape::Conformal(Conformal::new(2, true).unwrap());
        let sw = Swimmer::new(
            shape,
            1.0,
            1.0,
            BodyModel::Paper,
            "auto",
            Resolution::AUTO,
            Monopole::Error,
            1e-12,
        )
        .unwrap();
        let (_, flux) = sw.fluid_form(&[0.1, 0.05, -0.07, 0.02]).unwrap();
        assert!(flux.iter().all(|f| f.abs() < 1e-14), "{flux:?}");
    }

    #[test]
    fn mason_burdick_translational_added_mass_to_first_order() {
        let shape = Shape::Radial(Radial::mason_burdick(0.01).unwrap());
        let sw = swimmer(shape, "auto", None);
        let m = sw.mass_matrices(&[1.0, 0.0, 0.0]).unwrap().mr();
        let pi = std::f64::consts::PI;
        let want = 0.8 * pi * (1.0 - 2.0 * 0.01);
        // second-order remainder: 2.25 eps^2 rho pi (measured)
        assert!((m[(0, 0)] - 1.3 - want).abs() < 3.0 * 0.8 * pi * 1e-4);
    }

    #[test]
    fn potential_of_a_translating_circle() {
        let shape = Shape::Conformal(Conformal::new(1, false).unwrap());
        for solver in ["spectral", "bie"] {
            let sw = swimmer(shape.clone(), solver, Some(64));
            let p = [Cx::new(1.5, -0.7), Cx::new(0.2, 0.1)];
            let v = sw
                .potential(&[0.0, 0.0], &[0.0, 1.0, 0.0, 0.0, 0.0], &p)
                .unwrap();
            assert!(
                (v[0] + p[0].im / p[0].norm_sqr()).abs() < 1e-12,
                "{solver} {}",
                v[0]
            );
            assert!(v[1].is_nan());
        }
    }
}
