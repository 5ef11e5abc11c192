//! The fast path for star-shaped bodies: the Nyström method of [`super::bie`] written in polar
//! coordinates, at the small `N` its error estimate allows.
//!
//! The boundary is `x(sigma) = F(sigma) e^{i sigma}` about a point inside, sampled at the nodes
//! `sigma_j = 2 pi j / N` of a cached [`Grid`]. Everything the kernels need between two nodes is
//! then `F_i`, `F_j`, `F'_j` and tables of `d = i - j`:
//!
//! - `|x_i - x_j|^2 = q_d m_ij` with `q_d = 4 sin^2(pi d / N)` and
//!   `m_ij = F_i F_j + (F_i - F_j)^2 / q_d`, so Kress's smooth log remainder is `log m_ij` — one
//!   logarithm per pair, and none of the cancellation of `log r^2 - log q`;
//! - the double-layer numerator `(x_i - x_j) . (-i x'_j) = F_i F_j cos D - F_i F'_j sin D - F_j^2`,
//!   `D = sigma_i - sigma_j`, over `r^2`; on the diagonal the curvature term
//!   `(F F'' - F^2 - 2 F'^2) / (4 pi (F^2 + F'^2))`;
//! - Neumann data times the speed, `g |x'| = V . (-i x')`, `-i x' = (F - i F') e^{i sigma}`: no
//!   square root anywhere.
//!
//! The discretisation is exactly the general one (same nodes, same quadrature), so the two agree
//! to rounding at equal `N`; the gain is the cost per shape. The estimate of the error needs the
//! `N/2` solution as well: its nodes are the even nodes, so its kernels are read from the `N`
//! kernels (only the weights change), and it costs an eighth of the factorisation.
//!
//! Everything is generic over the scalar, so dual and hyper-dual numbers seeded along shape
//! directions give exact shape derivatives through [`super::implicit`].

use super::dense::DenseLu;
use super::implicit::System;
use crate::error::{require_finite_result, Error, Result};
use crate::memory;
use crate::quadrature::grid::Grid;
use crate::quadrature::polar::Polar;
use crate::scalar::Scalar;
use std::f64::consts::PI;

/// The kernels between the nodes, column-major `N x N` (`kd[j N + i]`: target `i`, source `j`).
pub struct Kernels<T> {
    n: usize,
    /// Double-layer kernel without the weight: `(x_i - x_j) . (-i x'_j) / (2 pi r^2)`, diagonal
    /// the curvature term.
    kd: Vec<T>,
    /// Kress's smooth log remainder `log(r^2 / q_d)`, diagonal `log |x'|^2` (symmetric).
    pub(crate) lm: Vec<T>,
}

/// Assembles the [`Kernels`] (one pass over the pairs `i < j`, one log and one division each).
pub fn kernels<T: Scalar>(g: &Grid, p: &Polar<T>) -> Result<Kernels<T>> {
    let n = p.len();
    let c = |v: f64| T::from_f64(v);
    let mut kd = memory::zeros("the star kernels", n * n, T::zero())?;
    let mut lm = memory::zeros("the star kernels", n * n, T::zero())?;
    let two_pi = c(1.0 / (2.0 * PI));
    let four_pi = c(1.0 / (4.0 * PI));
    for i in 0..n {
        let (fi, dfi, ddfi) = (p.f[i], p.df[i], p.ddf[i]);
        let sp2 = fi * fi + dfi * dfi;
        kd[i * n + i] = (fi * ddfi - fi * fi - c(2.0) * dfi * dfi) * four_pi / sp2;
        lm[i * n + i] = sp2.ln();
        for j in i + 1..n {
            let d = j - i;
            let (fj, dfj) = (p.f[j], p.df[j]);
            let (cs, sn, iq) = (c(g.cos[d]), c(g.sin[d]), c(g.inv_q[d]));
            let diff = fi - fj;
            let prod = fi * fj;
            let m = prod + diff * diff * iq;
            let l = m.ln();
            lm[j * n + i] = l;
            lm[i * n + j] = l;
            // 1 / r^2 = (1 / q) / m;  D = sigma_i - sigma_j = -2 pi d / N, so sin D = -sin_d
            let inv_r2 = iq / m * two_pi;
            kd[j * n + i] = (prod * cs + fi * dfj * sn - fj * fj) * inv_r2;
            kd[i * n + j] = (prod * cs - fj * dfi * sn - fi * fi) * inv_r2;
        }
    }
    Ok(Kernels { n, kd, lm })
}

