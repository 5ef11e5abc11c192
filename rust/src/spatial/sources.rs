//! The general 3-D solver: the exterior Neumann problem outside any smooth closed surface
//! `X(u, v)` (a map of the sphere, [`super::sampled`]) by the method of fundamental solutions,
//! the independent second method beside [`super::star`].
//!
//! - **Geometry** ([`super::sampled`]): the `2N x (N + 1)` grid of the double Fourier sphere,
//!   Fourier derivatives, the polar weights, the orientation from the sign of the volume.
//! - **Sources.** `M = N^2 / 4` point sources `1 / |x - y_s|` sit at Fibonacci points of the
//!   parameter sphere moved inward along the normal by `d = 0.8 / kappa`, `kappa` the surface's
//!   largest convex principal curvature (so the offset surface does not fold locally); each
//!   must see the surface under the solid angle `4 pi` and lie at least `d / 2` from every
//!   node, or the resolution is skipped as unresolved. Sources numerically dependent (the
//!   smallest diagonal of `R` below `1e-11` of the largest: deep sources in a round body) are
//!   thinned by thirds.
//! - **Solve.** The strengths minimise `sum_k w_k |d phi / dn (x_k) - U . n_k|^2` (rows
//!   weighted by the square roots of the area weights, one QR for the six rigid motions), and
//!   the form is `K_ij = -rho int phi_i (U_j . n) dS` by the same quadrature.
//! - **Control** ([`adapt`]). `N = 16, 24, ...` until the larger of the difference between two
//!   successive resolutions (relative max-norm, asymmetry included) and the map's Fourier tail
//!   is at most `tol`, else [`Error::Solver`]; the body is scaled to size about 1 by a power of
//!   two and the blocks are scaled back exactly, as in [`super::star`].

use super::rigid::{cross, dot, norm, M6};
pub use super::sampled::{
    grid_parameters, sample, unit_length, EllipsoidMap, Parametric, Sampled, StarMap,
};
use super::spectral;
use super::star::{difference, Info};
use crate::error::{Error, Result};
use crate::memory;
use faer::prelude::SolveLstsq;
use std::f64::consts::PI;

/// The `m` Fibonacci points of the parameter sphere `(u, v)`.
pub fn fibonacci(m: usize) -> Vec<(f64, f64)> {
    let golden = PI * (1.0 + 5f64.sqrt());
    (0..m)
        .map(|i| {
            let t = i as f64 + 0.5;
            (
                (golden * t).rem_euclid(2.0 * PI),
                (1.0 - 2.0 * t / m as f64).acos(),
            )
        })
        .collect()
}

/// What one resolution gave: its result, or why it cannot be judged yet (a source the grid
/// does not yet resolve, or a fold); the ladder goes on to the next resolution.
pub enum Rung<T> {
    /// The result.
    Done(T),
    /// Why not.
    Unresolved(String),
    /// The map folds at this resolution (a fold, or an edge sharper than the grid): where.
    Folded(String),
}

impl<T> Rung<T> {
    /// The result, or the rung that is not done as a rung of another type.
    pub fn done<U>(self) -> std::result::Result<T, Rung<U>> {
        match self {
            Rung::Done(x) => Ok(x),
            Rung::Unresolved(w) => Err(Rung::Unresolved(w)),
            Rung::Folded(w) => Err(Rung::Folded(w)),
        }
    }
}

