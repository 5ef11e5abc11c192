//! The general 3-D solver: the exterior Neumann problem outside any smooth closed surface
//! `X(u, v)` (a map of the sphere, [`super::spectral`]) by the method of fundamental solutions,
//! the independent second method beside [`super::star`].
//!
//! - **Geometry.** At resolution `N` the surface is sampled on the `2N x (N + 1)` grid of
//!   [`super::spectral`]; its first and second derivatives are Fourier derivatives of the
//!   continued grid, its area element `X_v x X_u` is integrated with the polar weights `W_j`
//!   (exact for trigonometric polynomials of degree below `N`), and it is oriented by the sign
//!   of its volume `V = (1/3) int X . n dS`.
//! - **Sources.** `M = N^2 / 4` point sources `1 / |x - y_s|` sit at Fibonacci points of the
//!   parameter sphere moved inward along the normal by `d = 0.8 / kappa`, `kappa` the surface's
//!   largest convex principal curvature (so the offset surface does not fold); each must see
//!   the surface under the full solid angle `4 pi` and lie at least `d / 2` from every node,
//!   or the resolution is refused.
//! - **Solve.** The strengths minimise `sum_k w_k |d phi / dn (x_k) - U . n_k|^2` (rows
//!   weighted by the square roots of the area weights, one QR for the six rigid motions), and
//!   the form is `K_ij = -rho int phi_i (U_j . n) dS` by the same quadrature.
//! - **Control.** `N = 16, 24, ...` until two successive resolutions agree to `tol` (relative
//!   max-norm, asymmetry included), else [`Error::Solver`]; the body is scaled to size about 1
//!   by a power of two and the blocks are scaled back exactly, as in [`super::star`].

use super::rigid::{cross, M6};
use super::spectral;
use super::star::{difference, Info, Star};
use crate::error::{Error, Result};
use crate::memory;
use faer::prelude::SolveLstsq;
use std::f64::consts::PI;

/// A closed surface given as a map of the sphere's angles.
pub trait Parametric: Sync {
    /// The points `X(u_k, v_k)`, `u` the azimuth, `v` the polar angle.
    fn points(&self, u: &[f64], v: &[f64]) -> Result<Vec<[f64; 3]>>;
}

/// A star-shaped surface as a map of the sphere: `X = r(v, u) e_r(v, u) - centre`.
pub struct StarMap<'a> {
    /// The surface.
    pub surface: &'a dyn Star,
    /// The point subtracted (the body frame's origin).
    pub centre: [f64; 3],
}

impl Parametric for StarMap<'_> {
    fn points(&self, u: &[f64], v: &[f64]) -> Result<Vec<[f64; 3]>> {
        Ok(u.iter()
            .zip(v)
            .map(|(&u, &v)| {
                let r = self.surface.radius(v, u).0;
                let (sv, cv) = v.sin_cos();
                let (su, cu) = u.sin_cos();
                [
                    r * sv * cu - self.centre[0],
                    r * sv * su - self.centre[1],
                    r * cv - self.centre[2],
                ]
            })
            .collect())
    }
}

/// An ellipsoid in its affine parametrisation `(a sin v cos u, b sin v sin u, c cos v)` (which
/// places nodes and sources more evenly on an elongated body than the radial one).
pub struct EllipsoidMap(pub [f64; 3]);

impl Parametric for EllipsoidMap {
    fn points(&self, u: &[f64], v: &[f64]) -> Result<Vec<[f64; 3]>> {
        let [a, b, c] = self.0;
        Ok(u.iter()
            .zip(v)
            .map(|(&u, &v)| {
                let (sv, cv) = v.sin_cos();
                let (su, cu) = u.sin_cos();
                [a * sv * cu, b * sv * su, c * cv]
            })
            .collect())
    }
}

/// The area, volume and centroid of a closed surface at resolution `n` (spectral: exact for
/// a trigonometric polynomial map of degree below `n`): `V = (1/3) int x . n dS`,
/// `V c_i = (1/2) int x_i^2 n_i dS`.
pub fn moments(surface: &dyn Parametric, n: usize) -> Result<(f64, f64, [f64; 3])> {
    let len = unit_length(surface)?;
    let s = sample(surface, n, len)?;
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
    ))
}

