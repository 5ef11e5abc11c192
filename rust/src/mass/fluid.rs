//! The fluid's kinetic-energy form through the swimmer's exterior solver, at the resolution its
//! error estimate chooses, and the exact shape derivatives of its rigid rows.
//!
//! - spectral (conformal family): exact Laurent arithmetic, generic over the scalar;
//! - star (radial family): the polar Nyström of [`crate::fluid::star`];
//! - bie (any family): the general Nyström of [`crate::fluid::bie`] on the family's boundary
//!   samples (graded at the corners of a polygon).
//!
//! The Nyström paths run through [`resolution::adapt`]: each solve at `N` nodes is compared with
//! the solve on its even nodes, relative to the largest entry of the whole mass matrix (body
//! included), and `N` grows until the estimate meets the swimmer's tolerance. The derivative
//! passes use the `N` of the value and its factorisation.

use super::body::{body_rows, rows_by_passes};
use super::mass_form_into;
use super::multi::{Assemble, Passes};
use super::Swimmer;
use crate::dual::{Dual, HyperDual};
use crate::error::{Error, Result};
use crate::fluid::dense::DenseLu;
use crate::fluid::implicit::{self, seed_dual, RowJets, System};
use crate::fluid::resolution::{self, Measured, SolverInfo};
use crate::fluid::star::{self, LevelSolution};
use crate::fluid::{bie, spectral, strip, Monopole, SolverKind};
use crate::limits::MAX_NODES;
use crate::memory;
use crate::model::BodyModel;
use crate::quadrature::grid::grid;
use crate::quadrature::polar::Polar;
use crate::scalar::{Cx, Scalar};
use crate::shape::conformal::ConformalMap;
use crate::shape::{BoundarySamples, Radial, Shape};

/// The estimate of the exact spectral solve: rounding in sums of `m + 2` Fourier terms.
pub(crate) fn spectral_info(m: usize, tol: f64) -> SolverInfo {
    SolverInfo {
        method: "spectral",
        n: m + 2,
        estimate: 8.0 * f64::EPSILON * (m + 2) as f64,
        tol,
        strip: None,
        tried: vec![],
    }
}

/// `max |a - b| / max |body + a|` over the entries a solve computes (the rigid rows and columns,
/// or everything).
fn rel_diff(a: &[f64], b: &[f64], body: &[f64], d: usize, rigid_only: bool) -> f64 {
    let (mut diff, mut scale) = (0.0f64, 0.0f64);
    for i in 0..d {
        for j in 0..d {
            if rigid_only && i >= 3 && j >= 3 {
                continue;
            }
            let k = i * d + j;
            diff = diff.max((a[k] - b[k]).abs());
            scale = scale.max((body[k] + a[k]).abs());
        }
    }
    if scale > 0.0 {
        diff / scale
    } else {
        diff
    }
}

fn add_into(out: &mut [f64], form: &[f64]) {
    for (o, f) in out.iter_mut().zip(form) {
        *o += f;
    }
}

/// Fluid kinetic-energy form (density included) and the net flux of each field.
pub fn fluid_form(sw: &Swimmer, s: &[f64]) -> Result<(Vec<f64>, Vec<f64>)> {
    sw.shape.validate(s)?;
    let d = 3 + sw.n_params();
    let mut form = vec![0.0; d * d];
    let (flux, _) = add_fluid_form(sw, s, &mut form, false)?;
    Ok((form, flux))
}

pub(crate) fn allow_flux(sw: &Swimmer) -> bool {
    sw.monopole == Monopole::Drop
}

fn check_flux(sw: &Swimmer, flux: &[f64]) -> Result<()> {
    if sw.monopole == Monopole::Error {
        if let Some(f) = flux.iter().find(|f| f.abs() > 1e-13) {
            return Err(crate::fluid::flux_error(*f));
        }
    }
    Ok(())
}

/// How far `s` is from the edge of the admissible set, for error messages.
pub fn margin(sw: &Swimmer, s: &[f64]) -> String {
    match &sw.shape {
        Shape::Conformal(f) => format!("T-norm {:.6} (admissible below 1)", f.t_norm(s)),
        Shape::Radial(f) => format!("min F = {:.3e} (admissible above 0)", f.min_radius(s)),
        Shape::Curve(c) => format!("a static curve of {} points", c.len()),
    }
}

