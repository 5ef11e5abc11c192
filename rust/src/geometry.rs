//! Geometry of swimming: exact shape derivatives of the local connection and its curvature.
//!
//! The mass matrices are computed on hyper-dual numbers — through the same generic spectral code
//! for the conformal family, and through the boundary-integral solver by implicit
//! differentiation for the radial family — so the derivatives of `A = M_r^-1 N` are exact:
//! `d_k A = M_r^-1 (d_k N - d_k M_r A)`, and likewise to second order. The curvature is the paper's
//! `F_ij = d_i A_j - d_j A_i - [A_i, A_j]` (section *Curvature of the connection*), with `A_i`
//! the column `i` of `A` read as an element `(v1, v2, w)` of se(2) and the matrix commutator
//! `[(v, w), (v', w')] = (w J v' - w' J v, 0)`, `J (v1, v2) = (-v2, v1)`.

use crate::dual::{Dual, HyperDual};
use crate::error::{Error, Result};
use crate::fluid::dense::parallelism;
use crate::fluid::{bie, spectral, SolverKind};
use crate::model::{BodyModel, Swimmer};
use crate::scalar::{Cx, Scalar};
use crate::shape::conformal::ConformalMap;
use crate::shape::Shape;
use nalgebra::DMatrix;

impl Swimmer {
    /// The full mass form over any scalar (conformal family, spectral solver).
    pub fn conformal_form<T: Scalar>(&self, s: &[T]) -> Result<Vec<T>> {
        let f = match (&self.shape, self.solver) {
            (Shape::Conformal(f), SolverKind::Spectral) => f,
            _ => {
                return Err(Error::Input(
                    "exact shape derivatives are available for the conformal family with the \
                     spectral solver (boundary-integral derivatives are not built yet)"
                        .into(),
                ))
            }
        };
        let values: Vec<f64> = s.iter().map(|v| v.value()).collect();
        self.shape.validate(&values)?;
        let d = 3 + f.n_params();
        let mut out = vec![T::zero(); d * d];
        f.add_body_form(s, self.mass, self.body == BodyModel::Transported, &mut out);
        let g = spectral::neumann_coefficients(&ConformalMap::new(s, f.normalize_area));
        g.add_energy_form(self.rho, &mut out);
        Ok(out)
    }

    /// The rigid rows and columns of the mass form over hyper-dual numbers, through the
    /// boundary-integral solver by implicit differentiation (radial family).
    fn bie_form_hyper(&self, s: &[HyperDual]) -> Result<Vec<HyperDual>> {
        let radial =
            match &self.shape {
                Shape::Radial(r) => r,
                _ => return Err(Error::Input(
                    "exact shape derivatives through the boundary-integral solver are built for \
                     the radial family (use solver=\"spectral\" for the conformal family)"
                        .into(),
                )),
            };
        let values: Vec<f64> = s.iter().map(|v| v.v).collect();
        self.shape.validate(&values)?;
        let d = 3 + self.n_params();
        let b = radial.samples_t(s, self.n_boundary);
        let mut velocity = vec![
            vec![Cx::real(HyperDual::one()); b.len()],
            vec![Cx::i(); b.len()],
            b.x.iter().map(|x| x.mul_i()).collect(),
        ];
        velocity.extend(b.shape_velocity.iter().cloned());
        let rows = bie::rigid_rows_hyper(&b, &velocity, self.rho, parallelism(b.len()))?;
        let mut out = vec![HyperDual::zero(); d * d];
        for p in 0..3 {
            for q in 0..d {
                out[p * d + q] = rows[p * d + q];
                out[q * d + p] = rows[p * d + q];
            }
        }
        out[0] += HyperDual::from_f64(self.mass);
        out[d + 1] += HyperDual::from_f64(self.mass);
        out[2 * d + 2] += radial.inertia_t(s, self.mass);
        Ok(out)
    }

    /// The mass form over hyper-dual numbers seeded with the directions `k` and `l`: spectral
    /// for the conformal family, implicit differentiation of the boundary-integral solver
    /// otherwise (rigid rows and columns only).
    fn form_hyper(&self, s: &[f64], k: usize, l: Option<usize>) -> Result<Vec<HyperDual>> {
        let sk: Vec<HyperDual> = (0..s.len())
            .map(|j| HyperDual {
                v: s[j],
                a: if j == k { 1.0 } else { 0.0 },
                b: if Some(j) == l { 1.0 } else { 0.0 },
                c: 0.0,
            })
            .collect();
        match self.solver {
            SolverKind::Spectral => self.conformal_form(&sk),
            SolverKind::Bie => self.bie_form_hyper(&sk),
        }
    }

