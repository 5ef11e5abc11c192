//! Dense LU solves with faer, with the parallelism chosen by the caller.
//!
//! Inside a batch (already parallel over shapes) each solve runs sequentially; a single large
//! solve may use faer's rayon parallelism.

use crate::error::{Error, Result};
use crate::memory;
use dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{Mat, Par};

/// The parallelism of a dense solve of size `n`: sequential below 512 unknowns (batches are
/// parallel over shapes instead), faer's rayon parallelism above. Batched and single calls use
/// the same rule, so they run the same code.
pub fn parallelism(n: usize) -> Par {
    if n >= 512 {
        Par::rayon(0)
    } else {
        Par::Seq
    }
}

/// Solves `a x = rhs` in place (`rhs` becomes `x`) by LU with partial pivoting; `a` is
/// overwritten by its factors. Fails with [`Error::Solver`] on a singular or non-finite system.
pub fn lu_solve_in_place(a: &mut Mat<f64>, rhs: &mut Mat<f64>, par: Par, what: &str) -> Result<()> {
    let n = a.nrows();
    let mut perm = vec![0usize; n];
    let mut perm_inv = vec![0usize; n];
    let req = factor::lu_in_place_scratch::<usize, f64>(n, n, par, Default::default()).or(
        solve::solve_in_place_scratch::<usize, f64>(n, rhs.ncols(), par),
    );
    let mut buf = memory::scratch(what, req)?;
    let stack = MemStack::new(&mut buf);
    factor_in_place(a, &mut perm, &mut perm_inv, par, stack)?;
    check_pivots(a, what)?;
    let p = faer::perm::PermRef::new_checked(&perm, &perm_inv, n);
    solve::solve_in_place(a.as_ref(), a.as_ref(), p, rhs.as_mut(), par, stack);
    Ok(())
}

/// Edge of the tiles of [`tiled`]: a 64 x 64 tile of doubles is 32 KiB, in the first-level cache.
const TILE: usize = 64;

/// Visits every `(i, j)` of an `n x n` matrix tile by tile, with a Ctrl-C check
/// ([`crate::cancel`]) before every row of tiles. A copy between row-major and column-major
/// storage in plain loop order reads or writes with a stride of `n`: at `N = 8192` that runs at
/// memory latency, seconds without a check; tile by tile it runs at memory bandwidth.
pub fn tiled(n: usize, mut visit: impl FnMut(usize, usize)) -> Result<()> {
    for i0 in (0..n).step_by(TILE) {
        crate::cancel::check()?;
        for j0 in (0..n).step_by(TILE) {
            for i in i0..(i0 + TILE).min(n) {
                for j in j0..(j0 + TILE).min(n) {
                    visit(i, j);
                }
            }
        }
    }
    Ok(())
}

/// Systems from this size on are factored in column panels with a Ctrl-C check between the
/// pieces of work ([`crate::cancel`]); one piece takes well under a second at `N = 8192`.
pub const BLOCKED_LU_MIN: usize = 1024;
/// Panel width of the blocked LU.
const PANEL: usize = 128;
/// Columns of the trailing update between two cancellation checks.
const UPDATE_COLUMNS: usize = 512;

/// LU with partial pivoting in place, `P a = L U` with row `i` of `P a` row `perm[i]` of `a`
/// (faer's convention, so faer's solve applies): faer's LU below [`BLOCKED_LU_MIN`], above it a
/// right-looking blocked LU whose panels are faer's LU of a tall panel, whose row swaps reach
/// the other columns as cycles of the panel's permutation, and whose trailing update is faer's
/// matrix product in column chunks, each preceded by [`crate::cancel::check`].
fn factor_in_place(
    a: &mut Mat<f64>,
    perm: &mut [usize],
    perm_inv: &mut [usize],
    par: Par,
    stack: &mut MemStack,
) -> Result<()> {
    let n = a.nrows();
    if n < BLOCKED_LU_MIN {
        factor::lu_in_place(a.as_mut(), perm, perm_inv, par, stack, Default::default());
        return Ok(());
    }
    for (i, p) in perm.iter_mut().enumerate() {
        *p = i;
    }
    let mut panel_perm = vec![0usize; n];
    let mut panel_inv = vec![0usize; n];
    let mut row = vec![0.0; n];
    let mut moved = vec![0usize; n];
    for j0 in (0..n).step_by(PANEL) {
        crate::cancel::check()?;
        let jb = PANEL.min(n - j0);
        let m = n - j0;
        let (pp, pi) = (&mut panel_perm[..m], &mut panel_inv[..m]);
        factor::lu_in_place(
            a.as_mut().submatrix_mut(j0, j0, m, jb),
            pp,
            pi,
            par,
            &mut *stack,
            Default::default(),
        );
        // the panel's row permutation on the columns left and right of it, on the rows it moves
        let k = moved_rows(pp, &mut moved);
        for c in (0..j0).chain(j0 + jb..n) {
            permute_rows(a, c, j0, pp, &moved[..k], &mut row);
        }
        let old: Vec<usize> = perm[j0..].to_vec();
        for i in 0..m {
            perm[j0 + i] = old[pp[i]];
        }
        if j0 + jb == n {
            break;
        }
        let (tl, mut tr, bl, mut br) = a.as_mut().split_at_mut(j0 + jb, j0 + jb);
        let l11 = tl.as_ref().submatrix(j0, j0, jb, jb);
        let l21 = bl.as_ref().subcols(j0, jb);
        let mut a12 = tr.as_mut().subrows_mut(j0, jb);
        faer::linalg::triangular_solve::solve_unit_lower_triangular_in_place(
            l11,
            a12.as_mut(),
            par,
        );
        let rest = n - j0 - jb;
        for c0 in (0..rest).step_by(UPDATE_COLUMNS) {
            crate::cancel::check()?;
            let w = UPDATE_COLUMNS.min(rest - c0);
            faer::linalg::matmul::matmul(
                br.as_mut().subcols_mut(c0, w),
                faer::Accum::Add,
                l21,
                a12.as_ref().subcols(c0, w),
                -1.0,
                par,
            );
        }
    }
    for (i, &p) in perm.iter().enumerate() {
        perm_inv[p] = i;
    }
    Ok(())
}

