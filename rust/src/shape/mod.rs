//! Shape families: parameters `s` to the body's boundary in the body frame, and admissibility.
//!
//! Three families share one interface ([`Shape`]): the paper's conformal family
//! ([`conformal`]), the Mason–Burdick radial family ([`radial`]) and static sampled curves
//! ([`curve`]). Each gives, at `N` equispaced values of its boundary parameter `t`, the boundary
//! point, its first two `t`-derivatives and the boundary velocity for a unit rate of each shape
//! parameter ([`BoundarySamples`]) — all a boundary-integral solver needs.

pub mod chain;
pub mod chain_series;
pub mod conformal;
pub mod curve;
pub mod inverse;
pub mod piecewise;
pub mod radial;

use crate::error::Result;
use crate::scalar::Cx;
use std::f64::consts::PI;

pub use conformal::Conformal;
pub use curve::Curve;
pub use radial::Radial;

/// A shape family of any kind.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// `phi(z) = z + sum c_k z^-k` (eqs. (3.4), external_conformal_map, deformation).
    Conformal(Conformal),
    /// `r = 1 + eps sum s_j f_j(sigma)`, recentred at the centre of mass (eq. (3.48),
    /// real_deformation).
    Radial(Radial),
    /// A fixed closed curve, no shape parameters.
    Curve(Curve),
}

/// Boundary data at `N` equispaced parameter values `t_j = 2 pi j / N`, counter-clockwise,
/// over any scalar (dual numbers carry shape derivatives).
#[derive(Clone, Debug)]
pub struct BoundarySamples<T = f64> {
    /// Boundary points `x(t_j)` in the body frame.
    pub x: Vec<Cx<T>>,
    /// `dx/dt`.
    pub dx: Vec<Cx<T>>,
    /// `d^2x/dt^2`.
    pub ddx: Vec<Cx<T>>,
    /// `shape_velocity[q][j]`: velocity of `x(t_j)` for a unit rate of shape parameter `q`.
    pub shape_velocity: Vec<Vec<Cx<T>>>,
    /// For curves with corners: each node's nearer corner and its offset from it, so that the
    /// difference of two nodes near the same corner is computed without cancellation.
    pub anchors: Option<Vec<(u32, Cx<T>)>>,
}

impl<T: crate::scalar::Scalar> BoundarySamples<T> {
    /// `x_i - x_j`, from the anchors when both nodes hang on the same corner.
    #[inline]
    pub fn diff(&self, i: usize, j: usize) -> Cx<T> {
        if let Some(a) = &self.anchors {
            if a[i].0 == a[j].0 {
                return a[i].1 - a[j].1;
            }
        }
        self.x[i] - self.x[j]
    }
}

impl<T> BoundarySamples<T> {
    /// Number of samples `N`.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

impl BoundarySamples<f64> {
    /// Enclosed area `(1/2i) \oint conj(x) dx` by the trapezoid rule (spectral for smooth curves).
    pub fn area(&self) -> f64 {
        let w = 2.0 * PI / self.len() as f64;
        0.5 * w
            * self
                .x
                .iter()
                .zip(&self.dx)
                .map(|(x, d)| (x.conj() * *d).im)
                .sum::<f64>()
    }

    /// Area centroid `(1/A) \int x dA = (1/(2iA)) \oint |x|^2 dx`.
    pub fn centroid(&self) -> Cx<f64> {
        let w = 2.0 * PI / self.len() as f64;
        let mut acc = Cx::zero();
        for (x, d) in self.x.iter().zip(&self.dx) {
            acc += d.scale(x.norm_sqr());
        }
        // (1 / 2i) acc = -i acc / 2
        let v = acc.scale(w / (2.0 * self.area()));
        Cx::new(v.im, -v.re)
    }
}

impl Shape {
    /// Number of real shape parameters.
    pub fn n_params(&self) -> usize {
        match self {
            Shape::Conformal(f) => f.n_params(),
            Shape::Radial(f) => f.n_params(),
            Shape::Curve(_) => 0,
        }
    }

    /// Checks that `s` has the right length, is finite and admissible.
    pub fn validate(&self, s: &[f64]) -> Result<()> {
        match self {
            Shape::Conformal(f) => f.validate(s),
            Shape::Radial(f) => f.validate(s),
            Shape::Curve(f) => f.validate(s),
        }
    }

