//! Closed curves with corners: smooth arcs that meet at corners, sampled on a graded mesh.
//!
//! Each arc runs from one corner to the next and is either a straight segment (a polygon's edge)
//! or the cubic spline through its samples (chord-length parameter, end slopes from the cubic
//! through the first and last four points). The boundary parameter `s in [0, 2 pi)` is split into
//! one interval per arc, in proportion to the arcs' chord lengths, and on each interval Kress's \[Kress90\]
//! sigmoidal substitution ("A Nyström method for boundary integral equations in domains with
//! corners", Numer. Math. 1990)
//!
//! `u = v^p / (v^p + (1 - v)^p)`, `v = (1/2 - 1/p) xi^3 + xi / p + 1/2`, `xi = (tau - pi) / pi`,
//!
//! maps the interval's own `tau in [0, 2 pi]` onto the arc parameter `u in [0, 1]` with
//! `u ~ tau^p` at both ends. The densities, singular like `r^(2/3)` at a convex corner, become
//! smooth to order about `2p/3` in `s`, and the periodic trapezoid rule converges at that order.
//!
//! Near a corner two nodes are close to each other and to the corner, so their difference is
//! computed from their offsets to the corner (the *anchors* of the samples), not from their
//! absolute positions, which would cancel.

use super::BoundarySamples;
use crate::error::{Error, Result};
use crate::scalar::Cx;
use std::f64::consts::PI;

/// Kress's grading exponent `p` for `n` nodes on `corners` arcs: `n / corners / 24 + 2`, between
/// 8 and 20. A fixed `p` gives an algebraic order of about `2p/3`; growing it with the nodes per
/// arc makes the convergence faster than any fixed power of `N` (measured on a square, a
/// rectangle, a triangle and an L-shaped hexagon: small `p` wins at few nodes, large at many).
pub fn grading(n: usize, corners: usize) -> i32 {
    ((n / corners.max(1)) as i32 / 24 + 2).clamp(8, 20)
}

/// `(u, 1 - u, du/dtau, d^2u/dtau^2)` of Kress's substitution at `tau in [0, 2 pi]`, with `u`
/// and `1 - u` each computed without cancellation.
pub fn graded(tau: f64, p: i32) -> [f64; 4] {
    let pf = p as f64;
    let xi = (tau - PI) / PI;
    let a = 0.5 - 1.0 / pf;
    let v = (a * xi * xi * xi + xi / pf + 0.5).clamp(0.0, 1.0);
    let dv = (3.0 * a * xi * xi + 1.0 / pf) / PI;
    let ddv = 6.0 * a * xi / (PI * PI);
    let (vp, wp) = (v.powi(p), (1.0 - v).powi(p));
    let d = vp + wp;
    let vw = v * (1.0 - v);
    let num = pf * vw.powi(p - 1);
    let du_dv = num / (d * d);
    let dnum = pf * (pf - 1.0) * vw.powi(p - 2) * (1.0 - 2.0 * v);
    let dd = pf * (v.powi(p - 1) - (1.0 - v).powi(p - 1));
    let d2u_dv2 = dnum / (d * d) - 2.0 * num * dd / (d * d * d);
    [vp / d, wp / d, du_dv * dv, d2u_dv2 * dv * dv + du_dv * ddv]
}

/// One cubic piece: `P + a1 d + a2 d^2 + a3 d^3` about its left knot (`d = t - t_i`) and
/// `Q + b1 e + b2 e^2 + a3 e^3` about its right knot (`e = t - t_{i+1}`).
#[derive(Clone, Debug, PartialEq)]
struct Piece {
    t0: f64,
    h: f64,
    left: [Cx<f64>; 4],
    right: [Cx<f64>; 4],
}

impl Piece {
    fn hermite(t0: f64, h: f64, p: Cx<f64>, q: Cx<f64>, dp: Cx<f64>, dq: Cx<f64>) -> Self {
        let slope = (q - p).scale(1.0 / h);
        let a3 = (dp + dq - slope.scale(2.0)).scale(1.0 / (h * h));
        let a2 = (slope.scale(3.0) - dp.scale(2.0) - dq).scale(1.0 / h);
        let b2 = (dp + dq.scale(2.0) - slope.scale(3.0)).scale(1.0 / h);
        Piece {
            t0,
            h,
            left: [p, dp, a2, a3],
            right: [q, dq, b2, a3],
        }
    }