/// An LU factorisation kept for several solves (implicit differentiation reuses it).
#[derive(Clone, Debug)]
pub struct Lu {
    factors: Mat<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    par: Par,
}

impl Lu {
    /// Factors `a` (consumed); fails like [`lu_solve_in_place`] on a singular system.
    pub fn new(mut a: Mat<f64>, par: Par, what: &str) -> Result<Self> {
        let n = a.nrows();
        let mut perm = vec![0usize; n];
        let mut perm_inv = vec![0usize; n];
        let req = factor::lu_in_place_scratch::<usize, f64>(n, n, par, Default::default());
        let mut buf = memory::scratch(what, req)?;
        factor_in_place(
            &mut a,
            &mut perm,
            &mut perm_inv,
            par,
            MemStack::new(&mut buf),
        )?;
        check_pivots(&a, what)?;
        Ok(Lu {
            factors: a,
            perm,
            perm_inv,
            par,
        })
    }

    /// Solves `a x = rhs` in place.
    pub fn solve(&self, rhs: &mut Mat<f64>) {
        let n = self.factors.nrows();
        let req = solve::solve_in_place_scratch::<usize, f64>(n, rhs.ncols(), self.par);
        let mut buf = MemBuffer::new(req);
        // the permutation arrays come from a successful factorisation of this size
        let p = faer::perm::PermRef::new_checked(&self.perm, &self.perm_inv, n);
        solve::solve_in_place(
            self.factors.as_ref(),
            self.factors.as_ref(),
            p,
            rhs.as_mut(),
            self.par,
            MemStack::new(&mut buf),
        );
    }
}

/// Largest system the column-major [`SmallLu`] factors itself; above it faer's blocked LU is
/// faster.
pub const SMALL_LU_MAX: usize = 56;

/// LU with partial pivoting of a small dense matrix, column-major, written out so that the
/// trailing updates vectorise (faer's blocked LU carries a fixed overhead that dominates below a
/// few hundred unknowns). The factors and the row permutation are kept for repeated solves.
#[derive(Clone, Debug, Default)]
pub struct SmallLu {
    n: usize,
    /// Column-major factors: `L` (unit diagonal) below, `U` on and above the diagonal.
    a: Vec<f64>,
    /// Row `k` of the factored matrix was row `piv[k]` before step `k`'s swap.
    piv: Vec<usize>,
}

