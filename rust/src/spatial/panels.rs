//! Exact integrals of the Laplace kernels over a flat triangle, for the panel solve on a mesh
//! ([`super::panel_solve`]).
//!
//! For a triangle `T = (v0, v1, v2)` with the unit normal `n` of `(v1 - v0) x (v2 - v0)` and a
//! point `x`:
//! - the double layer `∫_T (x - y) . n / |x - y|^3 dS_y`, the solid angle under which `x`
//!   sees `T` (positive on the side `n` points to), by van Oosterom and Strackee's formula
//!   `-2 atan2(a . (b x c), abc + (a . b) c + (a . c) b + (b . c) a)` with `a = v0 - x`, ...;
//! - the single layer `∫_T dS_y / |x - y|` in closed form (Wilton et al. 1984, Graglia 1993):
//!   with `h` the height of `x` over the plane and, per edge from `p` to `q` with unit
//!   direction `t` and outward in-plane normal `u = t x n`, `P = (p - x) . u`,
//!   `s^- = (p - x) . t`, `s^+ = (q - x) . t`, `R^± = |x - {p, q}|`, `R_0^2 = P^2 + h^2`:
//!   `sum_edges P ln((R^+ + s^+) / (R^- + s^-)) - |h| [atan(P s^+ / (R_0^2 + |h| R^+))
//!   - atan(P s^- / (R_0^2 + |h| R^-))]`, where the arctangents sum to the solid angle
//!   `|Omega|` (so the two kernels share it).
//!
//! Both are exact for any `x`, on the plane or off it, inside the triangle or not.

use super::rigid::{cross, dot, norm, V3};

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// A flat triangle with what the kernels need of it, made once per panel: the corners, the unit
/// normal, and per edge `k` (from corner `k` to `k + 1`) its unit direction, its outward
/// in-plane normal and its length.
#[derive(Clone, Copy, Debug)]
pub struct Panel {
    v: [V3; 3],
    n: V3,
    t: [V3; 3],
    u: [V3; 3],
    len: [f64; 3],
}

impl Panel {
    /// The panel of the triangle `t` (not degenerate: [`super::mesh::Mesh`] checks).
    pub fn new(t: &[V3; 3]) -> Self {
        let e = cross(sub(t[1], t[0]), sub(t[2], t[0]));
        let le = norm(e);
        let n = e.map(|x| x / le);
        let mut out = Panel {
            v: *t,
            n,
            t: [[0.0; 3]; 3],
            u: [[0.0; 3]; 3],
            len: [0.0; 3],
        };
        for k in 0..3 {
            let d = sub(t[(k + 1) % 3], t[k]);
            let ld = norm(d);
            out.t[k] = d.map(|x| x / ld);
            out.u[k] = cross(out.t[k], n);
            out.len[k] = ld;
        }
        out
    }
}

/// `(∫_T (x - y) . n / |x - y|^3 dS_y, ∫_T dS_y / |x - y|)`: the signed solid angle under
/// which `x` sees the panel, and the single layer (module docs), sharing the corners'
/// offsets and distances.
pub fn kernels(x: V3, p: &Panel) -> (f64, f64) {
    let d = [sub(p.v[0], x), sub(p.v[1], x), sub(p.v[2], x)];
    let r = [norm(d[0]), norm(d[1]), norm(d[2])];
    let num = dot(d[0], cross(d[1], d[2]));
    let omega = if num.abs() <= 1e-14 * r[0] * r[1] * r[2] {
        // on the triangle's plane (to rounding): no angle outside the triangle, and the
        // principal value inside; atan2's branch at den < 0 would give ±2 pi
        0.0
    } else {
        let den = r[0] * r[1] * r[2]
            + dot(d[0], d[1]) * r[2]
            + dot(d[0], d[2]) * r[1]
            + dot(d[1], d[2]) * r[0];
        -2.0 * num.atan2(den)
    };
    let h = -dot(d[0], p.n);
    let ah = h.abs();
    let mut single = 0.0;
    for k in 0..3 {
        let k1 = (k + 1) % 3;
        let pp = dot(d[k], p.u[k]);
        // an edge whose line passes through x's foot adds nothing (the factor P)
        if pp.abs() <= 1e-14 * p.len[k] {
            continue;
        }
        let (sm, sp) = (dot(d[k], p.t[k]), dot(d[k1], p.t[k]));
        let (rm, rp) = (r[k], r[k1]);
        let r02 = pp * pp + h * h;
        single += pp * edge_log(sm, sp, rm, rp, r02);
    }
    // the edges' arctangent terms sum to the solid angle: sum_e [atan(P s^+ / (R_0^2 + |h|
    // R^+)) - atan(P s^- / (R_0^2 + |h| R^-))] = |Omega|
    (omega, single - ah * omega.abs())
}

/// `∫_T (x - y) . n / |x - y|^3 dS_y`: the signed solid angle of `T` seen from `x`.
pub fn solid_angle(x: V3, t: &[V3; 3]) -> f64 {
    kernels(x, &Panel::new(t)).0
}

