//! The fluid potential of a swimmer at one shape and generalized velocity: on the boundary,
//! at field points (Green's representation or the conformal family's Laurent series), and the
//! assembled boundary-integral system for inspection.
//!
//! The Nyström paths solve at the resolution the mass stage's error estimate accepts
//! ([`crate::mass`]); the field at points refines from there by the same policy
//! ([`crate::fluid::resolution::adapt`], one cap, one estimate, one `SolverError`).

use crate::error::{require_finite, require_len, Error, Result};
use crate::fluid::resolution::{self, Measured, Resolution};
use crate::fluid::{bie, spectral, Monopole, SolverKind};
use crate::model::Swimmer;
use crate::scalar::Cx;
use crate::shape::conformal::ConformalMap;
use crate::shape::inverse;
use crate::shape::{BoundarySamples, Shape};

/// The fluid potential on the boundary for the generalized velocity
/// `velocity = (d1*', d2*', theta', s')`: boundary points and potential values (at the
/// nodes the Nyström solve chooses; 128 points for the spectral solver).
pub fn boundary_potential(
    sw: &Swimmer,
    s: &[f64],
    velocity: &[f64],
) -> Result<(Vec<Cx<f64>>, Vec<f64>)> {
    check_velocity(sw, s, velocity)?;
    match (sw.solver, &sw.shape) {
        (SolverKind::Spectral, Shape::Conformal(f)) => {
            let n = sw.n_boundary().unwrap_or(128);
            let g = spectral_data(sw, f.normalize_area, s, velocity)?;
            let b = sw.shape.samples(s, n);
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
            let (b, sol) = bie_solution(sw, s)?;
            let psi = (0..b.len())
                .map(|j| velocity.iter().zip(&sol.psi).map(|(u, p)| u * p[j]).sum())
                .collect();
            Ok((b.x, psi))
        }
    }
}

/// How [`potential`] evaluates the field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FieldMethod {
    /// The flow's path: Cauchy integrals of the boundary data, close evaluation by
    /// Helsing–Ojala panels, the boundary quadrature's resolution ([`crate::flow::instant`]).
    Cauchy,
    /// The conformal family's Laurent series (exact).
    Laurent,
    /// Green's representation on the Nyström solution, by the trapezoid rule (no close
    /// evaluation); the path for curves with corners, and an independent second method.
    Green,
}

impl FieldMethod {
    /// Parses `"auto"` (Cauchy, or Green for a curve with corners), `"cauchy"`, `"laurent"` or
    /// `"green"` for the swimmer `sw`.
    pub fn parse(name: &str, sw: &Swimmer) -> Result<Self> {
        let corners = matches!(&sw.shape, Shape::Curve(c) if c.corners() > 0);
        match name {
            "auto" if corners => Ok(FieldMethod::Green),
            "auto" | "cauchy" => Ok(FieldMethod::Cauchy),
            "laurent" => match sw.shape {
                Shape::Conformal(_) => Ok(FieldMethod::Laurent),
                _ => Err(Error::Input(
                    "method=\"laurent\" is defined for the conformal family only".into(),
                )),
            },
            "green" => Ok(FieldMethod::Green),
            _ => Err(Error::Input(format!(
                "unknown field method {name:?}; expected \"auto\", \"cauchy\", \"laurent\" or \
                 \"green\""
            ))),
        }
    }
}

/// The fluid potential at field points (body frame), `NaN` inside the body: the zero-flux
/// part (the source of an area change dropped, as in the mass matrices), by `method`:
/// - [`FieldMethod::Cauchy`]: the flow's own path, an [`crate::flow::instant::Instant`] of the
///   velocity with the boundary quadrature held to `max(solver_tol, 1e-11)`;
/// - [`FieldMethod::Laurent`]: the conformal family's series;
/// - [`FieldMethod::Green`]: Green's representation on the Nyström solution, from the mass
///   matrices' resolution, the one resolution policy holding the field to
///   `max(solver_tol, 1e-11)` of the boundary potential within the swimmer's largest `N`;
///   points too close to the boundary for that are an error.
pub fn potential(
    sw: &Swimmer,
    s: &[f64],
    velocity: &[f64],
    points: &[Cx<f64>],
    method: FieldMethod,
) -> Result<Vec<f64>> {
    check_velocity(sw, s, velocity)?;
    for p in points {
        require_finite("field point", &[p.re, p.im])?;
    }
    if method == FieldMethod::Cauchy {
        return cauchy_potential(sw, s, velocity, points);
    }
    if method == FieldMethod::Laurent {
        if let Shape::Conformal(f) = &sw.shape {
            return laurent_potential(sw, f.normalize_area, s, velocity, points);
        }
    }
    green_potential(sw, s, velocity, points)
}

