//! Several bodies in one fluid, optionally inside a fixed container: the multiply connected
//! exterior Neumann problem, error-controlled.
//!
//! The method is the one-body Nyström boundary integral equation on the union of the boundary
//! components ([`system`]): it is a second-kind equation, injective for any number of bodies,
//! exponentially convergent on smooth curves, and it keeps the corner grading of each component.
//! Each component has its own number of nodes; all of them grow together by one factor. The
//! error estimate compares the `(3K, 3K)` matrix with the one computed on half the nodes of every
//! component ([`super::resolution::adapt`]), and the first resolution already resolves every gap
//! ([`geometry::first_sizes`]), so the estimate sees the nearby body. When the tolerance cannot
//! be met within `max_boundary` nodes per component the solve fails with [`Error::Solver`] naming
//! the closest approach.

pub mod derivative;
pub mod geometry;
pub mod placed;
pub mod pressure;
pub mod refine;
pub mod system;

use super::resolution::{self, adapt, check_tol, Measured, Resolution, SolverInfo};
use crate::error::{Error, Result};
use crate::limits::{MAX_NODES, MIN_BOUNDARY};
use crate::memory;
use crate::scalar::Cx;
use crate::shape::{BoundarySamples, Curve};
pub use derivative::{Acceleration, Motion, Pair};
pub use geometry::Noun;
use geometry::{approaches, check_disjoint, first_sizes, name, Approach};
pub use placed::Placed;
use refine::{Focus, Map};
use std::cell::RefCell;
use std::f64::consts::PI;
use system::{reversed, Component};

/// The most bodies in one solve.
pub const MAX_BODIES: usize = 64;

/// The fluid added-mass matrix `(3K, 3K)` (row-major) of the static curves `bodies` over
/// `(v_x, v_y, omega)` of each body in turn (rotation about the coordinates' origin), in the
/// fluid outside them and inside `container` if given, with what the solve did. With
/// `Resolution::Fixed(n)` every component has `n` nodes.
pub fn added_mass(
    bodies: &[Curve],
    container: Option<&Curve>,
    rho: f64,
    res: Resolution,
    tol: f64,
) -> Result<(Vec<f64>, SolverInfo)> {
    let placed: Vec<Placed<'_>> = bodies.iter().map(Placed::fixed).collect();
    added_mass_placed(&placed, container, rho, res, tol, Noun::Body)
}

