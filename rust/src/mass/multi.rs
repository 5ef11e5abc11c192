//! The shape-derivative systems of the Nyström solvers in one multi-direction pass.
//!
//! Implicit differentiation of the rigid rows ([`crate::fluid::implicit::rigid_rows`]) needs
//! the system assembled on a [`Dual`] per direction `k` (first order) or on a [`HyperDual`] per
//! pair `k <= l` (second order): `n` or `n (n + 1) / 2` assemblies, each recomputing the
//! kernels' square roots and logarithms. Assembled once on [`Duals`] or [`Hypers`] (every
//! direction in one number) and split, they are the same systems to rounding, for the price of
//! one assembly with wider arithmetic. For up to [`MAX_DIRECTIONS`] parameters and systems
//! within [`MAX_BYTES`]; beyond, the caller keeps its passes.

use crate::dual::{pair_index, Dual, Duals, HyperDual, Hypers};
use crate::error::{Error, Result};
use crate::fluid::implicit::System;
use crate::memory::{self, Reservation};
use crate::scalar::Scalar;
use std::cell::RefCell;

/// The most shape parameters served by one pass (the radial families' modes; beyond, the
/// per-direction passes).
pub const MAX_DIRECTIONS: usize = 4;

/// The largest memory the one pass takes (bytes: the wide system and its split systems);
/// larger systems keep the per-direction passes, which assemble one system at a time.
pub const MAX_BYTES: usize = 64 << 20;

/// Something that assembles the Nyström system over any scalar at a shape.
pub trait Assemble {
    /// The system at shape `s`.
    fn system<T: Scalar>(&self, s: &[T]) -> Result<System<T>>;
}

/// The derivative systems a pass list needs, from one multi-direction assembly: at order 1
/// the `n` [`Dual`] systems (`d/ds_k`), at order 2 the [`HyperDual`] systems of the pairs
/// `k <= l` (row by row of the upper triangle). They hold their memory's reservation.
/// Each system is handed out once, by move ([`Passes::dual`], [`Passes::hyper`]).
pub struct Passes {
    systems: Systems,
    _mem: Reservation,
}

enum Systems {
    First(RefCell<Vec<Option<System<Dual>>>>),
    Second(RefCell<Vec<Option<System<HyperDual>>>>),
}

impl Passes {
    /// The passes at `s` for `order` on `m` unknowns, or `None` where one pass does not
    /// apply: order 0 or above 2, more than [`MAX_DIRECTIONS`] parameters, more than
    /// [`MAX_BYTES`], or more than the memory budget leaves (the per-direction passes need
    /// less).
    pub fn new(asm: &impl Assemble, s: &[f64], order: usize, m: usize) -> Result<Option<Self>> {
        let n = s.len();
        if n == 0 || n > MAX_DIRECTIONS || !(1..=2).contains(&order) {
            return Ok(None);
        }
        let pairs = n * (n + 1) / 2;
        // bytes per entry: the wide scalar, and the split systems (Dual or HyperDual each)
        let (wide, split, count) = if order == 1 {
            (8 * (1 + n), 16, n)
        } else {
            (8 * (1 + n + pairs), 32, pairs)
        };
        let bytes = memory::nystrom_bytes(m, wide, 3 + n)
            .saturating_add(m.saturating_mul(m).saturating_mul(split * count));
        if bytes > MAX_BYTES {
            return Ok(None);
        }
        let mem = match memory::reserve("the one-pass derivative systems", m, bytes) {
            Ok(r) => r,
            Err(Error::Memory(_)) => return Ok(None),
            Err(e) => return Err(e),
        };
        let one =
            |v: Vec<System<Dual>>| Systems::First(RefCell::new(v.into_iter().map(Some).collect()));
        let two = |v: Vec<System<HyperDual>>| {
            Systems::Second(RefCell::new(v.into_iter().map(Some).collect()))
        };
        let systems = match (order, n) {
            (1, 1) => one(first::<1>(asm, s)?),
            (1, 2) => one(first::<2>(asm, s)?),
            (1, 3) => one(first::<3>(asm, s)?),
            (1, 4) => one(first::<4>(asm, s)?),
            (2, 1) => two(second::<1, 1>(asm, s)?),
            (2, 2) => two(second::<2, 3>(asm, s)?),
            (2, 3) => two(second::<3, 6>(asm, s)?),
            (2, 4) => two(second::<4, 10>(asm, s)?),
            _ => return Ok(None),
        };
        Ok(Some(Passes { systems, _mem: mem }))
    }

    /// The [`Dual`] system along `k` (order 1), once (`None` after, or at order 2).
    pub fn dual(&self, k: usize) -> Option<System<Dual>> {
        match &self.systems {
            Systems::First(v) => v.borrow_mut().get_mut(k).and_then(Option::take),
            Systems::Second(_) => None,
        }
    }

    /// The [`HyperDual`] system of the pair `(k, l)`, `k <= l`, of `n` parameters (order 2),
    /// once (`None` after, or at order 1).
    pub fn hyper(&self, k: usize, l: usize, n: usize) -> Option<System<HyperDual>> {
        match &self.systems {
            Systems::Second(v) => v
                .borrow_mut()
                .get_mut(pair_index(k, l, n))
                .and_then(Option::take),
            Systems::First(_) => None,
        }
    }
}

