//! The full swimmer model's options: a shape family, a body model and an exterior solver.
//!
//! [`Swimmer`] is a plain struct, checked once by [`Swimmer::new`]. The stages that use it live in
//! the rooms above: the mass stage ([`crate::mass`]) evaluates the mass matrices of
//! eq. (3.38), kinetic_energy1, the local connection `A = M_r^-1 N` of eq. (3.40), Ham1 and their
//! exact shape derivatives; [`crate::flow`] the fluid potential on the boundary and in the field;
//! [`crate::dynamics`] the motion.

use crate::error::{Error, Result};
use crate::fluid::resolution::{self, Resolution};
use crate::fluid::{Family, Monopole, SolverKind};
use crate::limits::{boundary_nodes, MAX_BOUNDARY, MIN_BOUNDARY};
use crate::shape::Shape;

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
    /// The last certified box model of the rigid rows (`crate::mass::local`), shared by clones.
    pub local: LocalCache,
    /// Which path served the last stroke's sensitivities (`design::Local::path`).
    pub last_path: std::sync::Arc<std::sync::Mutex<(&'static str, usize)>>,
}

/// What a box model of the rigid rows last was: a model, or a box where none could be certified.
#[derive(Clone, Debug)]
pub enum LocalBox {
    /// A certified model.
    Model(std::sync::Arc<crate::quadrature::chebyshev::ChebBox>),
    /// The box `(lo, hi)` where none could be certified.
    Failed(Vec<f64>, Vec<f64>),
}

/// The swimmer's box-model cache.
pub type LocalCache = std::sync::Arc<std::sync::Mutex<Option<LocalBox>>>;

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
        let mass = crate::limits::scale("mass", mass, false)?;
        let rho = crate::limits::scale("fluid_density", rho, true)?;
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
            Resolution::Fixed(n) => Resolution::Fixed(boundary_nodes("n_boundary", n as i64)?),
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
            local: Default::default(),
            last_path: Default::default(),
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
}

/// A swimmer for the tests of the rooms above: mass 1.3, fluid density 0.8, the paper's body,
/// `solver`, `n` fixed nodes or adaptive, the source dropped, tolerance 1e-12.
#[cfg(test)]
pub(crate) fn test_swimmer(shape: Shape, solver: &str, n: Option<usize>) -> Swimmer {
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
    .expect("a valid test swimmer")
}
