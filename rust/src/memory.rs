//! The solvers' working memory: a budget, the reservations counted against it, and fallible
//! buffers.
//!
//! A dense solve on `N` boundary nodes holds kernels, a system matrix and its LU factors, each
//! `N^2` numbers (two, four or eight `f64` for dual and hyper-dual numbers): about 2.7 GB for a
//! hyper-dual star solve at `N = 4096`. Before a solve at `N` runs, its working memory is
//! estimated ([`nystrom_bytes`]) and reserved ([`reserve`]); the reservation is held while the
//! solve runs, so concurrent solves (a batch over shapes) are counted together. A reservation
//! above the budget is refused with [`Error::Memory`], which names the work, `N`, the bytes and
//! the budget. The large buffers themselves are allocated fallibly ([`zeros`], [`mat`],
//! [`scratch`]), so an allocator that says no (an address-space limit, `ulimit -v`) gives the
//! same error instead of aborting the process.
//!
//! **The budget** is the smaller of
//! - the user's budget ([`set_budget`], `swimrs.set_memory_budget`), by default half the
//!   physical memory (`MemTotal` of `/proc/meminfo`; 8 GiB where that is unknown), and
//! - half the address space left under `RLIMIT_AS` (`ulimit -v`) when that is finite: the
//!   process's address space is several times its resident memory (thread stacks, the
//!   allocator's per-thread arenas, faer's scratch), so only half of what is left is promised
//!   to the buffers this module counts.

use crate::error::{Error, Result};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The user's budget in bytes; 0 means the default.
static BUDGET: AtomicUsize = AtomicUsize::new(0);
/// Bytes reserved by the solves running now.
static IN_USE: AtomicUsize = AtomicUsize::new(0);

/// Smallest budget a user may set (below it no solve of the smallest `N` fits).
pub const MIN_BUDGET: usize = 1 << 20;
/// The default budget where the physical memory is unknown.
const FALLBACK: usize = 8 << 30;

/// Half the physical memory, or 8 GiB where it cannot be read.
pub fn default_budget() -> usize {
    static DEFAULT: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *DEFAULT.get_or_init(|| physical_memory().map_or(FALLBACK, |m| m / 2))
}

/// Reservations below this size skip the address-space reading (two small `/proc` reads, about
/// as long as a small solve): they are checked against the user's budget alone.
pub const SMALL: usize = 64 << 20;

/// The user's budget (the default unless [`set_budget`] changed it).
pub fn budget() -> usize {
    match BUDGET.load(Ordering::Relaxed) {
        0 => default_budget(),
        b => b,
    }
}

/// Sets the budget in bytes (`None`: back to the default).
pub fn set_budget(bytes: Option<usize>) -> Result<()> {
    match bytes {
        None => BUDGET.store(0, Ordering::Relaxed),
        Some(b) if b >= MIN_BUDGET => BUDGET.store(b, Ordering::Relaxed),
        Some(b) => {
            return Err(Error::Input(format!(
                "memory budget {b} bytes must be at least {MIN_BUDGET} bytes (1 MiB)"
            )))
        }
    }
    Ok(())
}

/// The budget in force now and why: the user's budget, or half the address space left under
/// `RLIMIT_AS` when that is smaller.
pub fn effective_budget() -> (usize, String) {
    let user = budget();
    let why = if BUDGET.load(Ordering::Relaxed) == 0 {
        "the default, half the physical memory".to_string()
    } else {
        "set by swimrs.set_memory_budget".to_string()
    };
    match address_space_left() {
        Some(left) if left / 2 < user => (
            left / 2,
            format!(
                "half the {} left under the address-space limit (ulimit -v)",
                show(left)
            ),
        ),
        _ => (user, why),
    }
}

/// Bytes reserved by the solves running now.
pub fn in_use() -> usize {
    IN_USE.load(Ordering::Relaxed)
}

/// A reservation of working memory, released when dropped.
#[derive(Debug)]
#[must_use = "the reservation is released when dropped"]
pub struct Reservation {
    bytes: usize,
}

impl Drop for Reservation {
    fn drop(&mut self) {
        IN_USE.fetch_sub(self.bytes, Ordering::Relaxed);
    }
}