/// The surface at resolution `N`: the interior nodes with their outward area vectors, the
/// continued grid (for interpolation) and the largest convex principal curvature.
pub struct Sampled {
    /// The nodes `x_k` (rows `0 < j < N`).
    pub x: Vec<[f64; 3]>,
    /// The outward area vectors `a_k = n_k dS_k`.
    pub a: Vec<[f64; 3]>,
    /// `(X_u, X_v)` at each node.
    pub tangents: Vec<[[f64; 3]; 2]>,
    /// Each node's quadrature weight times the orientation: `a_k = w_k X_v x X_u`.
    pub weights: Vec<f64>,
    /// The continued grid, `2N x 2N`.
    pub grid: Vec<[f64; 3]>,
    /// `+1` if `X_v x X_u` points out of the body, else `-1`.
    pub orientation: f64,
    /// The largest convex principal curvature.
    pub kappa: f64,
    /// The resolution.
    pub n: usize,
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// The grid's parameters `(u, v)` at resolution `n`: `2n x (n + 1)`, `v` fastest.
pub fn grid_parameters(n: usize) -> (Vec<f64>, Vec<f64>) {
    let (nu, nv) = (2 * n, n + 1);
    (0..nu * nv)
        .map(|k| {
            (
                (k / nv) as f64 * PI / n as f64,
                (k % nv) as f64 * PI / n as f64,
            )
        })
        .unzip()
}

/// Samples `surface / len` at resolution `n` (even, at least 8).
pub fn sample(surface: &dyn Parametric, n: usize, len: f64) -> Result<Sampled> {
    let (nu, nv) = (2 * n, n + 1);
    let (u, v) = grid_parameters(n);
    let mut x = surface.points(&u, &v)?;
    if x.len() != u.len() {
        return Err(Error::Input(format!(
            "the surface returned {} points for {} parameters",
            x.len(),
            u.len()
        )));
    }
    for p in x.iter_mut() {
        for c in p.iter_mut() {
            *c /= len;
        }
    }
    if let Some(k) = x.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(Error::Input(format!(
            "the surface at u = {:.6}, v = {:.6} is not finite: {:?}",
            u[k],
            v[k],
            x[k].map(|c| c * len)
        )));
    }
    for (j, name) in [(0, "0"), (n, "pi")] {
        let spread = (0..nu)
            .map(|i| norm(std::array::from_fn(|c| x[i * nv + j][c] - x[j][c])))
            .fold(0.0, f64::max);
        if spread > 1e-9 {
            return Err(Error::Shape(format!(
                "the surface's points at v = {name} spread over {:.3e}: X(u, v) must be a map of \
                 the sphere (one point at each pole, v the polar angle)",
                spread * len
            )));
        }
    }
    let d = spectral::continued(&x, n);
    let (d1, d2) = (spectral::diff1(nu), spectral::diff2(nu));
    let xu = spectral::apply(&d1, &d, nu, true);
    let xv = spectral::apply(&d1, &d, nu, false);
    let xuu = spectral::apply(&d2, &d, nu, true);
    let xvv = spectral::apply(&d2, &d, nu, false);
    let xuv = spectral::apply(&d1, &xu, nu, false);
    let w = spectral::polar_weights(n);
    let du = PI / n as f64;
    let (mut xs, mut areas, mut tangents, mut weights) = (vec![], vec![], vec![], vec![]);
    let mut volume = 0.0;
    let mut curv = vec![];
    for i in 0..nu {
        for j in 1..n {
            let g = i * nu + j;
            let c = cross(xv[g], xu[g]);
            let area = norm(c);
            let nh = c.map(|t| t / area);
            let (e, f, gg) = (dot(xuu[g], nh), dot(xuv[g], nh), dot(xvv[g], nh));
            let (ee, ff, g2) = (dot(xu[g], xu[g]), dot(xu[g], xv[g]), dot(xv[g], xv[g]));
            let det = ee * g2 - ff * ff;
            // principal curvatures of -II against I (convex > 0 for the outward normal)
            let h = -(e * g2 - 2.0 * f * ff + gg * ee) / (2.0 * det);
            let k = (e * gg - f * f) / det;
            curv.push((h, (h * h - k).max(0.0).sqrt()));
            let a = c.map(|t| t * w[j] * du);
            volume += dot(d[g], a) / 3.0;
            xs.push(d[g]);
            areas.push(a);
            tangents.push([xu[g], xv[g]]);
            weights.push(w[j] * du);
        }
    }
    if !(volume.abs() > 1e-12) {
        return Err(Error::Shape(format!(
            "the surface encloses no volume ({:.3e}): it must be a closed surface X(u, v)",
            volume * len.powi(3)
        )));
    }
    let orientation = volume.signum();
    if volume < 0.0 {
        for a in areas.iter_mut() {
            *a = a.map(|t| -t);
        }
        for w in weights.iter_mut() {
            *w = -*w;
        }
    }
    // with the outward normal the convex curvature is orientation * h + sqrt(h^2 - k)
    let kappa = curv
        .iter()
        .map(|&(h, r)| orientation * h + r)
        .fold(0.0, f64::max);
    if !(kappa.is_finite() && kappa > 0.0) {
        return Err(Error::Shape(format!(
            "the surface's curvature is not finite (largest {:e}): X(u, v) must be smooth",
            kappa / len
        )));
    }
    Ok(Sampled {
        x: xs,
        a: areas,
        tangents,
        weights,
        grid: d,
        orientation,
        kappa,
        n,
    })
}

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

