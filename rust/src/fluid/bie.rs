//! Exterior Neumann problem on any smooth closed curve by a Nyström boundary integral method.
//!
//! With `Phi(x, y) = (1/2 pi) log(1/|x - y|)` and `n` the normal pointing out of the body, the
//! potential of the fluid satisfies on the boundary (Green's representation, `psi -> 0` at
//! infinity, zero net flux)
//!
//! `(1/2) psi(x) - \oint d_{n_y} Phi(x, y) psi(y) ds_y = - \oint Phi(x, y) g(y) ds_y`,
//!
//! a second-kind equation with a smooth double-layer kernel (its diagonal limit is the
//! curvature term `x''.(-i x') / (4 pi |x'|^2)`). The trapezoid rule on an equispaced periodic
//! parametrisation converges exponentially for the double layer; the logarithmic single layer
//! uses Kress's splitting \[Kress\], `log|x(t) - x(tau)|^2 = log(4 sin^2((t - tau)/2)) + smooth`, with the
//! exact quadrature weights for the first term. The dense system is solved by faer's LU.
//!
//! Net flux (area change) is split off with the equilibrium density `omega`: the null vector of
//! `(1/2) I + K'` normalised to unit flux, whose potential is constant on the boundary. Data
//! `g = g_perp + Q omega` has energy `E(g_perp) + infinity`; the finite part is the one the
//! spectral solver keeps when it drops its `n = 0` term, so the two solvers agree.

use super::dense::{lu_solve_in_place, tiled};
use super::implicit::System;
use crate::error::{require_finite_result, Result};
use crate::memory;
use crate::quadrature::grid::grid;
use crate::scalar::{Cx, Scalar};
use crate::shape::BoundarySamples;
use faer::{Mat, Par};
use std::f64::consts::PI;

/// Solution of the exterior Neumann problems for a set of boundary velocity fields.
#[derive(Clone, Debug)]
pub struct BieSolution {
    /// Boundary potential `psi[q][j]` of each field (its zero-flux part).
    pub psi: Vec<Vec<f64>>,
    /// Zero-flux Neumann data `g_perp[q][j]` (equal to `V.n` when the field has no flux).
    pub g: Vec<Vec<f64>>,
    /// Net flux `\oint V.n ds` of each field.
    pub flux: Vec<f64>,
    /// Fluid kinetic-energy form (row-major), density included.
    pub form: Vec<f64>,
}

/// Node data shared by the kernels, over any scalar.
pub(super) struct Nodes<'a, T = f64> {
    pub(super) b: &'a BoundarySamples<T>,
    pub(super) speed: Vec<T>,
    pub(super) normal: Vec<Cx<T>>,
    pub(super) w: f64,
}

impl<'a, T: Scalar> Nodes<'a, T> {
    pub(super) fn new(b: &'a BoundarySamples<T>) -> Self {
        let speed: Vec<T> = b.dx.iter().map(|d| d.norm_sqr().sqrt()).collect();
        // a node exactly on a corner of a graded mesh has zero speed (and zero weight)
        let normal =
            b.dx.iter()
                .zip(&speed)
                .map(|(d, s)| {
                    if s.value() == 0.0 {
                        Cx::zero()
                    } else {
                        Cx::new(d.im / *s, -d.re / *s)
                    }
                })
                .collect();
        Nodes {
            b,
            speed,
            normal,
            w: 2.0 * PI / b.len() as f64,
        }
    }

    /// Neumann data `g_q(t_j) = V_q(t_j) . n(t_j)` of boundary velocity fields.
    pub(super) fn neumann_data(&self, velocity: &[Vec<Cx<T>>]) -> Vec<Vec<T>> {
        velocity
            .iter()
            .map(|v| {
                v.iter()
                    .zip(&self.normal)
                    .map(|(v, nn)| v.dot(*nn))
                    .collect()
            })
            .collect()
    }

    /// Diagonal limit of both double-layer kernels (times the speed), `x''.(-i x')/(4 pi |x'|^2)`.
    fn diagonal(&self, i: usize) -> T {
        let d = self.b.dx[i];
        if self.speed[i].value() == 0.0 {
            return T::zero();
        }
        self.b.ddx[i].dot(Cx::new(d.im, -d.re)) / (T::from_f64(4.0 * PI) * d.norm_sqr())
    }
}