    /// Offset from the expansion point, first and second derivative at `d` from it.
    fn eval(c: &[Cx<f64>; 4], d: f64) -> [Cx<f64>; 3] {
        let off = (c[1] + (c[2] + c[3].scale(d)).scale(d)).scale(d);
        let d1 = c[1] + (c[2].scale(2.0) + c[3].scale(3.0 * d)).scale(d);
        let d2 = c[2].scale(2.0) + c[3].scale(6.0 * d);
        [off, d1, d2]
    }
}

/// One smooth arc between two corners.
#[derive(Clone, Debug, PartialEq)]
struct Arc {
    start: Cx<f64>,
    end: Cx<f64>,
    pieces: Vec<Piece>,
    chord: f64,
    /// A straight edge (two points).
    straight: bool,
}

impl Arc {
    /// The arc through `pts` (first and last are corners), parameter `t in [0, 1]`.
    fn new(pts: &[Cx<f64>]) -> Self {
        let m = pts.len() - 1;
        let mut t = vec![0.0; m + 1];
        for i in 0..m {
            t[i + 1] = t[i] + (pts[i + 1] - pts[i]).abs();
        }
        let chord = t[m];
        t.iter_mut().for_each(|x| *x /= chord);
        let slopes = knot_slopes(pts, &t);
        let pieces = (0..m)
            .map(|i| {
                let h = t[i + 1] - t[i];
                Piece::hermite(t[i], h, pts[i], pts[i + 1], slopes[i], slopes[i + 1])
            })
            .collect();
        Arc {
            start: pts[0],
            end: pts[m],
            pieces,
            chord,
            straight: m == 1,
        }
    }

    /// Position offset from the nearer corner (and which), first and second `t`-derivatives at
    /// `t = u` (with `rest = 1 - u`, computed without cancellation).
    fn eval(&self, u: f64, rest: f64) -> (bool, [Cx<f64>; 3]) {
        if u <= 0.5 {
            let k = self
                .pieces
                .partition_point(|p| p.t0 + p.h <= u)
                .min(self.pieces.len() - 1);
            let p = &self.pieces[k];
            let [off, d1, d2] = Piece::eval(&p.left, u - p.t0);
            // offsets from the start corner: exact on the first piece
            let off = if k == 0 {
                off
            } else {
                p.left[0] - self.start + off
            };
            (true, [off, d1, d2])
        } else {
            let t = 1.0 - rest;
            let k = self
                .pieces
                .partition_point(|p| p.t0 + p.h < t)
                .min(self.pieces.len() - 1);
            let p = &self.pieces[k];
            let e = if k + 1 == self.pieces.len() {
                -rest
            } else {
                t - (p.t0 + p.h)
            };
            let [off, d1, d2] = Piece::eval(&p.right, e);
            let off = if k + 1 == self.pieces.len() {
                off
            } else {
                p.right[0] - self.end + off
            };
            (false, [off, d1, d2])
        }
    }
}

