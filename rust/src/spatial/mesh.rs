//! A closed triangulated surface: the checks that make it a body, its moments, its refinement.
//!
//! A mesh is a body when every edge is shared by exactly two faces that run along it in
//! opposite directions (closed, manifold, consistently oriented), it is in one piece, and no
//! face is degenerate. The faces are oriented outward by the sign of the enclosed volume
//! `V = sum_f v0 . (v1 x v2) / 6` (reversed, and said so, if it comes out negative). That the
//! surface does not pass through itself is checked by the panel solve, where it costs nothing
//! (every centroid must see the rest of the surface under the solid angle `-2 pi`).

use super::rigid::{cross, dot, norm, V3};
use crate::error::{Error, Result};
use std::collections::HashMap;

/// A checked, outward-oriented closed triangulated surface (made only by [`Mesh::new`], so its
/// faces name its vertices).
#[derive(Clone, Debug)]
pub struct Mesh {
    vertices: Vec<V3>,
    faces: Vec<[usize; 3]>,
    reversed: bool,
}

/// The smallest and largest size of a mesh (the mean distance of its vertices from their
/// centre): the rescaled solve and its `rho len^5` stay finite doubles.
pub const SIZE_RANGE: (f64, f64) = (1e-30, 1e30);

/// `(area, volume, centroid)` of a closed triangulated surface.
pub type MeshMoments = (f64, f64, V3);

fn corners(v: &[V3], f: &[usize; 3]) -> [V3; 3] {
    [v[f[0]], v[f[1]], v[f[2]]]
}

/// The area, the enclosed volume and the centroid of the enclosed solid, exactly (the
/// divergence theorem on the flat faces: tetrahedra from the vertices' mean, so that a body
/// far from the origin loses nothing to cancellation).
pub fn moments(vertices: &[V3], faces: &[[usize; 3]]) -> MeshMoments {
    let o = mean(vertices, faces);
    let (mut area, mut vol, mut c) = (0.0, 0.0, [0.0; 3]);
    for f in faces {
        let [a, b, d] = corners(vertices, f).map(|p| sub(p, o));
        area += 0.5 * norm(cross(sub(b, a), sub(d, a)));
        let v6 = dot(a, cross(b, d)) / 6.0;
        vol += v6;
        for k in 0..3 {
            c[k] += v6 * (a[k] + b[k] + d[k]) / 4.0;
        }
    }
    (area, vol, std::array::from_fn(|k| o[k] + c[k] / vol))
}

