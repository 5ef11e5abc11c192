//! Multivariate Taylor jets of the rigid rows, the connection and `M_r^-1` to any order.
//!
//! **Directions.** The rows are evaluated on [`Series`] along the directions `u = i / K`,
//! `i in N^n`, `|i| = K` (Griewank, Utke and Walther, Math. Comp. 69 (2000) 1117: the
//! `C(n + K - 1, K)` lattice points of the simplex). Along `u` the coefficient of `t^j` is
//! `c_j(u) = sum_{|a| = j} f_a u^a` with `f_a` the multivariate Taylor coefficients; the lattice
//! is unisolvent for the homogeneous polynomials of every degree `j <= K` (a degree-`j` one
//! vanishing on it times `(u_1 + ... + u_n)^(K - j)` would be a degree-`K` one vanishing on it),
//! so each degree is a small least-squares solve with a pseudo-inverse cached per `(n, K)`.
//!
//! **Nyström paths.** Along a direction the system is `A(t) psi(t) = b(t)` with
//! `A(t) = sum A_j t^j`: with the one LU of `A_0`, order by order (the implicit function
//! theorem), `A_0 psi_k = b_k - sum_{j=1}^{k} A_j psi_{k-j}`, and the rows
//! `K_pq(t) = -rho w sum psi_p(t) data_q(t)` by the Cauchy product. The spectral path and the
//! body's rows are evaluated on the series directly.
//!
//! **Resolution.** As for the first two orders ([`super::fluid`]): the jets at `N` and at `N/2`
//! are compared degree by degree, each degree relative to its own largest coefficient or the
//! value's, whichever is larger (body included), each with the model constant `100^(1 + j)`, and `N` grows until every degree meets
//! `solver_tol`; the per-degree estimates are kept.
//!
//! **Connection.** `X = M_r^-1` by Newton's iteration on jets, `X <- X + X (I - M_r X)` (each
//! step doubles the exact order), then `A = X N`.

use super::body::body_rows_t;
use super::fluid::{bandwidth_nodes, bie_system_t, margin, rigid_potentials, safety};
use super::fluid::{spectral_form, spectral_info, strip};
use super::Swimmer;
use crate::error::{Error, Result};
use crate::fluid::dense::DenseLu;
use crate::fluid::implicit::System;
use crate::fluid::resolution::{self, Measured, SolverInfo};
use crate::fluid::{star, SolverKind};
use crate::jet::{monomials, JetSpace};
use crate::memory;
use crate::quadrature::grid::grid;
use crate::quadrature::polar::Polar;
use crate::series::{Series, MAX_SERIES_ORDER};
use crate::shape::Shape;
use nalgebra::DMatrix;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// The direction lattice of `n` variables at order `K` and, per degree `j = 1..=K`, the
/// pseudo-inverse mapping the `t^j` coefficients along the directions to the degree-`j`
/// monomial coefficients (in [`JetSpace`] order).
pub struct Directions {
    /// The directions `i / K`.
    pub dirs: Vec<Vec<f64>>,
    /// `pinv[j - 1]`: (monomials of degree `j`) x (directions).
    pinv: Vec<DMatrix<f64>>,
}

fn lattice(n: usize, k: usize) -> Vec<Vec<usize>> {
    if n == 1 {
        return vec![vec![k]];
    }
    let mut out = Vec::new();
    for first in (0..=k).rev() {
        for mut rest in lattice(n - 1, k - first) {
            rest.insert(0, first);
            out.push(rest);
        }
    }
    out
}

impl Directions {
    fn new(n: usize, order: usize) -> Result<Self> {
        let dirs: Vec<Vec<f64>> = lattice(n, order)
            .into_iter()
            .map(|i| i.iter().map(|&v| v as f64 / order as f64).collect())
            .collect();
        let mons = monomials(n, order);
        let mut pinv = Vec::with_capacity(order);
        for j in 1..=order {
            let deg: Vec<&Vec<u8>> = mons
                .iter()
                .filter(|m| m.iter().map(|&e| e as usize).sum::<usize>() == j)
                .collect();
            let v = DMatrix::from_fn(dirs.len(), deg.len(), |r, c| {
                deg[c]
                    .iter()
                    .zip(&dirs[r])
                    .map(|(&e, &u)| u.powi(e as i32))
                    .product()
            });
            let p = v.pseudo_inverse(1e-13).map_err(|e| {
                Error::Solver(format!("internal: the direction lattice ({n}, {j}): {e}"))
            })?;
            pinv.push(p);
        }
        Ok(Directions { dirs, pinv })
    }