    /// The conformal mass form on dual numbers seeded along `k`, widened to hyper-dual numbers.
    fn conformal_dual(&self, s: &[f64], k: usize) -> Result<Vec<HyperDual>> {
        let sk: Vec<Dual> = (0..s.len())
            .map(|j| Dual {
                v: s[j],
                d: if j == k { 1.0 } else { 0.0 },
            })
            .collect();
        Ok(self
            .conformal_form(&sk)?
            .into_iter()
            .map(|x| HyperDual {
                v: x.v,
                a: x.d,
                b: 0.0,
                c: 0.0,
            })
            .collect())
    }

    /// `A(s)` (3 x n) and its derivatives `d_k A` (n of them, each 3 x n), exact:
    /// `d_k A = M_r^-1 (d_k N - d_k M_r A)`.
    pub fn connection_derivatives(&self, s: &[f64]) -> Result<(DMatrix<f64>, Vec<DMatrix<f64>>)> {
        let n = self.n_params();
        let d = 3 + n;
        let mut a = DMatrix::zeros(3, n);
        let mut da = Vec::with_capacity(n);
        for k in 0..n {
            let form = match self.solver {
                // first derivatives only: plain dual numbers cost half as much
                SolverKind::Spectral => self.conformal_dual(s, k)?,
                SolverKind::Bie => self.form_hyper(s, k, None)?,
            };
            let (inv, parts) = split(&form, d, n)?;
            if k == 0 {
                a = &inv * &parts.n;
            }
            da.push(&inv * (&parts.dn_a - &parts.dm_a * &a));
        }
        Ok((a, da))
    }

    /// Second derivatives `d_k d_l A` (n x n of them, each 3 x n), exact (hyper-dual numbers):
    /// `d_kl A = M_r^-1 (d_kl N - d_kl M_r A - d_k M_r d_l A - d_l M_r d_k A)`.
    pub fn connection_second_derivatives(&self, s: &[f64]) -> Result<Vec<DMatrix<f64>>> {
        let n = self.n_params();
        let d = 3 + n;
        let (a, da) = self.connection_derivatives(s)?;
        let mut out = vec![DMatrix::zeros(3, n); n * n];
        for k in 0..n {
            for l in k..n {
                let form = self.form_hyper(s, k, Some(l))?;
                let (inv, p) = split(&form, d, n)?;
                let v = inv * (&p.dn_ab - &p.dm_ab * &a - &p.dm_a * &da[l] - &p.dm_b * &da[k]);
                out[k * n + l] = v.clone();
                out[l * n + k] = v;
            }
        }
        Ok(out)
    }

    /// Taylor data of `A(s)` and `M_r(s)^-1` at `s` to order `order <= 2`, exact (dual and
    /// hyper-dual numbers): what the control vector fields and their brackets need.
    pub fn rigid_taylor(&self, s: &[f64], order: usize) -> Result<RigidTaylor> {
        let n = self.n_params();
        let d = 3 + n;
        let mut t = RigidTaylor {
            a: DMatrix::zeros(3, n),
            minv: DMatrix::zeros(3, 3),
            da: vec![],
            dminv: vec![],
            d2a: vec![],
            d2minv: vec![],
        };
        if order == 0 {
            let mut full = vec![0.0; d * d];
            self.rigid_form_into(s, &mut full)?;
            let mr = DMatrix::from_fn(3, 3, |i, j| full[i * d + j]);
            let nn = DMatrix::from_fn(3, n, |i, j| full[i * d + 3 + j]);
            t.minv = mr.try_inverse().ok_or_else(|| {
                Error::Solver("M_r is singular; the connection is undefined".into())
            })?;
            t.a = &t.minv * nn;
            return Ok(t);
        }
        let mut dm = Vec::with_capacity(n);
        for k in 0..n {
            let form = match self.solver {
                SolverKind::Spectral => self.conformal_dual(s, k)?,
                SolverKind::Bie => self.form_hyper(s, k, None)?,
            };
            let (inv, parts) = split(&form, d, n)?;
            if k == 0 {
                t.a = &inv * &parts.n;
                t.minv = inv.clone();
            }
            t.da.push(&inv * (&parts.dn_a - &parts.dm_a * &t.a));
            t.dminv.push(-(&inv * &parts.dm_a * &inv));
            dm.push(parts.dm_a);
        }
        if order >= 2 {
            t.d2a = vec![DMatrix::zeros(3, n); n * n];
            t.d2minv = vec![DMatrix::zeros(3, 3); n * n];
            for k in 0..n {
                for l in k..n {
                    let form = self.form_hyper(s, k, Some(l))?;
                    let (inv, p) = split(&form, d, n)?;
                    let v = &inv
                        * (&p.dn_ab - &p.dm_ab * &t.a - &p.dm_a * &t.da[l] - &p.dm_b * &t.da[k]);
                    // d_kl M^-1 = M^-1 (M_k M^-1 M_l + M_l M^-1 M_k - M_kl) M^-1
                    let w =
                        &inv * (&dm[k] * &inv * &dm[l] + &dm[l] * &inv * &dm[k] - &p.dm_ab) * &inv;
                    t.d2a[k * n + l] = v.clone();
                    t.d2a[l * n + k] = v;
                    t.d2minv[k * n + l] = w.clone();
                    t.d2minv[l * n + k] = w;
                }
            }
        }
        Ok(t)
    }

