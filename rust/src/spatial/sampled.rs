//! A closed surface `X(u, v)` given as a map of the sphere (`u` the azimuth, `v` the polar
//! angle), sampled on the double Fourier sphere ([`super::spectral`]): nodes, outward area
//! vectors, curvature, moments, and the checks that the map is one smooth cover of a surface.

use super::rigid::{cross, dot, norm};
use super::spectral;
use super::star::Star;
use crate::error::{Error, Result};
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
    /// The continued grid's Fourier tail ([`spectral::tail`]): how well `N` resolves the map.
    pub tail: f64,
    /// Where the map folds (or turns faster than the grid resolves), if it does.
    pub fold: Option<String>,
    /// The resolution.
    pub n: usize,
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

/// Refuses a map that is singular off the poles (`X_u`, `X_v` parallel); says where it folds
/// (the outward normals of two neighbouring nodes point apart: a fold, or at a coarse `N` an
/// edge sharper than the grid).
fn check_cover(
    areas: &[[f64; 3]],
    tangents: &[[[f64; 3]; 2]],
    n: usize,
    len: f64,
) -> Result<Option<String>> {
    let rows = n - 1;
    let at = |k: usize| {
        (
            (k / rows) as f64 * PI / n as f64,
            (k % rows + 1) as f64 * PI / n as f64,
        )
    };
    let unit = |a: [f64; 3]| a.map(|c| c / norm(a));
    for (k, (a, [xu, xv])) in areas.iter().zip(tangents).enumerate() {
        let sine = norm(cross(*xv, *xu)) / (norm(*xu) * norm(*xv));
        if !(sine > 1e-8) {
            let (u, v) = at(k);
            return Err(Error::Shape(format!(
                "X_u and X_v are parallel at u = {u:.4}, v = {v:.4} (sine of their angle \
                 {sine:.1e}, at least 1e-8 needed): X(u, v) must be a regular map of the sphere \
                 off its poles"
            )));
        }
        let right = (k + rows) % areas.len();
        let mut next = vec![right];
        if k % rows + 1 < rows {
            next.push(k + 1);
        }
        for m in next {
            if dot(unit(*a), unit(areas[m])) < 0.0 {
                let (u, v) = at(k);
                return Ok(Some(format!(
                    "X(u, v) folds at u = {u:.4}, v = {v:.4} at resolution N={n}: the outward \
                     normals of neighbouring nodes point apart (grid spacing {:.3e}); it must be \
                     a one-to-one map of the sphere, resolved by the grid",
                    norm(*xu).max(norm(*xv)) * PI / n as f64 * len
                )));
            }
        }
    }
    Ok(None)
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
                "the surface's points at v = {name} spread over {:.3e} (at most 1e-9 of its size \
                 {len:e}): X(u, v) must be a map of the sphere (one point at each pole, v the \
                 polar angle)",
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
            "the surface encloses no volume ({:.3e}, at least 1e-12 of its size cubed needed): \
             it must be a closed surface X(u, v)",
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
    let fold = check_cover(&areas, &tangents, n, len)?;
    let tail = spectral::tail(&d, nu);
    Ok(Sampled {
        x: xs,
        a: areas,
        tangents,
        weights,
        grid: d,
        orientation,
        kappa,
        tail,
        fold,
        n,
    })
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
    let (lo, hi) = super::ellipsoid::AXIS_RANGE;
    if !(lo..=hi).contains(&rms) {
        return Err(Error::Shape(format!(
            "the surface's size (root-mean-square radius {rms:.3e}) must be in [{lo:e}, {hi:e}] \
             (the rotational added mass grows as the fifth power of the size)"
        )));
    }
    Ok(2f64.powi(rms.log2().round() as i32))
}
