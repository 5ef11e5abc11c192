//! A static closed curve given by samples.
//!
//! Smooth curves: the samples are taken as equispaced values of a smooth periodic
//! parametrisation and the curve is their trigonometric interpolant, so boundary integrals on it
//! converge spectrally; [`Curve::data_tail`] says how well the samples resolve it (a corner in
//! data declared smooth shows as a slowly decaying tail). Curves with declared corners (and
//! polygons) are made of arcs between the corners, sampled on a graded mesh
//! ([`super::piecewise`]). Clockwise samples are reversed (the body is on the left of the
//! boundary). A curve used as a swimmer's body is recentred at its area centroid, which is the
//! centre of mass of a uniform body.

use super::piecewise::{power_of_two, Moments, Piecewise};
use super::BoundarySamples;
use crate::error::{Error, Result};
use crate::limits::{MAX_POINTS, MIN_POINTS};
use crate::scalar::Cx;
use std::f64::consts::PI;

/// How the curve between the samples is defined.
#[derive(Clone, Debug, PartialEq)]
enum Kind {
    /// Trigonometric interpolation coefficients `X_k`, `k = -N/2 .. N/2` (index `k + N/2`); for
    /// even `N` the Nyquist term is split evenly between `+-N/2`.
    Smooth(Vec<Cx<f64>>),
    /// Arcs between corners.
    Corners(Piecewise),
}

/// A closed curve with no shape parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    kind: Kind,
    n: usize,
    centroid: Cx<f64>,
    area: f64,
    recentred: bool,
    /// `\int |x - c|^2 dA / A` (polar moment per unit area about the centroid).
    gyration: f64,
}

impl Curve {
    /// The smooth curve through `points` (counter- or clockwise). With `recentre`, boundary
    /// samples are given relative to the area centroid.
    pub fn new(points: &[Cx<f64>], recentre: bool) -> Result<Self> {
        let (pts, _) = oriented(points, MIN_POINTS)?;
        let kind = Kind::Smooth(dft_coefficients(&pts));
        Curve::build(kind, pts.len(), recentre)
    }

    /// The curve through `points` with corners at the indices `corners` (into `points` as given);
    /// between corners the arcs are straight (two points) or cubic splines.
    pub fn with_corners(points: &[Cx<f64>], corners: &[usize], recentre: bool) -> Result<Self> {
        let n = points.len();
        let (pts, reversed) = oriented(points, 3)?;
        // indices into the (possibly reversed) points, increasing
        let mut idx: Vec<usize> = if reversed {
            corners.iter().map(|&c| (n - 1).saturating_sub(c)).collect()
        } else {
            corners.to_vec()
        };
        if corners.iter().any(|&c| c >= n) {
            return Err(Error::Input(format!(
                "corner indices must be below the number of points {n}, got {corners:?}"
            )));
        }
        idx.sort_unstable();
        let kind = Kind::Corners(Piecewise::new(&pts, &idx)?);
        Curve::build(kind, n, recentre)
    }

    /// The polygon with these vertices (counter- or clockwise).
    pub fn polygon(vertices: &[Cx<f64>], recentre: bool) -> Result<Self> {
        let idx: Vec<usize> = (0..vertices.len()).collect();
        Curve::with_corners(vertices, &idx, recentre)
    }

    fn build(kind: Kind, n: usize, recentre: bool) -> Result<Self> {
        let mut curve = Curve {
            kind,
            n,
            centroid: Cx::zero(),
            area: 0.0,
            recentred: false,
            gyration: 0.0,
        };
        let m = match &curve.kind {
            Kind::Corners(p) => p.moments(),
            Kind::Smooth(_) => sample_moments(&curve.samples(curve.quadrature_size())),
        };
        if !(m.area > 0.0 && m.area.is_finite() && m.gyration.is_finite()) {
            return Err(Error::Shape(format!(
                "the curve's area {:.3e} and moment {:.3e} are not positive and finite (a \
                 self-overlapping spline arc?)",
                m.area, m.gyration
            )));
        }
        (curve.centroid, curve.area, curve.gyration) = (m.centroid, m.area, m.gyration);
        curve.recentred = recentre;
        Ok(curve)
    }