    /// The cached lattice of `n` variables at `order`.
    pub fn of(n: usize, order: usize) -> Result<Arc<Directions>> {
        static CACHE: OnceLock<Mutex<Cache>> = OnceLock::new();
        let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
        if let Some(d) = cache.lock().map_err(poisoned)?.get(&(n, order)) {
            return Ok(d.clone());
        }
        let d = Arc::new(Directions::new(n, order)?);
        cache
            .lock()
            .map_err(poisoned)?
            .insert((n, order), d.clone());
        Ok(d)
    }

    /// Multivariate coefficients (`ncoef` blocks of `width`, [`JetSpace`] order) from the value
    /// and the series along each direction (`along[dir][entry]`).
    fn interpolate(&self, value: &[f64], along: &[Vec<Series>], order: usize) -> Vec<Vec<f64>> {
        let width = value.len();
        let mut out = vec![value.to_vec()];
        for j in 1..=order {
            let p = &self.pinv[j - 1];
            for row in 0..p.nrows() {
                let mut block = vec![0.0; width];
                for (dir, series) in along.iter().enumerate() {
                    let w = p[(row, dir)];
                    for (b, x) in block.iter_mut().zip(series) {
                        *b += w * x.c[j];
                    }
                }
                out.push(block);
            }
        }
        out
    }
}

/// The direction lattices built so far, by `(n, order)`.
type Cache = HashMap<(usize, usize), Arc<Directions>>;

fn poisoned<T>(_: T) -> Error {
    Error::Solver("internal: the direction cache was poisoned by a panic".into())
}

/// `s + t u` as series of order `order`.
fn seed(s: &[f64], u: &[f64], order: usize) -> Vec<Series> {
    s.iter()
        .zip(u)
        .map(|(&v, &d)| Series::variable(v, d, order))
        .collect()
}

/// Rigid rows (`3 x d`, row-major) as multivariate jets: `coef[monomial]`, [`JetSpace`] order.
#[derive(Clone, Debug, PartialEq)]
pub struct RowJet {
    /// Width `d = 3 + n`.
    pub d: usize,
    /// Order.
    pub order: usize,
    /// Taylor coefficients per monomial.
    pub coef: Vec<Vec<f64>>,
}

impl RowJet {
    fn add(&mut self, o: &RowJet) {
        for (a, b) in self.coef.iter_mut().zip(&o.coef) {
            a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
        }
    }
}

/// The jets of rows given over any scalar, by the series along the direction lattice.
fn rows_by_directions(
    s: &[f64],
    order: usize,
    value: Vec<f64>,
    rows: impl Fn(&[Series]) -> Result<Vec<Series>>,
) -> Result<Vec<Vec<f64>>> {
    let dirs = Directions::of(s.len(), order)?;
    let along = dirs
        .dirs
        .iter()
        .map(|u| rows(&seed(s, u, order)))
        .collect::<Result<Vec<_>>>()?;
    Ok(dirs.interpolate(&value, &along, order))
}

/// The rigid rows along one direction from the series system `sys`, with the LU of its value
/// and the three rigid potentials `psi0`: `A_0 psi_k = b_k - sum_{j>=1} A_j psi_{k-j}`.
fn rows_along(
    lu: &DenseLu,
    psi0: &[Vec<f64>],
    sys: &System<Series>,
    order: usize,
    rho: f64,
) -> Vec<Series> {
    let m = sys.m;
    let d = sys.data.len();
    let mut x: Vec<Vec<Vec<f64>>> = psi0.iter().map(|p| vec![p.clone()]).collect();
    for (p, xp) in x.iter_mut().enumerate() {
        for k in 1..=order {
            let mut r: Vec<f64> = sys.rhs[p * m..(p + 1) * m].iter().map(|v| v.c[k]).collect();
            for col in 0..m {
                let a = &sys.matrix[col * m..(col + 1) * m];
                for j in 1..=k {
                    let xv = xp[k - j][col];
                    if xv != 0.0 {
                        for (ri, aij) in r.iter_mut().zip(a) {
                            *ri -= aij.c[j] * xv;
                        }
                    }
                }
            }
            lu.solve(&mut r);
            xp.push(r);
        }
    }
    let scale = -rho * sys.w;
    let mut out = vec![Series::variable(0.0, 0.0, order); 3 * d];
    for (p, xp) in x.iter().enumerate() {
        for q in 0..d {
            let c = &mut out[p * d + q].c;
            for (a, xa) in xp.iter().enumerate() {
                for (i, xi) in xa.iter().enumerate() {
                    let g = &sys.data[q][i].c;
                    for b in 0..=order - a {
                        c[a + b] += scale * xi * g[b];
                    }
                }
            }
        }
    }
    for p in 0..3 {
        for q in 0..p {
            for k in 0..=order {
                let v = 0.5 * (out[p * d + q].c[k] + out[q * d + p].c[k]);
                out[p * d + q].c[k] = v;
                out[q * d + p].c[k] = v;
            }
        }
    }
    out
}