impl SmallLu {
    /// Factors the column-major `n x n` matrix `a` (taken over, so its buffer is reused). Fails
    /// with [`Error::Solver`] on a singular or non-finite matrix, like [`lu_solve_in_place`].
    pub fn factor(mut a: Vec<f64>, n: usize, what: &str) -> Result<Self> {
        debug_assert_eq!(a.len(), n * n);
        let mut piv = vec![0usize; n];
        let (mut pmin, mut pmax) = (f64::INFINITY, 0.0f64);
        for k in 0..n {
            let col = k * n;
            let mut p = k;
            let mut best = a[col + k].abs();
            for i in k + 1..n {
                let v = a[col + i].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            piv[k] = p;
            if p != k {
                for j in 0..n {
                    a.swap(j * n + k, j * n + p);
                }
            }
            let d = a[col + k];
            pmin = pmin.min(d.abs());
            pmax = pmax.max(d.abs());
            if d == 0.0 || !d.is_finite() {
                return Err(singular(what, n, 0.0));
            }
            let inv = 1.0 / d;
            for i in k + 1..n {
                a[col + i] *= inv;
            }
            // trailing update two columns at a time (each load of column k serves both)
            let (left, right) = a.split_at_mut((k + 1) * n);
            let lk = &left[col + k + 1..col + n];
            let mut pairs = right.chunks_exact_mut(2 * n);
            for two in &mut pairs {
                let (c0, c1) = two.split_at_mut(n);
                let (u0, u1) = (c0[k], c1[k]);
                for ((x0, x1), l) in c0[k + 1..].iter_mut().zip(&mut c1[k + 1..]).zip(lk) {
                    *x0 -= u0 * l;
                    *x1 -= u1 * l;
                }
            }
            let last = pairs.into_remainder();
            if !last.is_empty() {
                let u = last[k];
                for (x, l) in last[k + 1..].iter_mut().zip(lk) {
                    *x -= u * l;
                }
            }
        }
        if !(pmin > 1e-14 * pmax) || !pmax.is_finite() {
            return Err(singular(what, n, pmin / pmax));
        }
        Ok(SmallLu { n, a, piv })
    }

    /// Order of the factored matrix.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Solves `A x = b` in place for one right-hand side of length `n`.
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            b.swap(k, self.piv[k]);
        }
        // L y = b (unit lower triangular, column oriented)
        for k in 0..n {
            let v = b[k];
            if v != 0.0 {
                let col = &self.a[k * n + k + 1..(k + 1) * n];
                for (x, l) in b[k + 1..].iter_mut().zip(col) {
                    *x -= v * l;
                }
            }
        }
        // U x = y
        for k in (0..n).rev() {
            let v = b[k] / self.a[k * n + k];
            b[k] = v;
            if v != 0.0 {
                let col = &self.a[k * n..k * n + k];
                for (x, u) in b[..k].iter_mut().zip(col) {
                    *x -= v * u;
                }
            }
        }
    }

    /// Solves for several right-hand sides stored one after another (`b.len()` a multiple of `n`).
    pub fn solve_many(&self, b: &mut [f64]) {
        for rhs in b.chunks_exact_mut(self.n.max(1)) {
            self.solve(rhs);
        }
    }
}

/// An LU factorisation of a column-major matrix: [`SmallLu`] up to [`SMALL_LU_MAX`] unknowns,
/// faer's blocked (and above 512 unknowns parallel) LU beyond.
#[derive(Clone, Debug)]
pub enum DenseLu {
    /// The column-major LU of small systems.
    Small(SmallLu),
    /// faer's LU.
    Large(LargeLu),
}

/// faer's LU of a large system, with its order.
#[derive(Clone, Debug)]
pub struct LargeLu {
    n: usize,
    lu: Lu,
}

impl DenseLu {
    /// Factors the column-major `n x n` matrix `a`.
    pub fn factor(a: Vec<f64>, n: usize, what: &str) -> Result<Self> {
        if n <= SMALL_LU_MAX {
            return Ok(DenseLu::Small(SmallLu::factor(a, n, what)?));
        }
        let m = memory::mat(what, n, n, |i, j| a[j * n + i])?;
        drop(a);
        let lu = Lu::new(m, parallelism(n), what)?;
        Ok(DenseLu::Large(LargeLu { n, lu }))
    }

    /// Order of the system.
    pub fn n(&self) -> usize {
        match self {
            DenseLu::Small(s) => s.n(),
            DenseLu::Large(l) => l.n,
        }
    }

    /// Solves in place for one right-hand side.
    pub fn solve(&self, b: &mut [f64]) {
        self.solve_many(b)
    }

    /// Solves in place for right-hand sides stored one after another.
    pub fn solve_many(&self, b: &mut [f64]) {
        match self {
            DenseLu::Small(s) => s.solve_many(b),
            DenseLu::Large(l) => {
                let n = l.n;
                let k = b.len() / n.max(1);
                let mut m = Mat::from_fn(n, k, |i, j| b[j * n + i]);
                l.lu.solve(&mut m);
                for j in 0..k {
                    for i in 0..n {
                        b[j * n + i] = m[(i, j)];
                    }
                }
            }
        }
    }
}

fn singular(what: &str, n: usize, ratio: f64) -> Error {
    Error::Solver(format!(
        "{what}: the {n}x{n} system is singular or not finite (pivot ratio {ratio:.3e}); \
         the boundary is degenerate or under-resolved"
    ))
}

/// The rows a permutation moves (`p[i] != i`; at most twice the panel width) into `moved`;
/// returns their number.
fn moved_rows(p: &[usize], moved: &mut [usize]) -> usize {
    let mut k = 0;
    for (i, &pi) in p.iter().enumerate() {
        if pi != i {
            moved[k] = i;
            k += 1;
        }
    }
    k
}

