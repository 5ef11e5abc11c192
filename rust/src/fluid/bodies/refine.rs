//! Nodes clustered where another body comes close: a smooth periodic reparametrisation.
//!
//! Two bodies a gap `delta` apart make the kernels between them peaked on the scale `delta`. In
//! the curve's own parameter `t` the integrand then has a complex singularity at distance
//! `delta_t = delta / |x'|` from the real axis, and the trapezoid rule converges like
//! `exp(-delta_t N)`: tens of thousands of nodes for a gap of `1e-3`. The substitution
//! `t = sigma(tau)`,
//!
//! `sigma(tau) = tau + kappa - A sum_m beta_m Phi(tau - tau_m)`, `sigma' = A (1 - sum_m beta_m psi(tau - tau_m))`,
//!
//! with the bump `psi(u) = cos^8(u/2)`, its zero-mean antiderivative `Phi` (a trigonometric
//! polynomial of degree 4) and `A = 1 / (1 - c sum beta)`, `c = 70/256` its mean, is entire and
//! periodic, and shrinks the spacing at the focus `t_m = sigma(tau_m)` by `sigma'(tau_m) =
//! A (1 - beta_m)`. Near the focus `sigma - t_m ~ A ((1 - beta) u + beta u^3 / 3)`: the nearby
//! singularity moves out to about `(3 delta_t)^(1/3)` and the zeros of `sigma'` (where the
//! self-interaction's smooth part is singular) sit at `u = +-i sqrt((1 - beta) / beta)`; the
//! slack `1 - beta = (3 delta_t)^(2/3)` balances the two, so the rate is about `delta_t^(1/3)`
//! instead of `delta_t`. Every formula of the Nyström method holds in the new parameter (`x~' = x' sigma'`,
//! `x~'' = x'' sigma'^2 + x' sigma''`), and the error estimate compares levels on the same map.

use super::placed::Placed;
use crate::scalar::Cx;
use crate::shape::BoundarySamples;
use std::f64::consts::PI;

/// `C(8, 4 + k) / 256`, `k = 0..4`: the Fourier coefficients of `cos^8(u/2)`.
const BUMP: [f64; 5] = [
    70.0 / 256.0,
    56.0 / 256.0,
    28.0 / 256.0,
    8.0 / 256.0,
    1.0 / 256.0,
];
/// Foci closer than this (in the parameter) are merged: the bumps would overlap.
const SEPARATION: f64 = 2.0;
/// A focus is placed where `delta_t` is below this (above it the plain rule is fast enough).
pub const DELTA_MAP: f64 = 0.05;
/// The smallest slack `1 - beta` (the largest refinement, about 100 at one focus).
const MIN_SLACK: f64 = 0.01;
/// The most foci on one component.
const MAX_FOCI: usize = 2;

/// A point of a component to refine: its parameter and `delta_t` (the gap over `|x'|`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Focus {
    /// Parameter of the closest point, `t` in `[0, 2 pi)`.
    pub t: f64,
    /// The gap divided by the speed `|x'(t)|`: the distance of the nearby singularity from the
    /// real parameter axis.
    pub delta: f64,
}

/// The reparametrisation `t = sigma(tau)` of one component.
#[derive(Clone, Debug, PartialEq)]
pub struct Map {
    tau: Vec<f64>,
    beta: Vec<f64>,
    a: f64,
    shift: f64,
}

fn bump(u: f64) -> (f64, f64, f64) {
    // (Phi, Phi' = psi - c, Phi'') with Phi = 2 sum_k b_k sin(k u) / k
    let (mut f, mut d, mut dd) = (0.0, 0.0, 0.0);
    for (k, b) in BUMP.iter().enumerate().skip(1) {
        let kf = k as f64;
        let (s, c) = (kf * u).sin_cos();
        f += 2.0 * b * s / kf;
        d += 2.0 * b * c;
        dd -= 2.0 * b * kf * s;
    }
    (f, d, dd)
}