/// Reserves `bytes` of working memory for `what` on `n` nodes, or refuses with
/// [`Error::Memory`] when the solves running now and this one would exceed the budget.
pub fn reserve(what: &str, n: usize, bytes: usize) -> Result<Reservation> {
    reserve_sized(
        what,
        &format!("on N={n} boundary nodes"),
        bytes,
        "lower max_boundary or n_boundary, or relax the tolerance",
    )
}

/// [`reserve`] for a solve whose size is `size` (for example `"at degree L=40"`), with the
/// advice `advice` on how to need less.
pub fn reserve_sized(what: &str, size: &str, bytes: usize, advice: &str) -> Result<Reservation> {
    let mut cur = IN_USE.load(Ordering::Relaxed);
    let limit = if bytes < SMALL && cur < SMALL {
        budget()
    } else {
        effective_budget().0
    };
    loop {
        let total = cur.saturating_add(bytes);
        if total > limit {
            let (limit, why) = effective_budget();
            let others = if cur > 0 {
                format!(" (with {} held by the solves running now)", show(cur))
            } else {
                String::new()
            };
            return Err(Error::Memory(format!(
                "{what} {size} needs {} of working memory{others}, above the memory budget of \
                 {} ({why}); raise the budget with swimrs.set_memory_budget, {advice}",
                show(bytes),
                show(limit)
            )));
        }
        match IN_USE.compare_exchange_weak(cur, total, Ordering::Relaxed, Ordering::Relaxed) {
            Ok(_) => return Ok(Reservation { bytes }),
            Err(now) => cur = now,
        }
    }
}

/// The working memory of a Nyström solve on `n` nodes over a scalar of `scalar` bytes with
/// `fields` right-hand sides: four `N x N` arrays of the scalar (two kernels, the system and
/// the coarser levels' systems), two of `f64` (the factored matrix and a copy), and the
/// fields' data and solutions. Measured: the star solve at `N = 4096` grows the resident
/// memory by 775 MiB, the estimate is 768 MiB plus the fields.
pub fn nystrom_bytes(n: usize, scalar: usize, fields: usize) -> usize {
    let nn = n.saturating_mul(n);
    nn.saturating_mul(4 * scalar + 16)
        .saturating_add(n.saturating_mul(fields).saturating_mul(4 * scalar))
}

/// An empty vector with room for `cap` items, allocated fallibly (to be filled by `extend`):
/// [`Error::Memory`] names `what` and the bytes.
pub fn with_capacity<T>(what: &str, cap: usize) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(cap)
        .map_err(|_| refused(what, cap.saturating_mul(std::mem::size_of::<T>())))?;
    Ok(v)
}

/// `len` copies of `value`, allocated fallibly. The allocation is probed by
/// [`with_capacity`] and then made by `vec!`, which for `0.0` asks the allocator for zeroed
/// pages (no writing pass over the buffer: a fill of gigabytes would delay a Ctrl-C by a
/// second, and cost as much).
pub fn zeros<T: Clone>(what: &str, len: usize, value: T) -> Result<Vec<T>> {
    drop(with_capacity::<T>(what, len)?);
    Ok(vec![value; len])
}

/// A copy of `v`, allocated fallibly.
pub fn copy<T: Clone>(what: &str, v: &[T]) -> Result<Vec<T>> {
    let mut out = with_capacity(what, v.len())?;
    out.extend_from_slice(v);
    Ok(out)
}

/// Entries of [`mat`] written between two Ctrl-C checks (8 MiB of doubles).
const MAT_CHUNK: usize = 1 << 20;

/// A `rows x cols` faer matrix with entries `f(i, j)`, allocated fallibly. It is filled in
/// column chunks with a Ctrl-C check ([`crate::cancel`]) before each: filling a fresh matrix
/// touches every page of it, about a second per gigabyte.
pub fn mat(
    what: &str,
    rows: usize,
    cols: usize,
    mut f: impl FnMut(usize, usize) -> f64,
) -> Result<faer::Mat<f64>> {
    let mut m = faer::Mat::<f64>::new();
    m.try_reserve(rows, cols)
        .map_err(|_| refused(what, rows.saturating_mul(cols).saturating_mul(8)))?;
    let step = (MAT_CHUNK / rows.max(1)).max(1);
    m.resize_with(rows, 0, &mut f);
    for c in (0..cols).step_by(step) {
        crate::cancel::check()?;
        m.resize_with(rows, (c + step).min(cols), &mut f);
    }
    Ok(m)
}