/// The mean of the faces' vertices (each counted as often as faces name it).
fn mean(vertices: &[V3], faces: &[[usize; 3]]) -> V3 {
    let mut c = [0.0; 3];
    for &i in faces.iter().flatten() {
        for k in 0..3 {
            c[k] += vertices[i][k];
        }
    }
    let m = (3 * faces.len()).max(1) as f64;
    c.map(|x| x / m)
}

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// The mean distance of the faces' vertices from their mean (unused vertices ignored): the
/// mesh's size, whatever the coordinates' origin.
fn spread(vertices: &[V3], faces: &[[usize; 3]]) -> f64 {
    let c = mean(vertices, faces);
    let m = (3 * faces.len()).max(1) as f64;
    faces
        .iter()
        .flatten()
        .map(|&i| norm(sub(vertices[i], c)))
        .sum::<f64>()
        / m
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

impl Mesh {
    /// Checks `vertices` and `faces` (module docs) and orients the faces outward.
    pub fn new(vertices: Vec<V3>, mut faces: Vec<[usize; 3]>) -> Result<Self> {
        let nv = vertices.len();
        if faces.len() < 4 {
            return Err(Error::Shape(format!(
                "a closed triangulated surface has at least 4 faces, got {}",
                faces.len()
            )));
        }
        if let Some(i) = vertices
            .iter()
            .position(|p| p.iter().any(|x| !x.is_finite()))
        {
            return Err(Error::Shape(format!(
                "vertex {i} is not finite: {:?}",
                vertices[i]
            )));
        }
        let mut edges: HashMap<(usize, usize), Vec<(usize, bool)>> = HashMap::new();
        for (k, f) in faces.iter().enumerate() {
            if let Some(&i) = f.iter().find(|&&i| i >= nv) {
                return Err(Error::Shape(format!(
                    "face {k} names vertex {i}, but there are {nv} vertices (indices 0 to {})",
                    nv.saturating_sub(1)
                )));
            }
            if f[0] == f[1] || f[1] == f[2] || f[0] == f[2] {
                return Err(Error::Shape(format!("face {k} repeats a vertex: {f:?}")));
            }
            for e in 0..3 {
                let (a, b) = (f[e], f[(e + 1) % 3]);
                edges
                    .entry((a.min(b), a.max(b)))
                    .or_default()
                    .push((k, a < b));
            }
        }
        let size = spread(&vertices, &faces);
        if !(SIZE_RANGE.0..=SIZE_RANGE.1).contains(&size) {
            return Err(Error::Shape(format!(
                "the mesh's size {size:.3e} (the mean distance of its vertices from their centre) \
                 is outside [{:e}, {:e}]: rescale the coordinates",
                SIZE_RANGE.0, SIZE_RANGE.1
            )));
        }
        for (k, f) in faces.iter().enumerate() {
            let [a, b, d] = corners(&vertices, f);
            let (ab, ad, bd) = (sub(b, a), sub(d, a), sub(d, b));
            let twice = norm(cross(ab, ad));
            let longest = norm(ab).max(norm(ad)).max(norm(bd));
            // no area, or a sliver whose normal is lost to rounding
            if twice <= 1e-14 * size * size || twice <= 1e-12 * longest * longest {
                return Err(Error::Shape(format!(
                    "face {k} {f:?} is degenerate (area {:.3e}, longest edge {longest:.3e}): \
                     remove it or merge its vertices",
                    0.5 * twice
                )));
            }
        }
        let (area, _, _) = moments(&vertices, &faces);
        let mut parent: Vec<usize> = (0..faces.len()).collect();
        let mut sorted: Vec<_> = edges.into_iter().collect();
        sorted.sort_unstable_by_key(|(e, _)| *e);
        for ((a, b), uses) in &sorted {
            match uses.as_slice() {
                [(k, _)] => {
                    return Err(Error::Shape(format!(
                        "edge ({a}, {b}) of face {k} belongs to no other face: the surface \
                         must be closed (a watertight mesh)"
                    )))
                }
                [(k, dk), (l, dl)] => {
                    if dk == dl {
                        return Err(Error::Shape(format!(
                            "faces {k} and {l} are oriented inconsistently across edge ({a}, \
                             {b}): both run along it the same way"
                        )));
                    }
                    let (rk, rl) = (find(&mut parent, *k), find(&mut parent, *l));
                    parent[rk] = rl;
                }
                more => {
                    return Err(Error::Shape(format!(
                        "edge ({a}, {b}) belongs to {} faces: the surface must be a manifold \
                         (each edge shared by exactly two faces)",
                        more.len()
                    )))
                }
            }
        }
        let root = find(&mut parent, 0);
        if let Some(k) = (0..faces.len()).find(|&k| find(&mut parent, k) != root) {
            return Err(Error::Shape(format!(
                "the mesh has more than one closed surface (face {k} is not connected to face \
                 0): give one body"
            )));
        }
        let (_, vol, _) = moments(&vertices, &faces);
        if vol.abs() <= 1e-12 * area.powf(1.5) {
            return Err(Error::Shape(format!(
                "the surface encloses no volume (V = {vol:.3e}, area {area:.3e})"
            )));
        }
        let reversed = vol < 0.0;
        if reversed {
            for f in &mut faces {
                f.swap(1, 2);
            }
        }
        Ok(Mesh {
            vertices,
            faces,
            reversed,
        })
    }

    /// The vertices.
    pub fn vertices(&self) -> &[V3] {
        &self.vertices
    }

    /// The faces, outward (counter-clockwise seen from outside).
    pub fn faces(&self) -> &[[usize; 3]] {
        &self.faces
    }

    /// Whether the faces given were oriented inward (and have been reversed).
    pub fn reversed(&self) -> bool {
        self.reversed
    }

    /// The first pair of faces sharing no vertex that cross (an edge of one passes through the
    /// other), or `None`: the surface passing through itself. Bounding boxes prune the pairs;
    /// `O(m^2)` in the worst case, for the meshes the panel solve takes.
    pub fn crossing(&self) -> Option<(usize, usize)> {
        let t = self.triangles();
        let boxes: Vec<(V3, V3)> = t
            .iter()
            .map(|x| {
                let lo = std::array::from_fn(|k| x[0][k].min(x[1][k]).min(x[2][k]));
                let hi = std::array::from_fn(|k| x[0][k].max(x[1][k]).max(x[2][k]));
                (lo, hi)
            })
            .collect();
        for i in 0..t.len() {
            for j in i + 1..t.len() {
                let (a, b) = (&boxes[i], &boxes[j]);
                if (0..3).any(|k| a.1[k] < b.0[k] || b.1[k] < a.0[k]) {
                    continue;
                }
                if self.faces[i].iter().any(|v| self.faces[j].contains(v)) {
                    continue;
                }
                let pierces = |p: &[V3; 3], q: &[V3; 3]| {
                    (0..3).any(|e| segment_hits(p[e], p[(e + 1) % 3], q))
                };
                if pierces(&t[i], &t[j]) || pierces(&t[j], &t[i]) {
                    return Some((i, j));
                }
            }
        }
        None
    }

    /// The faces as triangles of points.
    pub fn triangles(&self) -> Vec<[V3; 3]> {
        self.faces
            .iter()
            .map(|f| corners(&self.vertices, f))
            .collect()
    }

    /// `(area, volume, centroid)`.
    pub fn moments(&self) -> MeshMoments {
        moments(&self.vertices, &self.faces)
    }
}

/// Whether the segment `p q` passes through the triangle `t` (Möller–Trumbore, the ends and
/// the triangle's edges included to rounding).
fn segment_hits(p: V3, q: V3, t: &[V3; 3]) -> bool {
    let d = sub(q, p);
    let (e1, e2) = (sub(t[1], t[0]), sub(t[2], t[0]));
    let h = cross(d, e2);
    let det = dot(e1, h);
    let scale = norm(d) * norm(e1) * norm(e2);
    if det.abs() <= 1e-14 * scale {
        return false; // parallel to the plane
    }
    let s = sub(p, t[0]);
    let u = dot(s, h) / det;
    let qv = cross(s, e1);
    let v = dot(d, qv) / det;
    let w = dot(e2, qv) / det;
    let eps = 1e-12;
    u >= -eps && v >= -eps && u + v <= 1.0 + eps && (-eps..=1.0 + eps).contains(&w)
}

/// Each triangle cut into four by its edges' midpoints: the same flat faces, panels half as
/// large.
pub fn refine(t: &[[V3; 3]]) -> Vec<[V3; 3]> {
    let mid = |a: V3, b: V3| -> V3 { std::array::from_fn(|k| 0.5 * (a[k] + b[k])) };
    let mut out = Vec::with_capacity(4 * t.len());
    for [a, b, c] in t.iter().copied() {
        let (ab, bc, ca) = (mid(a, b), mid(b, c), mid(c, a));
        out.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn octahedron() -> (Vec<V3>, Vec<[usize; 3]>) {
        let v = vec![
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
        ];
        let f = vec![
            [0, 2, 4],
            [2, 1, 4],
            [1, 3, 4],
            [3, 0, 4],
            [2, 0, 5],
            [1, 2, 5],
            [3, 1, 5],
            [0, 3, 5],
        ];
        (v, f)
    }

    #[test]
    fn refinement_keeps_the_polyhedron_and_inward_faces_are_reversed() {
        let (v, f) = octahedron();
        let m = Mesh::new(v.clone(), f.clone()).unwrap();
        assert!(!m.reversed());
        let (area, vol, _) = m.moments();
        assert!((vol - 4.0 / 3.0).abs() < 1e-15 && (area - 4.0 * 3f64.sqrt()).abs() < 1e-14);
        let fine = refine(&refine(&m.triangles()));
        let a: f64 = fine.iter().map(|t| super::super::panels::frame(t).2).sum();
        assert!((a - area).abs() < 1e-13 && fine.len() == 128);
        let inward: Vec<[usize; 3]> = f.iter().map(|t| [t[0], t[2], t[1]]).collect();
        let r = Mesh::new(v.clone(), inward).unwrap();
        assert!(r.reversed() && (r.moments().1 - vol).abs() < 1e-15);
        let open = Mesh::new(v, f[1..].to_vec()).unwrap_err().to_string();
        assert!(open.contains("belongs to no other face"), "{open}");
    }
}
