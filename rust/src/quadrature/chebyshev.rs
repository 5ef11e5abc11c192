//! Chebyshev interpolation of a vector-valued function on a box.
//!
//! The function is sampled on the tensor grid of Chebyshev–Lobatto points
//! `x_k = cos(pi k / p_d)`, `k = 0..p_d`, in each coordinate `d` of the box mapped to `[-1, 1]`;
//! the tensor coefficients come from the type-I discrete cosine transform along each axis
//! (Trefethen, *Approximation Theory and Approximation Practice*, SIAM 2013, ch. 3). For a
//! function analytic in a neighbourhood of the box the coefficients decay geometrically,
//! `|c_a| <~ prod_d rho_d^(-a_d)`, at a rate per axis (a thin axis decays fast and needs a low
//! `p_d`); the fit measures each `rho_d` from the largest coefficient of each layer `a_d = j`.
//!
//! **Error estimate** (relative to the largest value): per axis, the largest coefficient of its
//! last two layers summed as a geometric series at the measured rate (the tail beyond the grid,
//! which aliasing folds back). A consumer checks it against its tolerance and validates at
//! points off the grid.
//!
//! The whole tensor is kept: truncating to the coefficients above the samples' own noise
//! (a total or hyperbolic degree) was measured to save under a fifth of the terms at
//! `solver_tol = 1e-12` while the summed dropped mass exceeded the tolerance. Evaluation is
//! sum-factorised (contract the first, slowest axis, then the next, each with `T_j` and `T_j'`), value
//! and gradient in about `2 prod (p_d + 1) width` multiply-adds, contiguous over `width`. The
//! first contraction, nearly all of them, is one matrix product of the coefficients (as laid
//! out, a column-major `len x (p_0 + 1)` matrix) with the weights `[T_j, T_j']`, by faer's
//! kernels (FMA where the CPU has it); it runs at about twice the rate of the plain loop.

use crate::error::{Error, Result};
use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef, Par};
use std::borrow::Cow;
use std::cell::RefCell;
use std::f64::consts::PI;

/// A Chebyshev interpolant of a `width`-vector function on `[lo, hi]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ChebBox {
    /// Lower corner.
    pub lo: Vec<f64>,
    /// Upper corner.
    pub hi: Vec<f64>,
    /// Degree per axis of the sampling grid.
    pub degrees: Vec<usize>,
    /// Components of the function.
    pub width: usize,
    /// Tensor coefficients, axis 0 slowest, `width` per multi-index.
    coef: Vec<f64>,
    /// Estimated relative error (module docs).
    pub estimate: f64,
    /// Per axis, the largest coefficient of its last two layers (`a_d >= p_d - 1`), relative to
    /// the largest value: how well that axis is resolved.
    tails: Vec<f64>,
}

/// The Lobatto points of degree `p` on `[lo, hi]`: `x_k = m + r cos(pi k / p)`.
pub fn lobatto(lo: f64, hi: f64, p: usize) -> Vec<f64> {
    let (m, r) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    (0..=p)
        .map(|k| m + r * (PI * k as f64 / p as f64).cos())
        .collect()
}

/// The tensor grid of Lobatto points of degree `degrees[d]` along axis `d`, axis 0 slowest (the
/// order of the samples to [`ChebBox::fit`]).
pub fn grid(lo: &[f64], hi: &[f64], degrees: &[usize]) -> Vec<Vec<f64>> {
    let axes: Vec<Vec<f64>> = (0..lo.len())
        .map(|d| lobatto(lo[d], hi[d], degrees[d]))
        .collect();
    let n = lo.len();
    let total: usize = degrees.iter().map(|p| p + 1).product();
    (0..total)
        .map(|mut i| {
            let mut x = vec![0.0; n];
            for d in (0..n).rev() {
                x[d] = axes[d][i % (degrees[d] + 1)];
                i /= degrees[d] + 1;
            }
            x
        })
        .collect()
}