/// `ln((R^+ + s^+) / (R^- + s^-))`, written so that no end cancels: with
/// `(R + s)(R - s) = R_0^2` at both ends, the ratio is `(R^- - s^-) / (R^+ - s^+)` when both
/// `s` are negative, and when the edge straddles the foot (`s^- < 0 <= s^+`) the lower end is
/// `ln(R_0^2) - ln(R^- - s^-)`.
fn edge_log(sm: f64, sp: f64, rm: f64, rp: f64, r02: f64) -> f64 {
    if sm >= 0.0 {
        ((rp + sp) / (rm + sm)).ln()
    } else if sp <= 0.0 {
        ((rm - sm) / (rp - sp)).ln()
    } else {
        ((rp + sp) * (rm - sm)).ln() - r02.ln()
    }
}

/// `∫_T dS_y / |x - y|` in closed form (module docs).
pub fn single_layer(x: V3, t: &[V3; 3]) -> f64 {
    kernels(x, &Panel::new(t)).1
}

/// The centroid, the unit normal and the area of a triangle.
pub fn frame(t: &[V3; 3]) -> (V3, V3, f64) {
    let e = cross(sub(t[1], t[0]), sub(t[2], t[0]));
    let le = norm(e);
    let c = std::array::from_fn(|k| (t[0][k] + t[1][k] + t[2][k]) / 3.0);
    (c, [e[0] / le, e[1] / le, e[2] / le], 0.5 * le)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::legendre::gauss_legendre;

    /// `∫_T f dS` by Duffy's map on the three sub-triangles from `x`'s foot (so that `1/R`
    /// and `(x - y) . n / R^3` at or near `x` are integrated accurately): Gauss–Legendre of
    /// `q` points on each side of the square.
    fn duffy(x: V3, t: &[V3; 3], q: usize, f: impl Fn(V3) -> f64) -> f64 {
        let (_, n, _) = frame(t);
        let h = dot(sub(x, t[0]), n);
        let foot: V3 = std::array::from_fn(|k| x[k] - h * n[k]);
        let (g, w) = gauss_legendre(q);
        let mut sum = 0.0;
        for k in 0..3 {
            let (p, r) = (t[k], t[(k + 1) % 3]);
            // signed area of (foot, p, r) relative to T: negative outside the edge
            let sa = 0.5 * dot(cross(sub(p, foot), sub(r, foot)), n);
            for (a, wa) in g.iter().zip(&w) {
                for (b, wb) in g.iter().zip(&w) {
                    // s = sigma^3 grades the nodes towards x's foot (a near-singular peak)
                    let (sg, tt) = (0.5 * (a + 1.0), 0.5 * (b + 1.0));
                    let s = sg * sg * sg;
                    // y = foot + s (p - foot) + s tt (r - p), Jacobian 2 area s ds dtt
                    let y: V3 = std::array::from_fn(|i| {
                        foot[i] + s * (p[i] - foot[i]) + s * tt * (r[i] - p[i])
                    });
                    sum += 0.25 * wa * wb * 2.0 * sa * s * 3.0 * sg * sg * f(y);
                }
            }
        }
        sum
    }

    fn tri() -> [V3; 3] {
        [[0.1, -0.2, 0.05], [1.3, 0.1, -0.2], [0.2, 0.9, 0.3]]
    }

    #[test]
    fn solid_angle_and_single_layer_match_quadrature() {
        let t = tri();
        let (c, n, _) = frame(&t);
        let points: [V3; 6] = [
            std::array::from_fn(|k| c[k] + 0.3 * n[k]),
            std::array::from_fn(|k| c[k] - 0.02 * n[k]),
            [2.0, 1.5, -1.0],
            std::array::from_fn(|k| t[0][k] + 0.01 * n[k] + 0.3 * (t[1][k] - t[0][k])),
            std::array::from_fn(|k| c[k] + 0.7 * (t[1][k] - c[k])),
            // on the plane, outside the triangle
            std::array::from_fn(|k| {
                t[1][k] + 0.4 * (t[1][k] - t[2][k]) + 0.3 * (t[1][k] - t[0][k])
            }),
        ];
        for x in points {
            let d = |y: V3| {
                let r = sub(x, y);
                let l = norm(r);
                dot(r, n) / (l * l * l)
            };
            let s = |y: V3| 1.0 / norm(sub(x, y));
            // on the plane the double layer's integrand vanishes (its quadrature is 0 / 0)
            let on_plane = dot(sub(x, t[0]), n).abs() < 1e-15;
            let qd = if on_plane { 0.0 } else { duffy(x, &t, 64, d) };
            let qs = duffy(x, &t, 64, s);
            assert!(
                (solid_angle(x, &t) - qd).abs() < 1e-11,
                "{x:?} {qd} {}",
                solid_angle(x, &t)
            );
            assert!(
                (single_layer(x, &t) - qs).abs() < 1e-11,
                "{x:?} {qs} {}",
                single_layer(x, &t)
            );
        }
    }

    #[test]
    fn a_closed_surface_subtends_the_full_angle() {
        // a tetrahedron, faces outward: -4 pi inside, 0 outside, -2 pi on a face
        let v: [V3; 4] = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        let faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        let total = |x: V3| -> f64 {
            faces
                .iter()
                .map(|f| solid_angle(x, &[v[f[0]], v[f[1]], v[f[2]]]))
                .sum()
        };
        let pi = std::f64::consts::PI;
        assert!((total([0.2, 0.2, 0.2]) + 4.0 * pi).abs() < 1e-13);
        assert!(total([1.0, 1.0, 1.0]).abs() < 1e-13);
        assert!((total([0.2, 0.3, 0.0]) + 2.0 * pi).abs() < 1e-13);
    }
}
