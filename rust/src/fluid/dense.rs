//! Dense LU solves with faer, with the parallelism chosen by the caller.
//!
//! Inside a batch (already parallel over shapes) each solve runs sequentially; a single large
//! solve may use faer's rayon parallelism.

use crate::error::{Error, Result};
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
    let mut buf = MemBuffer::new(req);
    let stack = MemStack::new(&mut buf);
    let (_, p) = factor::lu_in_place(
        a.as_mut(),
        &mut perm,
        &mut perm_inv,
        par,
        stack,
        Default::default(),
    );
    check_pivots(a, what)?;
    solve::solve_in_place(a.as_ref(), a.as_ref(), p, rhs.as_mut(), par, stack);
    Ok(())
}

/// An LU factorisation kept for several solves (implicit differentiation reuses it).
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
        let mut buf = MemBuffer::new(req);
        factor::lu_in_place(
            a.as_mut(),
            &mut perm,
            &mut perm_inv,
            par,
            MemStack::new(&mut buf),
            Default::default(),
        );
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
        return Err(Error::Solver(format!(
            "{what}: the {n}x{n} system is singular or not finite (pivot ratio {:.3e}); \
             the boundary is degenerate or under-resolved",
            pivot_min / pivot_max
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let mut s = Mat::from_fn(2, 2, |_, _| 1.0);
        let mut rhs = Mat::from_fn(2, 1, |_, _| 1.0);
        assert!(lu_solve_in_place(&mut s, &mut rhs, Par::Seq, "test").is_err());
    }
}