/// The DCT-I along one axis of degree `p` whose index has stride `stride` in `data`:
/// `c_j = (2 / p) sum'' f_k cos(pi j k / p)`, halved at `j = 0, p`.
fn dct_axis(data: &mut [f64], p: usize, stride: usize) {
    let m = p + 1;
    let cos: Vec<f64> = (0..m * m)
        .map(|jk| (PI * ((jk / m) * (jk % m)) as f64 / p as f64).cos())
        .collect();
    let mut line = vec![0.0; m];
    for o in 0..data.len() / (m * stride) {
        for inner in 0..stride {
            let base = o * m * stride + inner;
            for (j, lj) in line.iter_mut().enumerate() {
                let mut acc = 0.0;
                for k in 0..m {
                    let w = if k == 0 || k == p { 0.5 } else { 1.0 };
                    acc += w * data[base + k * stride] * cos[j * m + k];
                }
                let h = if j == 0 || j == p { 0.5 } else { 1.0 };
                *lj = 2.0 / p as f64 * h * acc;
            }
            for (j, lj) in line.iter().enumerate() {
                data[base + j * stride] = *lj;
            }
        }
    }
}

/// Below this many entries of `a`, [`contract_into`] runs its own loop; from it, one
/// matrix product (faer's kernels, picked at run time for the CPU: FMA where it has it).
const PRODUCT_FROM: usize = 4096;

/// Writes to `dst` (resized to `k * len`, block `i` for weight `i`)
/// `dst[i * len + r] = sum_j ws[i][j] a[j * len + r]`, `len = a.len() / p`: contracts the
/// slowest axis of `a` with each of the `k` weight vectors (of length `p`). That is the product
/// `A W` of the `len x p` column-major `A` (`a` as laid out) and the `p x k` matrix `W` of the
/// weights, one pass over `a` for all of them. Returns `len`.
fn contract_into(a: &[f64], ws: &[&[f64]], dst: &mut Vec<f64>) -> usize {
    let (k, p) = (ws.len(), ws.first().map_or(1, |w| w.len()));
    let len = a.len() / p;
    dst.resize(len * k, 0.0);
    if a.len() < PRODUCT_FROM {
        for (w, out) in ws.iter().zip(dst.chunks_exact_mut(len)) {
            out.fill(0.0);
            for (wj, block) in w.iter().zip(a.chunks_exact(len)) {
                for (x, y) in out.iter_mut().zip(block) {
                    *x += wj * y;
                }
            }
        }
        return len;
    }
    let weights: Vec<f64> = ws.concat();
    matmul(
        MatMut::from_column_major_slice_mut(&mut dst[..], len, k),
        Accum::Replace,
        MatRef::from_column_major_slice(a, len, p),
        MatRef::from_column_major_slice(&weights, p, k),
        1.0,
        Par::Seq,
    );
    len
}

/// [`contract_into`] into fresh vectors, one per weight.
fn contract_all(a: &[f64], ws: &[&[f64]]) -> Vec<Vec<f64>> {
    let mut dst = vec![];
    let len = contract_into(a, ws, &mut dst);
    dst.chunks_exact(len.max(1)).map(<[f64]>::to_vec).collect()
}