    /// The curvature `F[c][i][j]` (3 x n x n, row-major) of eq. (Curvature of the connection).
    pub fn curvature(&self, s: &[f64]) -> Result<Vec<f64>> {
        let n = self.n_params();
        let (a, da) = self.connection_derivatives(s)?;
        let mut f = vec![0.0; 3 * n * n];
        for i in 0..n {
            for j in 0..n {
                let br = bracket(&col(&a, i), &col(&a, j));
                for c in 0..3 {
                    // d_i A_j - d_j A_i - [A_i, A_j]
                    f[(c * n + i) * n + j] = da[i][(c, j)] - da[j][(c, i)] - br[c];
                }
            }
        }
        Ok(f)
    }
}

/// `A(s)`, `M_r(s)^-1` and their first and second shape derivatives (`d[k]`, `d2[k * n + l]`;
/// empty beyond the order asked for).
#[derive(Clone, Debug)]
pub struct RigidTaylor {
    /// `A` (3 x n).
    pub a: DMatrix<f64>,
    /// `M_r^-1` (3 x 3).
    pub minv: DMatrix<f64>,
    /// `d_k A`.
    pub da: Vec<DMatrix<f64>>,
    /// `d_k M_r^-1`.
    pub dminv: Vec<DMatrix<f64>>,
    /// `d_k d_l A`.
    pub d2a: Vec<DMatrix<f64>>,
    /// `d_k d_l M_r^-1`.
    pub d2minv: Vec<DMatrix<f64>>,
}

/// The blocks of a hyper-dual mass form: `N` and the derivative parts of `M_r` and `N`.
struct Parts {
    n: DMatrix<f64>,
    dm_a: DMatrix<f64>,
    dm_b: DMatrix<f64>,
    dm_ab: DMatrix<f64>,
    dn_a: DMatrix<f64>,
    dn_ab: DMatrix<f64>,
}

/// `M_r^-1` and the [`Parts`] of a hyper-dual form of size `d = 3 + n`.
fn split(form: &[HyperDual], d: usize, n: usize) -> Result<(DMatrix<f64>, Parts)> {
    let m = |f: fn(&HyperDual) -> f64| DMatrix::from_fn(3, 3, |i, j| f(&form[i * d + j]));
    let nn = |f: fn(&HyperDual) -> f64| DMatrix::from_fn(3, n, |i, j| f(&form[i * d + 3 + j]));
    let inv = m(|h| h.v)
        .try_inverse()
        .ok_or_else(|| Error::Solver("M_r is singular; the connection is undefined".into()))?;
    let parts = Parts {
        n: nn(|h| h.v),
        dm_a: m(|h| h.a),
        dm_b: m(|h| h.b),
        dm_ab: m(|h| h.c),
        dn_a: nn(|h| h.a),
        dn_ab: nn(|h| h.c),
    };
    Ok((inv, parts))
}

fn col(a: &DMatrix<f64>, i: usize) -> [f64; 3] {
    [a[(0, i)], a[(1, i)], a[(2, i)]]
}

/// The se(2) bracket in coordinates `(v1, v2, w)`.
pub fn bracket(x: &[f64; 3], y: &[f64; 3]) -> [f64; 3] {
    [-x[2] * y[1] + y[2] * x[1], x[2] * y[0] - y[2] * x[0], 0.0]
}
