//! The exterior Neumann problem outside a star-shaped surface by exterior multipoles
//! (a Trefftz least-squares method), with its error estimate.
//!
//! The surface is `x = r(theta, phi) e_r`. The decaying potential is sought as
//! `phi = sum_{l <= L} sum_m c_lm r^-(l+1) Y_lm`, which is harmonic outside the surface for
//! any coefficients, and the Neumann data `d phi / dn = g` are met in the least-squares sense
//! of `L^2(dS)`, on a product grid of Gauss–Legendre nodes in `cos theta` and equispaced
//! nodes in `phi` (exact for the sphere's band-limited products, spectrally accurate for a smooth
//! surface). The exterior multipoles' normal derivatives are complete on such surfaces, and
//! for a smooth near-spherical one the error falls geometrically in `L`, at a rate set by how
//! far into the body the potential continues analytically; `L` is raised until two successive
//! degrees agree to the tolerance, or the solve fails with [`Error::Solver`].
//!
//! With `N dS = (r^2 e_r - r r_theta e_theta - r (r_phi / sin theta) e_phi) d(cos theta) d phi`,
//! `N . grad(r^-(l+1) Y) = r^-(l+2) (-(l+1) r^2 Y - r r_theta Y_theta - r r_phi Y_phi / sin^2
//! theta)`. The fluid's kinetic-energy form is `K_ij = -rho int phi_i g_j dS` (the normal points
//! into the fluid), symmetric up to the discretisation's error, which counts in the estimate.
//!
//! In 3-D a source `1/r` has finite energy, so the `l = 0` term is always kept: a volume change
//! needs no monopole policy (the rigid motions have no flux, and their `c_00` is zero to the
//! solve's accuracy).

use super::harmonics::{legendre, real_harmonics};
use super::rigid::{cross, M6};
use crate::error::{Error, Result};
use crate::memory;
use crate::quadrature::legendre::gauss_legendre;
use faer::linalg::solvers::SolveLstsq;

/// A star-shaped closed surface about the origin.
pub trait Star: Sync {
    /// `(r, dr/dtheta, dr/dphi)` at `(theta, phi)`, `0 < theta < pi`.
    fn radius(&self, theta: f64, phi: f64) -> (f64, f64, f64);
    /// The largest harmonic degree in `r` (a grid that resolves the surface needs about
    /// `4 (band + 1)` rings); 16 unless the surface says.
    fn band(&self) -> usize {
        16
    }
    /// The smallest `r`, for admissibility checks: a product grid of `max(64, 4 (band + 1))`
    /// Gauss–Legendre rings by twice as many meridians, both poles, then a local pattern search
    /// from the four lowest grid points down to a step of `1e-12` rad.
    fn min_radius(&self) -> f64 {
        let nt = (4 * (self.band() + 1)).max(64);
        let nph = 2 * nt;
        let r = |t: f64, p: f64| self.radius(t.clamp(0.0, std::f64::consts::PI), p).0;
        let mut low: Vec<(f64, f64, f64)> = vec![
            (r(0.0, 0.0), 0.0, 0.0),
            (r(std::f64::consts::PI, 0.0), std::f64::consts::PI, 0.0),
        ];
        let (x, _) = gauss_legendre(nt);
        for c in x {
            let t = c.acos();
            for k in 0..nph {
                let p = 2.0 * std::f64::consts::PI * k as f64 / nph as f64;
                low.push((r(t, p), t, p));
            }
        }
        low.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut best = low[0].0;
        let h0 = std::f64::consts::PI / nt as f64;
        for &(mut v, mut t, mut p) in low.iter().take(4) {
            let mut h = h0;
            while h > 1e-12 {
                let mut moved = false;
                for (dt, dp) in [(h, 0.0), (-h, 0.0), (0.0, h), (0.0, -h)] {
                    let w = r(t + dt, p + dp);
                    if w < v {
                        (v, t, p, moved) =
                            (w, (t + dt).clamp(0.0, std::f64::consts::PI), p + dp, true);
                    }
                }
                if !moved {
                    h *= 0.5;
                }
            }
            best = best.min(v);
        }
        best
    }
}