/// Rows `first..` of column `c` of `a` permuted by `p` (new row `first + i` is old row
/// `first + p[i]`), touching only the `moved` rows.
fn permute_rows(
    a: &mut Mat<f64>,
    c: usize,
    first: usize,
    p: &[usize],
    moved: &[usize],
    old: &mut [f64],
) {
    for (j, &i) in moved.iter().enumerate() {
        old[j] = a[(first + p[i], c)];
    }
    for (j, &i) in moved.iter().enumerate() {
        a[(first + i, c)] = old[j];
    }
}

fn check_pivots(a: &Mat<f64>, what: &str) -> Result<()> {
    let n = a.nrows();
    let mut pivot_min = f64::INFINITY;
    let mut pivot_max = 0.0f64;
    for i in 0..n {
        let d = a[(i, i)].abs();
        pivot_min = pivot_min.min(d);
        pivot_max = pivot_max.max(d);
    }
    if !(pivot_min > 1e-14 * pivot_max) || !pivot_max.is_finite() {
        return Err(singular(what, n, pivot_min / pivot_max));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocked_lu_solves_like_faers_lu() {
        // a non-symmetric system that needs pivoting, above the blocked threshold and not a
        // multiple of the panel width
        let n = BLOCKED_LU_MIN + 77;
        let entry = |i: usize, j: usize| {
            let x = ((i * 7919 + j * 104_729) % 1000) as f64 / 1000.0 - 0.5;
            if i == (j + 3) % n {
                x + 4.0
            } else {
                x
            }
        };
        let a = Mat::from_fn(n, n, entry);
        let b = Mat::from_fn(n, 2, |i, j| (i as f64 * 0.01 + j as f64).sin());
        let lu = Lu::new(a.clone(), Par::Seq, "test").unwrap();
        let mut x = b.clone();
        lu.solve(&mut x);
        let r = &a * &x - &b;
        let res = (0..n)
            .flat_map(|i| (0..2).map(move |j| (i, j)))
            .map(|(i, j)| r[(i, j)].abs())
            .fold(0.0, f64::max);
        assert!(res < 1e-10, "residual {res}");
        // the same solution as faer's unblocked call
        let mut a2 = a.clone();
        let mut x2 = b.clone();
        let (mut p, mut pi) = (vec![0usize; n], vec![0usize; n]);
        let req = factor::lu_in_place_scratch::<usize, f64>(n, n, Par::Seq, Default::default())
            .or(solve::solve_in_place_scratch::<usize, f64>(n, 2, Par::Seq));
        let mut buf = MemBuffer::new(req);
        let stack = MemStack::new(&mut buf);
        let (_, perm) = factor::lu_in_place(
            a2.as_mut(),
            &mut p,
            &mut pi,
            Par::Seq,
            stack,
            Default::default(),
        );
        solve::solve_in_place(a2.as_ref(), a2.as_ref(), perm, x2.as_mut(), Par::Seq, stack);
        let diff = (0..n)
            .map(|i| (x[(i, 0)] - x2[(i, 0)]).abs())
            .fold(0.0, f64::max);
        assert!(diff < 1e-11, "blocked and faer's LU differ by {diff}");
    }

    #[test]
    fn solves_a_small_system_and_rejects_a_singular_one() {
        let mut a = Mat::from_fn(3, 3, |i, j| {
            if i == j {
                4.0
            } else {
                1.0 + i as f64 - j as f64
            }
        });
        let a0 = a.clone();
        let mut b = Mat::from_fn(3, 2, |i, j| (i + 2 * j) as f64);
        let b0 = b.clone();
        lu_solve_in_place(&mut a, &mut b, Par::Seq, "test").unwrap();
        let r = &a0 * &b - &b0;
        assert!(r.norm_max() < 1e-14);
        let lu = Lu::new(a0.clone(), Par::Seq, "test").unwrap();
        let mut c = b0.clone();
        lu.solve(&mut c);
        assert!((&a0 * &c - &b0).norm_max() < 1e-14);
        // the small column-major LU gives the same solution
        let col: Vec<f64> = (0..9).map(|k| a0[(k % 3, k / 3)]).collect();
        let small = SmallLu::factor(col, 3, "test").unwrap();
        let mut d: Vec<f64> = (0..6).map(|k| b0[(k % 3, k / 3)]).collect();
        small.solve_many(&mut d);
        for k in 0..6 {
            assert!((d[k] - c[(k % 3, k / 3)]).abs() < 1e-14);
        }
        assert!(SmallLu::factor(vec![1.0; 4], 2, "test").is_err());
        let mut s = Mat::from_fn(2, 2, |_, _| 1.0);
        let mut rhs = Mat::from_fn(2, 1, |_, _| 1.0);
        assert!(lu_solve_in_place(&mut s, &mut rhs, Par::Seq, "test").is_err());
    }
}
