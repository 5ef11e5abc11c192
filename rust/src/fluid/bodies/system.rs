//! The Nyström system of the exterior Neumann problem for several bodies (and a fixed wall).
//!
//! The fluid occupies the region outside every body (and inside the container, when there is
//! one). With `n` the normal of each boundary component pointing into the fluid, Green's
//! representation of the potential is the same as for one body ([`super::super::bie`]):
//!
//! `(1/2) psi(x) - \oint_Gamma d_{n_y} Phi(x, y) psi(y) ds_y = - \oint_Gamma Phi(x, y) g(y) ds_y`,
//!
//! with `Gamma` the union of the components. Each component's own block is the one-body
//! discretisation (Kress's logarithmic splitting for the single layer, the curvature limit on the
//! diagonal of the double layer). The blocks between two components have smooth kernels and take
//! the plain trapezoid rule; they are peaked on the scale of the gap, which the resolution must
//! see (see [`super::geometry`]).
//!
//! **Circulation.** `psi` is single-valued, so the potential solved for has zero circulation
//! around every body: Kelvin's theorem for a fluid started from rest (the policy; a circulation
//! would add a multivalued harmonic function per body). Without a container the operator
//! `(1/2) I - K` is injective for any number of bodies: a null vector would make the double-layer
//! potential of `psi` vanish inside every body, hence have zero Neumann data and decay outside,
//! hence vanish in the fluid too, so `psi` (its jump) would be zero.
//!
//! **Container.** The container's samples are traversed clockwise, so that its normal points
//! into the fluid like the bodies'. In the bounded fluid the Neumann problem fixes `psi` up to a
//! constant, and `(1/2) I - K` has the constants as null space. The rank-one term
//! `1 (w |x'|)^T / L` over the container's nodes (its mean value) removes it and picks the
//! solution with zero mean on the wall; the energy `-rho \oint psi g ds` does not depend on the
//! constant, because every body's rigid data has zero flux.

use super::super::bie::{kernels, Kernels, Nodes};
use super::super::dense::{lu_solve_in_place, parallelism, tiled};
use crate::error::{require_finite_result, Result};
use crate::memory;
use crate::scalar::Cx;
use crate::shape::BoundarySamples;
use faer::Mat;
use std::f64::consts::PI;

/// What the solve is called in messages.
pub const WHAT: &str = "the many-body boundary integral equation";

/// One boundary component at one resolution.
pub struct Component {
    /// Its samples (a container's traversed clockwise: the normal into the fluid).
    pub samples: BoundarySamples,
    /// Whether it is the fixed container (no unknown velocity, zero Neumann data).
    pub wall: bool,
}

/// The samples of a container, traversed clockwise: node `j` is the counter-clockwise node
/// `(N - j) mod N`, `x'` changes sign and `x''` does not.
pub fn reversed(b: BoundarySamples) -> BoundarySamples {
    let n = b.len();
    let at = |j: usize| (n - j) % n;
    BoundarySamples {
        x: (0..n).map(|j| b.x[at(j)]).collect(),
        dx: (0..n).map(|j| -b.dx[at(j)]).collect(),
        ddx: (0..n).map(|j| b.ddx[at(j)]).collect(),
        shape_velocity: Vec::new(),
        anchors: b
            .anchors
            .as_ref()
            .map(|a| (0..n).map(|j| a[at(j)]).collect()),
    }
}

/// The assembled system of one resolution: `a psi = rhs` with one column per rigid field of
/// each body, and what the energy and its derivatives need.
pub(in crate::fluid) struct Assembled<'p> {
    /// The node data of each component.
    pub nodes: Vec<Nodes<'p>>,
    /// Where each component's nodes start.
    pub offsets: Vec<usize>,
    /// The components that are bodies (not the wall), in order.
    pub bodies: Vec<usize>,
    /// `data[f][q][j]`: Neumann data of rigid field `q` of body `bodies[f]` at its node `j`.
    pub data: Vec<Vec<Vec<f64>>>,
    /// The matrix `(1/2) I - K` (plus the wall's rank-one term).
    pub a: Mat<f64>,
    /// The right-hand sides `-S g`.
    pub rhs: Mat<f64>,
    /// Each component's own single-layer block (row-major), which rigid motions leave alone.
    pub self_sl: Vec<Vec<f64>>,
}

/// The rigid fields' Neumann data `V.n` on body `b`: `V = 1, i, i x`.
pub(in crate::fluid) fn rigid_data(nodes: &Nodes<'_>) -> Vec<Vec<f64>> {
    let b = nodes.b;
    let fields = vec![
        vec![Cx::real(1.0); b.len()],
        vec![Cx::i(); b.len()],
        b.x.iter().map(|x| x.mul_i()).collect(),
    ];
    nodes.neumann_data(&fields)
}