    /// Number of samples the curve was given by.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True if the curve has no samples (never, after construction).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Number of declared corners (0 for a smooth curve).
    pub fn corners(&self) -> usize {
        match &self.kind {
            Kind::Smooth(_) => 0,
            Kind::Corners(p) => p.corners(),
        }
    }

    /// How well the samples of a smooth curve resolve it: the largest trigonometric interpolation
    /// coefficient in the top half of the wavenumbers, relative to the largest one. Around 1e-16
    /// for smooth data; a corner gives a tail decaying like `k^-2` (0 for curves with corners).
    pub fn data_tail(&self) -> f64 {
        match &self.kind {
            Kind::Smooth(coef) => {
                let half = (self.n / 2) as i64;
                let big = coef.iter().map(|c| c.abs()).fold(0.0, f64::max);
                let tail = coef
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| (*i as i64 - half).abs() > half / 2)
                    .map(|(_, c)| c.abs())
                    .fold(0.0, f64::max);
                if big > 0.0 {
                    tail / big
                } else {
                    0.0
                }
            }
            Kind::Corners(_) => 0.0,
        }
    }

    /// The largest wavenumber `|k| >= 2` of a smooth curve's trigonometric interpolant whose
    /// coefficient exceeds `rel` times the largest (1 for an ellipse; 0 with corners).
    pub fn max_wavenumber(&self, rel: f64) -> usize {
        match &self.kind {
            Kind::Smooth(coef) => {
                let half = (self.n / 2) as i64;
                let big = coef.iter().map(|c| c.abs()).fold(0.0, f64::max);
                coef.iter()
                    .enumerate()
                    .filter(|(_, c)| c.abs() > rel * big)
                    .map(|(i, _)| (i as i64 - half).unsigned_abs() as usize)
                    .max()
                    .unwrap_or(0)
            }
            Kind::Corners(_) => 0,
        }
    }

    /// Samples of the trapezoid rule that is exact for the moments of the interpolant of a smooth
    /// curve (the second moment's integrand has bandwidth `2 N`); curves with corners use the
    /// exact Gauss rule of their arcs instead ([`Piecewise::moments`]), this size only for
    /// quadratures of other integrands.
    pub fn quadrature_size(&self) -> usize {
        match self.kind {
            Kind::Smooth(_) => (2 * self.n + 8).max(64),
            Kind::Corners(_) => 2048,
        }
    }

    /// Area centroid of the curve as given (exact for polygons and spline arcs, to rounding).
    pub fn centroid(&self) -> Cx<f64> {
        self.centroid
    }

    /// Enclosed area (exact for polygons and spline arcs, to rounding).
    pub fn area(&self) -> f64 {
        self.area
    }

    /// Curves have no shape parameters: `s` must be empty.
    pub fn validate(&self, s: &[f64]) -> Result<()> {
        if s.is_empty() {
            Ok(())
        } else {
            Err(Error::Input(format!(
                "a static curve has no shape parameters, got {} values",
                s.len()
            )))
        }
    }

    /// The curve and its two derivatives at `n` equispaced parameter values (graded at corners).
    pub fn samples(&self, n: usize) -> BoundarySamples {
        let shift = if self.recentred {
            self.centroid
        } else {
            Cx::zero()
        };
        let coef = match &self.kind {
            Kind::Corners(p) => return p.samples(n, shift),
            Kind::Smooth(coef) => coef,
        };
        let t: Vec<f64> = (0..n).map(|j| 2.0 * PI * j as f64 / n as f64).collect();
        let mut out = smooth_at(coef, self.n, &t);
        for x in &mut out.x {
            *x = *x - shift;
        }
        out
    }

    /// A smooth curve and its two derivatives at the parameter values `t` (in `[0, 2 pi)`, the
    /// parameter of the samples given), like [`Curve::samples`]; `None` for a curve with
    /// corners (its parametrisation is the graded one of [`Curve::samples`]).
    pub fn samples_at(&self, t: &[f64]) -> Option<BoundarySamples> {
        let Kind::Smooth(coef) = &self.kind else {
            return None;
        };
        let mut out = smooth_at(coef, self.n, t);
        if self.recentred {
            for x in &mut out.x {
                *x = *x - self.centroid;
            }
        }
        Some(out)
    }

    /// Kinetic-energy form of a uniform rigid body of mass `mass` bounded by the curve, about its
    /// centroid: `diag(M, M, I)`.
    pub fn body_form(&self, mass: f64) -> Vec<f64> {
        vec![
            mass,
            0.0,
            0.0,
            0.0,
            mass,
            0.0,
            0.0,
            0.0,
            mass * self.gyration,
        ]
    }
}