/// The zero-flux potential through the flow's Cauchy path.
fn cauchy_potential(
    sw: &Swimmer,
    s: &[f64],
    velocity: &[f64],
    points: &[Cx<f64>],
) -> Result<Vec<f64>> {
    let n = sw.n_params();
    let motion = crate::flow::kinematics::Motion {
        s: s.to_vec(),
        s_dot: velocity[3..].to_vec(),
        s_ddot: vec![0.0; n],
        xi: [velocity[0], velocity[1], velocity[2]],
        xi_dot: [0.0; 3],
        pose: [0.0; 3],
    };
    let f = crate::flow::instant::instant(sw, motion, sw.tol.max(1e-11), None)?;
    if sw.monopole == Monopole::Error {
        let flux = f.level.net_flux();
        if flux.abs() > 1e-13 {
            return Err(crate::fluid::flux_error(flux));
        }
    }
    let v = f.field(&[crate::flow::field::Quantity::ZeroFluxPotential], points)?;
    Ok(v[0].iter().map(|w| w.re).collect())
}

/// The conformal family's Laurent series of the zero-flux potential.
fn laurent_potential(
    sw: &Swimmer,
    normalize: bool,
    s: &[f64],
    velocity: &[f64],
    points: &[Cx<f64>],
) -> Result<Vec<f64>> {
    let g = spectral_data(sw, normalize, s, velocity)?;
    let map = ConformalMap::new(s, normalize);
    let b = sw.shape.samples(s, 512);
    points
        .iter()
        .map(|&p| {
            Ok(match inverse::locate(&map, &b, p)? {
                None => f64::NAN,
                Some(z) => spectral::potential_at(&g, z),
            })
        })
        .collect()
}

/// Green's representation on the Nyström solution, through the one resolution policy
/// ([`resolution::adapt`]): a level of `N` nodes is compared with the level on `N/2` (the mass
/// matrices' solve first), the estimate the largest difference at the points relative to the
/// boundary potential, within the swimmer's largest `N` ([`super::instant::max_nodes`]).
fn green_potential(
    sw: &Swimmer,
    s: &[f64],
    velocity: &[f64],
    points: &[Cx<f64>],
) -> Result<Vec<f64>> {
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
    let at = |n: usize| -> Result<Vec<f64>> {
        let (b, v) = crate::mass::boundary_fields(sw, s, n);
        let par = crate::fluid::dense::parallelism(n);
        let sol = bie::solve(&b, &v, sw.rho, crate::mass::allow_flux(sw), false, par)?;
        Ok(field(&b, &sol).0)
    };
    let (b, sol) = bie_solution(sw, s)?;
    let max = super::instant::max_nodes(sw);
    let mut previous = Some((b.len(), field(&b, &sol)));
    let tol = sw.tol.max(1e-11);
    let first = (2 * b.len()).min(max);
    let result = resolution::adapt(
        Resolution::Auto { max },
        tol,
        first,
        None,
        1.0,
        "Green's representation",
        || crate::mass::margin(sw, s),
        |n| {
            let bytes = crate::memory::nystrom_bytes(n, 16, velocity.len());
            let _mem = crate::memory::reserve("Green's representation", n, bytes)?;
            let coarse = match previous.take() {
                Some((m, (v, _))) if m == n / 2 => v,
                _ => at(n / 2)?,
            };
            let (b2, v2) = crate::mass::boundary_fields(sw, s, n);
            let par = crate::fluid::dense::parallelism(n);
            let sol2 = bie::solve(&b2, &v2, sw.rho, crate::mass::allow_flux(sw), false, par)?;
            let (fine, size) = field(&b2, &sol2);
            let err = coarse
                .iter()
                .zip(&fine)
                .map(|(a, b)| match (a.is_nan(), b.is_nan()) {
                    (true, true) => 0.0,
                    (false, false) => (a - b).abs() / size.max(1e-300),
                    _ => f64::INFINITY,
                })
                .fold(0.0f64, f64::max);
            previous = Some((n, (fine.clone(), size)));
            Ok((fine, Measured::half(err)))
        },
    );
    match result {
        Ok((v, _)) => Ok(v),
        Err(Error::Solver(msg)) => Err(Error::Solver(format!(
            "{msg}; for Green's representation of the field: a point too close to the \
             boundary? method=\"cauchy\" evaluates the field close to the boundary"
        ))),
        Err(e) => Err(e),
    }
}

/// The conformal family's complex potential `W` and complex velocity `u - i v` at body-frame
/// points for `velocity = (xi, s')`, from the Laurent series (see [`crate::fluid::field`]);
/// `NaN` inside the body. Other families: an input error.
pub fn laurent_field(
    sw: &Swimmer,
    s: &[f64],
    velocity: &[f64],
    points: &[Cx<f64>],
) -> Result<Vec<(Cx<f64>, Cx<f64>)>> {
    check_velocity(sw, s, velocity)?;
    for p in points {
        require_finite("field point", &[p.re, p.im])?;
    }
    let Shape::Conformal(f) = &sw.shape else {
        return Err(Error::Input(
            "the Laurent-series field is defined for the conformal family only".into(),
        ));
    };
    let g = crate::fluid::field::conformal_coefficients(s, f.normalize_area, velocity);
    let map = ConformalMap::new(s, f.normalize_area);
    let b = sw.shape.samples(s, 512);
    crate::fluid::field::laurent_field(&map, &g, points, |p| inverse::locate(&map, &b, p))
}