/// One quadrature node of the surface: its point `x`, `N = n dS / (d cos theta d phi)` and the
/// weight of `d cos theta d phi`.
#[derive(Clone, Copy, Debug)]
pub struct Node {
    /// The point.
    pub x: [f64; 3],
    /// The area-weighted normal per unit `d cos theta d phi`, pointing into the fluid.
    pub n: [f64; 3],
    /// The product weight.
    pub w: f64,
    /// The polar angle of the node on the parameter sphere.
    pub theta: f64,
    /// The azimuth of the node on the parameter sphere.
    pub phi: f64,
}

/// The product grid with `nt` nodes in `cos theta` and `2 nt` in `phi`, with each ring's
/// Legendre tables at degree `lmax`.
pub(super) struct Grid {
    pub(super) nodes: Vec<Node>,
    /// `(r, r_theta, r_phi / sin theta, theta, phi)` per node.
    pub(super) polar: Vec<[f64; 5]>,
    /// Each ring's Legendre tables `(P_lm, dP_lm/dtheta)`.
    pub(super) rings: Vec<(Vec<f64>, Vec<f64>)>,
    /// Nodes per ring.
    pub(super) per_ring: usize,
}

pub(super) fn grid(surface: &dyn Star, nt: usize, lmax: usize) -> Grid {
    let nph = 2 * nt;
    let (xs, ws) = gauss_legendre(nt);
    let mut nodes = Vec::with_capacity(nt * nph);
    let mut polar = Vec::with_capacity(nt * nph);
    let mut rings = Vec::with_capacity(nt);
    let half = (lmax + 1) * (lmax + 2) / 2;
    for (c, wt) in xs.iter().zip(&ws) {
        let s = (1.0 - c * c).sqrt();
        let th = c.acos();
        let (mut p, mut dp) = (vec![0.0; half], vec![0.0; half]);
        legendre(lmax, *c, s, &mut p, &mut dp);
        rings.push((p, dp));
        for k in 0..nph {
            let ph = 2.0 * std::f64::consts::PI * k as f64 / nph as f64;
            let (r, rt, rp) = surface.radius(th, ph);
            let (sp, cp) = ph.sin_cos();
            let er = [s * cp, s * sp, *c];
            let et = [c * cp, c * sp, -s];
            let ep = [-sp, cp, 0.0];
            let rps = rp / s;
            let n = std::array::from_fn(|i| r * r * er[i] - r * rt * et[i] - r * rps * ep[i]);
            nodes.push(Node {
                x: [r * er[0], r * er[1], r * er[2]],
                n,
                w: wt * 2.0 * std::f64::consts::PI / nph as f64,
                theta: th,
                phi: ph,
            });
            polar.push([r, rt, rps, th, ph]);
        }
    }
    Grid {
        nodes,
        polar,
        rings,
        per_ring: nph,
    }
}

/// The nodes a solve at degree `lmax` uses (`nt = ceil(1.5 (lmax + 1)) + 2` rings).
pub fn rings_for(lmax: usize) -> usize {
    (3 * (lmax + 1)).div_ceil(2) + 2
}

