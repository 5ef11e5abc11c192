//! # swimrs — swimming by shape changes in a 2-D ideal fluid
//!
//! The numerical core of the `swimrs` Python package, after Zoppello & Cardin, "Swim-like motion
//! of bodies immersed in an ideal fluid". A deformable planar body moves by changing its shape in
//! an unbounded inviscid, incompressible, irrotational fluid. The body and the fluid together have
//! the kinetic energy of eq. (kinetic_energy1),
//! `T = (1/2)(xi^T M_r xi + 2 xi^T N s' + s'^T M_d s')`, and the motion follows from the local
//! connection `A = M_r^-1 N` (eq. Ham_reconstr).
//!
//! Modules: [`shape`] (families and admissibility), [`fluid`] (exterior Neumann solvers),
//! [`mass`] (mass matrices), [`model`] (the swimmer), [`batch`] (parallel batches). Only
//! `python` (behind the `python` feature) knows about Python.

pub mod batch;
pub mod control;
pub mod dual;
pub mod dynamics;
pub mod error;
pub mod fluid;
pub mod gait;
pub mod geometry;
pub mod integrate;
pub mod mass;
pub mod model;
pub mod paper;
pub mod scalar;
pub mod shape;

#[cfg(feature = "python")]
mod python;

pub use error::{Error, Result};
pub use model::{BodyModel, Swimmer};