/// The fluid's rigid rows as jets to `order` at `nodes` nodes (Nyström paths).
fn nystrom_jet_at(sw: &Swimmer, s: &[f64], order: usize, nodes: usize) -> Result<Vec<Vec<f64>>> {
    let system = |x: &[f64]| -> Result<System<f64>> {
        match (sw.solver, &sw.shape) {
            (SolverKind::Star, Shape::Radial(f)) => {
                let g = grid(nodes)?;
                star::rigid_system(&g, &Polar::of_radial(f, x, &g))
            }
            _ => bie_system_t(sw, x, nodes),
        }
    };
    let series = |x: &[Series]| -> Result<System<Series>> {
        match (sw.solver, &sw.shape) {
            (SolverKind::Star, Shape::Radial(f)) => {
                let g = grid(nodes)?;
                star::rigid_system(&g, &Polar::of_radial(f, x, &g))
            }
            _ => bie_system_t(sw, x, nodes),
        }
    };
    let value = system(s)?;
    let matrix = memory::copy("the boundary integral equation", &value.matrix)?;
    let lu = DenseLu::factor(matrix, value.m, "boundary integral equation")?;
    let psi = rigid_potentials(&value, &lu);
    let d = value.data.len();
    let mut rows0 = vec![0.0; 3 * d];
    for p in 0..3 {
        for q in 0..d {
            let e: f64 = psi[p].iter().zip(&value.data[q]).map(|(a, b)| a * b).sum();
            rows0[p * d + q] = -sw.rho * value.w * e;
        }
    }
    for p in 0..3 {
        for q in 0..p {
            let v = 0.5 * (rows0[p * d + q] + rows0[q * d + p]);
            rows0[p * d + q] = v;
            rows0[q * d + p] = v;
        }
    }
    rows_by_directions(s, order, rows0, |x| {
        Ok(rows_along(&lu, &psi, &series(x)?, order, sw.rho))
    })
}

/// `max |a - b| / max |a + body|` over the coefficients of degree `j` (monomials `lo..hi`),
/// the scale at least the value's (`floor`): a degree whose coefficients vanish or nearly so
/// has only rounding noise to compare.
fn degree_rel_diff(
    a: &[Vec<f64>],
    b: &[Vec<f64>],
    body: &[Vec<f64>],
    (lo, hi): (usize, usize),
    floor: f64,
) -> f64 {
    let (mut diff, mut scale) = (0.0f64, floor);
    for i in lo..hi {
        for ((x, y), z) in a[i].iter().zip(&b[i]).zip(&body[i]) {
            diff = diff.max((x - y).abs());
            scale = scale.max((x + z).abs());
        }
    }
    if scale > 0.0 {
        diff / scale
    } else {
        diff
    }
}

/// The body's rigid rows as jets to `order`.
fn body_jet(sw: &Swimmer, s: &[f64], order: usize) -> Result<RowJet> {
    let d = 3 + sw.n_params();
    let coef = rows_by_directions(s, order, body_rows_t(sw, s), |x| Ok(body_rows_t(sw, x)))?;
    Ok(RowJet { d, order, coef })
}

