//! Error-controlled resolution of the Nyström solvers.
//!
//! Every curve solve at `N` nodes also gives the solution on the even nodes (an `N/2` solve that
//! costs an eighth of the factorisation). Their difference `e_half` (relative to the largest entry
//! of the mass matrix) measures the error of the `N/2` solution. The error at `N` is then
//! estimated in one of three ways:
//!
//! - **with the rate of the shape.** For the shape families the error decays like
//!   `C exp(-2 eta N)`, `eta` the strip half-width of [`super::strip`]; measured over 2063
//!   (shape, N) pairs of radial shapes with 3 to 8 modes and `eps` from 0.02 to 0.3, the local rate
//!   never fell below 0.75 of `2 eta` once `e_half <= 1e-4`. So when `e_half <= 1e-4` and
//!   `e_half <= 100 exp(-eta N)` (the measurement agrees with the model), the estimate is
//!   `2 e_half exp(-0.75 eta N)`: the `N/2` error carried over the last `N/2` nodes at three
//!   quarters of the model's rate. A shape dominated by one high wavenumber `k` converges
//!   unevenly: `N` near a multiple of `k` is resonant (for `r = 1 + (cos 2s)/230 + (cos 23s)/134`
//!   the error is `3e-14` at `N = 128`, `3e-11` at 136, `3e-15` at 144), and a lucky `N/2` level
//!   fakes a small estimate. The `N/4` level (every fourth node, when it also agrees with the
//!   model) is carried over `3N/4` nodes the same way, and the larger of the two is the estimate;
//!   for shapes with a wavenumber above [`RESONANT_WAVENUMBER`] it is multiplied by
//!   [`RESONANT_SAFETY`] (see there for the measurements).
//! - **with a measured rate** (curves with corners, on their graded meshes). The solve on every
//!   fourth node gives `e_quarter`, the error at `N/4`. When both are in the asymptotic range
//!   (`e_quarter <= 1e-3`, `e_half <= e_quarter / 10`), the estimate is `e_half^2 / e_quarter`:
//!   the reduction seen over the last `N/4` nodes applied once more over the next `N/2` (for
//!   geometric convergence it would apply twice; 695 (shape, N) checks found no estimate below
//!   `1e-6` that the true error exceeded). On the graded meshes of curves with corners the
//!   convergence is algebraic and irregular, and the reduction claimed is at most 1/16 (fourth
//!   order).
//! - **without** (smooth static curves, shapes beyond the degrees whose strip is computed, a
//!   measurement that contradicts the model, pre-asymptotic levels), `e_half` itself: the `N`
//!   solution is taken to be no worse than the `N/2` one. A measured rate is not used for smooth
//!   curves: one dominated by a single high wavenumber converges unevenly in `N` (errors of
//!   `5e-12`, `2e-10`, `2e-11` at `N = 192, 240, 288` for `r = 1 + (cos 2s)/340 + (cos 34s)/68`),
//!   and a lucky coarse level fakes a rate.
//!
//! Rounding puts a floor of [`FLOOR`] (or `1.5e-16 N`) under every estimate. With `Resolution::Auto` the first `N`
//! comes from the rate (the `N` at which the model meets the tolerance, at 1.75 eta instead of
//! 2 eta) or from the shape's bandwidth; a failed estimate moves to the `N` the measurement and
//! the rate predict (at least 1.25 times more), or doubles. `N` is a multiple of 8 and depends on
//! the shape only, so batches are bitwise equal to single calls. When the tolerance cannot be met
//! below the largest `N`, the solve fails with [`Error::Solver`] naming the shape's margin, the
//! `N` tried and the estimates — never a silently wrong matrix.

use crate::error::{Error, Result};

/// Default relative tolerance of the exterior solves.
pub const DEFAULT_TOL: f64 = 1e-12;
/// Smallest tolerance accepted (rounding bounds what can be verified).
pub const MIN_TOL: f64 = crate::limits::MIN_SOLVER_TOL;
/// Rounding floor of every estimate, and its growth per node (the rounding error of an `N`-node
/// Nyström solve grows about linearly with `N`).
pub const FLOOR: f64 = 5e-15;
const FLOOR_PER_NODE: f64 = 1.5e-16;
/// Default largest `N` of the adaptive resolution: one solve at 2048 nodes takes about a second
/// on one core, so a near-edge shape fails in bounded time instead of stalling a simulation.
pub const DEFAULT_MAX: usize = 2048;
/// How the number of boundary nodes is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Resolution {
    /// Per shape, from the error estimate, with at most `max` nodes.
    Auto {
        /// The largest `N` tried.
        max: usize,
    },
    /// A fixed number of nodes (a multiple of 4); the estimate is still checked.
    Fixed(usize),
}

