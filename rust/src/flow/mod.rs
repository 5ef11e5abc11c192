//! The fluid of a swimmer at an instant: the kinematics from the equations of motion, the
//! pressure on the body and the force and torque it exerts, the field at points (velocity,
//! potential, stream function, pressure), and the potential of a generalized velocity.
//!
//! This room sits above the mass stage and the dynamics (its Nyström solves run at the
//! resolution the mass matrices' estimate chooses; `xi'` comes from eq. (3.44), Ham_reconstr)
//! and below the analyses; the exterior solvers themselves are in [`crate::fluid`] and take the
//! boundary as data.

pub mod chain;
pub mod field;
pub mod instant;
pub mod kinematics;
pub mod potential;