/// Slopes at the knots of the cubic spline through `p` at `t`: straight for two points, the
/// parabola for three, the clamped spline with end slopes from the cubic through the first and
/// last four points otherwise (fourth-order accurate).
fn knot_slopes(p: &[Cx<f64>], t: &[f64]) -> Vec<Cx<f64>> {
    let m = p.len() - 1;
    if m == 1 {
        let d = (p[1] - p[0]).scale(1.0 / (t[1] - t[0]));
        return vec![d, d];
    }
    // derivative at t[at] of the Lagrange polynomial through the points idx
    let lagrange_slope = |idx: &[usize], at: usize| -> Cx<f64> {
        let mut acc = Cx::zero();
        for &j in idx {
            // l_j'(x) = l_j(x) sum_{k != j} 1 / (x - t_k), evaluated at a node
            let x = t[at];
            let mut w = 0.0;
            if j == at {
                for &k in idx {
                    if k != j {
                        w += 1.0 / (t[j] - t[k]);
                    }
                }
            } else {
                let mut num = 1.0;
                let mut den = 1.0;
                for &k in idx {
                    if k != j {
                        den *= t[j] - t[k];
                        if k != at {
                            num *= x - t[k];
                        }
                    }
                }
                w = num / den;
            }
            acc += p[j].scale(w);
        }
        acc
    };
    if m == 2 {
        return (0..3).map(|i| lagrange_slope(&[0, 1, 2], i)).collect();
    }
    let d0 = lagrange_slope(&[0, 1, 2, 3], 0);
    let dm = lagrange_slope(&[m - 3, m - 2, m - 1, m], m);
    // tridiagonal system for the interior slopes (Thomas algorithm, real coefficients)
    let h: Vec<f64> = (0..m).map(|i| t[i + 1] - t[i]).collect();
    let n = m - 1;
    let mut diag = vec![0.0; n];
    let mut lower = vec![0.0; n];
    let mut upper = vec![0.0; n];
    let mut rhs = vec![Cx::zero(); n];
    for r in 0..n {
        let i = r + 1;
        lower[r] = h[i];
        diag[r] = 2.0 * (h[i - 1] + h[i]);
        upper[r] = h[i - 1];
        let s1 = (p[i] - p[i - 1]).scale(h[i] / h[i - 1]);
        let s2 = (p[i + 1] - p[i]).scale(h[i - 1] / h[i]);
        rhs[r] = (s1 + s2).scale(3.0);
    }
    rhs[0] = rhs[0] - d0.scale(lower[0]);
    rhs[n - 1] = rhs[n - 1] - dm.scale(upper[n - 1]);
    for r in 1..n {
        let f = lower[r] / diag[r - 1];
        diag[r] -= f * upper[r - 1];
        rhs[r] = rhs[r] - rhs[r - 1].scale(f);
    }
    let mut d = vec![Cx::zero(); m + 1];
    d[0] = d0;
    d[m] = dm;
    for r in (0..n).rev() {
        // the last row's coupling to d[m] already sits in its right-hand side
        let next = if r + 1 < n { d[r + 2] } else { Cx::zero() };
        d[r + 1] = (rhs[r] - next.scale(upper[r])).scale(1.0 / diag[r]);
    }
    d
}

/// Gauss–Legendre nodes and weights on `[0, 1]`, six points: exact for polynomials of degree 11,
/// so for the area, first and second moments of cubic arcs (degrees 5, 8 and 11).
const GL6: [(f64, f64); 6] = [
    (0.033_765_242_898_423_99, 0.085_662_246_189_585_17),
    (0.169_395_306_766_867_74, 0.180_380_786_524_069_3),
    (0.380_690_406_958_401_56, 0.233_956_967_286_345_52),
    (0.619_309_593_041_598_4, 0.233_956_967_286_345_52),
    (0.830_604_693_233_132_3, 0.180_380_786_524_069_3),
    (0.966_234_757_101_576, 0.085_662_246_189_585_17),
];

/// Area, centroid and `\int |x - c|^2 dA / A` of a region bounded by a closed curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moments {
    /// Enclosed area.
    pub area: f64,
    /// Area centroid `c`.
    pub centroid: Cx<f64>,
    /// `\int |x - c|^2 dA / A`, the squared radius of gyration about the centroid.
    pub gyration: f64,
}