impl Resolution {
    /// Adaptive with the default largest `N`.
    pub const AUTO: Resolution = Resolution::Auto { max: DEFAULT_MAX };
}

/// What a solve did: the method, the resolution and the estimated error.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverInfo {
    /// `"spectral"`, `"star"`, `"bie"` or `"bie-graded"`.
    pub method: &'static str,
    /// Boundary nodes of the accepted solve (Laurent coefficients of the data for spectral).
    pub n: usize,
    /// Estimated relative error of the mass matrix (max-norm, relative to its largest entry).
    pub estimate: f64,
    /// The tolerance it was held to.
    pub tol: f64,
    /// Strip half-width of the parametrisation (`None` without a rate).
    pub strip: Option<f64>,
    /// `(N, estimate)` of every solve made, in order.
    pub tried: Vec<(usize, f64)>,
}

/// The errors measured at one resolution: `e_half` (the solve on the even nodes against the full
/// one) and, without a rate, `e_quarter` (every fourth node).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measured {
    /// `max |M_N - M_{N/2}| / max |M_N|`.
    pub half: f64,
    /// `max |M_N - M_{N/4}| / max |M_N|`, when measured.
    pub quarter: Option<f64>,
    /// The smallest error reduction per doubling of `N` the measured rate may claim: 0 for
    /// smooth curves (geometric convergence), 1/16 on graded meshes, whose algebraic convergence
    /// is irregular enough that a lucky `N/2` level can fake a fast rate (the polygons measured
    /// all converged faster than `N^-4`, which is what 1/16 assumes).
    pub min_reduction: f64,
    /// Factor on the rate-based estimate: 1, or [`RESONANT_SAFETY`] for shapes with a wavenumber
    /// above [`RESONANT_WAVENUMBER`].
    pub safety: f64,
    /// The largest constant `C` of `e_half = C exp(-eta N)` that still counts as agreeing with
    /// the model: 100 for matrices, `100^(1 + order)` for shape derivatives of that order (each
    /// derivative brings a factor of the wavenumbers into the constant, not into the rate).
    pub constant: f64,
    /// The measurement's own rounding floor, when it is above [`floor`] (the flow's spectral
    /// derivative: `8 N eps`); 0 otherwise. An estimate at or below it cannot improve with `N`.
    pub rounding: f64,
}

/// Above this boundary wavenumber the error is uneven in `N` (resonances of the nodes with the
/// mode and its combinations with the others: `N` near `j (k +- 2)`).
pub const RESONANT_WAVENUMBER: usize = 6;
/// The rate-based estimate's factor there: over 10,040 (shape, N) checks of radial shapes (five
/// seeds of Mason–Burdick shapes, random shapes with 3 to 8 modes up to wavenumber 12, and shapes
/// dominated by one mode between 10 and 50), the true error exceeded the plain estimate by up to
/// 13 at resonant `N`, always for shapes with a mode above 6 (the Mason–Burdick shapes, modes up
/// to 3, never did); 30 leaves a margin of two.
pub const RESONANT_SAFETY: f64 = 30.0;

impl Measured {
    /// Only the `N/2` level.
    pub fn half(half: f64) -> Self {
        Measured {
            half,
            quarter: None,
            min_reduction: 0.0,
            safety: 1.0,
            constant: 100.0,
            rounding: 0.0,
        }
    }
}

/// Least error reduction per doubling assumed on graded meshes (fourth order).
pub const GRADED_REDUCTION: f64 = 1.0 / 16.0;

/// The rounding floor of an estimate at `n` nodes.
pub fn floor(n: usize) -> f64 {
    FLOOR.max(FLOOR_PER_NODE * n as f64)
}

/// The estimated relative error at `n` nodes from the measured errors (see the module docs).
pub fn estimate(m: Measured, n: usize, strip: Option<f64>) -> f64 {
    let nf = n as f64;
    let e = match (strip, m.quarter) {
        (Some(eta), q) if trusted(m, n, eta) => {
            // from N/2 over N/2 nodes; from N/4 (when it agrees with the model too) over 3N/4
            let from_half = 2.0 * m.half * (-0.75 * eta * nf).exp();
            let from_quarter = match q {
                Some(q) if q <= 1e-3 && q <= 100.0 * (-0.5 * eta * nf).exp() => {
                    2.0 * q * (-1.125 * eta * nf).exp()
                }
                _ => 0.0,
            };
            m.safety * from_half.max(from_quarter)
        }
        (None, Some(q)) if measured_rate(m.half, q) => m.half * (m.half / q).max(m.min_reduction),
        _ => m.half,
    };
    e.max(floor(n))
}