/// Fewest nodes that resolve the shape's bandwidth: four per wavenumber of the boundary, or
/// the sample count of a curve.
pub(crate) fn bandwidth_nodes(sw: &Swimmer) -> usize {
    let k = match &sw.shape {
        Shape::Conformal(f) => f.m + 1,
        Shape::Radial(f) => f.max_wavenumber(),
        Shape::Curve(c) => return resolution::round8(c.len() as f64, 16, MAX_NODES),
    };
    resolution::round8(4.0 * (k + 1) as f64, 16, MAX_NODES)
}

/// The rate-based estimate's safety factor for the shape's highest wavenumber.
pub(crate) fn safety(sw: &Swimmer) -> f64 {
    let k = match &sw.shape {
        Shape::Conformal(f) => f.m + 1,
        Shape::Radial(f) => f.max_wavenumber(),
        Shape::Curve(_) => 0,
    };
    if k > resolution::RESONANT_WAVENUMBER {
        resolution::RESONANT_SAFETY
    } else {
        1.0
    }
}

pub(crate) fn strip(sw: &Swimmer, s: &[f64]) -> Option<f64> {
    match &sw.shape {
        Shape::Conformal(f) => strip::conformal(f, s),
        Shape::Radial(f) => strip::radial(f, s),
        Shape::Curve(_) => None,
    }
}

/// Adds the fluid form to `out`, which holds the body form (the shape must be valid); returns
/// the net fluxes and what the solve did. With `rigid_only` the Nyström solvers skip `M_d`.
pub(crate) fn add_fluid_form(
    sw: &Swimmer,
    s: &[f64],
    out: &mut [f64],
    rigid_only: bool,
) -> Result<(Vec<f64>, SolverInfo)> {
    match (sw.solver, &sw.shape) {
        (SolverKind::Spectral, Shape::Conformal(f)) => {
            let g = spectral::neumann_coefficients(&ConformalMap::new(s, f.normalize_area));
            let flux = g.flux();
            check_flux(sw, &flux)?;
            g.add_energy_form(sw.rho, out);
            Ok((flux, spectral_info(f.m, sw.tol)))
        }
        (SolverKind::Star, Shape::Radial(f)) => {
            let (level, info) = star_level(sw, f, s, out, rigid_only)?;
            add_into(out, &level.form);
            Ok((level.flux, info))
        }
        (_, Shape::Curve(_)) => {
            // a static curve: one solve serves every instant
            let (form, flux, info) = sw
                .static_fluid
                .get_or_init(|| {
                    let ((_, sol), info) = bie_level(sw, s, out, false)?;
                    Ok((sol.form, sol.flux, info))
                })
                .clone()?;
            add_into(out, &form);
            Ok((flux, info))
        }
        _ => {
            let ((_, sol), info) = bie_level(sw, s, out, rigid_only)?;
            add_into(out, &sol.form);
            Ok((sol.flux, info))
        }
    }
}

/// The star solve at the resolution the estimate accepts; `body` is the body form (the
/// scale of the relative error).
fn star_level(
    sw: &Swimmer,
    f: &Radial,
    s: &[f64],
    body: &[f64],
    rigid_only: bool,
) -> Result<(LevelSolution, SolverInfo)> {
    let d = 3 + sw.n_params();
    let n_min = bandwidth_nodes(sw);
    let solve = |nodes: usize| {
        let g = grid(nodes)?;
        let p = Polar::of_radial(f, s, &g);
        star::solve(&g, &p, sw.rho, !rigid_only, allow_flux(sw))
    };
    resolution::adapt(
        sw.resolution,
        sw.tol,
        n_min,
        strip(sw, s),
        1.0,
        "star",
        || margin(sw, s),
        |nodes| {
            let _mem = memory::reserve(
                "the star Nyström solve",
                nodes,
                memory::nystrom_bytes(nodes, 8, d),
            )?;
            let (fine, coarse, quarter) = solve(nodes)?;
            let half = rel_diff(&fine.form, &coarse, body, d, rigid_only);
            let quarter = quarter.map(|q| rel_diff(&fine.form, &q, body, d, rigid_only));
            let m = Measured {
                quarter,
                safety: safety(sw),
                ..Measured::half(half)
            };
            Ok((fine, m))
        },
    )
}

