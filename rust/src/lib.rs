//! # swimrs — swimming by shape changes in a 2-D ideal fluid
//!
//! The numerical core of the `swimrs` Python package, after Zoppello & Cardin, "Swim-like motion
//! of bodies immersed in an ideal fluid". A deformable planar body moves by changing its shape in
//! an unbounded inviscid, incompressible, irrotational fluid. The body and the fluid together have
//! the kinetic energy of eq. (kinetic_energy1),
//! `T = (1/2)(xi^T M_r xi + 2 xi^T N s' + s'^T M_d s')`, and the motion follows from the local
//! connection `A = M_r^-1 N` (eq. Ham_reconstr).
//!
//! A shape `s` walks through the rooms in order: [`shape`] (families and admissibility) gives the
//! boundary, [`fluid`] solves the exterior Neumann problems (spectral, star-shaped and general
//! Nyström solvers, each with its error estimate), [`mass`] adds the body and makes the mass
//! matrices, the connection and their exact derivatives, [`dynamics`] and [`integrate`] move the
//! swimmer, [`geometry`] and [`control`] analyse it; [`model`] holds a swimmer's options and
//! [`batch`] runs rows in parallel. Only `python` (behind the `python` feature) knows about
//! Python.

pub mod batch;
pub mod cancel;
pub mod control;
pub mod design;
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
