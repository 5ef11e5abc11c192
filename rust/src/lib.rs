//! # swimrs — swimming by shape changes in a 2-D ideal fluid
//!
//! The numerical core of the `swimrs` Python package, after Zoppello & Cardin \[ZC\],
//! "Swim-like motion of bodies immersed in an ideal fluid". A deformable planar body moves by
//! changing its shape in an unbounded inviscid, incompressible, irrotational fluid. The body and
//! the fluid together have the kinetic energy of eq. (3.38), kinetic_energy1,
//! `T = (1/2)(xi^T M_r xi + 2 xi^T N s' + s'^T M_d s')`, and the motion follows from the local
//! connection `A = M_r^-1 N` (eq. (3.44), Ham_reconstr).
//!
//! A shape `s` walks through the rooms in order, each using only the rooms below it (checked by
//! a test that reads the sources):
//!
//! 1. ground floor: [`error`], [`limits`] (every size limit), [`memory`] (the solvers' memory
//!    budget), [`scalar`], [`dual`], [`series`] and [`jet`] (univariate and multivariate Taylor
//!    arithmetic), [`cancel`], [`batch`];
//! 2. [`shape`]: families, admissibility, boundary samples, the conformal map's inverse;
//! 3. [`quadrature`]: grids and the polar tables of star-shaped boundaries;
//! 4. [`fluid`]: the exterior solvers on boundary data (spectral, star-shaped and general
//!    Nyström, each with its error estimate), the boundary flow, the field's Cauchy integrals;
//! 5. [`model`]: a swimmer's options, a plain struct;
//! 6. [`mass`]: body + fluid kinetic energy: mass matrices, connection, their exact derivatives;
//! 7. [`gait`], [`integrate`], [`dynamics`]: strokes, Runge–Kutta tableaux as data, the motion;
//! 8. [`flow`]: the fluid of a swimmer at an instant (potential on the boundary and in the field);
//! 9. [`geometry`], [`paper`], [`control`], [`design`]: curvature, the closed-form model,
//!    brackets and scans, stroke sensitivities.
//!
//! 10. [`spatial`]: three dimensions: ellipsoids (Lamb, Carlson), near-spherical bodies and
//!     their exterior solve, Kirchhoff's equations on SE(3);
//! 11. [`api`]: the facade, the only path by which a front end reaches the rooms.
//!
//! Only `python` (behind the `python` feature) knows about Python, and it names only [`api`]. Sources are cited by the short
//! keys of the documentation's references page (`docs/references.md`: \[ZC\], \[Kress\], \[HO\],
//! \[HNW\], ...); the paper's equations by label and number (`docs/paper-labels.md`).

pub mod api;
pub mod batch;
pub mod cancel;
pub mod control;
pub mod design;
pub mod dual;
pub mod dynamics;
pub mod error;
pub mod flow;
pub mod fluid;
pub mod gait;
pub mod geometry;
pub mod integrate;
pub mod jet;
pub mod limits;
pub mod mass;
pub mod memory;
pub mod model;
pub mod paper;
pub mod quadrature;
pub mod scalar;
pub mod series;
pub mod shape;
pub mod spatial;

#[cfg(feature = "python")]
mod python;

#[cfg(test)]
mod layers;

pub use error::{Error, Result};
pub use model::{BodyModel, Swimmer};