fn trusted(m: Measured, n: usize, eta: f64) -> bool {
    eta.is_finite() && m.half <= 1e-4 && m.half <= m.constant * (-eta * n as f64).exp()
        || eta == f64::INFINITY && m.half <= 1e-4
}

fn measured_rate(half: f64, quarter: f64) -> bool {
    quarter <= 1e-3 && half <= 0.1 * quarter
}

/// Rounds up to a multiple of 8 within `[lo, hi]` (`lo`, `hi` multiples of 8).
pub fn round8(n: f64, lo: usize, hi: usize) -> usize {
    let n = if n.is_finite() {
        n.clamp(0.0, 1e9)
    } else {
        1e9
    };
    let n = (n.ceil() as usize).div_ceil(8) * 8;
    n.max(lo).min(hi)
}

/// The first `N`: where the model `C exp(-1.75 eta N) = tol / 4` (or `n_min` without a rate);
/// `c` is the model's constant (1 for matrices, larger for their shape derivatives).
pub fn first(n_min: usize, strip: Option<f64>, tol: f64, c: f64, max: usize) -> usize {
    match strip {
        Some(eta) if eta.is_finite() && eta > 0.0 => {
            round8((4.0 * c / tol).ln() / (1.75 * eta), n_min, max)
        }
        _ => round8(n_min as f64, n_min, max),
    }
}

/// The next `N` after an estimate above the tolerance.
pub fn next(n: usize, m: Measured, strip: Option<f64>, tol: f64, max: usize) -> usize {
    let nf = n as f64;
    let grow = match (strip, m.quarter) {
        (Some(eta), _) if trusted(m, n, eta) && eta.is_finite() => {
            // e_half = C exp(-eta n); want 2 C exp(-1.75 eta N) <= tol / 4
            let c = m.half * (eta * nf).exp();
            ((8.0 * c / tol).ln() / (1.75 * eta)).max(1.25 * nf)
        }
        (None, Some(q)) if measured_rate(m.half, q) => {
            // a reduction r per n/4 nodes; the estimate at N is e_half r^((N - n)/(n/4)) r
            let r = (m.half / q).max(m.min_reduction);
            (nf + 0.25 * nf * ((tol / 4.0) / (m.half * r)).ln() / r.ln()).max(1.25 * nf)
        }
        _ => 2.0 * nf,
    };
    round8(grow, n + 8, max)
}

/// Runs `solve(N) -> (output, measured errors)` at the resolution the policy and the estimate
/// choose, starting from [`first`] with the model constant `c`. `margin()` describes how far the
/// shape is from the edge of its admissible set (for the error message).
pub fn adapt<O>(
    resolution: Resolution,
    tol: f64,
    n_min: usize,
    strip: Option<f64>,
    c: f64,
    method: &'static str,
    margin: impl Fn() -> String,
    mut solve: impl FnMut(usize) -> Result<(O, Measured)>,
) -> Result<(O, SolverInfo)> {
    let mut tried = Vec::new();
    let mut n = match resolution {
        Resolution::Fixed(n) => n,
        Resolution::Auto { max } => first(n_min.min(max), strip, tol, c, max),
    };
    loop {
        let (out, measured) = solve(n)?;
        let est = estimate(measured, n, strip);
        tried.push((n, est));
        if est <= tol {
            let info = SolverInfo {
                method,
                n,
                estimate: est,
                tol,
                strip,
                tried,
            };
            return Ok((out, info));
        }
        let list = tried
            .iter()
            .map(|(n, e)| format!("N={n}: {e:.1e}"))
            .collect::<Vec<_>>()
            .join(", ");
        match resolution {
            Resolution::Fixed(_) => {
                return Err(Error::Solver(format!(
                    "n_boundary={n} gives an estimated relative error {est:.1e} above \
                     solver_tol={tol:.1e} ({}); raise n_boundary, omit it (adaptive), or raise \
                     solver_tol",
                    margin()
                )))
            }
            // more nodes only raise the rounding floor
            _ if est <= floor(n).max(measured.rounding) => {
                return Err(Error::Solver(format!(
                    "solver_tol={tol:.1e} is below the rounding floor {est:.1e} of the \
                     {n}-node solve this shape needs ({}); use a larger solver_tol",
                    margin()
                )))
            }
            Resolution::Auto { max } if n >= max => {
                return Err(Error::Solver(format!(
                    "the exterior solve cannot reach solver_tol={tol:.1e} with at most {max} \
                     boundary nodes (estimated relative errors {list}); the shape is too close \
                     to the edge of its admissible set ({}); raise max_boundary or solver_tol",
                    margin()
                )))
            }
            Resolution::Auto { max } => n = next(n, measured, strip, tol, max),
        }
    }
}