/// The fluid's kinetic-energy form at degree `lmax` for the Neumann data `data(node, out)`
/// (`out[j] = U_j . N`, `k` columns): `K = -rho int phi_i g_j dS`, not symmetrised.
pub fn form_at(
    surface: &dyn Star,
    lmax: usize,
    k: usize,
    rho: f64,
    data: &dyn Fn(&Node, &mut [f64]),
) -> Result<Vec<f64>> {
    let nt = rings_for(lmax);
    let g = grid(surface, nt, lmax);
    let q = g.nodes.len();
    let p = (lmax + 1) * (lmax + 1);
    // the matrix, faer's QR of it (a copy and its Householder blocks), the potentials; the data
    // with the solve's copy of it and the weighted data; the solution
    let bytes = (4 * q * p + 3 * q * k + p * k) * 8;
    let _hold = memory::reserve_sized(
        "the star-shaped 3-D solve",
        &format!("at degree L={lmax} ({q} nodes, {p} multipoles)"),
        bytes,
        "lower max_degree or relax solver_tol",
    )?;
    let mut a = memory::mat("the multipole matrix", q, p, |_, _| 0.0)?;
    let mut rhs = memory::mat("the Neumann data", q, k, |_, _| 0.0)?;
    let mut vals = memory::zeros("the multipole potentials", q * p, 0.0)?;
    let (mut y, mut yt, mut yp) = (vec![0.0; p], vec![0.0; p], vec![0.0; p]);
    let mut col = vec![0.0; k];
    let mut gw = memory::zeros("the weighted Neumann data", q * k, 0.0)?;
    for (iq, (node, pol)) in g.nodes.iter().zip(&g.polar).enumerate() {
        if iq % g.per_ring == 0 {
            crate::cancel::check()?;
        }
        let (pt, dpt) = &g.rings[iq / g.per_ring];
        real_harmonics(lmax, pol[4], pt, dpt, &mut y, &mut yt, &mut yp);
        let [r, rt, rps, th, _] = *pol;
        let s = th.sin();
        let nn = (node.n[0] * node.n[0] + node.n[1] * node.n[1] + node.n[2] * node.n[2]).sqrt();
        let scale = (node.w / nn).sqrt();
        let inv = 1.0 / r;
        let mut rl = inv; // r^-(l+1)
        for l in 0..=lmax {
            let lf = l as f64;
            for idx in l * l..(l + 1) * (l + 1) {
                let dn = rl
                    * inv
                    * (-(lf + 1.0) * r * r * y[idx] - r * rt * yt[idx] - r * rps * yp[idx] / s);
                a[(iq, idx)] = dn * scale;
                vals[iq * p + idx] = rl * y[idx];
            }
            rl *= inv;
        }
        data(node, &mut col);
        for j in 0..k {
            rhs[(iq, j)] = col[j] * scale;
            gw[iq * k + j] = col[j] * node.w;
        }
    }
    // the rows carry sqrt(w / |N|): g sqrt(w |N|) = (U . N) sqrt(w / |N|)
    let sol = a.qr().solve_lstsq(&rhs);
    let mut form = vec![0.0; k * k];
    for iq in 0..q {
        for i in 0..k {
            let phi: f64 = (0..p).map(|c| vals[iq * p + c] * sol[(c, i)]).sum();
            for j in 0..k {
                form[i * k + j] -= rho * phi * gw[iq * k + j];
            }
        }
    }
    if form.iter().any(|v| !v.is_finite()) {
        return Err(Error::Solver(format!(
            "the star-shaped 3-D solve at degree L={lmax} is not finite: the body is too far from \
             a sphere for exterior multipoles (min r = {:.3e} on the unit-size body); use a \
             smaller deformation",
            surface.min_radius()
        )));
    }
    Ok(form)
}

/// What an adaptive 3-D solve did.
#[derive(Clone, Debug, PartialEq)]
pub struct Info {
    /// The solver's name: `"star"`.
    pub method: &'static str,
    /// The accepted resolution (the multipole degree `L`).
    pub n: usize,
    /// Estimated relative error (max-norm over the largest entry).
    pub estimate: f64,
    /// The tolerance.
    pub tol: f64,
    /// `(n, estimate)` of every degree compared with the one below it (the first degree solved
    /// has none, so it is not listed).
    pub tried: Vec<(usize, f64)>,
}

/// The degrees tried by the adaptive solve, up to `max` (at least 12): from `start` (kept in
/// `[4, max - 4]`) by steps of about a quarter, rounded to multiples of 4, and no two successive
/// degrees less than 4 apart (a short last step is merged into `max`), so every comparison
/// measures the error of the coarser degree.
pub fn ladder(start: usize, max: usize) -> Vec<usize> {
    let mut out = vec![];
    let mut l = start.max(4).min(max.saturating_sub(4)).max(1);
    while l < max {
        out.push(l);
        l = (l + l / 4).max(l + 4).div_ceil(4) * 4;
    }
    if out.len() > 1 && max - out[out.len() - 1] < 4 {
        out.pop();
    }
    out.push(max);
    out
}

/// Relative max-norm difference and asymmetry of `k x k` forms.
pub fn difference(a: &[f64], b: &[f64], k: usize) -> f64 {
    let big = a.iter().map(|v| v.abs()).fold(f64::MIN_POSITIVE, f64::max);
    let mut d = 0.0_f64;
    for i in 0..k {
        for j in 0..k {
            d = d
                .max((a[i * k + j] - b[i * k + j]).abs())
                .max((a[i * k + j] - a[j * k + i]).abs());
        }
    }
    d / big
}