/// `s` seeded along every direction: `d_k s_j = delta_jk` (`s` has `N` parameters).
fn seed_first<const N: usize>(s: &[f64]) -> Vec<Duals<N>> {
    debug_assert_eq!(s.len(), N);
    (0..N)
        .map(|j| Duals {
            v: s[j],
            d: std::array::from_fn(|k| if j == k { 1.0 } else { 0.0 }),
        })
        .collect()
}

/// The `N` [`Dual`] systems `d/ds_k` from one assembly on [`Duals`].
fn first<const N: usize>(asm: &impl Assemble, s: &[f64]) -> Result<Vec<System<Dual>>> {
    let sys = asm.system(&seed_first::<N>(s))?;
    Ok((0..N)
        .map(|k| map_system(&sys, |x| Dual { v: x.v, d: x.d[k] }))
        .collect())
}

/// The [`HyperDual`] systems of the `H` pairs `k <= l` from one assembly on [`Hypers`].
fn second<const N: usize, const H: usize>(
    asm: &impl Assemble,
    s: &[f64],
) -> Result<Vec<System<HyperDual>>> {
    let x: Vec<Hypers<N, H>> = seed_first::<N>(s)
        .into_iter()
        .map(|d| Hypers {
            v: d.v,
            d: d.d,
            h: [0.0; H],
        })
        .collect();
    let sys = asm.system(&x)?;
    Ok(Hypers::<N, H>::PAIRS
        .iter()
        .enumerate()
        .map(|(i, &(k, l))| {
            map_system(&sys, |x| HyperDual {
                v: x.v,
                a: x.d[k],
                b: x.d[l],
                c: x.h[i],
            })
        })
        .collect())
}

/// The system with every entry mapped by `f`.
fn map_system<T, U>(s: &System<T>, f: impl Fn(&T) -> U) -> System<U> {
    System {
        m: s.m,
        w: s.w,
        matrix: s.matrix.iter().map(&f).collect(),
        rhs: s.rhs.iter().map(&f).collect(),
        nrhs: s.nrhs,
        data: s.data.iter().map(|q| q.iter().map(&f).collect()).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fluid::implicit::{seed_dual, seed_hyper};

    /// A system whose entries are nonlinear in the shape (square roots, logarithms, products,
    /// quotients, as the kernels are).
    struct Toy;

    impl Assemble for Toy {
        fn system<T: Scalar>(&self, s: &[T]) -> Result<System<T>> {
            let m = 5;
            let n = s.len();
            let entry = |i: usize| {
                let a = T::from_f64(1.0 + i as f64) + s[i % n] * s[(i + 1) % n];
                let b = (T::from_f64(2.0) + s[(i + 2) % n] * s[(i + 2) % n]).sqrt();
                a.ln() * b / (T::from_f64(3.0) - s[i % n])
            };
            Ok(System {
                m,
                w: 0.5,
                matrix: (0..m * m).map(entry).collect(),
                rhs: (0..m).map(|i| entry(i + 7)).collect(),
                nrhs: 1,
                data: vec![(0..m).map(|i| entry(i + 3)).collect()],
            })
        }
    }

    fn close<T>(a: &System<T>, b: &System<T>, parts: impl Fn(&T) -> Vec<f64>) -> f64 {
        let all = |s: &System<T>| -> Vec<f64> {
            s.matrix
                .iter()
                .chain(&s.rhs)
                .chain(s.data.iter().flatten())
                .flat_map(&parts)
                .collect()
        };
        all(a)
            .iter()
            .zip(all(b))
            .map(|(x, y)| (x - y).abs() / y.abs().max(1.0))
            .fold(0.0, f64::max)
    }

    #[test]
    fn one_pass_gives_the_systems_of_the_passes_per_direction() {
        for n in 1..=MAX_DIRECTIONS {
            let s: Vec<f64> = (0..n).map(|k| 0.3 - 0.2 * k as f64).collect();
            let first = Passes::new(&Toy, &s, 1, 5)
                .unwrap()
                .expect("small: one pass");
            for k in 0..n {
                let want = Toy.system(&seed_dual(&s, k)).unwrap();
                let got = first.dual(k).unwrap();
                assert!(
                    close(&got, &want, |x| vec![x.v, x.d]) < 1e-15,
                    "n={n} k={k}"
                );
            }
            let second = Passes::new(&Toy, &s, 2, 5)
                .unwrap()
                .expect("small: one pass");
            for k in 0..n {
                for l in k..n {
                    let want = Toy.system(&seed_hyper(&s, k, l)).unwrap();
                    let got = second.hyper(k, l, n).unwrap();
                    let e = close(&got, &want, |x| vec![x.v, x.a, x.b, x.c]);
                    assert_eq!(e, 0.0, "n={n} ({k}, {l}): {e}");
                }
            }
            assert!(first.hyper(0, 0, n).is_none() && second.dual(0).is_none());
        }
        // beyond the directions, or a system above the byte cap: the passes per direction
        assert!(Passes::new(&Toy, &[0.1; 5], 1, 5).unwrap().is_none());
        assert!(Passes::new(&Toy, &[0.1; 3], 2, 4000).unwrap().is_none());
        assert!(Passes::new(&Toy, &[0.1; 3], 3, 5).unwrap().is_none());
    }
}