impl Moments {
    /// The moments of a region whose boundary is made of `straight` edges `(p, q)` and of
    /// `curved` quadrature points `(y, dy, w)` (positions relative to `origin`, in units of
    /// `scale`, a power of two so that the scaling is exact). Two passes: the area
    /// `A = (1/2) Im \oint conj(y) dy` and the first moment `\int y dA = (1/2i) \oint |y|^2 dy`
    /// give the centroid `c`; then `\int |y - c|^2 dA = (1/4) Im \oint (y - c) conj(y - c)^2 dy`
    /// about it. A straight edge contributes the moments of its triangle with the origin (the
    /// shoelace formulas: `cross/2`, `(p + q) cross/6`, `(|p|^2 + p.q + |q|^2) cross/12` with
    /// `cross = Im(conj(p) q)`), which keep a thin triangle's centroid at the mean of its
    /// vertices to rounding; a curved arc from `a` to `b` (its `ends`) the moments of its
    /// sector, the line integral plus those along the radii to `a` and from `b`
    /// (`(1/2i)(|a|^2 a - |b|^2 b)/3` for the first moment; nothing for the area and the second
    /// moment, whose forms vanish along radii).
    pub fn of(
        straight: &[(Cx<f64>, Cx<f64>)],
        curved: &[(Cx<f64>, Cx<f64>, f64)],
        ends: &[(Cx<f64>, Cx<f64>)],
        origin: Cx<f64>,
        scale: f64,
    ) -> Moments {
        let (mut area, mut first) = (0.0, Cx::zero());
        for &(p, q) in straight {
            let cross = (p.conj() * q).im;
            area += 0.5 * cross;
            first += (p + q).scale(cross / 6.0);
        }
        for &(y, dy, w) in curved {
            area += 0.5 * w * (y.conj() * dy).im;
            // (1/2i) |y|^2 dy
            let v = dy.scale(0.5 * w * y.norm_sqr());
            first += Cx::new(v.im, -v.re);
        }
        for &(a, b) in ends {
            let v = (a.scale(a.norm_sqr()) - b.scale(b.norm_sqr())).scale(1.0 / 6.0);
            first += Cx::new(v.im, -v.re);
        }
        let c = first.scale(1.0 / area);
        let mut second = 0.0;
        for &(p, q) in straight {
            let (p, q) = (p - c, q - c);
            let cross = (p.conj() * q).im;
            second += (p.norm_sqr() + (p.conj() * q).re + q.norm_sqr()) * cross / 12.0;
        }
        for &(y, dy, w) in curved {
            let z = y - c;
            second += 0.25 * w * (z * z.conj() * z.conj() * dy).im;
        }
        Moments {
            area: area * scale * scale,
            centroid: origin + c.scale(scale),
            gyration: second / area * scale * scale,
        }
    }
}

/// The power of two nearest to `x` (positive, finite), for exact scaling.
pub fn power_of_two(x: f64) -> f64 {
    if x > 0.0 && x.is_finite() {
        2f64.powi(x.log2().round() as i32)
    } else {
        1.0
    }
}

/// The corners less those that are none: a declared corner between two straight edges that
/// continue each other (an interior angle of pi, to rounding) joins them into one edge. Its
/// point stays a knot of the merged arc, whose spline through collinear points is the straight
/// edge itself.
fn merge_straight(points: &[Cx<f64>], corners: &[usize]) -> Vec<usize> {
    let n = points.len();
    let mut keep: Vec<usize> = corners.to_vec();
    loop {
        let m = keep.len();
        if m <= 3 {
            return keep;
        }
        let straight = (0..m).find(|&k| {
            let (prev, c, next) = (keep[(k + m - 1) % m], keep[k], keep[(k + 1) % m]);
            if (c + n - prev) % n != 1 || (next + n - c) % n != 1 {
                return false;
            }
            let (a, b) = (points[c] - points[prev], points[next] - points[c]);
            let cross = (a.conj() * b).im;
            let dot = (a.conj() * b).re;
            dot > 0.0 && cross.abs() <= 8.0 * f64::EPSILON * a.abs() * b.abs()
        });
        match straight {
            Some(k) => {
                keep.remove(k);
            }
            None => return keep,
        }
    }
}

/// A closed curve of smooth arcs meeting at corners.
#[derive(Clone, Debug, PartialEq)]
pub struct Piecewise {
    arcs: Vec<Arc>,
    /// Start of arc `k`'s interval in `s`; `starts[arcs.len()] = starts[0] + 2 pi`.
    starts: Vec<f64>,
    /// Number of samples the curve was given by.
    n_points: usize,
}