/// Boundary samples and the boundary velocity of each generalized velocity
/// `(x, y, rotation, s_1..s_n)` at `n` nodes, for the general Nyström solver.
pub(crate) fn boundary_fields(
    sw: &Swimmer,
    s: &[f64],
    n: usize,
) -> (BoundarySamples, Vec<Vec<Cx<f64>>>) {
    let b = sw.shape.samples(s, n);
    let v = velocity_fields(&b);
    (b, v)
}

/// The general Nyström solve at the resolution the estimate accepts: the samples and the
/// solution at the accepted `N`.
pub(crate) fn bie_level(
    sw: &Swimmer,
    s: &[f64],
    body: &[f64],
    rigid_only: bool,
) -> Result<((BoundarySamples, bie::BieSolution), SolverInfo)> {
    let d = 3 + sw.n_params();
    let n_min = bandwidth_nodes(sw);
    let solve = |n: usize| -> Result<(BoundarySamples, bie::BieSolution)> {
        let (b, v) = boundary_fields(sw, s, n);
        let par = crate::fluid::dense::parallelism(n);
        let sol = bie::solve(&b, &v, sw.rho, allow_flux(sw), rigid_only, par)?;
        Ok((b, sol))
    };
    let strip = strip(sw, s);
    let graded = matches!(&sw.shape, Shape::Curve(c) if c.corners() > 0);
    resolution::adapt(
        sw.resolution,
        sw.tol,
        n_min,
        strip,
        1.0,
        if graded { "bie-graded" } else { "bie" },
        || margin(sw, s),
        |n| {
            let _mem = memory::reserve(
                "the boundary-integral solve",
                n,
                memory::nystrom_bytes(n, 16, d),
            )?;
            let fine = solve(n)?;
            let coarse = |k: usize| -> Result<f64> {
                let (_, c) = solve(n / k)?;
                Ok(rel_diff(&fine.1.form, &c.form, body, d, rigid_only))
            };
            let half = coarse(2)?;
            // a third level: with the shape's rate it guards against a lucky N/2 level, on a
            // graded mesh it measures the rate (a smooth curve without a rate keeps the
            // conservative estimate)
            let quarter = if (strip.is_some() || graded) && n >= 64 {
                Some(coarse(4)?)
            } else {
                None
            };
            let m = Measured {
                half,
                quarter,
                min_reduction: if graded {
                    resolution::GRADED_REDUCTION
                } else {
                    0.0
                },
                safety: safety(sw),
                constant: 100.0,
                rounding: 0.0,
            };
            Ok((fine, m))
        },
    )
}

/// The rigid rows of the fluid form with their exact shape derivatives to `order`, and what
/// the solve did. The Nyström paths hold the derivatives to the tolerance too: the rows and
/// their derivatives at `N` are compared with those of the `N/2` solve (each part relative to
/// its own largest entry, body included), and `N` grows until the estimate meets `solver_tol`
/// — derivatives converge like the values, with larger constants (second derivatives need a
/// few more nodes than the matrices).
pub(crate) fn fluid_rows(sw: &Swimmer, s: &[f64], order: usize) -> Result<(RowJets, SolverInfo)> {
    let n = sw.n_params();
    let d = 3 + n;
    if let (SolverKind::Spectral, Shape::Conformal(f)) = (sw.solver, &sw.shape) {
        let rows = rows_by_passes(
            s,
            d,
            order,
            |x: &[Dual]| Ok(spectral_form(sw, x)),
            |x: &[HyperDual]| Ok(spectral_form(sw, x)),
            spectral_form(sw, s),
        )?;
        return Ok((rows, spectral_info(f.m, sw.tol)));
    }
    let body = body_rows(sw, s, order)?;
    let mut previous: Option<(usize, RowJets)> = None;
    let method = if sw.solver == SolverKind::Star {
        "star"
    } else {
        "bie"
    };
    resolution::adapt(
        sw.resolution,
        sw.tol,
        bandwidth_nodes(sw),
        strip(sw, s),
        first_constant(order),
        method,
        || margin(sw, s),
        |nodes| {
            // the rows' derivatives: dual (first order) or hyper-dual (second) systems
            let scalar = if order >= 2 { 32 } else { 16 };
            let bytes = memory::nystrom_bytes(nodes, scalar, d);
            let _mem = memory::reserve("the differentiated exterior solve", nodes, bytes)?;
            let fine = rows_at(sw, s, order, nodes)?;
            // a level at twice the last one compares with the last one's rows (the same solve)
            let half = match previous.take() {
                Some((last, rows)) if 2 * last == nodes => rows,
                _ => rows_at(sw, s, order, nodes / 2)?,
            };
            previous = Some((nodes, fine.clone()));
            let m = Measured {
                safety: safety(sw),
                constant: 100f64.powi(1 + order as i32),
                ..Measured::half(jets_rel_diff(&fine, &half, &body))
            };
            Ok((fine, m))
        },
    )
}