/// The rigid rows (body plus fluid) as jets to `order`, what the solve did and the estimated
/// relative error of each degree `0..=order`.
pub fn rigid_row_jets(
    sw: &Swimmer,
    s: &[f64],
    order: usize,
) -> Result<(RowJet, SolverInfo, Vec<f64>)> {
    if order > MAX_SERIES_ORDER {
        return Err(Error::Input(format!(
            "order={order} is out of range: 0 <= order <= {MAX_SERIES_ORDER}"
        )));
    }
    sw.shape.validate(s)?;
    let n = sw.n_params();
    let d = 3 + n;
    let body = body_jet(sw, s, order)?;
    let (fluid, info, estimates) = match (sw.solver, &sw.shape) {
        (SolverKind::Spectral, Shape::Conformal(f)) => {
            let full = |x: &[Series]| -> Result<Vec<Series>> {
                let mut v = spectral_form(sw, x);
                v.truncate(3 * d);
                Ok(v)
            };
            let mut value = spectral_form(sw, s);
            value.truncate(3 * d);
            let coef = rows_by_directions(s, order, value, full)?;
            let info = spectral_info(f.m, sw.tol);
            let est = vec![info.estimate; order + 1];
            (coef, info, est)
        }
        (_, Shape::Curve(_)) => {
            return Err(Error::Input(
                "a static curve has no shape parameters to differentiate".into(),
            ))
        }
        _ => {
            let space = JetSpace::new(n, order);
            let st = strip(sw, s);
            let mut previous: Option<(usize, Vec<Vec<f64>>)> = None;
            let method = if sw.solver == SolverKind::Star {
                "star"
            } else {
                "bie"
            };
            let ((coef, est), info) = resolution::adapt(
                sw.resolution,
                sw.tol,
                bandwidth_nodes(sw),
                st,
                if order == 0 { 1.0 } else { 100.0 },
                method,
                || margin(sw, s),
                |nodes| {
                    let scalar = std::mem::size_of::<Series>();
                    let bytes = memory::nystrom_bytes(nodes, scalar, d);
                    let _mem = memory::reserve("the differentiated exterior solve", nodes, bytes)?;
                    let fine = nystrom_jet_at(sw, s, order, nodes)?;
                    // a level at twice the last one compares with the last one's jets
                    let half = match previous.take() {
                        Some((last, jets)) if 2 * last == nodes => jets,
                        _ => nystrom_jet_at(sw, s, order, nodes / 2)?,
                    };
                    previous = Some((nodes, fine.clone()));
                    // the degree whose estimate is largest sets the level's measurement
                    let mut worst = (f64::NEG_INFINITY, Measured::half(0.0));
                    let mut est = Vec::with_capacity(order + 1);
                    let value_scale = fine[0]
                        .iter()
                        .zip(&body.coef[0])
                        .fold(0.0f64, |m, (x, y)| m.max((x + y).abs()));
                    for j in 0..=order {
                        let lo = if j == 0 { 0 } else { space.len(j - 1) };
                        let range = (lo, space.len(j));
                        let h = degree_rel_diff(&fine, &half, &body.coef, range, value_scale);
                        let m = Measured {
                            safety: safety(sw),
                            constant: 100f64.powi(1 + j as i32),
                            ..Measured::half(h)
                        };
                        let e = resolution::estimate(m, nodes, st);
                        est.push(e);
                        if e > worst.0 {
                            worst = (e, m);
                        }
                    }
                    Ok(((fine, est), worst.1))
                },
            )?;
            (coef, info, est)
        }
    };
    let mut rows = RowJet {
        d,
        order,
        coef: fluid,
    };
    rows.add(&body);
    Ok((rows, info, estimates))
}

/// `A(s) = M_r^-1 N` and `M_r^-1` as multivariate jets to `order` in the shape parameters.
#[derive(Clone, Debug)]
pub struct RigidJets {
    /// The monomials (graded order) of `n` variables to `order`.
    pub space: JetSpace,
    /// Jets of `A`, row-major `3 x n`, each `space.ncoef` coefficients.
    pub a: Vec<Vec<f64>>,
    /// Jets of `M_r^-1`, row-major `3 x 3`.
    pub minv: Vec<Vec<f64>>,
    /// What the exterior solve did.
    pub info: SolverInfo,
    /// Estimated relative error of the rows' coefficients of each degree.
    pub estimates: Vec<f64>,
}

/// `out = a b` for row-major matrices of jets (`a`: r x k, `b`: k x c).
fn mat_mul(
    space: &JetSpace,
    a: &[Vec<f64>],
    b: &[Vec<f64>],
    r: usize,
    k: usize,
    c: usize,
) -> Vec<Vec<f64>> {
    let nc = space.ncoef;
    let mut out = vec![vec![0.0; nc]; r * c];
    for i in 0..r {
        for j in 0..c {
            for l in 0..k {
                space.mul_acc(
                    &a[i * k + l],
                    &b[l * c + j],
                    1.0,
                    &mut out[i * c + j],
                    space.order,
                );
            }
        }
    }
    out
}