/// Assembles the system on the given components.
pub(in crate::fluid) fn assemble(parts: &[Component]) -> Result<Assembled<'_>> {
    let nodes: Vec<Nodes<'_>> = parts.iter().map(|p| Nodes::new(&p.samples)).collect();
    let offsets: Vec<usize> = parts
        .iter()
        .scan(0, |acc, p| {
            let at = *acc;
            *acc += p.samples.len();
            Some(at)
        })
        .collect();
    let total: usize = parts.iter().map(|p| p.samples.len()).sum();
    let bodies: Vec<usize> = (0..parts.len()).filter(|&k| !parts[k].wall).collect();
    let nf = 3 * bodies.len();
    // the rigid fields of body k live on its nodes only: 1, i, i x (rotation about the origin)
    let data: Vec<Vec<Vec<f64>>> = bodies.iter().map(|&k| rigid_data(&nodes[k])).collect();
    let mut a = memory::mat(WHAT, total, total, |_, _| 0.0)?;
    let mut rhs = memory::mat(WHAT, total, nf, |_, _| 0.0)?;
    let mut self_sl = Vec::with_capacity(nodes.len());
    for (ka, pa) in nodes.iter().enumerate() {
        let (oa, na) = (offsets[ka], pa.b.len());
        // the component's own block, as for one body
        let Kernels { dl, sl, .. } = kernels(pa, false)?;
        tiled(na, |i, j| a[(oa + i, oa + j)] = dl[i * na + j])?;
        if let Some(f) = bodies.iter().position(|&k| k == ka) {
            own_block(&mut rhs, &sl, oa, na, f, &data[f]);
        }
        self_sl.push(sl);
        // the blocks of the other components acting on this one's nodes
        for (kb, pb) in nodes.iter().enumerate() {
            if kb == ka {
                continue;
            }
            let (ob, nb) = (offsets[kb], pb.b.len());
            let c = pb.w / (2.0 * PI);
            let field = bodies.iter().position(|&k| k == kb);
            for i in 0..na {
                if i % 64 == 0 {
                    crate::cancel::check()?;
                }
                let xi = pa.b.x[i];
                let mut acc = [0.0; 3];
                for j in 0..nb {
                    let d = xi - pb.b.x[j];
                    let r2 = d.norm_sqr();
                    a[(oa + i, ob + j)] = -c * d.dot(pb.normal[j]) * pb.speed[j] / r2;
                    if let Some(f) = field {
                        // S_ij = w Phi(x_i, y_j) |y_j'|, Phi = -log(r) / (2 pi)
                        let s = -pb.w * r2.ln() / (4.0 * PI) * pb.speed[j];
                        for (q, acc) in acc.iter_mut().enumerate() {
                            *acc += s * data[f][q][j];
                        }
                    }
                }
                if let Some(f) = field {
                    for (q, acc) in acc.iter().enumerate() {
                        rhs[(oa + i, 3 * f + q)] = -acc;
                    }
                }
            }
        }
    }
    if let Some(kw) = parts.iter().position(|p| p.wall) {
        // the rank-one term that fixes the constant: the container's mean value
        let (ow, pw) = (offsets[kw], &nodes[kw]);
        let length: f64 = pw.speed.iter().sum::<f64>() * pw.w;
        for j in 0..pw.b.len() {
            let m = pw.w * pw.speed[j] / length;
            for i in 0..total {
                a[(i, ow + j)] += m;
            }
        }
    }
    Ok(Assembled {
        nodes,
        offsets,
        bodies,
        data,
        a,
        rhs,
        self_sl,
    })
}

impl Assembled<'_> {
    /// `K_pq = -rho \oint psi_p g_q ds` over the bodies (the wall's data is zero), with `psi`
    /// the solution columns and `data` the Neumann data (values or their derivatives), not
    /// symmetrised.
    pub fn energy(&self, psi: &Mat<f64>, data: &[Vec<Vec<f64>>], rho: f64) -> Vec<f64> {
        let nf = 3 * self.bodies.len();
        let mut out = vec![0.0; nf * nf];
        for p in 0..nf {
            for (f, &k) in self.bodies.iter().enumerate() {
                let (ok, nd) = (self.offsets[k], &self.nodes[k]);
                for q in 0..3 {
                    let e: f64 = (0..nd.b.len())
                        .map(|j| psi[(ok + j, p)] * data[f][q][j] * nd.speed[j])
                        .sum();
                    out[p * nf + 3 * f + q] = -rho * nd.w * e;
                }
            }
        }
        out
    }
}

/// `r[own rows, field f] -= S_kk g` for a body's own single-layer block (the
/// right-hand side `-S g` and its rates: rigid motions leave the block alone).
pub(super) fn own_block(
    r: &mut Mat<f64>,
    sl: &[f64],
    oa: usize,
    na: usize,
    f: usize,
    g: &[Vec<f64>],
) {
    for (q, g) in g.iter().enumerate() {
        for i in 0..na {
            let s: f64 = (0..na).map(|j| sl[i * na + j] * g[j]).sum();
            r[(oa + i, 3 * f + q)] -= s;
        }
    }
}

/// Symmetrises a square row-major matrix in place.
pub fn symmetrise(m: &mut [f64], n: usize) {
    for p in 0..n {
        for q in 0..p {
            let v = 0.5 * (m[p * n + q] + m[q * n + p]);
            m[p * n + q] = v;
            m[q * n + p] = v;
        }
    }
}

/// The fluid kinetic-energy form `(3K, 3K)` (row-major, density included) over
/// `(v_x, v_y, omega)` of each body in turn, rotation about the coordinates' origin, from one
/// solve on the given components.
pub fn form(parts: &[Component], rho: f64) -> Result<Vec<f64>> {
    let mut sys = assemble(parts)?;
    let total = sys.a.nrows();
    let mut psi = std::mem::replace(&mut sys.rhs, Mat::new());
    lu_solve_in_place(&mut sys.a, &mut psi, parallelism(total), WHAT)?;
    let mut out = sys.energy(&psi, &sys.data, rho);
    symmetrise(&mut out, 3 * sys.bodies.len());
    require_finite_result("the many-body added-mass matrix", &out)?;
    Ok(out)
}