/// The rigid rows `[M_r | N]` (3 x d, row-major, body plus fluid) and their exact first
/// shape derivatives, at the resolution the fluid rows' estimate accepts.
pub fn rigid_rows_jet(sw: &Swimmer, s: &[f64]) -> Result<RowJets> {
    rigid_rows_to(sw, s, 1)
}

/// The rigid rows and their exact shape derivatives to `order <= 2`.
pub fn rigid_rows_to(sw: &Swimmer, s: &[f64], order: usize) -> Result<RowJets> {
    sw.shape.validate(s)?;
    let (mut rows, _) = fluid_rows(sw, s, order)?;
    rows.add(&body_rows(sw, s, order)?);
    Ok(rows)
}

/// The rigid rows and their derivatives at `nodes` nodes, by implicit differentiation of the
/// swimmer's Nyström solver; the derivative systems from one multi-direction pass where it
/// applies ([`Passes`]), else one pass per direction or pair.
fn rows_at(sw: &Swimmer, s: &[f64], order: usize, nodes: usize) -> Result<RowJets> {
    let n = sw.n_params();
    let asm = match (sw.solver, &sw.shape) {
        (SolverKind::Star, Shape::Radial(f)) => Assembler {
            sw,
            nodes,
            star: Some((f, grid(nodes)?)),
        },
        _ => Assembler {
            sw,
            nodes,
            star: None,
        },
    };
    let value = match &asm.star {
        Some((f, g)) => star::rigid_system(g, &Polar::of_radial(f, s, g))?,
        None => {
            let b = sw.shape.samples(s, nodes);
            bie::system(&b, &velocity_fields(&b))?
        }
    };
    let passes = Passes::new(&asm, s, order, value.m)?;
    differentiated_rows(
        sw,
        &value,
        n,
        order,
        |k| match passes.as_ref().and_then(|p| p.dual(k)) {
            Some(sys) => Ok(sys),
            None => asm.system(&implicit::seed_dual(s, k)),
        },
        |k, l| match passes.as_ref().and_then(|p| p.hyper(k, l, n)) {
            Some(sys) => Ok(sys),
            None => asm.system(&implicit::seed_hyper(s, k, l)),
        },
    )
}

/// The swimmer's Nyström system at `nodes` nodes over any scalar: the star system of a radial
/// shape (`star`, with its grid), else the general one.
struct Assembler<'a> {
    sw: &'a Swimmer,
    nodes: usize,
    star: Option<(&'a Radial, std::sync::Arc<crate::quadrature::grid::Grid>)>,
}

impl Assemble for Assembler<'_> {
    fn system<T: Scalar>(&self, s: &[T]) -> Result<System<T>> {
        match &self.star {
            Some((f, g)) => star::rigid_system(g, &Polar::of_radial(f, s, g)),
            None => bie_system_t(self.sw, s, self.nodes),
        }
    }
}

/// The rigid rows of a Nyström system and their shape derivatives to `order` by implicit
/// differentiation: one LU of `value`, the dual and hyper-dual systems from `dual`, `hyper`.
fn differentiated_rows(
    sw: &Swimmer,
    value: &System<f64>,
    n: usize,
    order: usize,
    dual: impl Fn(usize) -> Result<System<Dual>>,
    hyper: impl Fn(usize, usize) -> Result<System<HyperDual>>,
) -> Result<RowJets> {
    let matrix = crate::memory::copy("the boundary integral equation", &value.matrix)?;
    let lu = DenseLu::factor(matrix, value.m, "boundary integral equation")?;
    let psi = rigid_potentials(value, &lu);
    implicit::rigid_rows(value, &lu, &psi, n, order, sw.rho, dual, hyper)
}