/// The three discretised operators (row-major `N x N`), built in one pass over the pairs
/// `i < j` (one logarithm per pair: `log(4 sin^2((t_i - t_j)/2))` and Kress's weights depend on
/// `i - j` only), over any scalar.
pub(super) struct Kernels<T> {
    /// `(1/2) I - K` (double layer).
    pub(super) dl: Vec<T>,
    /// `S`, with `(S g)(x_i) ~ sum_j S_ij g_j` for `\oint Phi(x_i, y) g ds_y`.
    pub(super) sl: Vec<T>,
    /// `(1/2) I + K'` (adjoint double layer), when asked for.
    pub(super) adj: Option<Vec<T>>,
}

pub(super) fn kernels<T: Scalar>(nodes: &Nodes<'_, T>, adjoint: bool) -> Result<Kernels<T>> {
    let n = nodes.b.len();
    let (sp, nr) = (&nodes.speed, &nodes.normal);
    let k = |v: f64| T::from_f64(v);
    let w = nodes.w;
    let g = grid(n)?;
    let (r, logsin) = (&g.kress, &g.log_q);
    let what = "the boundary-integral kernels";
    let mut dl = memory::zeros(what, n * n, T::zero())?;
    let mut sl = memory::zeros(what, n * n, T::zero())?;
    let mut adj = if adjoint {
        Some(memory::zeros(what, n * n, T::zero())?)
    } else {
        None
    };
    let c = k(w / (2.0 * PI));
    let quarter = k(1.0 / (4.0 * PI));
    for i in 0..n {
        if i % 64 == 0 {
            crate::cancel::check()?;
        }
        let diag = nodes.diagonal(i);
        dl[i * n + i] = k(0.5) - k(w) * diag;
        if sp[i].value() != 0.0 {
            sl[i * n + i] = -(k(r[0]) + k(2.0 * w) * sp[i].ln()) * sp[i] * quarter;
        }
        if let Some(a) = adj.as_mut() {
            a[i * n + i] = k(0.5) + k(w) * diag;
        }
        for j in i + 1..n {
            let d = nodes.b.diff(i, j);
            let r2 = d.norm_sqr();
            let (dn_j, dn_i) = (d.dot(nr[j]), d.dot(nr[i]));
            // double layer: K_ij = w (x_i - x_j).n_j |x_j'| / (2 pi r^2); K_ji flips the sign
            dl[i * n + j] = -c * dn_j * sp[j] / r2;
            dl[j * n + i] = c * dn_i * sp[i] / r2;
            // single layer: -(R_d + w (log r^2 - log 4 sin^2)) |x'| / (4 pi); both even in d
            let m = j - i;
            let core = -(k(r[m]) + k(w) * (r2.ln() - k(logsin[m]))) * quarter;
            sl[i * n + j] = core * sp[j];
            sl[j * n + i] = core * sp[i];
            if let Some(a) = adj.as_mut() {
                // K'_ij = -w (x_i - x_j).n_i |x_j'| / (2 pi r^2)
                a[i * n + j] = -c * dn_i * sp[j] / r2;
                a[j * n + i] = c * dn_j * sp[i] / r2;
            }
        }
    }
    Ok(Kernels { dl, sl, adj })
}

/// The row-major `n x n` matrix `v` as a faer matrix, copied tile by tile ([`tiled`]).
fn to_mat(v: &[f64], n: usize) -> Result<Mat<f64>> {
    let mut a = memory::mat("the boundary integral equation", n, n, |_, _| 0.0)?;
    tiled(n, |i, j| a[(i, j)] = v[i * n + j])?;
    Ok(a)
}

/// The assembled Nyström system `((1/2) I - K) psi = -S g_perp`, one column per field.
#[derive(Clone, Debug)]
pub struct BieSystem {
    /// The `N x N` matrix `(1/2) I - K`.
    pub matrix: Mat<f64>,
    /// Right-hand sides `-S g_perp` (`N x q`).
    pub rhs: Mat<f64>,
    /// Zero-flux Neumann data `g_perp[q][j]`.
    pub g: Vec<Vec<f64>>,
    /// Net flux of each field.
    pub flux: Vec<f64>,
    /// `|x'(t_j)|`.
    pub speed: Vec<f64>,
}