/// The trigonometric interpolant with coefficients `coef` (of `n` samples) and its two
/// derivatives at the parameter values `t`.
fn smooth_at(coef: &[Cx<f64>], n: usize, t: &[f64]) -> BoundarySamples {
    let half = (n / 2) as i64;
    let mut out = BoundarySamples {
        x: Vec::with_capacity(t.len()),
        dx: Vec::with_capacity(t.len()),
        ddx: Vec::with_capacity(t.len()),
        shape_velocity: Vec::new(),
        anchors: None,
    };
    for &t in t {
        let (mut x, mut dx, mut ddx) = (Cx::zero(), Cx::zero(), Cx::zero());
        for (idx, &c) in coef.iter().enumerate() {
            let kf = (idx as i64 - half) as f64;
            let w = c * Cx::cis(kf * t);
            x += w;
            dx += w.mul_i().scale(kf);
            ddx += w.scale(-kf * kf);
        }
        out.x.push(x);
        out.dx.push(dx);
        out.ddx.push(ddx);
    }
    out
}

/// Checks the samples (count, finite, enclosing area, simple) and orders them counter-clockwise
/// (true when they were reversed).
fn oriented(points: &[Cx<f64>], min: usize) -> Result<(Vec<Cx<f64>>, bool)> {
    let n = points.len();
    if !(min..=MAX_POINTS).contains(&n) {
        return Err(Error::Input(format!(
            "a closed curve needs between {min} and {MAX_POINTS} points, got {n}"
        )));
    }
    if let Some(i) = points
        .iter()
        .position(|p| !(p.re.is_finite() && p.im.is_finite()))
    {
        return Err(Error::Input(format!(
            "curve point {i} is not finite: {:?}",
            (points[i].re, points[i].im)
        )));
    }
    let extent = points
        .iter()
        .map(|p| (*p - points[0]).abs())
        .fold(0.0, f64::max);
    let far = points.iter().map(|p| p.abs()).fold(0.0, f64::max);
    let (lo, hi) = (crate::limits::MIN_SCALE, crate::limits::MAX_SCALE);
    // (all points equal: no area, refused below as a shape)
    if (extent > 0.0 && !(lo..=hi).contains(&extent)) || far > hi {
        return Err(Error::Input(format!(
            "the curve's size {extent:.3e} (largest |point| {far:.3e}) must be between {lo:e} and \
             {hi:e}, like every physical scale; rescale the points"
        )));
    }
    let signed: f64 = (0..n)
        .map(|j| (points[j].conj() * points[(j + 1) % n]).im)
        .sum::<f64>()
        * 0.5;
    let scale = points.iter().map(|p| p.abs()).fold(0.0, f64::max);
    if !(signed.abs() > 1e-12 * scale * scale) {
        return Err(Error::Shape(format!(
            "the curve encloses no area (polygon area {signed:.3e}); give a closed curve"
        )));
    }
    let mut pts: Vec<Cx<f64>> = points.to_vec();
    if signed < 0.0 {
        pts.reverse();
    }
    check_simple(&pts)?;
    Ok((pts, signed < 0.0))
}