    /// Boundary data at `n` equispaced parameter values (the shape must be valid).
    pub fn samples(&self, s: &[f64], n: usize) -> BoundarySamples {
        match self {
            Shape::Conformal(f) => {
                let mut out = empty_samples(n, f.n_params());
                for j in 0..n {
                    let t = 2.0 * PI * j as f64 / n as f64;
                    let [x, dx, ddx] = f.boundary_point(s, t);
                    out.x[j] = x;
                    out.dx[j] = dx;
                    out.ddx[j] = ddx;
                    for (q, v) in f.shape_velocities(s, t).into_iter().enumerate() {
                        out.shape_velocity[q][j] = v;
                    }
                }
                out
            }
            Shape::Radial(f) => f.samples(s, n),
            Shape::Curve(f) => f.samples(n),
        }
    }

    /// A sample count at which the trapezoid rule integrates the body's polynomial boundary
    /// integrals (area, centroid) exactly, or is converged for a sampled curve.
    pub fn exact_quadrature_size(&self) -> usize {
        match self {
            Shape::Conformal(f) => 4 * (f.m + 1) + 16,
            Shape::Radial(f) => 4 * (f.max_wavenumber() + 1) + 16,
            // 2048 graded nodes for corners: `f.len()` (the vertices) gave a polygon's area
            // from four nodes (1.64 for the square of area 4)
            Shape::Curve(f) => f.quadrature_size(),
        }
    }

    /// Area of the body.
    pub fn area(&self, s: &[f64]) -> Result<f64> {
        self.validate(s)?;
        Ok(match self {
            Shape::Conformal(f) => f.area(s),
            Shape::Curve(c) => c.area(),
            _ => self.samples(s, self.exact_quadrature_size()).area(),
        })
    }

