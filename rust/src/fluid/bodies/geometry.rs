//! Where the boundary components are with respect to each other: disjointness, nesting in the
//! container, and the closest approach of every pair (which sets the resolution they need).
//!
//! Between two components a distance `delta` apart the kernels are peaked with width `delta`,
//! and the trapezoid rule with spacing `h` at the closest points errs like `exp(-2 pi delta / h)`
//! (the nearest complex singularity of the integrand sits at distance `delta / |x'|` from the
//! real parameter axis). Before the error estimate is trusted the coarser of its two levels
//! must see the other body: [`first_sizes`] starts every component at a spacing of at most
//! `delta / 2` at its closest point, so that the `N/2` level has spacing `delta` and the
//! comparison of the two measures the near-field error instead of missing it on both.

use super::refine::Map;
use crate::error::{Error, Result};
use crate::scalar::Cx;
use crate::shape::BoundarySamples;
use std::f64::consts::PI;

/// The closest approach of two components: their indices, the distance and the nodes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Approach {
    /// The first component.
    pub a: usize,
    /// The second component (`a < b`).
    pub b: usize,
    /// The smallest distance between a node of `a` and a node of `b`.
    pub gap: f64,
    /// The node of `a` at the closest approach.
    pub at_a: usize,
    /// The node of `b` at the closest approach.
    pub at_b: usize,
}

/// What the components are called in messages: bodies of an array, or links of a chain.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Noun {
    /// `body k`, `the bodies`.
    Body,
    /// `link k`, `the links`.
    Link,
}

impl Noun {
    /// The singular.
    pub fn one(self) -> &'static str {
        match self {
            Noun::Body => "body",
            Noun::Link => "link",
        }
    }

    /// The plural.
    pub fn many(self) -> &'static str {
        match self {
            Noun::Body => "bodies",
            Noun::Link => "links",
        }
    }
}

/// The name of component `k` in messages (`body k` or `link k`, `the container` for the wall).
pub fn name(k: usize, wall: Option<usize>, noun: Noun) -> String {
    if Some(k) == wall {
        "the container".into()
    } else {
        format!("{} {k}", noun.one())
    }
}

/// The closest approach of every pair of components, over their nodes.
pub fn approaches(parts: &[&BoundarySamples]) -> Vec<Approach> {
    let mut out = Vec::new();
    for a in 0..parts.len() {
        for b in a + 1..parts.len() {
            let mut best = Approach {
                a,
                b,
                gap: f64::INFINITY,
                at_a: 0,
                at_b: 0,
            };
            for (i, xi) in parts[a].x.iter().enumerate() {
                for (j, xj) in parts[b].x.iter().enumerate() {
                    let d = (*xi - *xj).abs();
                    if d < best.gap {
                        (best.gap, best.at_a, best.at_b) = (d, i, j);
                    }
                }
            }
            out.push(best);
        }
    }
    out
}

/// Whether `p` lies inside the polygon through `poly` (even-odd ray casting).
fn inside(poly: &[Cx<f64>], p: Cx<f64>) -> bool {
    let mut c = false;
    let n = poly.len();
    for i in 0..n {
        let (u, v) = (poly[i], poly[(i + 1) % n]);
        if (u.im > p.im) != (v.im > p.im) {
            let x = u.re + (p.im - u.im) / (v.im - u.im) * (v.re - u.re);
            if p.re < x {
                c = !c;
            }
        }
    }
    c
}

/// Fails with [`Error::Shape`] unless the bodies are disjoint (no node of one inside another)
/// and, with a container (`wall`), every body lies inside it; the message calls them `noun`.
pub fn check_disjoint(parts: &[&BoundarySamples], wall: Option<usize>, noun: Noun) -> Result<()> {
    for a in 0..parts.len() {
        for b in 0..parts.len() {
            if a == b {
                continue;
            }
            let want_inside = Some(b) == wall;
            if Some(a) == wall {
                continue;
            }
            if let Some(j) = parts[a]
                .x
                .iter()
                .position(|p| inside(&parts[b].x, *p) != want_inside)
            {
                let p = parts[a].x[j];
                let how = if want_inside {
                    "lies outside the container"
                } else {
                    "lies inside"
                };
                let whom = if want_inside {
                    String::new()
                } else {
                    format!(" {}", name(b, wall, noun))
                };
                let many = noun.many();
                return Err(Error::Shape(format!(
                    "the {many} overlap: the point ({:.6}, {:.6}) of {} {how}{whom}; {many} must \
                     be disjoint closed curves{}",
                    p.re,
                    p.im,
                    name(a, wall, noun),
                    if wall.is_some() {
                        " inside the container"
                    } else {
                        ""
                    }
                )));
            }
        }
    }
    Ok(())
}

/// The first number of nodes of each component: its own `base[k]`, raised so that the node
/// spacing `2 pi |x'| sigma' / N` at each closest approach is at most half the gap (`sigma'`
/// the spacing factor of the component's map there, 1 without one).
pub fn first_sizes(
    parts: &[&BoundarySamples],
    base: &[usize],
    near: &[Approach],
    maps: &[Option<Map>],
) -> Vec<f64> {
    let mut n: Vec<f64> = base.iter().map(|&b| b as f64).collect();
    for ap in near {
        for (k, j) in [(ap.a, ap.at_a), (ap.b, ap.at_b)] {
            let b = parts[k];
            // the speed in the parameter of the samples given (2 pi periodic)
            let speed = b.dx[j].abs();
            let t = 2.0 * PI * j as f64 / b.len() as f64;
            let factor = maps[k].as_ref().map_or(1.0, |m| m.density_at(t));
            n[k] = n[k].max(4.0 * PI * speed * factor / ap.gap);
        }
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(c: Cx<f64>, r: f64, n: usize) -> BoundarySamples {
        let t = |j: usize| 2.0 * PI * j as f64 / n as f64;
        BoundarySamples {
            x: (0..n).map(|j| c + Cx::cis(t(j)).scale(r)).collect(),
            dx: (0..n).map(|j| Cx::cis(t(j)).mul_i().scale(r)).collect(),
            ddx: (0..n).map(|j| Cx::cis(t(j)).scale(-r)).collect(),
            shape_velocity: Vec::new(),
            anchors: None,
        }
    }

    #[test]
    fn the_closest_approach_of_two_circles_and_the_first_sizes() {
        let (a, b) = (
            circle(Cx::real(-1.05), 1.0, 64),
            circle(Cx::real(1.05), 1.0, 64),
        );
        let near = approaches(&[&a, &b]);
        assert_eq!(near.len(), 1);
        assert!((near[0].gap - 0.1).abs() < 1e-14, "{near:?}");
        assert_eq!((near[0].at_a, near[0].at_b), (0, 32));
        let n = first_sizes(&[&a, &b], &[16, 16], &near, &[None, None]);
        assert!((n[0] - 40.0 * PI).abs() < 1e-9 && n[0] == n[1], "{n:?}");
        assert!(check_disjoint(&[&a, &b], None, Noun::Body).is_ok());
        let c = circle(Cx::real(-0.5), 1.0, 64);
        let e = check_disjoint(&[&a, &c], None, Noun::Body)
            .unwrap_err()
            .to_string();
        assert!(e.contains("body 0 lies inside body 1"), "{e}");
        let tank = circle(Cx::zero(), 2.0, 64);
        assert!(check_disjoint(&[&a, &tank], Some(1), Noun::Body).is_err());
        let small = circle(Cx::real(0.2), 0.5, 64);
        assert!(check_disjoint(&[&small, &tank], Some(1), Noun::Body).is_ok());
    }
}