/// The Nyström system on the nodes `0, stride, 2 stride, ...` (`stride` 1, 2 or 4):
/// `((1/2) I - w K) psi = (1/4 pi) (R + w L) data`, for the first `nrhs` fields.
pub fn level_system<T: Scalar>(
    g: &Grid,
    k: &Kernels<T>,
    data: &[Vec<T>],
    stride: usize,
    nrhs: usize,
) -> Result<System<T>> {
    let m = k.n / stride;
    let w = g.w * stride as f64;
    let (half, wt) = (T::from_f64(0.5), T::from_f64(-w));
    let mut matrix = gather(&k.kd, k.n, stride)?;
    matrix.iter_mut().for_each(|v| *v *= wt);
    for j in 0..m {
        matrix[j * m + j] += half;
    }
    let data: Vec<Vec<T>> = data
        .iter()
        .map(|dq| dq.iter().step_by(stride).copied().collect())
        .collect();
    let lm = if stride == 1 {
        std::borrow::Cow::Borrowed(&k.lm[..])
    } else {
        std::borrow::Cow::Owned(gather(&k.lm, k.n, stride)?)
    };
    let rhs = level_rhs(&lm, g.kress_for(stride), w, &data[..nrhs]);
    Ok(System {
        m,
        w,
        matrix,
        rhs,
        nrhs,
        data,
    })
}

/// The entries of a column-major `n x n` matrix at the nodes `0, stride, ...` (column-major).
fn gather<T: Scalar>(a: &[T], n: usize, stride: usize) -> Result<Vec<T>> {
    let what = "a star level system";
    if stride == 1 {
        return memory::copy(what, a);
    }
    let m = n / stride;
    let mut out = memory::with_capacity(what, m * m)?;
    for j in 0..m {
        let col = &a[j * stride * n..(j * stride + 1) * n];
        out.extend(col.iter().step_by(stride));
    }
    Ok(out)
}

/// The right-hand sides `(1/4 pi) (R + w L) data` of level data (column per field), with the
/// level's `L` (column-major `m x m`) and Kress weights `kress`.
pub fn level_rhs<T: Scalar>(lm: &[T], kress: &[f64], w: f64, data: &[Vec<T>]) -> Vec<T> {
    let m = kress.len();
    let wt = T::from_f64(w);
    let mut rhs = vec![T::zero(); m * data.len()];
    let mut s = vec![T::zero(); m];
    for j in 0..m {
        // column j of R + w L: R_{(i - j) mod m} is kress[m - j..] then kress[..m - j]
        let col = &lm[j * m..(j + 1) * m];
        let (s_lo, s_hi) = s.split_at_mut(j);
        let (l_lo, l_hi) = col.split_at(j);
        for ((si, l), r) in s_lo.iter_mut().zip(l_lo).zip(&kress[m - j..]) {
            *si = wt * *l + T::from_f64(*r);
        }
        for ((si, l), r) in s_hi.iter_mut().zip(l_hi).zip(&kress[..m - j]) {
            *si = wt * *l + T::from_f64(*r);
        }
        for (dq, out) in data.iter().zip(rhs.chunks_exact_mut(m)) {
            let gj = dq[j];
            for (r, si) in out.iter_mut().zip(&s) {
                *r += *si * gj;
            }
        }
    }
    let quarter = T::from_f64(1.0 / (4.0 * PI));
    rhs.iter_mut().for_each(|v| *v *= quarter);
    rhs
}

/// The `N`-node system of the three rigid fields over any scalar (the derivative passes).
pub fn rigid_system<T: Scalar>(g: &Grid, p: &Polar<T>) -> Result<System<T>> {
    let k = kernels(g, p)?;
    level_system(g, &k, &p.data(g), 1, 3)
}