/// The general Nyström system of the rigid fields over any scalar.
pub(crate) fn bie_system_t<T: Scalar>(sw: &Swimmer, s: &[T], n: usize) -> Result<System<T>> {
    let b = match &sw.shape {
        Shape::Radial(f) => f.samples_t(s, n),
        Shape::Conformal(f) => f.samples_t(s, n),
        Shape::Curve(_) => {
            return Err(Error::Input(
                "a static curve has no shape parameters to differentiate".into(),
            ))
        }
    };
    let v = velocity_fields(&b);
    bie::system(&b, &v)
}

/// The whole mass form (row-major `(3 + n)^2`, body plus fluid, `M_d` included) and its exact
/// first shape derivatives, one form per `d/ds_k`: dual numbers through the Laurent
/// arithmetic and the body's form. The spectral solver of the conformal family only; the
/// Nyström solvers differentiate the rigid rows (`M_r`, `N`) alone.
pub fn mass_form_derivatives(sw: &Swimmer, s: &[f64]) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    let f = match (sw.solver, &sw.shape) {
        (SolverKind::Spectral, Shape::Conformal(f)) => f,
        _ => {
            return Err(Error::Solver(
                "exact shape derivatives of the whole mass form (M_d included) exist for the \
                 spectral solver of the conformal family only; the Nyström solvers \
                 differentiate M_r and N (connection_derivatives)"
                    .into(),
            ))
        }
    };
    let d = 3 + s.len();
    let mut value = vec![0.0; d * d];
    mass_form_into(sw, s, &mut value)?;
    let transported = sw.body == BodyModel::Transported;
    let d1 = (0..s.len())
        .map(|k| {
            let x = seed_dual(s, k);
            let mut form = spectral_form(sw, &x);
            f.add_body_form(&x, sw.mass, transported, &mut form);
            form.iter().map(|v| v.d).collect()
        })
        .collect();
    Ok((value, d1))
}

/// The fluid form of the conformal family over any scalar (spectral, exact).
pub(crate) fn spectral_form<T: Scalar>(sw: &Swimmer, s: &[T]) -> Vec<T> {
    let normalize = matches!(&sw.shape, Shape::Conformal(f) if f.normalize_area);
    let d = 3 + s.len();
    let mut out = vec![T::zero(); d * d];
    let g = spectral::neumann_coefficients(&ConformalMap::new(s, normalize));
    g.add_energy_form(sw.rho, &mut out);
    out
}

/// The model constant of the first guess of `N` for derivatives of this order: 100 (derivatives
/// carry larger constants than the matrices; measured over Mason–Burdick shapes, this guess makes
/// about 80 % of the shapes succeed at the first `N`, against 30 % with the matrices' guess).
fn first_constant(order: usize) -> f64 {
    if order == 0 {
        1.0
    } else {
        100.0
    }
}

/// The largest of `max |a - b| / max |a + body|` over the value, first- and second-derivative
/// parts of two sets of rigid rows.
fn jets_rel_diff(a: &RowJets, b: &RowJets, body: &RowJets) -> f64 {
    let rel = |x: &[f64], y: &[f64], z: &[f64]| {
        let diff = x
            .iter()
            .zip(y)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        let scale = x
            .iter()
            .zip(z)
            .map(|(p, q)| (p + q).abs())
            .fold(0.0, f64::max);
        if scale > 0.0 {
            diff / scale
        } else {
            diff
        }
    };
    let flat = |v: &[Vec<f64>]| v.concat();
    rel(&a.value, &b.value, &body.value)
        .max(rel(&flat(&a.d1), &flat(&b.d1), &flat(&body.d1)))
        .max(rel(&flat(&a.d2), &flat(&b.d2), &flat(&body.d2)))
}

/// The boundary velocities of `(x, y, rotation, s_1..s_n)` at boundary samples.
fn velocity_fields<T: Scalar>(b: &BoundarySamples<T>) -> Vec<Vec<Cx<T>>> {
    let mut v = vec![
        vec![Cx::real(T::one()); b.len()],
        vec![Cx::i(); b.len()],
        b.x.iter().map(|x| x.mul_i()).collect(),
    ];
    v.extend(b.shape_velocity.iter().cloned());
    v
}

/// The three rigid potentials of an `f64` system.
pub(crate) fn rigid_potentials(sys: &System<f64>, lu: &DenseLu) -> Vec<Vec<f64>> {
    let mut x = sys.rhs[..3 * sys.m].to_vec();
    lu.solve_many(&mut x);
    x.chunks_exact(sys.m).map(|c| c.to_vec()).collect()
}