fn check_velocity(sw: &Swimmer, s: &[f64], velocity: &[f64]) -> Result<()> {
    sw.shape.validate(s)?;
    require_len("velocity (xi, s')", velocity, 3 + sw.n_params())?;
    require_finite("velocity (xi, s')", velocity)
}

fn spectral_data(
    sw: &Swimmer,
    normalize: bool,
    s: &[f64],
    velocity: &[f64],
) -> Result<Vec<Cx<f64>>> {
    let g = spectral::neumann_coefficients(&ConformalMap::new(s, normalize));
    if sw.monopole == Monopole::Error {
        if let Some(f) = g.flux().iter().find(|f| f.abs() > 1e-13) {
            return Err(crate::fluid::flux_error(*f));
        }
    }
    Ok(g.combine(velocity))
}

/// The general Nyström solution of every field at the resolution its estimate accepts.
fn bie_solution(sw: &Swimmer, s: &[f64]) -> Result<(BoundarySamples, bie::BieSolution)> {
    let d = 3 + sw.n_params();
    let mut body = vec![0.0; d * d];
    crate::mass::add_body_form(sw, s, &mut body);
    Ok(crate::mass::bie_level(sw, s, &body, false)?.0)
}

/// The assembled boundary-integral system at shape `s` and `n` nodes (for inspection and
/// benchmarks).
pub fn bie_system(sw: &Swimmer, s: &[f64], n: usize) -> Result<bie::BieSystem> {
    sw.shape.validate(s)?;
    let bytes = crate::memory::nystrom_bytes(n, 16, 3 + sw.n_params());
    let _mem = crate::memory::reserve("the boundary-integral system", n, bytes)?;
    let (b, v) = crate::mass::boundary_fields(sw, s, n);
    bie::assemble(
        &b,
        &v,
        sw.monopole == Monopole::Drop,
        false,
        crate::fluid::dense::parallelism(n),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::test_swimmer as swimmer;
    use crate::shape::Conformal;

    #[test]
    fn potential_of_a_translating_circle() {
        let shape = Shape::Conformal(Conformal::new(1, false).unwrap());
        for solver in ["spectral", "bie"] {
            let sw = swimmer(shape.clone(), solver, Some(64));
            let p = [Cx::new(1.5, -0.7), Cx::new(0.2, 0.1)];
            for m in [
                FieldMethod::Cauchy,
                FieldMethod::Laurent,
                FieldMethod::Green,
            ] {
                let v = potential(&sw, &[0.0, 0.0], &[0.0, 1.0, 0.0, 0.0, 0.0], &p, m).unwrap();
                assert!(
                    (v[0] + p[0].im / p[0].norm_sqr()).abs() < 1e-12,
                    "{solver} {}",
                    v[0]
                );
                assert!(v[1].is_nan());
            }
        }
    }

    #[test]
    fn the_three_methods_agree_on_an_area_changing_radial_velocity() {
        // a shape velocity with net flux: the zero-flux convention of the mass matrices
        let shape = Shape::Radial(crate::shape::Radial::mason_burdick(0.2).unwrap());
        let sw = swimmer(shape, "auto", None);
        let (s, u) = ([0.4, -0.3, 0.2], [0.1, -0.2, 0.3, 0.5, 0.2, -0.3]);
        let p = [Cx::new(2.5, 0.4), Cx::new(-1.0, 2.2), Cx::new(0.3, -2.8)];
        let a = potential(&sw, &s, &u, &p, FieldMethod::Cauchy).unwrap();
        let b = potential(&sw, &s, &u, &p, FieldMethod::Green).unwrap();
        let size = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-10 * size, "{x} {y}");
        }
    }

    #[test]
    fn green_refines_by_the_one_policy_and_names_the_close_point() {
        let shape = Shape::Conformal(Conformal::new(1, false).unwrap());
        let sw = Swimmer {
            resolution: Resolution::Auto { max: 256 },
            ..swimmer(shape, "bie", None)
        };
        let u = [0.0, 1.0, 0.0, 0.0, 0.0];
        // far points converge at the cap: the translating circle's potential -y/r^2
        let far = [Cx::new(1.8, -0.9)];
        let v = potential(&sw, &[0.0, 0.0], &u, &far, FieldMethod::Green).unwrap();
        assert!(
            (v[0] + far[0].im / far[0].norm_sqr()).abs() < 1e-11,
            "{}",
            v[0]
        );
        // a point 1e-6 outside the boundary is out of reach of 256 nodes
        let close = [Cx::cis(0.7).scale(1.0 + 1e-6)];
        let e = potential(&sw, &[0.0, 0.0], &u, &close, FieldMethod::Green).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("at most 256 boundary nodes"), "{msg}");
        assert!(msg.contains("method=\"cauchy\""), "{msg}");
    }
}