/// The adaptive form: degrees from `max(start, band + 4)` until two successive ones agree to
/// `tol`; returns the symmetrised finer form and what was done.
pub fn adaptive_form(
    surface: &dyn Star,
    start: usize,
    max: usize,
    tol: f64,
    k: usize,
    rho: f64,
    data: &dyn Fn(&Node, &mut [f64]),
) -> Result<(Vec<f64>, Info)> {
    let mut tried = vec![];
    let mut prev: Option<Vec<f64>> = None;
    for l in ladder(start.max(surface.band() + 4), max) {
        let f = form_at(surface, l, k, rho, data)?;
        if let Some(pf) = &prev {
            let e = difference(&f, pf, k);
            tried.push((l, e));
            if e <= tol {
                let mut sym = f.clone();
                for i in 0..k {
                    for j in 0..k {
                        sym[i * k + j] = 0.5 * (f[i * k + j] + f[j * k + i]);
                    }
                }
                return Ok((
                    sym,
                    Info {
                        method: "star",
                        n: l,
                        estimate: e,
                        tol,
                        tried,
                    },
                ));
            }
        }
        prev = Some(f);
    }
    let last = tried.last().map_or(f64::NAN, |t| t.1);
    Err(Error::Solver(format!(
        "the star-shaped 3-D solve did not reach solver_tol={tol:e}: at degree L={max} two \
         successive degrees differ by {last:e}; raise max_degree (at most {}) or relax solver_tol",
        crate::limits::MAX_DEGREE_3D
    )))
}

/// The rigid Neumann data about `centre`: `N` (translations) and `(x - centre) x N` (rotations).
pub fn rigid_data(centre: [f64; 3]) -> impl Fn(&Node, &mut [f64]) {
    move |node: &Node, out: &mut [f64]| {
        let y = [
            node.x[0] - centre[0],
            node.x[1] - centre[1],
            node.x[2] - centre[2],
        ];
        let rot = cross(y, node.n);
        out[..3].copy_from_slice(&node.n);
        out[3..6].copy_from_slice(&rot);
    }
}

/// A star-shaped surface scaled by `1 / len`.
pub(super) struct Scaled<'a, S: ?Sized> {
    /// The surface.
    pub(super) surface: &'a S,
    /// The length it is divided by.
    pub(super) len: f64,
}

impl<S: Star + ?Sized> Star for Scaled<'_, S> {
    fn radius(&self, theta: f64, phi: f64) -> (f64, f64, f64) {
        let (r, rt, rp) = self.surface.radius(theta, phi);
        (r / self.len, rt / self.len, rp / self.len)
    }
    fn band(&self) -> usize {
        self.surface.band()
    }
}

/// The power of two nearest the mean radius over twelve directions (three latitudes by four
/// meridians): the length the solves scale by (a dent in one direction does not set it).
pub(super) fn unit_length(surface: &dyn Star) -> Result<f64> {
    let pi = std::f64::consts::PI;
    let mut sum = 0.0;
    for t in [0.25 * pi, 0.5 * pi, 0.75 * pi] {
        for k in 0..4 {
            let r = surface.radius(t, 0.5 * pi * k as f64).0;
            if !(r.is_finite() && r > 0.0) {
                return Err(Error::Shape(format!(
                    "the surface's radius at theta = {t:.3}, phi = {:.3} is {r}; a star-shaped \
                     body needs r > 0",
                    0.5 * pi * k as f64
                )));
            }
            sum += r;
        }
    }
    Ok(2f64.powi((sum / 12.0).log2().round() as i32))
}

/// The 6x6 added mass about `centre`, adaptive. The solve runs on the surface scaled to size
/// about 1 by a power of two `len` (so `r^-(l+1)` neither overflows nor underflows at any size)
/// and the blocks are scaled back exactly: translation `len^3`, coupling `len^4`, rotation
/// `len^5`.
pub fn added_mass(
    surface: &dyn Star,
    centre: [f64; 3],
    rho: f64,
    tol: f64,
    max: usize,
) -> Result<(M6, Info)> {
    let len = unit_length(surface)?;
    let scaled = Scaled { surface, len };
    let data = rigid_data(centre.map(|c| c / len));
    let (f, info) = adaptive_form(&scaled, 8, max, tol, 6, rho, &data)?;
    let pow = |i: usize| if i < 3 { len } else { len * len };
    Ok((
        std::array::from_fn(|i| std::array::from_fn(|j| f[i * 6 + j] * len * pow(i) * pow(j))),
        info,
    ))
}