    /// Area centroid. For the radial family and for curves this is the centre of the region in
    /// the coordinates the family is defined in (the offset the body frame removes); for the
    /// conformal family it is the area centroid of `chi(D)`, which differs from the centre of
    /// mass (at the origin) because `chi` does not preserve area.
    pub fn centroid(&self, s: &[f64]) -> Result<Cx<f64>> {
        self.validate(s)?;
        Ok(match self {
            Shape::Conformal(_) => self.samples(s, self.exact_quadrature_size()).centroid(),
            Shape::Radial(f) => f.center_of_mass(s).0,
            Shape::Curve(f) => f.centroid(),
        })
    }
}

fn empty_samples(n: usize, n_params: usize) -> BoundarySamples {
    BoundarySamples {
        x: vec![Cx::zero(); n],
        dx: vec![Cx::zero(); n],
        ddx: vec![Cx::zero(); n],
        shape_velocity: vec![vec![Cx::zero(); n]; n_params],
        anchors: None,
    }
}

/// Number of equispaced samples used to locate the extrema of a trigonometric polynomial of
/// the given degree.
pub fn extremum_samples(degree: usize) -> usize {
    16 * (degree + 1)
}

/// Minimum over `[0, 2 pi)` of a trigonometric polynomial `f` of the given degree, from its
/// values at `extremum_samples(degree)` equispaced points (`samples[j] = f(2 pi j / n)`).
///
/// Between samples a trigonometric polynomial of degree `D` with spacing `h` dips at most
/// `|f''| h^2 / 8 <= D^2 |f - c| h^2 / 8 < 0.02 (max f - min f)` below the nearest sample
/// (Bernstein's inequality, any constant `c`), so the local minima of the samples within
/// `0.04 (max - min)` of the best — at most four of them, best first — are refined by safeguarded
/// parabolic interpolation.
pub fn minimize_trig(samples: &[f64], f: impl Fn(f64) -> f64) -> f64 {
    let n = samples.len();
    let h = 2.0 * PI / n as f64;
    let best = samples.iter().cloned().fold(f64::INFINITY, f64::min);
    let worst = samples.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let threshold = best + 0.04 * (worst - best);
    let mut candidates: Vec<(f64, usize)> = (0..n)
        .filter(|&j| {
            let v = samples[j];
            v <= threshold && v <= samples[(j + n - 1) % n] && v < samples[(j + 1) % n]
        })
        .map(|j| (samples[j], j))
        .collect();
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut result = best;
    for &(_, j) in candidates.iter().take(4) {
        let x = [j as f64 * h - h, j as f64 * h, j as f64 * h + h];
        let y = [samples[(j + n - 1) % n], samples[j], samples[(j + 1) % n]];
        result = result.min(parabolic_min(&f, x, y));
    }
    result
}

/// Refines a bracketed minimum `y[1] <= y[0], y[2]` by successive parabolic interpolation.
fn parabolic_min(f: &impl Fn(f64) -> f64, mut x: [f64; 3], mut y: [f64; 3]) -> f64 {
    for _ in 0..12 {
        let (d1, d2) = (x[1] - x[0], x[1] - x[2]);
        let (e1, e2) = (y[1] - y[2], y[1] - y[0]);
        let den = d1 * e1 - d2 * e2;
        if den == 0.0 {
            break;
        }
        let v = x[1] - 0.5 * (d1 * d1 * e1 - d2 * d2 * e2) / den;
        if !(v > x[0] && v < x[2]) || (v - x[1]).abs() < 1e-12 {
            break;
        }
        let fv = f(v);
        if fv < y[1] {
            // the new best point; keep the bracket around it
            if v < x[1] {
                (x[2], y[2]) = (x[1], y[1]);
            } else {
                (x[0], y[0]) = (x[1], y[1]);
            }
            (x[1], y[1]) = (v, fv);
        } else if v < x[1] {
            (x[0], y[0]) = (v, fv);
        } else {
            (x[2], y[2]) = (v, fv);
        }
    }
    y[1]
}

/// Minimum over `[0, 2 pi)` of a trigonometric polynomial of the given degree.
pub fn minimize_periodic(f: impl Fn(f64) -> f64, degree: usize) -> f64 {
    let n = extremum_samples(degree);
    let samples: Vec<f64> = (0..n).map(|j| f(2.0 * PI * j as f64 / n as f64)).collect();
    minimize_trig(&samples, f)
}

/// `[a, b, c]` with short numbers ([`fmt_num`]), for error messages; past 8 entries the
/// listing ends with the number of entries left out.
pub fn fmt_vec(v: &[f64]) -> String {
    const SHOWN: usize = 8;
    let mut parts: Vec<String> = v.iter().take(SHOWN).map(|&x| fmt_num(x)).collect();
    if v.len() > SHOWN {
        parts.push(format!("... ({} more)", v.len() - SHOWN));
    }
    format!("[{}]", parts.join(", "))
}

/// A number in a short general format: six significant digits, fixed notation between 1e-4
/// and 1e6, scientific outside, trailing zeros dropped (`0.1`, `-9.5`, `1e+300`).
pub fn fmt_num(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    let trim = |s: String| {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if a == 0.0 || (1e-4..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor().max(-5.0) as i64).clamp(0, 10) as usize;
        trim(format!("{x:.decimals$}"))
    } else {
        let s = format!("{x:.5e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let e: i32 = e.parse().unwrap_or(0);
        format!(
            "{}e{}{:02}",
            trim(m.to_string()),
            if e < 0 { '-' } else { '+' },
            e.abs()
        )
    }
}

/// The node of `x` nearest to `p` and its distance.
pub fn nearest_node(x: &[Cx<f64>], p: Cx<f64>) -> (usize, f64) {
    let (mut best, mut jb) = (f64::INFINITY, 0);
    for (j, y) in x.iter().enumerate() {
        let r = (p - *y).abs();
        if r < best {
            best = r;
            jb = j;
        }
    }
    (jb, best)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_are_short() {
        assert_eq!(fmt_num(0.1), "0.1");
        assert_eq!(fmt_num(-9.5), "-9.5");
        assert_eq!(fmt_num(0.0), "0");
        assert_eq!(fmt_num(1e300), "1e+300");
        assert_eq!(fmt_num(1.234567e-7), "1.23457e-07");
        assert_eq!(fmt_num(123456.0), "123456");
        let long = fmt_vec(&[1e300; 20]);
        assert!(
            long.len() < 100 && long.ends_with("... (12 more)]"),
            "{long}"
        );
    }

    #[test]
    fn ellipse_area_and_centroid_from_samples() {
        let f = Shape::Conformal(Conformal::new(1, false).unwrap());
        let s = [0.3, 0.0];
        let b = f.samples(&s, 32);
        assert!((b.area() - PI * 1.3 * 0.7).abs() < 1e-13);
        assert!(b.centroid().abs() < 1e-14);
    }

    #[test]
    fn golden_section_finds_the_minimum_of_a_cosine() {
        let m = minimize_periodic(|t| (3.0 * t - 0.4).cos(), 3);
        assert!((m + 1.0).abs() < 1e-14, "{m}");
        // two nearly equal minima: the deeper one wins
        let f = |t: f64| (2.0 * t).cos() + 0.01 * t.cos();
        let m = minimize_periodic(f, 2);
        assert!((m - f(PI / 2.0 + 0.0025)).abs() < 1e-6, "{m}");
        assert_eq!(minimize_periodic(|_| 0.5, 4), 0.5);
    }
}
