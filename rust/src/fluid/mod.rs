//! Exterior potential flow around the body: the fluid's share of the kinetic energy.
//!
//! Two solvers for the exterior Neumann problem `Delta psi = 0`, `d psi/dn = V.n`, `psi -> 0`:
//! [`spectral`] (exact, conformal family, generic over the scalar type) and [`bie`] (Nyström
//! boundary integrals, any smooth closed curve). Both return the fluid kinetic-energy form over
//! the generalized velocity `(d1*', d2*', theta', s')`.
//!
//! **Net flux.** A shape change that alters the area is a net source; in 2-D its potential grows
//! like `log r` and its kinetic energy is infinite. The rigid rows never carry flux, so `M_r` and
//! `N` — all the motion depends on — are unaffected. For the shape block the policy is explicit
//! ([`Monopole`]): drop the source's (infinite, shape-independent) self-energy and keep the
//! finite rest, or refuse.

pub mod bie;
pub mod dense;
pub mod laurent;
pub mod spectral;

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

/// Which exterior solver to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolverKind {
    /// Exact Laurent arithmetic (conformal family only).
    Spectral,
    /// Nyström boundary integral equation.
    Bie,
}

impl SolverKind {
    /// Parses `"auto"`, `"spectral"` or `"bie"`; `auto` is spectral when `conformal`.
    pub fn parse(name: &str, conformal: bool) -> Result<Self> {
        match (name, conformal) {
            ("auto", true) | ("spectral", true) => Ok(SolverKind::Spectral),
            ("auto", false) | ("bie", _) => Ok(SolverKind::Bie),
            ("spectral", false) => Err(Error::Input(
                "solver=\"spectral\" applies to the conformal family only; use \"bie\" or \"auto\""
                    .into(),
            )),
            _ => Err(Error::Input(format!(
                "unknown solver {name:?}; expected \"auto\", \"spectral\" or \"bie\""
            ))),
        }
    }
}