/// A scratch buffer for faer, allocated fallibly.
pub fn scratch(what: &str, req: dyn_stack::StackReq) -> Result<dyn_stack::MemBuffer> {
    dyn_stack::MemBuffer::try_new(req).map_err(|_| refused(what, req.size_bytes()))
}

/// The error of an allocation the system refused.
fn refused(what: &str, bytes: usize) -> Error {
    let (limit, why) = effective_budget();
    Error::Memory(format!(
        "the system refused {} for {what} (memory budget {}, {why}); lower max_boundary or \
         n_boundary, or relax the tolerance",
        show(bytes),
        show(limit)
    ))
}

/// `1.50 GiB`, `12.0 MiB`, `512 bytes`.
pub fn show(bytes: usize) -> String {
    let b = bytes as f64;
    if b >= (1u64 << 30) as f64 {
        format!("{:.2} GiB ({bytes} bytes)", b / (1u64 << 30) as f64)
    } else if b >= (1u64 << 20) as f64 {
        format!("{:.1} MiB ({bytes} bytes)", b / (1u64 << 20) as f64)
    } else {
        format!("{bytes} bytes")
    }
}

/// `MemTotal` in bytes.
fn physical_memory() -> Option<usize> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: usize = line.split_whitespace().nth(1)?.parse().ok()?;
    kb.checked_mul(1024)
}

/// The address space left under a finite `RLIMIT_AS`: the soft limit (`Max address space` of
/// `/proc/self/limits`) less the process's size now (`VmSize` of `/proc/self/status`).
fn address_space_left() -> Option<usize> {
    let limits = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = limits
        .lines()
        .find(|l| l.starts_with("Max address space"))?;
    let soft: usize = line
        .trim_start_matches("Max address space")
        .split_whitespace()
        .next()?
        .parse()
        .ok()?; // "unlimited" does not parse: no limit
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let size = status.lines().find(|l| l.starts_with("VmSize:"))?;
    let kb: usize = size.split_whitespace().nth(1)?.parse().ok()?;
    Some(soft.saturating_sub(kb.saturating_mul(1024)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reservations_count_together_and_are_released() {
        let (limit, _) = effective_budget();
        let a = reserve("a", 8, limit / 2).unwrap();
        let e = reserve("b", 16, limit / 2 + limit / 4).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, Error::Memory(_)));
        assert!(msg.contains("b on N=16 boundary nodes needs"), "{msg}");
        assert!(msg.contains("held by the solves running now"), "{msg}");
        drop(a);
        let b = reserve("b", 16, limit / 2 + limit / 4).unwrap();
        drop(b);
    }

    #[test]
    fn a_refused_allocation_is_an_error() {
        let e = zeros("a test buffer", usize::MAX / 8, 0.0f64).unwrap_err();
        assert!(e.to_string().contains("the system refused"), "{e}");
        let e = mat("a test matrix", 1 << 31, 1 << 31, |_, _| 0.0).unwrap_err();
        assert!(e.to_string().contains("a test matrix"), "{e}");
    }

    #[test]
    fn the_budget_is_settable_within_range() {
        // (other tests run solves concurrently: the budget is set to its own value only)
        assert!(set_budget(Some(10)).is_err());
        let b = budget();
        set_budget(Some(b)).unwrap();
        assert_eq!(budget(), b);
        set_budget(None).unwrap();
        assert_eq!(budget(), default_budget());
    }

    #[test]
    fn the_estimate_grows_as_n_squared() {
        assert_eq!(nystrom_bytes(100, 8, 0), 100 * 100 * 48);
        assert!(nystrom_bytes(usize::MAX, 32, 4) == usize::MAX);
    }
}