/// `m` sources of [`sample`]'s surface (module docs) and the offset `d`, each seeing the
/// surface under the solid angle `4 pi` (within 10 %) from at least `d / 2` away; a source
/// seeing `k != 1` full angles is a map that covers the surface `k` times ([`Error::Shape`]).
pub fn sources(s: &Sampled, m: usize, len: f64) -> Result<Rung<(Vec<[f64; 3]>, f64)>> {
    let d = 0.8 / s.kappa;
    let nu = 2 * s.n;
    let mut out = Vec::with_capacity(m);
    for (u, v) in fibonacci(m) {
        let [p, pu, pv] = spectral::interpolate(&s.grid, nu, u, v);
        let c = cross(pv, pu);
        let l = norm(c) * s.orientation;
        out.push(std::array::from_fn(|k| p[k] - d * c[k] / l));
    }
    for y in &out {
        crate::cancel::check()?;
        let mut omega = 0.0;
        let mut near = f64::INFINITY;
        for (x, a) in s.x.iter().zip(&s.a) {
            let r: [f64; 3] = std::array::from_fn(|k| x[k] - y[k]);
            let dist = norm(r);
            near = near.min(dist);
            omega += dot(r, *a) / (dist * dist * dist);
        }
        let seen = omega / (4.0 * PI);
        let k = seen.round();
        if (seen - k).abs() < 0.1 && k != 1.0 && k != 0.0 && near >= 0.5 * d {
            return Err(Error::Shape(format!(
                "X(u, v) covers the body {k} times (a point inside sees {seen:.3} full solid \
                 angles): it must be a one-to-one map of the sphere"
            )));
        }
        if !((seen - 1.0).abs() < 0.1 && near >= 0.5 * d) {
            return Ok(Rung::Unresolved(format!(
                "at resolution N={} a source {:.3e} inside the surface (at {:.3?}) sees {seen:.3} \
                 of the full solid angle (1 +- 0.1 needed) and lies {:.3e} from the nearest node \
                 (at least {:.3e} needed): the surface is thinner or more sharply curved than the \
                 grid resolves",
                s.n,
                d * len,
                y.map(|c| c * len),
                near * len,
                0.5 * d * len
            )));
        }
    }
    Ok(Rung::Done((out, d)))
}

/// The fitted sources at one resolution: the weighted least-squares system `A q = b` (rows
/// `sqrt(alpha_k)`), its QR and solution.
pub struct Fit {
    /// The sources.
    pub ys: Vec<[f64; 3]>,
    /// The matrix.
    pub a: faer::Mat<f64>,
    /// Its QR.
    pub qr: faer::linalg::solvers::Qr<f64>,
    /// The data `(a, x x a) / sqrt(alpha)`.
    pub b: faer::Mat<f64>,
    /// The strengths.
    pub sol: faer::Mat<f64>,
    /// The memory reserved for the fit and the caller's `extra` matrices.
    pub hold: memory::Reservation,
}

/// The smallest ratio of `R`'s diagonal entries the fit accepts before it drops sources.
const RANK_RATIO: f64 = 1e-11;

/// Fits `N^2 / 4` sources, or fewer (by thirds, at most four times) while `R`'s diagonal shows
/// them numerically dependent (deep sources in a round body); `extra` further `q x m` matrices
/// are reserved for the caller.
pub fn fit(s: &Sampled, len: f64, extra: usize) -> Result<Rung<Fit>> {
    if let Some(why) = &s.fold {
        return Ok(Rung::Folded(why.clone()));
    }
    let q = s.x.len();
    let alpha: Vec<f64> = s.a.iter().map(|a| norm(*a)).collect();
    let mut m = s.n * s.n / 4;
    let mut ratio = 0.0;
    for _ in 0..4 {
        let ys = match sources(s, m, len)?.done() {
            Ok((ys, _)) => ys,
            Err(rung) => return Ok(rung),
        };
        let bytes = ((2 + extra) * q * m + 16 * q + 6 * m) * 8;
        let hold = memory::reserve_sized(
            "the 3-D source solve",
            &format!("at resolution N={} ({q} nodes, {m} sources)", s.n),
            bytes,
            "lower max_resolution or relax solver_tol",
        )?;
        let a = memory::mat("the source matrix", q, m, |k, c| {
            let r: [f64; 3] = std::array::from_fn(|t| s.x[k][t] - ys[c][t]);
            let dist = norm(r);
            -dot(r, s.a[k]) / (alpha[k].sqrt() * dist * dist * dist)
        })?;
        let b = memory::mat("the weighted data", q, 6, |k, j| {
            let r = cross(s.x[k], s.a[k]);
            [s.a[k][0], s.a[k][1], s.a[k][2], r[0], r[1], r[2]][j] / alpha[k].sqrt()
        })?;
        crate::cancel::check()?;
        let qr = a.qr();
        let r = qr.thin_R();
        let diag: Vec<f64> = (0..m.min(q)).map(|i| r[(i, i)].abs()).collect();
        let (lo, hi) = diag
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(l, h), &v| (l.min(v), h.max(v)));
        ratio = lo / hi;
        if ratio.is_finite() && ratio >= RANK_RATIO {
            let sol = qr.solve_lstsq(&b);
            if sol
                .col_iter()
                .flat_map(|c| c.iter().copied().collect::<Vec<_>>())
                .all(f64::is_finite)
            {
                return Ok(Rung::Done(Fit {
                    ys,
                    a,
                    qr,
                    b,
                    sol,
                    hold,
                }));
            }
        }
        m = m * 2 / 3;
    }
    Err(Error::Solver(format!(
        "the 3-D source solve at resolution N={} stays numerically rank-deficient with {m} \
         sources (smallest over largest diagonal of R {ratio:.1e}, at least {RANK_RATIO:e} \
         needed)",
        s.n
    )))
}