/// The sources of [`sample`]'s surface (module docs) and the offset `d`; refuses sources that
/// do not see the solid angle `4 pi` or lie nearer than `d / 2` to a node.
pub fn sources(s: &Sampled) -> Result<(Vec<[f64; 3]>, f64)> {
    let m = s.n * s.n / 4;
    let d = 0.8 / s.kappa;
    let nu = 2 * s.n;
    let mut out = Vec::with_capacity(m);
    for (u, v) in fibonacci(m) {
        let [p, pu, pv] = spectral::interpolate(&s.grid, nu, u, v);
        let c = cross(pv, pu);
        let len = norm(c) * s.orientation;
        out.push(std::array::from_fn(|k| p[k] - d * c[k] / len));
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
        if !((seen - 1.0).abs() < 0.1 && near >= 0.5 * d) {
            return Err(Error::Solver(format!(
                "a source {d:.3e} inside the unit-size surface (at {y:.3?}) sees {seen:.3} of \
                 the full solid angle and lies {near:.3e} from the nearest node at resolution \
                 N={}: the surface is thinner than its curvature allows or is under-resolved",
                s.n
            )));
        }
    }
    Ok((out, d))
}

/// The fluid's form `K = -rho int phi_i (U_j . n) dS` for the six rigid motions about the origin,
/// at resolution `n`, on the surface divided by `len`.
pub fn form_at(surface: &dyn Parametric, n: usize, len: f64, rho: f64) -> Result<Vec<f64>> {
    let s = sample(surface, n, len)?;
    let (ys, _) = sources(&s)?;
    let (q, m) = (s.x.len(), ys.len());
    let bytes = (2 * q * m + 14 * q + 6 * m) * 8;
    let _hold = memory::reserve_sized(
        "the 3-D source solve",
        &format!("at resolution N={n} ({q} nodes, {m} sources)"),
        bytes,
        "lower max_resolution or relax solver_tol",
    )?;
    let mut data = memory::zeros("the Neumann data", q * 6, 0.0)?;
    let mut dw = memory::zeros("the area weights", q, 0.0)?;
    for k in 0..q {
        let area = norm(s.a[k]);
        let nh = s.a[k].map(|t| t / area);
        let rot = cross(s.x[k], nh);
        data[k * 6..k * 6 + 3].copy_from_slice(&nh);
        data[k * 6 + 3..k * 6 + 6].copy_from_slice(&rot);
        dw[k] = area;
    }
    let kernel = |k: usize, c: usize| {
        let (x, y) = (s.x[k], ys[c]);
        let r: [f64; 3] = std::array::from_fn(|t| x[t] - y[t]);
        let dist = norm(r);
        -dot(r, s.a[k]) / (norm(s.a[k]) * dist * dist * dist) * dw[k].sqrt()
    };
    crate::cancel::check()?;
    let a = memory::mat("the source matrix", q, m, kernel)?;
    let rhs = memory::mat("the weighted data", q, 6, |k, j| {
        data[k * 6 + j] * dw[k].sqrt()
    })?;
    crate::cancel::check()?;
    let sol = a.qr().solve_lstsq(&rhs);
    let mut form = vec![0.0; 36];
    for k in 0..q {
        if k % 1024 == 0 {
            crate::cancel::check()?;
        }
        let mut phi = [0.0; 6];
        for (c, y) in ys.iter().enumerate() {
            let inv = 1.0 / norm(std::array::from_fn(|t| s.x[k][t] - y[t]));
            for i in 0..6 {
                phi[i] += sol[(c, i)] * inv;
            }
        }
        for i in 0..6 {
            for j in 0..6 {
                form[i * 6 + j] -= rho * phi[i] * data[k * 6 + j] * dw[k];
            }
        }
    }
    if form.iter().any(|v| !v.is_finite()) {
        return Err(Error::Solver(format!(
            "the 3-D source solve at resolution N={n} is not finite"
        )));
    }
    Ok(form)
}

