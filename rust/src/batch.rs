//! Batched evaluation over rows of a `(k, n)` array, in parallel with rayon.
//!
//! Each row is computed by the same code as a single call, so batched results are bitwise equal
//! to one-at-a-time results whatever the number of threads. On failure the error of the
//! lowest-numbered failing row is reported, with its row index.

use crate::error::Result;
use rayon::prelude::*;

/// Applies `f(row, out)` to each of the `rows.len() / width` rows; `f` writes the row's `out_len`
/// outputs into its slice of `out` (`out_len` per row). Error messages number rows from
/// `first_row`.
pub fn map_rows<F>(
    rows: &[f64],
    width: usize,
    out_len: usize,
    first_row: usize,
    out: &mut [f64],
    f: F,
) -> Result<()>
where
    F: Fn(&[f64], &mut [f64]) -> Result<()> + Sync,
{
    let results: Vec<Result<()>> = out
        .par_chunks_mut(out_len.max(1))
        .enumerate()
        .map(|(i, dst)| {
            crate::cancel::check()?;
            f(&rows[i * width..(i + 1) * width], dst)
        })
        .collect();
    for (i, r) in results.into_iter().enumerate() {
        if let Err(e) = r {
            return Err(e.at(format_args!("row {}", first_row + i)));
        }
    }
    Ok(())
}

/// Applies `f(i)` to the items `i` in `start..start + count` in parallel and collects the
/// results in order; on failure returns the lowest failing index with its error (what a
/// single call of that item would have returned).
pub fn map_items<T, E, F>(
    start: usize,
    count: usize,
    f: F,
) -> std::result::Result<Vec<T>, (usize, E)>
where
    T: Send,
    E: Send,
    F: Fn(usize) -> std::result::Result<T, E> + Sync,
{
    let results: Vec<std::result::Result<T, E>> =
        (start..start + count).into_par_iter().map(&f).collect();
    let mut out = Vec::with_capacity(count);
    for (j, r) in results.into_iter().enumerate() {
        match r {
            Ok(v) => out.push(v),
            Err(e) => return Err((start + j, e)),
        }
    }
    Ok(out)
}

/// Set in a process forked from this one (by the bindings' `os.register_at_fork` hook).
static FORKED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
/// The pool of a forked child: `(pid, pool)`.
static CHILD_POOL: std::sync::Mutex<Option<(u32, std::sync::Arc<rayon::ThreadPool>)>> =
    std::sync::Mutex::new(None);

/// Marks this process as forked (called in the child right after `fork`).
pub fn mark_forked() {
    FORKED.store(true, std::sync::atomic::Ordering::Relaxed);
}

/// Runs `f` on this process's thread pool: rayon's global pool, or, in a process forked from
/// another (a `fork` multiprocessing worker), a pool of its own. A forked child's copy of the
/// global pool has no threads, and any parallel call would wait for them forever; the child
/// builds a pool (as many threads as the parent's) and runs `f` inside it. Every parallel
/// entry point of the bindings goes through here; outside a forked child it costs one relaxed
/// load.
pub fn on_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if !FORKED.load(std::sync::atomic::Ordering::Relaxed) {
        return f();
    }
    let pid = std::process::id();
    let pool = {
        let mut guard = match CHILD_POOL.lock() {
            Ok(g) => g,
            Err(poisoned) => poisoned.into_inner(),
        };
        match guard.as_ref() {
            Some((p, pool)) if *p == pid => Some(pool.clone()),
            _ => {
                let threads = rayon::current_num_threads().max(1);
                let built = rayon::ThreadPoolBuilder::new().num_threads(threads).build();
                let pool = built.ok().map(std::sync::Arc::new);
                *guard = pool.clone().map(|p| (pid, p));
                pool
            }
        }
    };
    match pool {
        Some(p) => p.install(f),
        None => f(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    #[test]
    fn rows_in_order_and_first_error_reported() {
        let rows = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let mut out = vec![0.0; 3];
        map_rows(&rows, 2, 1, 0, &mut out, |r, o| {
            o[0] = r[0] * r[1];
            Ok(())
        })
        .unwrap();
        assert_eq!(out, vec![2.0, 12.0, 30.0]);
        let e = map_rows(&rows, 2, 1, 10, &mut out, |r, _| {
            if r[0] > 2.0 {
                Err(Error::Shape("bad".into()))
            } else {
                Ok(())
            }
        })
        .unwrap_err();
        assert_eq!(e, Error::Shape("row 11: bad".into()));
    }

    #[test]
    fn items_in_order_and_the_first_failure_reported() {
        let ok = map_items(3, 4, |i| Ok::<usize, ()>(i * i)).unwrap();
        assert_eq!(ok, vec![9, 16, 25, 36]);
        let bad = map_items(0, 10, |i| if i % 4 == 3 { Err(i) } else { Ok(i) });
        assert_eq!(bad, Err((3, 3)));
    }
}