/// Assembles the system for the boundary velocity fields `velocity[q][j]` (the first three
/// rigid). With `allow_flux`, net flux is split off with the equilibrium density, otherwise it is
/// an error. With `rigid_only` only the three rigid fields get a right-hand side: their
/// potentials determine `M_r` and `N` (which never depend on the flux policy), not `M_d`.
pub fn assemble(
    b: &BoundarySamples,
    velocity: &[Vec<Cx<f64>>],
    allow_flux: bool,
    rigid_only: bool,
    par: Par,
) -> Result<BieSystem> {
    let n = b.len();
    let nodes = Nodes::new(b);
    let mut g = nodes.neumann_data(velocity);
    let perimeter: f64 = nodes.speed.iter().sum::<f64>() * nodes.w;
    let flux: Vec<f64> = g
        .iter()
        .map(|gq| nodes.w * gq.iter().zip(&nodes.speed).map(|(a, s)| a * s).sum::<f64>())
        .collect();
    let gmax = g.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
    let tiny = 1e-13 * perimeter * gmax.max(1e-300);
    // the rigid fields carry no flux (exactly, in the continuum): only shape fields are checked
    let shape_flux = flux.get(3..).unwrap_or(&[]);
    let has_flux = shape_flux.iter().any(|f| f.abs() > tiny);
    if has_flux && !allow_flux {
        let worst = shape_flux.iter().fold(0.0f64, |a, f| a.max(f.abs()));
        return Err(super::flux_error(worst));
    }
    let project = has_flux && !rigid_only;
    let Kernels { dl, sl, adj } = kernels(&nodes, project)?;
    if let Some(adj) = adj {
        let omega = equilibrium_density(&adj, &nodes, par)?;
        for (gq, fq) in g.iter_mut().zip(&flux) {
            for (a, o) in gq.iter_mut().zip(&omega) {
                *a -= fq * o;
            }
        }
    }
    let nsolve = if rigid_only { 3.min(g.len()) } else { g.len() };
    // rhs = -S g, row by row over the row-major single layer (no second N x N copy)
    let mut rhs = memory::mat("the right-hand sides", n, nsolve, |_, _| 0.0)?;
    for i in 0..n {
        if i % 256 == 0 {
            crate::cancel::check()?;
        }
        let row = &sl[i * n..(i + 1) * n];
        for (q, gq) in g.iter().take(nsolve).enumerate() {
            rhs[(i, q)] = -row.iter().zip(gq).map(|(s, g)| s * g).sum::<f64>();
        }
    }
    Ok(BieSystem {
        matrix: to_mat(&dl, n)?,
        rhs,
        g,
        flux,
        speed: nodes.speed,
    })
}

/// Solves the exterior Neumann problem for the boundary velocity fields `velocity[q][j]` and
/// forms the fluid kinetic energy `K_pq = -rho \oint psi_p g_q ds` (symmetrised). With
/// `rigid_only`, only the rows and columns of the three rigid fields are formed (`M_r` and `N`);
/// the shape block is left zero.
pub fn solve(
    b: &BoundarySamples,
    velocity: &[Vec<Cx<f64>>],
    rho: f64,
    allow_flux: bool,
    rigid_only: bool,
    par: Par,
) -> Result<BieSolution> {
    let n = b.len();
    let nq = velocity.len();
    let w = 2.0 * PI / n as f64;
    let BieSystem {
        mut matrix,
        mut rhs,
        g,
        flux,
        speed,
    } = assemble(b, velocity, allow_flux, rigid_only, par)?;
    lu_solve_in_place(&mut matrix, &mut rhs, par, "boundary integral equation")?;
    let nsolved = rhs.ncols();
    let psi: Vec<Vec<f64>> = (0..nsolved)
        .map(|q| (0..n).map(|i| rhs[(i, q)]).collect())
        .collect();
    let mut form = vec![0.0; nq * nq];
    for p in 0..nsolved {
        for q in 0..nq {
            let e: f64 = (0..n).map(|j| psi[p][j] * g[q][j] * speed[j]).sum();
            form[p * nq + q] = -rho * w * e;
        }
    }
    for p in 0..nq {
        for q in 0..p {
            let m = if q < nsolved && p < nsolved {
                0.5 * (form[p * nq + q] + form[q * nq + p])
            } else {
                form[q * nq + p]
            };
            form[p * nq + q] = m;
            form[q * nq + p] = m;
        }
    }
    require_finite_result("the boundary-integral mass matrix", &form)?;
    Ok(BieSolution { psi, g, flux, form })
}

/// The system `((1/2) I - K) psi = -S g` of the three rigid fields over any scalar (dual and
/// hyper-dual numbers carry shape derivatives for [`super::implicit`]), with the Neumann data
/// times the speed of every field. The shape velocities may carry flux: only the rigid potentials
/// are solved for, and `M_r` and `N` do not depend on the flux policy.
pub fn system<T: Scalar>(b: &BoundarySamples<T>, velocity: &[Vec<Cx<T>>]) -> Result<System<T>> {
    let n = b.len();
    let nodes = Nodes::new(b);
    let g = nodes.neumann_data(velocity);
    let Kernels { dl, sl, .. } = kernels(&nodes, false)?;
    let mut matrix = memory::zeros("the boundary integral equation", n * n, T::zero())?;
    tiled(n, |i, j| matrix[j * n + i] = dl[i * n + j])?;
    let mut rhs = vec![T::zero(); 3 * n];
    for q in 0..3 {
        crate::cancel::check()?;
        for i in 0..n {
            let mut acc = T::zero();
            for j in 0..n {
                acc += sl[i * n + j] * g[q][j];
            }
            rhs[q * n + i] = -acc;
        }
    }
    let data = g
        .iter()
        .map(|gq| gq.iter().zip(&nodes.speed).map(|(a, s)| *a * *s).collect())
        .collect();
    Ok(System {
        m: n,
        w: nodes.w,
        matrix,
        rhs,
        nrhs: 3,
        data,
    })
}