impl Piecewise {
    /// The curve through `points` (counter-clockwise) with corners at the indices `corners`
    /// (sorted, distinct, at least one); arcs run from each corner to the next.
    pub fn new(points: &[Cx<f64>], corners: &[usize]) -> Result<Self> {
        let n = points.len();
        if corners.is_empty() || corners.iter().any(|&c| c >= n) {
            return Err(Error::Input(format!(
                "corners must be between 1 and {n} indices into the {n} points, got {corners:?}"
            )));
        }
        if corners.windows(2).any(|w| w[0] >= w[1]) {
            return Err(Error::Input(format!(
                "corner indices must be increasing and distinct, got {corners:?}"
            )));
        }
        let corners = &merge_straight(points, corners);
        let mut arcs = Vec::with_capacity(corners.len());
        for (k, &c) in corners.iter().enumerate() {
            let next = corners[(k + 1) % corners.len()];
            let end = if next > c { next } else { next + n };
            let pts: Vec<Cx<f64>> = (c..=end).map(|i| points[i % n]).collect();
            if pts.windows(2).any(|w| (w[1] - w[0]).abs() == 0.0) {
                return Err(Error::Shape(format!(
                    "the curve repeats a point on the arc from corner {c} to corner {next}"
                )));
            }
            arcs.push(Arc::new(&pts));
        }
        // each arc's share of the parameter: its length, but at least a quarter of the mean, so
        // that a very short edge still gets the nodes its two graded ends need
        let mean = arcs.iter().map(|a| a.chord).sum::<f64>() / arcs.len() as f64;
        let share: Vec<f64> = arcs.iter().map(|a| a.chord.max(0.25 * mean)).collect();
        let total: f64 = share.iter().sum();
        // start off a node-aligned position: 1/(2 sqrt 5) of the first arc's share, so no grid of
        // any size puts a node exactly on a corner
        let shift = 2.0 * PI * share[0] / total * 0.5 / 5f64.sqrt();
        let mut starts = vec![shift];
        for w in &share {
            let last = *starts.last().unwrap_or(&shift);
            starts.push(last + 2.0 * PI * w / total);
        }
        Ok(Piecewise {
            arcs,
            starts,
            n_points: n,
        })
    }

    /// Number of samples the curve was given by.
    pub fn len(&self) -> usize {
        self.n_points
    }

    /// True without samples (never, after construction).
    pub fn is_empty(&self) -> bool {
        self.n_points == 0
    }

    /// Number of corners.
    pub fn corners(&self) -> usize {
        self.arcs.len()
    }

    /// Area, centroid and radius of gyration, exact to rounding: the arcs are cubic polynomials
    /// in their parameter, so six Gauss–Legendre points per piece integrate every moment exactly
    /// (shoelace formulas for a polygon), in coordinates relative to the first corner and scaled
    /// to order one.
    pub fn moments(&self) -> Moments {
        let origin = self.arcs[0].start;
        let size = self
            .arcs
            .iter()
            .map(|a| (a.start - origin).abs())
            .fold(0.0, f64::max);
        let scale = power_of_two(size);
        let inv = 1.0 / scale;
        let (mut straight, mut curved, mut ends) = (Vec::new(), Vec::new(), Vec::new());
        for a in &self.arcs {
            let span = ((a.start - origin).scale(inv), (a.end - origin).scale(inv));
            if a.straight {
                straight.push(span);
                continue;
            }
            ends.push(span);
            for p in &a.pieces {
                let base = (p.left[0] - origin).scale(inv);
                for &(x, w) in &GL6 {
                    let [off, d1, _] = Piece::eval(&p.left, x * p.h);
                    curved.push((base + off.scale(inv), d1.scale(inv), w * p.h));
                }
            }
        }
        Moments::of(&straight, &curved, &ends, origin, scale)
    }