impl Map {
    /// The map for these foci (the nearest first; at most two, at least 2 radians apart),
    /// or `None` when none needs refining.
    pub fn new(foci: &[Focus]) -> Option<Map> {
        let mut sorted: Vec<Focus> = foci
            .iter()
            .copied()
            .filter(|f| f.delta < DELTA_MAP)
            .collect();
        sorted.sort_by(|x, y| x.delta.total_cmp(&y.delta));
        let mut kept: Vec<Focus> = Vec::new();
        for f in sorted {
            let apart = |g: &Focus| {
                let d = (f.t - g.t).rem_euclid(2.0 * PI);
                d.min(2.0 * PI - d) >= SEPARATION
            };
            if kept.len() < MAX_FOCI && kept.iter().all(apart) {
                kept.push(f);
            }
        }
        if kept.is_empty() {
            return None;
        }
        let beta: Vec<f64> = kept
            .iter()
            .map(|f| 1.0 - (3.0 * f.delta).powf(2.0 / 3.0).clamp(MIN_SLACK, 1.0))
            .collect();
        let a = 1.0 / (1.0 - BUMP[0] * beta.iter().sum::<f64>());
        // tau_m with sigma(tau_m) = t_m. One focus: tau = t. Two: tau_1 = t_1 and the shift
        // kappa = -A beta_2 Phi(s) put the first in place, and the separation s = tau_2 - tau_1
        // solves s - A (beta_1 + beta_2) Phi(s) = t_2 - t_1 (by bisection: increasing wherever
        // the bumps do not overlap)
        let mut tau = vec![kept[0].t];
        let mut shift = 0.0;
        if let Some(second) = kept.get(1) {
            let dt = (second.t - kept[0].t).rem_euclid(2.0 * PI);
            let sum = beta[0] + beta[1];
            let h = |s: f64| s - a * sum * bump(s).0 - dt;
            let (mut lo, mut hi) = (0.0, 2.0 * PI);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if h(mid) < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let s = 0.5 * (lo + hi);
            tau.push(kept[0].t + s);
            shift = -a * beta[1] * bump(s).0;
        }
        let map = Map {
            tau,
            beta,
            a,
            shift,
        };
        // the bumps must not add up to a fold (sigma' > 0 everywhere)
        let lowest = (0..4096)
            .map(|j| map.eval(2.0 * PI * j as f64 / 4096.0).1)
            .fold(f64::INFINITY, f64::min);
        (lowest > 0.5 * map.a * MIN_SLACK).then_some(map)
    }

    /// `(sigma, sigma', sigma'')` at `tau`.
    pub fn eval(&self, tau: f64) -> (f64, f64, f64) {
        let (mut s, mut d, mut dd) = (tau + self.shift, 1.0, 0.0);
        for (t0, b) in self.tau.iter().zip(&self.beta) {
            let (f, fd, fdd) = bump(tau - t0);
            s -= self.a * b * f;
            d -= self.a * b * fd;
            dd -= self.a * b * fdd;
        }
        (s, d, dd)
    }

    /// `sigma'` where `sigma = t` (the spacing factor there), by bisection (`sigma` increases).
    pub fn density_at(&self, t: f64) -> f64 {
        let (mut lo, mut hi) = (t - PI, t + PI);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.eval(mid).0 < t {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        self.eval(0.5 * (lo + hi)).1
    }

    /// The curve sampled at `n` nodes equispaced in `tau`; `None` for a curve with corners.
    pub fn samples(&self, curve: &Placed<'_>, n: usize) -> Option<BoundarySamples> {
        let maps: Vec<(f64, f64, f64)> = (0..n)
            .map(|j| self.eval(2.0 * PI * j as f64 / n as f64))
            .collect();
        let t: Vec<f64> = maps.iter().map(|m| m.0).collect();
        let mut b = curve.samples_at(&t)?;
        for (j, &(_, d, dd)) in maps.iter().enumerate() {
            let (x1, x2) = (b.dx[j], b.ddx[j]);
            b.dx[j] = x1.scale(d);
            b.ddx[j] = x2.scale(d * d) + x1.scale(dd);
        }
        Some(b)
    }
}

/// The parameter of the point of a smooth `curve` nearest to `y`, near `t` (golden-section
/// search over two node spacings `h` either side), with the distance.
pub fn nearest(curve: &Placed<'_>, y: Cx<f64>, t: f64, h: f64) -> Option<(f64, f64)> {
    let dist = |s: f64| curve.samples_at(&[s]).map(|b| (b.x[0] - y).abs());
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (t - 2.0 * h, t + 2.0 * h);
    for _ in 0..60 {
        let (u, v) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if dist(u)? < dist(v)? {
            hi = v;
        } else {
            lo = u;
        }
    }
    let s = 0.5 * (lo + hi);
    Some((s.rem_euclid(2.0 * PI), dist(s)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_is_a_periodic_diffeomorphism_with_its_foci_in_place() {
        for foci in [
            vec![Focus {
                t: 0.3,
                delta: 1e-3,
            }],
            vec![
                Focus {
                    t: 0.3,
                    delta: 1e-2,
                },
                Focus {
                    t: 3.5,
                    delta: 2e-3,
                },
            ],
        ] {
            let map = Map::new(&foci).unwrap();
            let (s0, _, _) = map.eval(0.0);
            let (s1, _, _) = map.eval(2.0 * PI);
            assert!((s1 - s0 - 2.0 * PI).abs() < 1e-14);
            for f in &foci {
                let d = map.density_at(f.t);
                let want = map.a * (3.0 * f.delta).powf(2.0 / 3.0);
                assert!((d - want).abs() < 1e-9 * want, "{d} {want}");
            }
            // sigma' and sigma'' against differences of sigma
            for tau in [0.1, 1.0, 2.5, 4.0] {
                let h = 1e-5;
                let (sp, sm) = (map.eval(tau + h), map.eval(tau - h));
                let (_, d, dd) = map.eval(tau);
                assert!(((sp.0 - sm.0) / (2.0 * h) - d).abs() < 1e-8);
                assert!(((sp.1 - sm.1) / (2.0 * h) - dd).abs() < 1e-7);
            }
        }
        assert!(Map::new(&[Focus { t: 1.0, delta: 0.5 }]).is_none());
    }
}