/// [`added_mass`] of curves placed by rigid motions (the links of a chain), called `noun` in
/// messages.
pub fn added_mass_placed(
    bodies: &[Placed<'_>],
    container: Option<&Curve>,
    rho: f64,
    res: Resolution,
    tol: f64,
    noun: Noun,
) -> Result<(Vec<f64>, SolverInfo)> {
    let (mut parts, info) = adaptive(bodies, container, res, tol, noun, |c| {
        Ok(vec![system::form(c, rho)?])
    })?;
    Ok((parts.swap_remove(0), info))
}

/// [`added_mass_placed`] (no container), its exact derivatives along the rigid motions
/// `motions[q][k]` of the bodies and its second derivatives along each of `pairs`
/// ([`derivative`]); the estimate holds every derivative to the tolerance too (each relative to
/// its own largest entry).
pub fn added_mass_derivatives(
    bodies: &[Placed<'_>],
    motions: &[Vec<Motion>],
    pairs: &[Pair],
    rho: f64,
    res: Resolution,
    tol: f64,
    noun: Noun,
) -> Result<AddedMassJets> {
    let (mut parts, info) = adaptive(bodies, None, res, tol, noun, |c| {
        let (v, d, d2) = derivative::form_derivatives(c, rho, motions, pairs)?;
        Ok(std::iter::once(v).chain(d).chain(d2).collect())
    })?;
    let second = parts.split_off(1 + motions.len());
    let value = parts.remove(0);
    Ok((value, parts, second, info))
}

/// The added mass, its first derivatives and its second derivatives along the pairs asked for,
/// with what the solve did ([`added_mass_derivatives`]).
pub type AddedMassJets = (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>, SolverInfo);

/// `(F_x, F_y, tau)` of the fluid on each of the bodies placed (no container) while they move
/// by `m` ([`pressure`]), at the resolution the estimate accepts: the `3K` values are compared
/// with those on half (and a quarter) of the nodes, relative to the largest of them.
pub fn body_forces_placed(
    bodies: &[Placed<'_>],
    m: &pressure::BodiesMotion,
    rho: f64,
    res: Resolution,
    tol: f64,
    noun: Noun,
) -> Result<(Vec<f64>, SolverInfo)> {
    let (mut parts, info) = adaptive(bodies, None, res, tol, noun, |c| {
        Ok(vec![pressure::body_forces(c, rho, m)?])
    })?;
    Ok((parts.swap_remove(0), info))
}

/// The fluid velocity `u + i v` at `points` (frame components; `NaN` inside a body) around the
/// bodies placed (no container) moving with the velocities `w` ([`pressure::body_field`]), at
/// the resolution the estimate accepts ([`body_flow_placed`]).
pub fn body_field_placed(
    bodies: &[Placed<'_>],
    w: &[f64],
    points: &[Cx<f64>],
    res: Resolution,
    tol: f64,
    noun: Noun,
) -> Result<(Vec<Cx<f64>>, SolverInfo)> {
    let (flow, info) = body_flow_placed(bodies, w, None, points, res, tol, noun)?;
    Ok((flow.velocity, info))
}

/// The flow at points around moving bodies ([`body_flow_placed`]); `NaN` inside a body.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyFlow {
    /// `u + i v`, frame components.
    pub velocity: Vec<Cx<f64>>,
    /// The potential `phi` (zero at infinity).
    pub potential: Vec<f64>,
    /// The stream function `psi` (zero at infinity; `NaN` on a body's curve too).
    pub stream: Vec<f64>,
    /// `d phi / dt` at the fixed lab points, when the rates were given.
    pub potential_rate: Option<Vec<f64>>,
}

/// The velocity, potential, stream function and (given the rates `(w', m)` of
/// [`pressure::BodiesMotion`]) `d phi / dt` at `points` around the bodies placed (no
/// container) moving with the velocities `w` ([`pressure::body_field`]), at the resolution the
/// estimate accepts: every part at the points compared with its values on half (and a quarter)
/// of the nodes, relative to its largest value.
pub fn body_flow_placed(
    bodies: &[Placed<'_>],
    w: &[f64],
    rates: Option<(&[f64], &[Motion])>,
    points: &[Cx<f64>],
    res: Resolution,
    tol: f64,
    noun: Noun,
) -> Result<(BodyFlow, SolverInfo)> {
    let (parts, info) = adaptive(bodies, None, res, tol, noun, |c| {
        pressure::body_field(c, w, rates, points)
    })?;
    let inside = |p: usize| parts[1][p] != 0.0;
    let real = |k: usize| -> Vec<f64> {
        (0..points.len())
            .map(|p| if inside(p) { f64::NAN } else { parts[k][p] })
            .collect()
    };
    let velocity = (0..points.len())
        .map(|p| {
            if inside(p) {
                Cx::new(f64::NAN, f64::NAN)
            } else {
                Cx::new(parts[0][2 * p], parts[0][2 * p + 1])
            }
        })
        .collect();
    let flow = BodyFlow {
        velocity,
        potential: real(2),
        stream: real(3),
        potential_rate: rates.map(|_| real(4)),
    };
    Ok((flow, info))
}

/// One resolution's sizes (nodes per component) and the parts solved there.
type Solved = (Vec<usize>, Vec<Vec<f64>>);

/// The adaptive resolution shared by the solves: `eval` gives the parts (the matrix, its
/// derivatives) on the components at one resolution; the estimate is the largest relative
/// difference of any part from its value on half (and a quarter) of the nodes.
fn adaptive(
    bodies: &[Placed<'_>],
    container: Option<&Curve>,
    res: Resolution,
    tol: f64,
    noun: Noun,
    eval: impl Fn(&[Component]) -> Result<Vec<Vec<f64>>>,
) -> Result<(Vec<Vec<f64>>, SolverInfo)> {
    let tol = check_tol(tol)?;
    if bodies.is_empty() || bodies.len() > MAX_BODIES {
        return Err(Error::Input(format!(
            "added_mass needs between 1 and {MAX_BODIES} {}, got {}",
            noun.many(),
            bodies.len()
        )));
    }
    let curves: Vec<Placed<'_>> = bodies
        .iter()
        .copied()
        .chain(container.map(Placed::fixed))
        .collect();
    let wall = container.map(|_| bodies.len());
    let base: Vec<usize> = curves
        .iter()
        .map(|c| resolution::round8(c.len() as f64, MIN_BOUNDARY.max(16), MAX_NODES))
        .collect();
    // where the components are, on samples fine enough to place them
    let probe: Vec<BoundarySamples> = curves
        .iter()
        .zip(&base)
        .map(|(c, &b)| c.samples((4 * b).max(256)))
        .collect();
    let refs: Vec<&BoundarySamples> = probe.iter().collect();
    check_disjoint(&refs, wall, noun)?;
    let near = approaches(&refs);
    let maps = focus_maps(&curves, &probe, &near);
    let first = first_sizes(&refs, &base, &near, &maps);
    let closest = |near: &[Approach]| -> String {
        match near.iter().min_by(|x, y| x.gap.total_cmp(&y.gap)) {
            Some(ap) => format!(
                "closest approach {:.3e} between {} and {}",
                ap.gap,
                name(ap.a, wall, noun),
                name(ap.b, wall, noun)
            ),
            None => format!("one {}", noun.one()),
        }
    };
    // the level `n` is the number of nodes of the component that needs the most; the others
    // scale with it
    let biggest = first.iter().cloned().fold(0.0, f64::max);
    if let Resolution::Auto { max } = res {
        if biggest > max as f64 {
            return Err(Error::Solver(format!(
                "the bodies are too close for max_boundary={max}: resolving the {} needs about \
                 {} nodes on one component; raise max_boundary or move the bodies apart",
                closest(&near),
                biggest.ceil()
            )));
        }
    }
    let sizes = |n: usize| -> Vec<usize> {
        match res {
            Resolution::Fixed(_) => vec![n; curves.len()],
            Resolution::Auto { .. } => first
                .iter()
                .map(|&f| resolution::round8(f * n as f64 / biggest, 16, MAX_NODES))
                .collect(),
        }
    };
    let solve_once = |sizes: &[usize]| -> Result<Vec<Vec<f64>>> {
        let parts: Vec<Component> = curves
            .iter()
            .zip(sizes.iter().copied())
            .enumerate()
            .map(|(k, (c, m))| {
                let b = match &maps[k] {
                    Some(map) => map.samples(c, m).unwrap_or_else(|| c.samples(m)),
                    None => c.samples(m),
                };
                let wall = Some(k) == wall;
                let samples = if wall { reversed(b) } else { b };
                Component { samples, wall }
            })
            .collect();
        eval(&parts)
    };
    // every level compares with half and a quarter of its nodes, which the levels below
    // solved already when the ladder doubles: each set of sizes is solved once
    let solved: RefCell<Vec<Solved>> = RefCell::new(Vec::new());
    let solve = |sizes: &[usize]| -> Result<Vec<Vec<f64>>> {
        if let Some((_, parts)) = solved.borrow().iter().find(|(s, _)| s == sizes) {
            return Ok(parts.clone());
        }
        let parts = solve_once(sizes)?;
        solved.borrow_mut().push((sizes.to_vec(), parts.clone()));
        Ok(parts)
    };
    let d = 3 * bodies.len();
    let graded = curves.iter().any(|c| c.curve.corners() > 0);
    // a measured rate only where the one-body measurements trust it: graded meshes (with their
    // least reduction) and smooth curves without a wavenumber above the resonant one, whose
    // uneven convergence lets a lucky coarse level fake a rate (`resolution`)
    let rate = curves.iter().all(|c| {
        c.curve.corners() > 0 || c.curve.max_wavenumber(1e-8) <= resolution::RESONANT_WAVENUMBER
    });
    adapt(
        res,
        tol,
        resolution::round8(biggest, 16, MAX_NODES),
        None,
        1.0,
        "bie-bodies",
        || closest(&near),
        |n| {
            // the comparison levels have exactly a half and a quarter of the nodes of every
            // component
            let fine_sizes = sizes(n);
            let total: usize = fine_sizes.iter().sum();
            let _mem = memory::reserve(
                "the many-body boundary-integral solve",
                total,
                memory::nystrom_bytes(total, 8, d),
            )?;
            let fine = solve(&fine_sizes)?;
            let error_of = |div: usize| -> Result<f64> {
                let level: Vec<usize> = fine_sizes.iter().map(|m| m / div).collect();
                let coarse = solve(&level)?;
                Ok(fine
                    .iter()
                    .zip(&coarse)
                    .map(|(f, c)| {
                        let scale = f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                        let diff = f
                            .iter()
                            .zip(c)
                            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
                        if scale > 0.0 {
                            diff / scale
                        } else {
                            diff
                        }
                    })
                    .fold(0.0, f64::max))
            };
            let half = error_of(2)?;
            // the N/4 level measures the rate (geometric on smooth curves with or without a map)
            let quarter = if rate && fine_sizes.iter().all(|&m| m >= 32) {
                Some(error_of(4)?)
            } else {
                None
            };
            // on graded meshes (corners) the convergence is algebraic and irregular: the
            // measured rate may claim at most the reduction the one-body solver allows there
            let m = Measured {
                quarter,
                min_reduction: if graded {
                    resolution::GRADED_REDUCTION
                } else {
                    0.0
                },
                ..Measured::half(half)
            };
            Ok((fine, m))
        },
    )
    .map(|(form, mut info)| {
        info.n = sizes(info.n).iter().sum();
        info.tried = info
            .tried
            .iter()
            .map(|&(n, e)| (sizes(n).iter().sum(), e))
            .collect();
        (form, info)
    })
}

/// The reparametrisation of each smooth component that clusters its nodes at its closest
/// approaches to the others ([`refine`]), located precisely by alternating nearest-point
/// searches from the probe's closest nodes.
fn focus_maps(
    curves: &[Placed<'_>],
    probe: &[BoundarySamples],
    near: &[Approach],
) -> Vec<Option<Map>> {
    let mut foci: Vec<Vec<Focus>> = vec![Vec::new(); curves.len()];
    for ap in near {
        let param = |k: usize, j: usize| 2.0 * PI * j as f64 / probe[k].len() as f64;
        let (mut ta, mut tb) = (param(ap.a, ap.at_a), param(ap.b, ap.at_b));
        let (ha, hb) = (
            2.0 * PI / probe[ap.a].len() as f64,
            2.0 * PI / probe[ap.b].len() as f64,
        );
        let (mut ya, mut yb) = (probe[ap.a].x[ap.at_a], probe[ap.b].x[ap.at_b]);
        let mut gap = ap.gap;
        for _ in 0..3 {
            if let Some((t, _)) = refine::nearest(&curves[ap.a], yb, ta, ha) {
                ta = t;
                ya = curves[ap.a].samples_at(&[t]).map_or(ya, |b| b.x[0]);
            }
            if let Some((t, d)) = refine::nearest(&curves[ap.b], ya, tb, hb) {
                (tb, gap) = (t, d);
                yb = curves[ap.b].samples_at(&[t]).map_or(yb, |b| b.x[0]);
            }
        }
        for (k, t) in [(ap.a, ta), (ap.b, tb)] {
            if let Some(b) = curves[k].samples_at(&[t]) {
                foci[k].push(Focus {
                    t,
                    delta: gap / b.dx[0].abs(),
                });
            }
        }
    }
    foci.iter().map(|f| Map::new(f)).collect()
}

#[cfg(test)]
mod tests;