/// Checks a user tolerance.
pub fn check_tol(tol: f64) -> Result<f64> {
    if tol.is_finite() && (MIN_TOL..1.0).contains(&tol) {
        Ok(tol)
    } else {
        Err(Error::Input(format!(
            "solver_tol={tol} must be in [{MIN_TOL:e}, 1) (relative error of the mass matrix)"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimate_uses_the_rate_only_when_the_measurement_agrees() {
        let half = Measured::half;
        // e_half consistent with the model at eta = 0.5, N = 20: exp(-10) = 4.5e-5
        let e = estimate(half(1e-9), 20, Some(0.5));
        assert!((e - 2e-9 * (-7.5f64).exp()).abs() < 1e-24, "{e}");
        // e_half far above the model: no extrapolation
        assert_eq!(estimate(half(1e-6), 40, Some(0.5)), 1e-6);
        assert_eq!(estimate(half(1e-6), 40, None), 1e-6);
        assert_eq!(estimate(half(0.0), 16, None), FLOOR);
        assert_eq!(estimate(half(0.0), 1000, None), 1.5e-13);
        // a measured rate: 1e-4 at N/4, 1e-8 at N/2 gives 1e-12
        let m = Measured {
            quarter: Some(1e-4),
            ..Measured::half(1e-8)
        };
        assert!((estimate(m, 64, None) - 1e-12).abs() < 1e-24);
        let graded = Measured {
            min_reduction: GRADED_REDUCTION,
            ..m
        };
        assert!((estimate(graded, 64, None) - 1e-8 / 16.0).abs() < 1e-22);
        let pre = Measured {
            quarter: Some(0.5),
            ..Measured::half(1e-8)
        };
        assert_eq!(estimate(pre, 64, None), 1e-8);
    }

    #[test]
    fn adapt_refines_until_the_estimate_meets_the_tolerance() {
        // a fake solver whose N/2 error is exp(-0.5 N) (eta = 0.5)
        let fake = |n: usize| Ok((n, Measured::half((-0.5 * n as f64).exp())));
        let (n, info) = adapt(
            Resolution::AUTO,
            1e-12,
            16,
            Some(0.5),
            1.0,
            "t",
            String::new,
            fake,
        )
        .unwrap();
        assert_eq!(n, info.n);
        assert!(info.estimate <= 1e-12 && n % 8 == 0);
        // without a rate the N/2 error itself must meet the tolerance: N >= 55.3
        let (n, _) = adapt(
            Resolution::AUTO,
            1e-12,
            16,
            None,
            1.0,
            "t",
            String::new,
            fake,
        )
        .unwrap();
        assert!(n >= 56 && (-0.5 * n as f64).exp() <= 1e-12, "{n}");
        // with a measured rate far fewer nodes: the quarter error is exp(-0.25 N)
        let three = |n: usize| {
            let m = Measured {
                quarter: Some((-0.25 * n as f64).exp()),
                ..Measured::half((-0.5 * n as f64).exp())
            };
            Ok((n, m))
        };
        let (n3, info) = adapt(
            Resolution::AUTO,
            1e-12,
            16,
            None,
            1.0,
            "t",
            String::new,
            three,
        )
        .unwrap();
        assert!(n3 < n && info.estimate <= 1e-12, "{n3} {info:?}");
        let bad = |n: usize| Ok((n, Measured::half(1e-3)));
        let e = adapt(
            Resolution::Fixed(16),
            1e-12,
            16,
            None,
            1.0,
            "t",
            || "m".into(),
            bad,
        )
        .unwrap_err();
        assert!(e.to_string().contains("n_boundary=16"), "{e}");
        let e = adapt(
            Resolution::AUTO,
            1e-12,
            16,
            None,
            1.0,
            "t",
            || "min F = 0.01".into(),
            bad,
        )
        .unwrap_err();
        assert!(e.to_string().contains("min F = 0.01"), "{e}");
    }

    #[test]
    fn a_measurement_at_its_own_rounding_floor_is_refused_as_such() {
        // a level whose error sits at its own floor 1e-12 cannot meet 1e-13 at any N
        let flat = |n: usize| {
            let m = Measured {
                rounding: 1e-12,
                ..Measured::half(1e-12)
            };
            Ok((n, m))
        };
        let e = adapt(
            Resolution::AUTO,
            1e-13,
            64,
            None,
            1.0,
            "t",
            String::new,
            flat,
        )
        .unwrap_err();
        assert!(e.to_string().contains("below the rounding floor"), "{e}");
    }
}