    /// Boundary data at `n` equispaced values of `s` on the graded mesh, with the anchors (offset
    /// of each node from its nearer corner) that keep differences near corners accurate; `shift`
    /// is subtracted from every position.
    pub fn samples(&self, n: usize, shift: Cx<f64>) -> BoundarySamples {
        let mut out = BoundarySamples {
            x: Vec::with_capacity(n),
            dx: Vec::with_capacity(n),
            ddx: Vec::with_capacity(n),
            shape_velocity: Vec::new(),
            anchors: Some(Vec::with_capacity(n)),
        };
        let na = self.arcs.len();
        let p = grading(n, na);
        for j in 0..n {
            let mut s = 2.0 * PI * j as f64 / n as f64;
            if s < self.starts[0] {
                s += 2.0 * PI;
            }
            let k = self
                .starts
                .partition_point(|&a| a <= s)
                .saturating_sub(1)
                .min(na - 1);
            let width = self.starts[k + 1] - self.starts[k];
            let tau = 2.0 * PI * (s - self.starts[k]) / width;
            let [u, rest, du, ddu] = graded(tau.clamp(0.0, 2.0 * PI), p);
            let scale = 2.0 * PI / width;
            let arc = &self.arcs[k];
            let (at_start, [off, d1, d2]) = arc.eval(u, rest);
            let (corner, index) = if at_start {
                (arc.start, k)
            } else {
                (arc.end, (k + 1) % na)
            };
            let (dt, ddt) = (du * scale, ddu * scale * scale);
            out.x.push(corner + off - shift);
            out.dx.push(d1.scale(dt));
            out.ddx.push(d2.scale(dt * dt) + d1.scale(ddt));
            if let Some(a) = out.anchors.as_mut() {
                a.push((index as u32, off));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn graded_substitution_is_a_smooth_sigmoid() {
        let [u0, r0, d0, _] = graded(0.0, 8);
        assert_eq!((u0, r0, d0), (0.0, 1.0, 0.0));
        let [u, r, _, _] = graded(PI, 8);
        assert!((u - 0.5).abs() < 1e-15 && (r - 0.5).abs() < 1e-15);
        // derivatives against central differences
        for &tau in &[0.3, 1.7, 4.0, 6.0] {
            let h = 1e-5;
            let [_, _, du, ddu] = graded(tau, 8);
            let f = |t: f64| graded(t, 8)[0];
            let g = |t: f64| graded(t, 8)[2];
            assert!((du - (f(tau + h) - f(tau - h)) / (2.0 * h)).abs() < 1e-8);
            assert!((ddu - (g(tau + h) - g(tau - h)) / (2.0 * h)).abs() < 1e-7);
        }
        // u ~ tau^p at the ends: 1 - u computed without cancellation
        let [_, rest, _, _] = graded(2.0 * PI - 1e-3, 8);
        assert!(rest > 0.0 && rest < 1e-20);
    }

    #[test]
    fn splines_reproduce_cubics_and_polygons_their_edges() {
        // samples of a cubic arc y(x): the chord-length spline follows it to fourth order
        let f = |t: f64| Cx::new(t, 0.3 * t * t * t - 0.2 * t);
        let deviation = |m: usize| {
            let mut pts = vec![Cx::new(0.0, -1.0)];
            pts.extend((0..=m).map(|i| f(i as f64 / m as f64)));
            let c = Piecewise::new(&pts, &[0, 1, m + 1]).unwrap();
            let b = c.samples(512, Cx::zero());
            let mut worst = 0.0f64;
            for x in &b.x {
                let on_line = x.re.abs() < 1e-12 || (x.im + 1.0 - 1.1 * x.re).abs() < 1e-9;
                if !on_line {
                    worst = worst.max((x.im - f(x.re).im).abs());
                }
            }
            worst
        };
        let (coarse, fine) = (deviation(12), deviation(24));
        assert!(coarse < 1e-4 && coarse / fine > 12.0, "{coarse} {fine}");
        let square = [
            Cx::new(1.0, -1.0),
            Cx::new(1.0, 1.0),
            Cx::new(-1.0, 1.0),
            Cx::new(-1.0, -1.0),
        ];
        let sq = Piecewise::new(&square, &[0, 1, 2, 3]).unwrap();
        // the graded trapezoid rule converges fast on the polygon's area
        let area = |n: usize| sq.samples(n, Cx::zero()).area();
        assert!((area(64) - 4.0).abs() < 1e-5 && (area(512) - 4.0).abs() < 1e-13);
        let b = sq.samples(64, Cx::zero());
        for x in &b.x {
            assert!((x.re.abs() - 1.0).abs() < 1e-15 || (x.im.abs() - 1.0).abs() < 1e-15);
        }
    }
}