/// Equilibrium density times the speed, `nu = omega |x'|`: `((1/2) I + w K^T) nu = 0`,
/// `w sum nu = 1` (the adjoint double layer `(1/2) I + K'` is `|x'|^-1 ((1/2) I + w K^T) |x'|`),
/// by a bordered system.
fn equilibrium(sys: &System<f64>, what: &str) -> Result<Vec<f64>> {
    let m = sys.m;
    let w = sys.w;
    let b = m + 1;
    let mut a = memory::zeros(what, b * b, 0.0)?;
    // (1/2) I + w K^T = I - ((1/2) I - w K)^T
    for j in 0..m {
        for i in 0..m {
            let id = if i == j { 1.0 } else { 0.0 };
            a[j * b + i] = id - sys.matrix[i * m + j];
        }
        a[j * b + m] = w;
        a[m * b + j] = 1.0;
    }
    let lu = DenseLu::factor(a, b, what)?;
    let mut rhs = vec![0.0; b];
    rhs[m] = 1.0;
    lu.solve(&mut rhs);
    rhs.truncate(m);
    Ok(rhs)
}

/// The solution of one level: the fluid form and what the derivative passes reuse.
pub struct LevelSolution {
    /// Fluid kinetic-energy form (row-major `d x d`, density included): rigid rows and columns
    /// only unless the shape block was asked for.
    pub form: Vec<f64>,
    /// Net flux `\oint V . n ds` of each field.
    pub flux: Vec<f64>,
    /// The factored system matrix.
    pub lu: DenseLu,
    /// Potentials of the solved fields at the level's nodes.
    pub psi: Vec<Vec<f64>>,
    /// The level's system.
    pub system: System<f64>,
}

/// Solves one level for the rigid fields (`shape_block = false`) or for every field. With the
/// shape block and net flux, the flux is split off with the equilibrium density when
/// `allow_flux`, or refused.
pub fn solve_level(
    g: &Grid,
    k: &Kernels<f64>,
    data: &[Vec<f64>],
    stride: usize,
    rho: f64,
    shape_block: bool,
    allow_flux: bool,
) -> Result<LevelSolution> {
    let nq = data.len();
    let mut system = level_system(g, k, data, stride, if shape_block { nq } else { 3 })?;
    let m = system.m;
    let flux: Vec<f64> = system
        .data
        .iter()
        .map(|d| system.w * d.iter().sum::<f64>())
        .collect();
    let matrix = memory::copy("the star system", &system.matrix)?;
    let lu = DenseLu::factor(matrix, m, "boundary integral equation")?;
    if shape_block {
        let gmax = system
            .data
            .iter()
            .flatten()
            .fold(0.0f64, |a, v| a.max(v.abs()));
        let tiny = 1e-13 * 2.0 * PI * gmax.max(1e-300);
        let shape_flux = &flux[3..];
        if shape_flux.iter().any(|f| f.abs() > tiny) {
            if !allow_flux {
                let worst = shape_flux.iter().fold(0.0f64, |a, f| a.max(f.abs()));
                return Err(super::flux_error(worst));
            }
            // g - Q omega: the right-hand sides are linear in the data, so only the equilibrium
            // density's own right-hand side is new
            let nu = equilibrium(&system, "equilibrium density")?;
            let lm = gather(&k.lm, k.n, stride)?;
            let rhs_nu = level_rhs(
                &lm,
                g.kress_for(stride),
                system.w,
                std::slice::from_ref(&nu),
            );
            for (q, fq) in flux.iter().enumerate() {
                for (a, o) in system.data[q].iter_mut().zip(&nu) {
                    *a -= fq * o;
                }
                for (r, o) in system.rhs[q * m..(q + 1) * m].iter_mut().zip(&rhs_nu) {
                    *r -= fq * o;
                }
            }
        }
    }
    let mut sol = system.rhs.clone();
    lu.solve_many(&mut sol);
    let psi: Vec<Vec<f64>> = sol.chunks_exact(m).map(|c| c.to_vec()).collect();
    let form = energy_form(&psi, &system.data, system.w, rho, nq);
    require_finite_result("the boundary-integral mass matrix", &form)?;
    Ok(LevelSolution {
        form,
        flux,
        lu,
        psi,
        system,
    })
}

