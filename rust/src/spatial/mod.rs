//! Three dimensions: bodies in an unbounded 3-D ideal fluid (the paper's first perspective).
//!
//! - [`carlson`]: Carlson's `R_D` over any [`crate::scalar::Scalar`];
//! - [`ellipsoid`]: Lamb's added masses of an ellipsoid, exact (`R_D`), with exact derivatives;
//! - [`harmonics`]: real spherical harmonics;
//! - [`surface`]: the star-shaped surfaces: near-spherical `r = 1 + eps sum s_j Y_j`, ellipsoids;
//! - [`star`]: the exterior Neumann solve outside a star-shaped surface (multipoles, least
//!   squares), adaptive in the degree with its error estimate;
//! - [`spectral`], [`sampled`], [`sources`]: the general solver outside any smooth closed surface `X(u, v)`
//!   (the double Fourier sphere, fundamental solutions), adaptive with its error estimate, and
//!   [`source_jacobian`], its exact first shape derivatives;
//! - [`mesh`], [`panels`], [`panel_solve`]: a closed triangulated surface, the exact flat-panel
//!   integrals of the Laplace kernels, and the panel solve with Richardson extrapolation;
//! - [`sensitivity`], [`hessian`]: its exact first and second derivatives along the shape's
//!   parameters;
//! - [`rigid`]: SE(3) poses, Kirchhoff's equations and their invariants;
//! - [`gauss`]: the Gauss–Legendre integrator that keeps the quadratic invariants;
//! - [`swimmer`]: a deforming body: locked mass matrix, connection, motion along a stroke;
//! - [`derivatives`]: their exact shape derivatives and the connection's curvature.

pub mod carlson;
pub mod derivatives;
pub mod ellipsoid;
pub mod gauss;
pub mod harmonics;
pub mod hessian;
pub mod mesh;
pub mod panel_solve;
pub mod panels;
pub mod rigid;
pub mod sampled;
pub mod sensitivity;
pub mod source_jacobian;
pub mod sources;
pub mod spectral;
pub mod star;
pub mod surface;
pub mod swimmer;

#[cfg(test)]
mod tests;
