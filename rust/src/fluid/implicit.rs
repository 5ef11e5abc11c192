//! Exact shape derivatives of the rigid rows of the fluid form, by implicit differentiation of a
//! discretised exterior problem.
//!
//! A Nyström discretisation is a linear system `A(s) psi = b(s)` with the fluid form
//! `K_pq = -rho w sum_j psi_p(j) data_q(j)`. Assembling it on dual or hyper-dual numbers seeded
//! along the shape directions `k`, `l` gives `d_k A`, `d_l A`, `d_kl A` (and the same of `b` and
//! the data) exactly; then, with the one factorisation of `A`,
//!
//! `A d_k psi = d_k b - d_k A psi`,
//! `A d_kl psi = d_kl b - d_kl A psi - d_k A d_l psi - d_l A d_k psi`,
//!
//! and the product rule on `K`. Only the three rigid potentials are needed: `M_r` and `N` (all
//! the motion and the geometry depend on) never depend on the flux policy.

use super::dense::DenseLu;
use crate::dual::{Dual, HyperDual};
use crate::error::Result;
use crate::scalar::Scalar;

/// A discretised exterior problem over any scalar: `matrix psi = rhs`.
#[derive(Clone, Debug)]
pub struct System<T> {
    /// Number of unknowns.
    pub m: usize,
    /// Quadrature weight of the energy form.
    pub w: f64,
    /// Column-major `m x m` matrix.
    pub matrix: Vec<T>,
    /// Right-hand sides, `nrhs` columns of length `m`.
    pub rhs: Vec<T>,
    /// Number of right-hand sides (the first fields).
    pub nrhs: usize,
    /// Neumann data times the speed (the energy's test functions), per field.
    pub data: Vec<Vec<T>>,
}

/// The rigid rows of a form (`3 x d`, row-major) and their first and second shape derivatives.
#[derive(Clone, Debug, PartialEq)]
pub struct RowJets {
    /// Width `d = 3 + n`.
    pub d: usize,
    /// Value.
    pub value: Vec<f64>,
    /// `d_k` of the rows, `k = 0..n` (empty below order 1).
    pub d1: Vec<Vec<f64>>,
    /// `d_k d_l` of the rows at `k * n + l` (empty below order 2).
    pub d2: Vec<Vec<f64>>,
}

impl RowJets {
    /// Zero rows of width `d` with room for `n` directions to `order`.
    pub fn zeros(d: usize, n: usize, order: usize) -> Self {
        RowJets {
            d,
            value: vec![0.0; 3 * d],
            d1: if order >= 1 {
                vec![vec![0.0; 3 * d]; n]
            } else {
                vec![]
            },
            d2: if order >= 2 {
                vec![vec![0.0; 3 * d]; n * n]
            } else {
                vec![]
            },
        }
    }

    /// Adds `other` (same shape) into `self`.
    pub fn add(&mut self, other: &RowJets) {
        let add = |a: &mut Vec<f64>, b: &Vec<f64>| a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
        add(&mut self.value, &other.value);
        for (a, b) in self.d1.iter_mut().zip(&other.d1) {
            add(a, b);
        }
        for (a, b) in self.d2.iter_mut().zip(&other.d2) {
            add(a, b);
        }
    }
}

/// `y += M x` for the part `part` of a column-major matrix of scalars.
fn matvec_part<T: Copy>(mat: &[T], m: usize, part: impl Fn(&T) -> f64, x: &[f64], y: &mut [f64]) {
    for (j, &xj) in x.iter().enumerate() {
        if xj != 0.0 {
            for (yi, a) in y.iter_mut().zip(&mat[j * m..(j + 1) * m]) {
                *yi += part(a) * xj;
            }
        }
    }
}

/// The three rigid potentials of a level and their first derivatives along the `n` directions.
struct First {
    psi: Vec<Vec<Vec<f64>>>,
    data: Vec<Vec<Vec<f64>>>,
}

/// A product term of the form's derivative: potentials of the three rigid fields and the data.
type Term<'a> = (&'a [Vec<f64>], &'a [Vec<f64>]);