/// The fluid's form `K = -rho int phi_i (U_j . n) dS` for the six rigid motions about the
/// origin at resolution `n`, on the surface divided by `len`, and the map's Fourier tail.
pub fn form_at(
    surface: &dyn Parametric,
    n: usize,
    len: f64,
    rho: f64,
) -> Result<Rung<(Vec<f64>, f64)>> {
    let s = sample(surface, n, len)?;
    let f = match fit(&s, len, 0)?.done() {
        Ok(f) => f,
        Err(rung) => return Ok(rung),
    };
    let mut form = vec![0.0; 36];
    for k in 0..s.x.len() {
        if k % 1024 == 0 {
            crate::cancel::check()?;
        }
        let mut phi = [0.0; 6];
        for (c, y) in f.ys.iter().enumerate() {
            let inv = 1.0 / norm(std::array::from_fn(|t| s.x[k][t] - y[t]));
            for i in 0..6 {
                phi[i] += f.sol[(c, i)] * inv;
            }
        }
        let r = cross(s.x[k], s.a[k]);
        let g = [s.a[k][0], s.a[k][1], s.a[k][2], r[0], r[1], r[2]];
        for i in 0..6 {
            for j in 0..6 {
                form[i * 6 + j] -= rho * phi[i] * g[j];
            }
        }
    }
    if form.iter().any(|v| !v.is_finite()) {
        return Err(Error::Solver(format!(
            "the 3-D source solve at resolution N={n} is not finite"
        )));
    }
    Ok(Rung::Done((form, s.tail)))
}

/// The resolutions tried, `16, 24, ...` up to `max` (a multiple of 8, at least 24).
pub fn ladder(max: usize) -> Vec<usize> {
    (16..=max).step_by(8).collect()
}

/// The adaptive driver of the matrix and of its derivatives: `at(n)` at each resolution of the
/// ladder (with the map's Fourier tail) until the estimate, the larger of `compare(new, old)`
/// and the tail, is at most `tol`; else [`Error::Solver`] naming the last resolution's outcome.
pub fn adapt<T>(
    what: &str,
    max: usize,
    tol: f64,
    mut at: impl FnMut(usize) -> Result<Rung<(T, f64)>>,
    compare: impl Fn(&T, &T) -> f64,
) -> Result<(T, Info)> {
    let mut tried = vec![];
    let mut prev: Option<T> = None;
    let mut last = "no resolution was tried".to_string();
    let mut folded = false;
    for n in ladder(max) {
        let (f, tail) = match at(n)? {
            Rung::Done(x) => x,
            Rung::Unresolved(why) => {
                (last, folded) = (why, false);
                prev = None;
                continue;
            }
            Rung::Folded(why) => {
                (last, folded) = (why, true);
                prev = None;
                continue;
            }
        };
        folded = false;
        if let Some(pf) = &prev {
            let e = compare(&f, pf).max(tail);
            tried.push((n, e));
            last = format!(
                "at resolution N={n} two successive resolutions differ by {:.3e} and the map's \
                 Fourier tail is {tail:.3e}",
                compare(&f, pf)
            );
            if e <= tol {
                let info = Info {
                    method: "sources",
                    n,
                    estimate: e,
                    tol,
                    tried,
                };
                return Ok((f, info));
            }
        }
        prev = Some(f);
    }
    if folded {
        return Err(Error::Shape(last));
    }
    let cap = crate::limits::MAX_RESOLUTION_3D;
    let advice = if max < cap {
        format!("raise max_resolution (at most {cap}) or relax solver_tol")
    } else {
        "relax solver_tol: the body is beyond this solver at its largest resolution (too thin, \
         too sharply curved, or X(u, v) not smooth as a function on the sphere)"
            .to_string()
    };
    Err(Error::Solver(format!(
        "{what} did not reach solver_tol={tol:e} by max_resolution={max}: {last}; {advice}"
    )))
}

