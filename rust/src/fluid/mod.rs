//! Exterior potential flow around the body: the fluid's share of the kinetic energy.
//!
//! Three solvers for the exterior Neumann problem `Delta psi = 0`, `d psi/dn = V.n`, `psi -> 0`:
//! [`spectral`] (exact, conformal family, generic over the scalar type), [`star`] (the Nyström
//! method in polar coordinates, fast, for star-shaped bodies such as the radial family) and
//! [`bie`] (Nyström boundary integrals on any closed curve, graded at corners). All return the
//! fluid kinetic-energy form over the generalized velocity `(d1*', d2*', theta', s')`. The two
//! Nyström solvers choose their number of nodes per shape from an error estimate
//! ([`resolution`], with the convergence rate of [`strip`]) and give exact shape derivatives by
//! implicit differentiation ([`implicit`]).
//!
//! **Net flux.** A shape change that alters the area is a net source; in 2-D its potential grows
//! like `log r` and its kinetic energy is infinite. The rigid rows never carry flux, so `M_r` and
//! `N` — all the motion depends on — are unaffected. For the shape block the policy is explicit
//! ([`Monopole`]): drop the source's (infinite, shape-independent) self-energy and keep the
//! finite rest, or refuse.

pub mod bie;
pub mod bodies;
pub mod dense;
pub mod field;
pub mod flow;
pub mod implicit;
pub mod laurent;
pub mod resolution;
pub mod spectral;
pub mod star;
pub mod strip;

use crate::error::{Error, Result};

/// What to do with the net flux of shape velocities that change the area.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Monopole {
    /// Split off the source part (data proportional to the equilibrium density, whose potential is
    /// constant on the boundary and has infinite energy) and keep the finite remainder. In the
    /// conformal variable this is dropping the `n = 0` Fourier mode.
    Drop,
    /// Fail with [`Error::Solver`] when a shape velocity has net flux.
    Error,
}

impl Monopole {
    /// Parses `"drop"` or `"error"`.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "drop" => Ok(Monopole::Drop),
            "error" => Ok(Monopole::Error),
            _ => Err(Error::Input(format!(
                "unknown monopole policy {name:?}; expected \"drop\" or \"error\""
            ))),
        }
    }
}

/// The error for a shape velocity with net flux under `monopole="error"`.
pub fn flux_error(flux: f64) -> Error {
    Error::Solver(format!(
        "the shape velocity has net flux {flux:.3e} (the area changes), which has infinite \
         kinetic energy in 2-D; use monopole=\"drop\" or an area-preserving family"
    ))
}

/// Which exterior solver to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolverKind {
    /// Exact Laurent arithmetic (conformal family only).
    Spectral,
    /// The Nyström method in polar coordinates (radial family).
    Star,
    /// The general Nyström boundary integral equation.
    Bie,
}

/// The kind of shape family, for the choice of a solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// The conformal family.
    Conformal,
    /// The radial family.
    Radial,
    /// A static curve.
    Curve,
}

impl SolverKind {
    /// Parses `"auto"`, `"spectral"`, `"star"` or `"bie"`; `auto` is the fastest exact solver of
    /// the family: spectral for the conformal family, star for the radial family, bie otherwise.
    pub fn parse(name: &str, family: Family) -> Result<Self> {
        match (name, family) {
            ("auto", Family::Conformal) | ("spectral", Family::Conformal) => {
                Ok(SolverKind::Spectral)
            }
            ("auto", Family::Radial) | ("star", Family::Radial) => Ok(SolverKind::Star),
            ("auto", Family::Curve) | ("bie", _) => Ok(SolverKind::Bie),
            ("spectral", _) => Err(Error::Input(
                "solver=\"spectral\" applies to the conformal family only; use \"bie\" or \"auto\""
                    .into(),
            )),
            ("star", _) => Err(Error::Input(
                "solver=\"star\" applies to the radial family only; use \"bie\" or \"auto\"".into(),
            )),
            _ => Err(Error::Input(format!(
                "unknown solver {name:?}; expected \"auto\", \"spectral\", \"star\" or \"bie\""
            ))),
        }
    }

    /// The solver's name.
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::Spectral => "spectral",
            SolverKind::Star => "star",
            SolverKind::Bie => "bie",
        }
    }
}