/// Rows of `K_pq = -rho w sum psi_p data_q`, rigid block symmetrised, from given potentials and
/// data (any combination of derivative parts, summed).
fn rows(terms: &[Term<'_>], w: f64, rho: f64, d: usize) -> Vec<f64> {
    let mut out = vec![0.0; 3 * d];
    for (psi, data) in terms {
        for p in 0..3 {
            for q in 0..d {
                let e: f64 = psi[p].iter().zip(&data[q]).map(|(a, b)| a * b).sum();
                out[p * d + q] -= rho * w * e;
            }
        }
    }
    for p in 0..3 {
        for q in 0..p {
            let v = 0.5 * (out[p * d + q] + out[q * d + p]);
            out[p * d + q] = v;
            out[q * d + p] = v;
        }
    }
    out
}

/// Solves `A x = r` for each rigid field: `r = b_part - sum (M_part psi)`.
fn solve_fields(lu: &DenseLu, mut r: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    for x in r.iter_mut() {
        lu.solve(x);
    }
    r
}

/// The rigid rows of the fluid form and their exact derivatives to `order` (0, 1 or 2) along
/// the `n` shape directions. `value` is the `f64` system with its factorisation `lu` and its
/// rigid potentials `psi`; `dual(k)` and `hyper(k, l)` assemble the same system on dual numbers
/// seeded along `k`, and on hyper-dual numbers seeded along `k` and `l` (`k <= l`).
pub fn rigid_rows<FD, FH>(
    value: &System<f64>,
    lu: &DenseLu,
    psi: &[Vec<f64>],
    n: usize,
    order: usize,
    rho: f64,
    dual: FD,
    hyper: FH,
) -> Result<RowJets>
where
    FD: Fn(usize) -> Result<System<Dual>>,
    FH: Fn(usize, usize) -> Result<System<HyperDual>>,
{
    let m = value.m;
    let d = value.data.len();
    let w = value.w;
    let psi0 = &psi[..3];
    let mut out = RowJets::zeros(d, n, order);
    out.value = rows(&[(psi0, &value.data)], w, rho, d);
    if order == 0 {
        return Ok(out);
    }
    // first derivatives: from dual passes, or from the diagonal hyper-dual passes (k, k)
    let mut first = First {
        psi: Vec::with_capacity(n),
        data: Vec::with_capacity(n),
    };
    let mut diag = Vec::new();
    for k in 0..n {
        let (dpsi, ddata) = if order == 1 {
            let s = dual(k)?;
            let r: Vec<Vec<f64>> = (0..3)
                .map(|p| {
                    let mut r: Vec<f64> = s.rhs[p * m..(p + 1) * m].iter().map(|v| v.d).collect();
                    let neg: Vec<f64> = psi0[p].iter().map(|v| -v).collect();
                    matvec_part(&s.matrix, m, |a| a.d, &neg, &mut r);
                    r
                })
                .collect();
            let ddata: Vec<Vec<f64>> = s
                .data
                .iter()
                .map(|q| q.iter().map(|v| v.d).collect())
                .collect();
            (solve_fields(lu, r), ddata)
        } else {
            let s = hyper(k, k)?;
            let r: Vec<Vec<f64>> = (0..3)
                .map(|p| {
                    let mut r: Vec<f64> = s.rhs[p * m..(p + 1) * m].iter().map(|v| v.a).collect();
                    let neg: Vec<f64> = psi0[p].iter().map(|v| -v).collect();
                    matvec_part(&s.matrix, m, |a| a.a, &neg, &mut r);
                    r
                })
                .collect();
            let ddata: Vec<Vec<f64>> = s
                .data
                .iter()
                .map(|q| q.iter().map(|v| v.a).collect())
                .collect();
            let dpsi = solve_fields(lu, r);
            diag.push(s);
            (dpsi, ddata)
        };
        out.d1[k] = rows(&[(&dpsi, &value.data), (psi0, &ddata)], w, rho, d);
        first.psi.push(dpsi);
        first.data.push(ddata);
    }
    if order == 1 {
        return Ok(out);
    }
    for k in 0..n {
        for l in k..n {
            let owned;
            let s = if k == l {
                &diag[k]
            } else {
                owned = hyper(k, l)?;
                &owned
            };
            let r: Vec<Vec<f64>> = (0..3)
                .map(|p| {
                    let mut r: Vec<f64> = s.rhs[p * m..(p + 1) * m].iter().map(|v| v.c).collect();
                    let neg = |x: &[f64]| x.iter().map(|v| -v).collect::<Vec<f64>>();
                    matvec_part(&s.matrix, m, |a| a.c, &neg(&psi0[p]), &mut r);
                    matvec_part(&s.matrix, m, |a| a.a, &neg(&first.psi[l][p]), &mut r);
                    matvec_part(&s.matrix, m, |a| a.b, &neg(&first.psi[k][p]), &mut r);
                    r
                })
                .collect();
            let d2psi = solve_fields(lu, r);
            let d2data: Vec<Vec<f64>> = s
                .data
                .iter()
                .map(|q| q.iter().map(|v| v.c).collect())
                .collect();
            let v = rows(
                &[
                    (&d2psi, &value.data),
                    (&first.psi[k], &first.data[l]),
                    (&first.psi[l], &first.data[k]),
                    (psi0, &d2data),
                ],
                w,
                rho,
                d,
            );
            out.d2[l * n + k] = v.clone();
            out.d2[k * n + l] = v;
        }
    }
    Ok(out)
}

/// Shape parameters seeded as dual numbers along `k`.
pub fn seed_dual(s: &[f64], k: usize) -> Vec<Dual> {
    s.iter()
        .enumerate()
        .map(|(j, &v)| Dual {
            v,
            d: if j == k { 1.0 } else { 0.0 },
        })
        .collect()
}

/// Shape parameters seeded as hyper-dual numbers along `k` (first part) and `l` (second).
pub fn seed_hyper(s: &[f64], k: usize, l: usize) -> Vec<HyperDual> {
    s.iter()
        .enumerate()
        .map(|(j, &v)| HyperDual {
            v,
            a: if j == k { 1.0 } else { 0.0 },
            b: if j == l { 1.0 } else { 0.0 },
            c: 0.0,
        })
        .collect()
}

/// The value parts of a system over any scalar.
pub fn values<T: Scalar>(s: &System<T>) -> System<f64> {
    let v = |x: &[T]| x.iter().map(|y| y.value()).collect::<Vec<f64>>();
    System {
        m: s.m,
        w: s.w,
        matrix: v(&s.matrix),
        rhs: v(&s.rhs),
        nrhs: s.nrhs,
        data: s.data.iter().map(|q| v(q)).collect(),
    }
}