/// Equilibrium density: `((1/2) I + K') omega = 0`, `\oint omega ds = 1`, by a bordered system.
/// `adj` is `(1/2) I + K'`, row-major.
fn equilibrium_density(adj: &[f64], nodes: &Nodes<'_>, par: Par) -> Result<Vec<f64>> {
    let n = nodes.b.len();
    let mut a = memory::mat("the equilibrium density", n + 1, n + 1, |i, j| {
        match (i < n, j < n) {
            (true, true) => 0.0,
            (true, false) => 1.0,
            (false, true) => nodes.w * nodes.speed[j],
            (false, false) => 0.0,
        }
    })?;
    tiled(n, |i, j| a[(i, j)] = adj[i * n + j])?;
    let mut rhs = Mat::from_fn(n + 1, 1, |i, _| if i == n { 1.0 } else { 0.0 });
    lu_solve_in_place(&mut a, &mut rhs, par, "equilibrium density")?;
    Ok((0..n).map(|i| rhs[(i, 0)]).collect())
}

/// The potential `psi(x) = \oint [psi d_{n_y}Phi - Phi g] ds_y` at field points, from a solution's
/// boundary potential and data; `NaN` at points inside the body (winding number test).
pub fn potential_at(b: &BoundarySamples, psi: &[f64], g: &[f64], points: &[Cx<f64>]) -> Vec<f64> {
    let nodes = Nodes::new(b);
    points
        .iter()
        .map(|&p| {
            let mut wind = 0.0;
            let mut acc = 0.0;
            for j in 0..b.len() {
                // written with |d| (not |d|^2) so that far points neither overflow nor give inf * 0
                let d = p - b.x[j];
                let r = d.abs();
                let dl = (d.dot(nodes.normal[j]) / r) / r / (2.0 * PI) * nodes.speed[j];
                wind += dl;
                acc += psi[j] * dl + r.ln() / (2.0 * PI) * g[j] * nodes.speed[j];
            }
            if nodes.w * wind < -0.5 {
                f64::NAN
            } else {
                nodes.w * acc
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::{Conformal, Shape};

    fn rigid_fields(b: &BoundarySamples) -> Vec<Vec<Cx<f64>>> {
        vec![
            vec![Cx::real(1.0); b.len()],
            vec![Cx::i(); b.len()],
            b.x.iter().map(|x| x.mul_i()).collect(),
        ]
    }

    #[test]
    fn ellipse_added_masses_converge_exponentially() {
        let shape = Shape::Conformal(Conformal::new(1, false).unwrap());
        let c = 0.5;
        let (a, bb) = (1.0 + c, 1.0 - c);
        let exact = [
            PI * bb * bb,
            PI * a * a,
            PI * (a * a - bb * bb).powi(2) / 8.0,
        ];
        let err = |n: usize| {
            let b = shape.samples(&[c, 0.0], n);
            let sol = solve(&b, &rigid_fields(&b), 1.0, false, false, Par::Seq).unwrap();
            (0..3)
                .map(|i| (sol.form[4 * i] - exact[i]).abs() / exact[i])
                .fold(0.0, f64::max)
        };
        assert!(err(16) > 1e-6);
        assert!(err(96) < 1e-12, "{}", err(96));
    }

    #[test]
    fn circle_potential_at_field_points() {
        // translation in x: psi = -cos(theta) / r outside the unit circle
        let shape = Shape::Conformal(Conformal::new(1, false).unwrap());
        let b = shape.samples(&[0.0, 0.0], 64);
        let sol = solve(&b, &rigid_fields(&b), 1.0, false, false, Par::Seq).unwrap();
        let pts = [Cx::new(2.0, 0.5), Cx::new(-1.5, -1.5), Cx::new(0.1, 0.2)];
        let v = potential_at(&b, &sol.psi[0], &sol.g[0], &pts);
        for (p, v) in pts.iter().zip(&v).take(2) {
            assert!((v + p.re / p.norm_sqr()).abs() < 1e-12, "{v}");
        }
        assert!(v[2].is_nan());
    }
}