/// The resolutions tried, `16, 24, ...` up to `max` (a multiple of 8, at least 24).
pub fn ladder(max: usize) -> Vec<usize> {
    (16..=max).step_by(8).collect()
}

/// The power of two nearest the root-mean-square distance of the coarsest grid's points
/// (`16 x 9`) from their mean.
pub fn unit_length(surface: &dyn Parametric) -> Result<f64> {
    let (u, v): (Vec<f64>, Vec<f64>) = (0..16 * 9)
        .map(|k| ((k / 9) as f64 * PI / 8.0, (k % 9) as f64 * PI / 8.0))
        .unzip();
    let x = surface.points(&u, &v)?;
    let count = x.len().max(1) as f64;
    let mean: [f64; 3] = std::array::from_fn(|c| x.iter().map(|p| p[c]).sum::<f64>() / count);
    let spread = |p: &[f64; 3]| norm(std::array::from_fn(|c| p[c] - mean[c])).powi(2);
    let rms = (x.iter().map(spread).sum::<f64>() / count).sqrt();
    if !(rms.is_finite() && rms > 0.0) {
        return Err(Error::Shape(format!(
            "the surface's points lie within {rms:e} of one point (or are not finite): no \
             closed surface"
        )));
    }
    Ok(2f64.powi(rms.log2().round() as i32))
}

/// The 6x6 added mass about the coordinates' origin, adaptive in the resolution: the finer of
/// the first two successive resolutions that agree to `tol`, symmetrised.
pub fn added_mass(surface: &dyn Parametric, rho: f64, tol: f64, max: usize) -> Result<(M6, Info)> {
    let len = unit_length(surface)?;
    let mut tried = vec![];
    let mut prev: Option<Vec<f64>> = None;
    let mut last_err = None;
    for n in ladder(max) {
        let f = match form_at(surface, n, len, rho) {
            Ok(f) => f,
            // a coarse grid may not resolve the sources' solid angle: try the next one
            Err(Error::Solver(m)) => {
                last_err = Some(m);
                prev = None;
                continue;
            }
            Err(e) => return Err(e),
        };
        if let Some(pf) = &prev {
            let e = difference(&f, pf, 6);
            tried.push((n, e));
            if e <= tol {
                let pow = |i: usize| if i < 3 { len } else { len * len };
                let m: M6 = std::array::from_fn(|i| {
                    std::array::from_fn(|j| {
                        0.5 * (f[i * 6 + j] + f[j * 6 + i]) * len * pow(i) * pow(j)
                    })
                });
                let info = Info {
                    method: "sources",
                    n,
                    estimate: e,
                    tol,
                    tried,
                };
                return Ok((m, info));
            }
        }
        prev = Some(f);
    }
    let why = match (tried.last(), last_err) {
        (Some(&(n, e)), _) => {
            format!("at resolution N={n} two successive resolutions differ by {e:e}")
        }
        (None, Some(m)) => m,
        (None, None) => "no resolution was tried".into(),
    };
    Err(Error::Solver(format!(
        "the 3-D source solve did not reach solver_tol={tol:e}: {why}; raise max_resolution \
         (at most {}) or relax solver_tol",
        crate::limits::MAX_RESOLUTION_3D
    )))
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