/// The connection's and `M_r^-1`'s jets to `order` at `s`.
pub fn rigid_jets(sw: &Swimmer, s: &[f64], order: usize) -> Result<RigidJets> {
    let n = sw.n_params();
    let (rows, info, estimates) = rigid_row_jets(sw, s, order)?;
    let space = JetSpace::new(n, order);
    let nc = space.ncoef;
    let d = rows.d;
    let entry =
        |i: usize, j: usize| -> Vec<f64> { rows.coef.iter().map(|c| c[i * d + j]).collect() };
    let m: Vec<Vec<f64>> = (0..9).map(|k| entry(k / 3, k % 3)).collect();
    let nn: Vec<Vec<f64>> = (0..3 * n).map(|k| entry(k / n, 3 + k % n)).collect();
    let m0 = DMatrix::from_fn(3, 3, |i, j| m[i * 3 + j][0]);
    let inv0 = m0
        .try_inverse()
        .ok_or_else(|| Error::Solver("M_r is singular; the connection is undefined".into()))?;
    let mut x: Vec<Vec<f64>> = (0..9)
        .map(|k| {
            let mut v = vec![0.0; nc];
            v[0] = inv0[(k / 3, k % 3)];
            v
        })
        .collect();
    let mut exact = 0usize;
    while exact < order {
        // E = I - M X, X <- X + X E
        let mut e = mat_mul(&space, &m, &x, 3, 3, 3);
        for (k, ek) in e.iter_mut().enumerate() {
            ek.iter_mut().for_each(|v| *v = -*v);
            if k % 4 == 0 {
                ek[0] += 1.0;
            }
        }
        let xe = mat_mul(&space, &x, &e, 3, 3, 3);
        for (xk, dk) in x.iter_mut().zip(&xe) {
            xk.iter_mut().zip(dk).for_each(|(a, b)| *a += b);
        }
        exact = 2 * exact + 1;
    }
    let a = mat_mul(&space, &x, &nn, 3, 3, n);
    Ok(RigidJets {
        space,
        a,
        minv: x,
        info,
        estimates,
    })
}

/// The `order`-th shape derivatives of the connection, `d^K A / ds_l1 ... ds_lK` for every
/// `(l1, ..., lK)` in `0..n` (row-major over the `l`s, then the `3 x n` entries): each is
/// `a! A_a` for the multi-index `a` counting the `l`s.
pub fn connection_derivative_tensor(sw: &Swimmer, s: &[f64], order: usize) -> Result<Vec<f64>> {
    let n = sw.n_params();
    let j = rigid_jets(sw, s, order)?;
    let index: HashMap<Vec<u8>, usize> = monomials(n, order)
        .into_iter()
        .enumerate()
        .map(|(i, m)| (m, i))
        .collect();
    let count = n.pow(order as u32);
    let mut out = Vec::with_capacity(count * 3 * n);
    for flat in 0..count {
        let mut e = vec![0u8; n];
        let mut rest = flat;
        for _ in 0..order {
            e[rest % n] += 1;
            rest /= n;
        }
        let fact: f64 = e
            .iter()
            .map(|&k| (1..=k as u64).product::<u64>() as f64)
            .product();
        let k = index[&e];
        out.extend(j.a.iter().map(|c| fact * c[k]));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lattice_recovers_a_polynomial_of_every_degree() {
        // f(s) = exp(s0 + 2 s1 - s2) about 0: coefficients 1, 2^b (-1)^c / (a! b! c!)
        for order in [1usize, 3, 7] {
            let n = 3;
            let dirs = Directions::of(n, order).unwrap();
            let along: Vec<Vec<Series>> = dirs
                .dirs
                .iter()
                .map(|u| {
                    // exp(t w) with w = u0 + 2 u1 - u2
                    let w = u[0] + 2.0 * u[1] - u[2];
                    let mut c = [0.0; MAX_SERIES_ORDER + 1];
                    let mut f = 1.0;
                    for (j, cj) in c.iter_mut().enumerate().take(order + 1) {
                        if j > 0 {
                            f *= j as f64;
                        }
                        *cj = w.powi(j as i32) / f;
                    }
                    vec![Series { c, k: order as u8 }]
                })
                .collect();
            let coef = dirs.interpolate(&[1.0], &along, order);
            let fact = |k: u8| (1..=k as u64).product::<u64>() as f64;
            for (mono, c) in monomials(n, order).iter().zip(&coef) {
                let want = 2f64.powi(mono[1] as i32) * (-1f64).powi(mono[2] as i32)
                    / (fact(mono[0]) * fact(mono[1]) * fact(mono[2]));
                assert!(
                    (c[0] - want).abs() < 1e-11,
                    "{order} {mono:?}: {} vs {want}",
                    c[0]
                );
            }
        }
    }
}