thread_local! {
    /// The first axis's contraction, the large one, reused across evaluations on a thread
    /// (its buffer is not allocated and faulted in again per point). Borrowed for the whole
    /// of an evaluation: nothing inside may run rayon work (the product is `Par::Seq`), which
    /// could steal another evaluation onto this thread while it is borrowed.
    static FIRST: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

impl ChebBox {
    /// Fits the interpolant from `samples` (`width` values per grid point, in [`grid`] order).
    pub fn fit(
        lo: &[f64],
        hi: &[f64],
        degrees: &[usize],
        width: usize,
        samples: &[f64],
    ) -> Result<Self> {
        let n = lo.len();
        let total: usize = degrees.iter().map(|p| p + 1).product();
        if n == 0
            || degrees.len() != n
            || degrees.iter().any(|&p| p < 2)
            || samples.len() != total * width
            || lo.iter().zip(hi).any(|(a, b)| a >= b)
        {
            return Err(Error::Input(format!(
                "internal: a Chebyshev box of degrees {degrees:?} needs lo < hi and {} samples, \
                 got {}",
                total * width,
                samples.len()
            )));
        }
        let mut coef = samples.to_vec();
        let mut stride = total * width;
        for &p in degrees {
            stride /= p + 1;
            dct_axis(&mut coef, p, stride);
        }
        let scale = samples.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let rel = if scale > 0.0 { 1.0 / scale } else { 0.0 };
        // per axis: the largest coefficient of each layer a_d = j
        let mut layers: Vec<Vec<f64>> = degrees.iter().map(|&p| vec![0.0; p + 1]).collect();
        for (i, c) in coef.chunks_exact(width).enumerate() {
            let mag = c.iter().fold(0.0f64, |s, v| s.max(v.abs())) * rel;
            let mut r = i;
            for d in (0..n).rev() {
                let ad = r % (degrees[d] + 1);
                r /= degrees[d] + 1;
                layers[d][ad] = layers[d][ad].max(mag);
            }
        }
        let tails: Vec<f64> = (0..n)
            .map(|d| layers[d][degrees[d] - 1].max(layers[d][degrees[d]]))
            .collect();
        // the tail beyond the grid as a geometric series at the measured rate (a noisy tail
        // underestimates the rate, which makes the estimate larger)
        let estimate = (0..n)
            .map(|d| {
                let ratio = layers[d][0] / tails[d].max(f64::MIN_POSITIVE);
                let rho = (ratio.ln() / (degrees[d] as f64 - 0.5)).max(0.0).exp();
                tails[d] * if rho > 1.5 { rho / (rho - 1.0) } else { 3.0 }
            })
            .sum();
        Ok(ChebBox {
            lo: lo.to_vec(),
            hi: hi.to_vec(),
            degrees: degrees.to_vec(),
            width,
            coef,
            estimate,
            tails,
        })
    }

    /// Per axis, the relative size of the last two coefficient layers (field `tails`).
    pub fn axis_tails(&self) -> &[f64] {
        &self.tails
    }

    /// Number of coefficients per component.
    pub fn terms(&self) -> usize {
        self.coef.len() / self.width
    }

    /// Whether `s` lies in the box.
    pub fn contains(&self, s: &[f64]) -> bool {
        s.len() == self.lo.len()
            && s.iter()
                .zip(self.lo.iter().zip(&self.hi))
                .all(|(x, (a, b))| *a <= *x && *x <= *b)
    }

    /// `T_j(x(s_d))` and `d/ds_d T_j(x(s_d))`, `j = 0..=p_d`.
    fn basis(&self, d: usize, s: f64) -> (Vec<f64>, Vec<f64>) {
        let p = self.degrees[d];
        let r = 0.5 * (self.hi[d] - self.lo[d]);
        let x = ((s - 0.5 * (self.lo[d] + self.hi[d])) / r).clamp(-1.0, 1.0);
        let (mut t, mut dt) = (vec![0.0; p + 1], vec![0.0; p + 1]);
        t[0] = 1.0;
        t[1] = x;
        dt[1] = 1.0 / r;
        // T_j' = j U_{j-1}, U_0 = 1, U_1 = 2x
        let (mut u_prev, mut u) = (0.0, 1.0);
        for j in 2..=p {
            t[j] = 2.0 * x * t[j - 1] - t[j - 2];
            let u_next = 2.0 * x * u - u_prev;
            u_prev = u;
            u = u_next;
            dt[j] = j as f64 * u / r;
        }
        (t, dt)
    }

    /// `T_j`, `d/ds T_j` and `d²/ds² T_j` of `x(s_d)`, `j = 0..=p_d`, by the differentiated
    /// three-term recurrence (`T_j' = 2 T_{j-1} + 2x T_{j-1}' - T_{j-2}'`, and once more).
    fn basis2(&self, d: usize, s: f64) -> [Vec<f64>; 3] {
        let p = self.degrees[d];
        let r = 0.5 * (self.hi[d] - self.lo[d]);
        let x = ((s - 0.5 * (self.lo[d] + self.hi[d])) / r).clamp(-1.0, 1.0);
        let (mut t, mut dt, mut ddt) = (vec![0.0; p + 1], vec![0.0; p + 1], vec![0.0; p + 1]);
        t[0] = 1.0;
        t[1] = x;
        dt[1] = 1.0;
        for j in 2..=p {
            t[j] = 2.0 * x * t[j - 1] - t[j - 2];
            dt[j] = 2.0 * t[j - 1] + 2.0 * x * dt[j - 1] - dt[j - 2];
            ddt[j] = 4.0 * dt[j - 1] + 2.0 * x * ddt[j - 1] - ddt[j - 2];
        }
        for j in 0..=p {
            dt[j] /= r;
            ddt[j] /= r * r;
        }
        [t, dt, ddt]
    }

    /// The value (`width`), the gradient (`n` blocks of `width`) and the Hessian (`n * n`
    /// blocks, `d²/ds_k ds_l` at `k * n + l`) at `s` in the box: the sum-factorised contraction
    /// of [`ChebBox::eval`] carrying every derivative multi-index of order at most two.
    pub fn eval2(&self, s: &[f64], value: &mut [f64], grad: &mut [f64], hess: &mut [f64]) {
        let (n, w) = (self.lo.len(), self.width);
        FIRST.with(|cell| {
            let mut first = cell.borrow_mut();
            let basis = self.basis2(0, s[0]);
            let len = contract_into(&self.coef, &[&basis[0], &basis[1], &basis[2]], &mut first);
            // (derivative count per axis so far, partially contracted array)
            let mut parts: Vec<(Vec<u8>, Cow<'_, [f64]>)> = (0..3)
                .map(|k| {
                    let mut m = vec![0; n];
                    m[0] = k as u8;
                    (m, Cow::Borrowed(&first[k * len..(k + 1) * len]))
                })
                .collect();
            for d in 1..n {
                let basis = self.basis2(d, s[d]);
                let mut next = Vec::with_capacity(parts.len() * 2);
                for (m, a) in &parts {
                    let order = m.iter().sum::<u8>() as usize;
                    let ws: Vec<&[f64]> = basis[..3 - order].iter().map(|b| &b[..]).collect();
                    for (k, out) in contract_all(a, &ws).into_iter().enumerate() {
                        let mut mk = m.clone();
                        mk[d] += k as u8;
                        next.push((mk, Cow::Owned(out)));
                    }
                }
                parts = next;
            }
            for (m, a) in &parts {
                let axes: Vec<usize> = (0..n).flat_map(|k| vec![k; m[k] as usize]).collect();
                match axes[..] {
                    [] => value[..w].copy_from_slice(a),
                    [k] => grad[k * w..(k + 1) * w].copy_from_slice(a),
                    [k, l] => {
                        hess[(k * n + l) * w..(k * n + l + 1) * w].copy_from_slice(a);
                        hess[(l * n + k) * w..(l * n + k + 1) * w].copy_from_slice(a);
                    }
                    _ => {}
                }
            }
        });
    }

    /// The value (`width`) and, with `grad`, the gradient (`n` blocks of `width`, `d/ds_k`) at
    /// `s` in the box.
    pub fn eval(&self, s: &[f64], value: &mut [f64], grad: Option<&mut [f64]>) {
        let (n, w) = (self.lo.len(), self.width);
        let want_grad = grad.is_some();
        FIRST.with(|cell| {
            let mut first = cell.borrow_mut();
            let (t, dt) = self.basis(0, s[0]);
            let weights: &[&[f64]] = if want_grad { &[&t, &dt] } else { &[&t] };
            let len = contract_into(&self.coef, weights, &mut first);
            // parts[0] is the value, parts[1 + k] the derivative along axis k, as the axes
            // from the first (slowest) up to the current one are contracted
            let mut parts: Vec<Option<Cow<'_, [f64]>>> = vec![None; n + 1];
            parts[0] = Some(Cow::Borrowed(&first[..len]));
            if want_grad {
                parts[1] = Some(Cow::Borrowed(&first[len..2 * len]));
            }
            for d in 1..n {
                let (t, dt) = self.basis(d, s[d]);
                let mut next: Vec<Option<Cow<'_, [f64]>>> = vec![None; n + 1];
                let src0 = parts[0].as_deref().expect("contracted above");
                if want_grad {
                    let [out, g]: [Vec<f64>; 2] = contract_all(src0, &[&t, &dt])
                        .try_into()
                        .expect("two weights, two outputs");
                    next[0] = Some(Cow::Owned(out));
                    next[1 + d] = Some(Cow::Owned(g));
                    for k in 0..d {
                        let src = parts[1 + k].as_deref().expect("contracted above");
                        next[1 + k] = contract_all(src, &[&t]).pop().map(Cow::Owned);
                    }
                } else {
                    next[0] = contract_all(src0, &[&t]).pop().map(Cow::Owned);
                }
                parts = next;
            }
            value[..w].copy_from_slice(parts[0].as_deref().expect("n >= 1"));
            if let Some(g) = grad {
                for k in 0..n {
                    g[k * w..(k + 1) * w].copy_from_slice(parts[1 + k].as_deref().expect("n >= 1"));
                }
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_product_contraction_equals_the_plain_sum() {
        // a 17 x 5202 block (the box's first axis) through the product, against the plain
        // sum of w_j a_j in order, to rounding relative to the sum of the magnitudes
        let (p, len) = (17usize, 5202usize);
        let a: Vec<f64> = (0..p * len)
            .map(|i| ((i * 7919) % 1009) as f64 / 1009.0 - 0.5)
            .collect();
        let w: Vec<f64> = (0..p).map(|j| (0.3 * j as f64).cos()).collect();
        let dw: Vec<f64> = (0..p).map(|j| j as f64 * (0.3 * j as f64).sin()).collect();
        assert!(a.len() >= PRODUCT_FROM);
        let mut dst = vec![];
        assert_eq!(contract_into(&a, &[&w, &dw], &mut dst), len);
        for (k, wt) in [&w, &dw].iter().enumerate() {
            for r in (0..len).step_by(97) {
                let want: f64 = (0..p).map(|j| wt[j] * a[j * len + r]).sum();
                let scale: f64 = (0..p).map(|j| (wt[j] * a[j * len + r]).abs()).sum();
                // two summation orders of p terms differ by at most about 2 p eps of the scale
                let tol = 2.0 * p as f64 * f64::EPSILON * scale.max(1.0);
                assert!((dst[k * len + r] - want).abs() <= tol);
            }
        }
        // below the threshold the loop serves, with the same layout
        let small = &a[..p * 100];
        let mut dst2 = vec![];
        assert_eq!(contract_into(small, &[&w], &mut dst2), 100);
        let want: f64 = (0..p).map(|j| w[j] * small[j * 100 + 7]).sum();
        assert!((dst2[7] - want).abs() < 1e-14);
    }

    #[test]
    fn an_analytic_function_and_its_gradient_converge_geometrically() {
        // f(x, y, z) = 1 / (3 - x - y z), analytic near [-1, 1]^2 x [0, 1]
        let f = |x: &[f64]| 1.0 / (3.0 - x[0] - x[1] * x[2]);
        let (lo, hi) = ([-1.0, -1.0, 0.0], [1.0, 1.0, 1.0]);
        let mut errs = vec![];
        for p in [8usize, 16, 24] {
            let deg = [p, p, p];
            let samples: Vec<f64> = grid(&lo, &hi, &deg).iter().map(|x| f(x)).collect();
            let b = ChebBox::fit(&lo, &hi, &deg, 1, &samples).unwrap();
            let mut e = 0.0f64;
            for k in 0..50 {
                let x = [
                    -1.0 + 2.0 * ((k as f64 * 0.618) % 1.0),
                    -1.0 + 2.0 * ((k as f64 * 0.414) % 1.0),
                    (k as f64 * 0.732) % 1.0,
                ];
                let (mut v, mut g) = ([0.0], [0.0; 3]);
                b.eval(&x, &mut v, Some(&mut g));
                let d = 3.0 - x[0] - x[1] * x[2];
                let want_g = [1.0 / (d * d), x[2] / (d * d), x[1] / (d * d)];
                e = e.max((v[0] - f(&x)).abs());
                for i in 0..3 {
                    e = e.max((g[i] - want_g[i]).abs() / 10.0);
                }
            }
            assert!(
                b.estimate >= e / 10.0,
                "p {p}: estimate {} vs error {e}",
                b.estimate
            );
            errs.push(e);
        }
        assert!(
            errs[2] < 1e-7 && errs[2] < 1e-2 * errs[1] && errs[1] < 1e-2 * errs[0],
            "{errs:?}"
        );
    }

    #[test]
    fn the_hessian_of_the_interpolant_converges_to_the_functions() {
        // f = 1 / (3 - x - y z): its exact value, gradient and Hessian at off-grid points
        let f = |x: &[f64]| 1.0 / (3.0 - x[0] - x[1] * x[2]);
        let (lo, hi) = ([-1.0, -1.0, 0.0], [1.0, 1.0, 1.0]);
        let mut errs = vec![];
        for p in [8usize, 16, 32] {
            let deg = [p, p, p];
            let samples: Vec<f64> = grid(&lo, &hi, &deg).iter().map(|x| f(x)).collect();
            let b = ChebBox::fit(&lo, &hi, &deg, 1, &samples).unwrap();
            let mut e = 0.0f64;
            for k in 0..20 {
                let x = [
                    -1.0 + 2.0 * ((k as f64 * 0.618) % 1.0),
                    -1.0 + 2.0 * ((k as f64 * 0.414) % 1.0),
                    (k as f64 * 0.732) % 1.0,
                ];
                let (mut v, mut g, mut h) = ([0.0], [0.0; 3], [0.0; 9]);
                b.eval2(&x, &mut v, &mut g, &mut h);
                // the same value and gradient as eval
                let (mut v1, mut g1) = ([0.0], [0.0; 3]);
                b.eval(&x, &mut v1, Some(&mut g1));
                assert!(
                    (v[0] - v1[0]).abs() < 1e-15 && (0..3).all(|i| (g[i] - g1[i]).abs() < 1e-13)
                );
                let dd = 3.0 - x[0] - x[1] * x[2];
                let u = [1.0, x[2], x[1]]; // -d(dd)/dx_i
                                           // d2 f = 2 u_i u_j / dd^3 + (d2 of -dd)_ij / dd^2; -dd has x1 x2 only
                for i in 0..3 {
                    for j in 0..3 {
                        let mixed = if (i, j) == (1, 2) || (i, j) == (2, 1) {
                            1.0
                        } else {
                            0.0
                        };
                        let want = 2.0 * u[i] * u[j] / dd.powi(3) + mixed / (dd * dd);
                        e = e.max((h[i * 3 + j] - want).abs());
                    }
                }
            }
            errs.push(e);
        }
        assert!(errs[2] < 1e-9 && errs[1] < 1e-2 * errs[0], "{errs:?}");
    }

    #[test]
    fn a_thin_axis_needs_fewer_points_and_its_tail_says_so() {
        // exp(x + 10 y) on [-1, 1] x [-0.01, 0.01]: along y the function is nearly linear
        let f = |x: &[f64]| (x[0] + 10.0 * x[1]).exp();
        let (lo, hi) = ([-1.0, -0.01], [1.0, 0.01]);
        let deg = [24, 8];
        let samples: Vec<f64> = grid(&lo, &hi, &deg).iter().map(|x| f(x)).collect();
        let b = ChebBox::fit(&lo, &hi, &deg, 1, &samples).unwrap();
        let t = b.axis_tails();
        // the x tail: e/2^23 I_23(1) ~ 1e-23; the y tail: (0.1)^7 I_7 ~ 1e-12
        assert!(t[0] < 1e-15 && t[1] > 1e-14 && t[1] < 1e-9, "{t:?}");
        let (mut v, mut g) = ([0.0], [0.0; 2]);
        let x = [0.3, -0.004];
        b.eval(&x, &mut v, Some(&mut g));
        assert!(
            (v[0] - f(&x)).abs() < 1e-10 * f(&x),
            "{} vs {}",
            v[0],
            f(&x)
        );
        assert!((g[1] - 10.0 * f(&x)).abs() < 1e-8 * f(&x));
    }
}