/// The 6x6 added mass about the coordinates' origin, adaptive in the resolution ([`adapt`]):
/// the finer of the accepted pair, symmetrised and scaled back.
pub fn added_mass(surface: &dyn Parametric, rho: f64, tol: f64, max: usize) -> Result<(M6, Info)> {
    let len = unit_length(surface)?;
    let (f, info) = adapt(
        "the 3-D source solve",
        max,
        tol,
        |n| form_at(surface, n, len, rho),
        |a, b| difference(a, b, 6),
    )?;
    let pow = |i: usize| if i < 3 { len } else { len * len };
    let m: M6 = std::array::from_fn(|i| {
        std::array::from_fn(|j| 0.5 * (f[i * 6 + j] + f[j * 6 + i]) * len * pow(i) * pow(j))
    });
    Ok((m, info))
}

/// `(area, volume, centroid, the map's Fourier tail, where it folds)`.
pub type Moments = (f64, f64, [f64; 3], f64, Option<String>);

/// The area, volume and centroid of a closed surface at resolution `n` by the polar weights
/// (spectrally accurate for a smooth map), and the map's Fourier tail; refuses a map that
/// covers the body more than once (checked by sixteen interior points' solid angles) and says
/// where it folds.
pub fn moments(surface: &dyn Parametric, n: usize) -> Result<Moments> {
    let len = unit_length(surface)?;
    let s = sample(surface, n, len)?;
    sources(&s, 16, len)?;
    let mut area = 0.0;
    let mut volume = 0.0;
    let mut first = [0.0; 3];
    for (x, a) in s.x.iter().zip(&s.a) {
        area += norm(*a);
        volume += dot(*x, *a) / 3.0;
        for c in 0..3 {
            first[c] += 0.5 * x[c] * x[c] * a[c];
        }
    }
    Ok((
        area * len * len,
        volume * len.powi(3),
        first.map(|f| f / volume * len),
        s.tail,
        s.fold,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::ellipsoid::added_mass as lamb;
    use crate::spatial::surface::EllipsoidSurface;

    /// A parametrisation the solver has not seen: the ellipsoid's own, `(a sin v cos u, ...)`,
    /// reversed in orientation and shifted off the origin.
    struct Shifted([f64; 3], [f64; 3]);

    impl Parametric for Shifted {
        fn points(&self, u: &[f64], v: &[f64]) -> Result<Vec<[f64; 3]>> {
            let [a, b, c] = self.0;
            Ok(u.iter()
                .zip(v)
                .map(|(&u, &v)| {
                    [
                        a * v.sin() * (-u).cos() + self.1[0],
                        b * v.sin() * (-u).sin() + self.1[1],
                        c * v.cos() + self.1[2],
                    ]
                })
                .collect())
        }
    }

    #[test]
    fn a_triaxial_ellipsoid_matches_carlson_through_both_parametrisations() {
        let axes = [1.5, 1.2, 1.0];
        let exact = lamb(axes, 1.0);
        let surface = EllipsoidSurface { axes };
        let map = StarMap {
            surface: &surface,
            centre: [0.0; 3],
        };
        let (m, info) = added_mass(&map, 1.0, 1e-6, 48).unwrap();
        assert_eq!(info.method, "sources");
        for i in 0..6 {
            assert!((m[i][i] - exact[i]).abs() < 1e-6 * exact[0], "{i}: {m:?}");
        }
        // shifted by c: the translation block is unchanged, the rotation block about the
        // origin gains the coupling c x (the parallel-axis law of the added mass)
        let (ms, _) = added_mass(&Shifted(axes, [0.0; 3]), 1.0, 1e-6, 48).unwrap();
        for i in 0..6 {
            for j in 0..6 {
                assert!((ms[i][j] - m[i][j]).abs() < 1e-6 * exact[0], "{i} {j}");
            }
        }
    }

    #[test]
    fn a_surface_that_is_not_a_map_of_the_sphere_is_refused() {
        struct Torus;
        impl Parametric for Torus {
            fn points(&self, u: &[f64], v: &[f64]) -> Result<Vec<[f64; 3]>> {
                Ok(u.iter()
                    .zip(v)
                    .map(|(&u, &v)| {
                        let r = 2.0 + (2.0 * v).cos();
                        [r * u.cos(), r * u.sin(), (2.0 * v).sin()]
                    })
                    .collect())
            }
        }
        let e = added_mass(&Torus, 1.0, 1e-6, 24).unwrap_err();
        assert!(e.to_string().contains("map of the sphere"), "{e}");
    }
}