/// The moments of the region bounded by equispaced samples of a smooth curve, by the
/// trapezoid rule (exact for the trigonometric interpolant at [`Curve::quadrature_size`]), in
/// coordinates relative to the first sample and scaled to order one.
fn sample_moments(b: &BoundarySamples) -> Moments {
    let origin = b.x[0];
    let size = b.x.iter().map(|x| (*x - origin).abs()).fold(0.0, f64::max);
    let scale = power_of_two(size);
    let (inv, w) = (1.0 / scale, 2.0 * PI / b.len() as f64);
    let pts: Vec<_> =
        b.x.iter()
            .zip(&b.dx)
            .map(|(x, d)| ((*x - origin).scale(inv), d.scale(inv), w))
            .collect();
    Moments::of(&[], &pts, &[], origin, scale)
}

/// `X_k = (1/N) sum_j x_j e^{-i k t_j}` for `k = -N/2 .. N/2`, Nyquist split for even `N`.
fn dft_coefficients(x: &[Cx<f64>]) -> Vec<Cx<f64>> {
    let n = x.len();
    let half = (n / 2) as i64;
    let mut coef = Vec::with_capacity(2 * half as usize + 1);
    for k in -half..=half {
        let mut acc = Cx::zero();
        for (j, &xj) in x.iter().enumerate() {
            acc += xj * Cx::cis(-2.0 * PI * (k * j as i64) as f64 / n as f64);
        }
        let mut c = acc.scale(1.0 / n as f64);
        if n % 2 == 0 && k.abs() == half {
            c = c.scale(0.5);
        }
        coef.push(c);
    }
    coef
}

/// Fails if two non-adjacent polygon edges cross.
fn check_simple(p: &[Cx<f64>]) -> Result<()> {
    let n = p.len();
    let cross = |a: Cx<f64>, b: Cx<f64>| a.re * b.im - a.im * b.re;
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let (c, d) = (p[j], p[(j + 1) % n]);
            let d1 = cross(b - a, c - a);
            let d2 = cross(b - a, d - a);
            let d3 = cross(d - c, a - c);
            let d4 = cross(d - c, b - c);
            if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
                return Err(Error::Shape(format!(
                    "the curve crosses itself: edge {i} meets edge {j}"
                )));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ellipse(a: f64, b: f64, n: usize, clockwise: bool) -> Vec<Cx<f64>> {
        (0..n)
            .map(|j| {
                let t = 2.0 * PI * j as f64 / n as f64 * if clockwise { -1.0 } else { 1.0 };
                Cx::new(a * t.cos() + 0.3, b * t.sin() - 0.2)
            })
            .collect()
    }

    #[test]
    fn interpolant_has_exact_area_centroid_and_inertia() {
        for cw in [false, true] {
            let c = Curve::new(&ellipse(2.0, 0.5, 32, cw), true).unwrap();
            let b = c.samples(64);
            assert!((b.area() - PI).abs() < 1e-13);
            assert!((c.centroid() - Cx::new(0.3, -0.2)).abs() < 1e-14);
            assert!(b.centroid().abs() < 1e-14);
            let f = c.body_form(1.0);
            assert!((f[8] - (4.0 + 0.25) / 4.0).abs() < 1e-13, "{}", f[8]);
        }
    }

    #[test]
    fn rejects_bad_curves() {
        assert!(Curve::new(&ellipse(1.0, 1.0, 4, false), false).is_err());
        let eight: Vec<Cx<f64>> = (0..40)
            .map(|j| {
                let t = 2.0 * PI * j as f64 / 40.0;
                Cx::new(t.sin(), (2.0 * t).sin() * 0.5 + 0.01 * t.cos())
            })
            .collect();
        assert!(Curve::new(&eight, false).is_err());
    }
}
