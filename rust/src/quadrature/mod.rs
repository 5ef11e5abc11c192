//! What the solvers integrate with: periodic trapezoid grids with their cached trigonometric
//! tables ([`grid`]), star-shaped boundaries tabulated on them ([`polar`]), Chebyshev
//! interpolation on boxes ([`chebyshev`]), trigonometric interpolation in time ([`periodic`]) and
//! Gauss–Legendre rules ([`legendre`]).
//!
//! The room sits between the shapes and the fluid: it may read a shape's parameters, and the
//! exterior solvers read its tables; it never solves anything.

pub mod chebyshev;
pub mod fourier;
pub mod grid;
pub mod legendre;
pub mod periodic;
pub mod polar;