/// `K_pq = -rho w sum_j psi_p(j) data_q(j)`, symmetrised where both fields were solved.
pub fn energy_form(psi: &[Vec<f64>], data: &[Vec<f64>], w: f64, rho: f64, nq: usize) -> Vec<f64> {
    let ns = psi.len();
    let mut form = vec![0.0; nq * nq];
    for (p, pp) in psi.iter().enumerate() {
        for (q, dq) in data.iter().enumerate() {
            let e: f64 = pp.iter().zip(dq).map(|(a, b)| a * b).sum();
            form[p * nq + q] = -rho * w * e;
        }
    }
    for p in 0..nq {
        for q in 0..p {
            let v = if p < ns {
                0.5 * (form[p * nq + q] + form[q * nq + p])
            } else {
                form[q * nq + p]
            };
            form[p * nq + q] = v;
            form[q * nq + p] = v;
        }
    }
    form
}

/// The form at `N`, at `N/2` (the even nodes) and, when `8 | N`, at `N/4` (every fourth node),
/// and the `N` level's solution.
pub fn solve(
    g: &Grid,
    p: &Polar<f64>,
    rho: f64,
    shape_block: bool,
    allow_flux: bool,
) -> Result<(LevelSolution, Vec<f64>, Option<Vec<f64>>)> {
    if p.len() != g.n {
        return Err(Error::Input(format!(
            "internal: {} polar samples on a {}-node grid",
            p.len(),
            g.n
        )));
    }
    let k = kernels(g, p)?;
    let data = p.data(g);
    let fine = solve_level(g, &k, &data, 1, rho, shape_block, allow_flux)?;
    let half = solve_level(g, &k, &data, 2, rho, shape_block, allow_flux)?;
    let quarter = if g.n % 8 == 0 && g.n >= 32 {
        Some(solve_level(g, &k, &data, 4, rho, shape_block, allow_flux)?.form)
    } else {
        None
    };
    Ok((fine, half.form, quarter))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::grid::grid;
    use crate::scalar::Cx;

    fn ellipse_polar(a: f64, b: f64, n: usize) -> Polar<f64> {
        // r(sigma) of the ellipse x^2/a^2 + y^2/b^2 = 1 and its derivatives (by the chain rule
        // of r = (c^2/a^2 + s^2/b^2)^(-1/2))
        let mut p = Polar {
            f: vec![],
            df: vec![],
            ddf: vec![],
            origin: Cx::zero(),
            shape_velocity: vec![],
        };
        for j in 0..n {
            let t = 2.0 * PI * j as f64 / n as f64;
            let (s, c) = t.sin_cos();
            let u = c * c / (a * a) + s * s / (b * b);
            let du = 2.0 * s * c * (1.0 / (b * b) - 1.0 / (a * a));
            let ddu = 2.0 * (c * c - s * s) * (1.0 / (b * b) - 1.0 / (a * a));
            let f = u.powf(-0.5);
            let df = -0.5 * u.powf(-1.5) * du;
            let ddf = 0.75 * u.powf(-2.5) * du * du - 0.5 * u.powf(-1.5) * ddu;
            p.f.push(f);
            p.df.push(df);
            p.ddf.push(ddf);
        }
        p
    }

    #[test]
    fn ellipse_added_masses_in_polar_form() {
        let (a, b) = (1.3, 0.8);
        let exact = [PI * b * b, PI * a * a, PI * (a * a - b * b).powi(2) / 8.0];
        let err = |n: usize| {
            let g = grid(n).unwrap();
            let (sol, half, _) = solve(&g, &ellipse_polar(a, b, n), 1.0, false, false).unwrap();
            let e = (0..3)
                .map(|i| (sol.form[4 * i] - exact[i]).abs())
                .fold(0.0, f64::max);
            let diff = (0..3)
                .map(|i| (sol.form[4 * i] - half[4 * i]).abs())
                .fold(0.0, f64::max);
            (e, diff)
        };
        let (fine, _) = err(128);
        assert!(fine < 1e-13 * exact[1], "{fine}");
        // the even nodes are a genuine N/2 solve, and their difference bounds the N error
        let (e32, d32) = err(32);
        let (e16, _) = err(16);
        assert!(
            d32 > e32 && (d32 - e16).abs() < 0.1 * e16,
            "{e32} {d32} {e16}"
        );
    }
}
