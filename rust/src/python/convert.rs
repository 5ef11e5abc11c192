//! Array conversions and the one helper that runs long work: GIL released, in chunks, with
//! Ctrl-C checks and an optional progress callback between chunks.

use crate::batch::map_rows;
use crate::error::Result;
use crate::scalar::Cx;
use numpy::{Complex64, PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use std::time::Instant;

pub fn vec1(a: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    a.as_array().iter().copied().collect()
}

pub fn rows2(a: &PyReadonlyArray2<'_, f64>) -> (Vec<f64>, usize, usize) {
    let shape = a.shape();
    (a.as_array().iter().copied().collect(), shape[0], shape[1])
}

/// The rows of a `(k, n)` batch of shapes, checking `n`; returns the data and `k`.
pub fn shape_rows(a: &PyReadonlyArray2<'_, f64>, n: usize) -> PyResult<(Vec<f64>, usize)> {
    let (rows, k, w) = rows2(a);
    if w != n {
        return Err(crate::error::Error::Input(format!(
            "each row of s must have {n} entries, got {w}"
        ))
        .into());
    }
    Ok((rows, k))
}

pub fn points(a: &PyReadonlyArray1<'_, Complex64>) -> Vec<Cx<f64>> {
    a.as_array().iter().map(|c| Cx::new(c.re, c.im)).collect()
}

pub fn complex_array<'py>(py: Python<'py>, v: &[Cx<f64>]) -> Bound<'py, PyArray1<Complex64>> {
    PyArray1::from_vec(py, v.iter().map(|c| Complex64::new(c.re, c.im)).collect())
}

/// Runs `f` on every row of `rows` (`width` columns), `out_len` outputs per row, in parallel
/// with the GIL released, in [`chunked`] pieces.
pub fn run_rows<F>(
    py: Python<'_>,
    rows: &[f64],
    width: usize,
    out_len: usize,
    progress: Option<&Bound<'_, PyAny>>,
    f: F,
) -> PyResult<Vec<f64>>
where
    F: Fn(&[f64], &mut [f64]) -> Result<()> + Sync + Send,
{
    let k = rows.len().checked_div(width).unwrap_or(0);
    chunked(py, k, out_len, progress, |start, m, out| {
        let part = &rows[start * width..(start + m) * width];
        map_rows(part, width, out_len, start, out, &f)
    })
}

/// Runs `f(start, m, rows)` over `0..count` in chunks sized to take about a tenth of a second,
/// GIL released, with Ctrl-C checks and `progress(done, count)` between chunks; `f` fills the
/// `m` rows of `width` of its chunk in the preallocated output. The first chunk is one item per
/// thread (a full-model state at depth 2 costs tens of milliseconds); each next chunk is sized
/// from the measured time per item, at most doubling.
pub fn chunked<F>(
    py: Python<'_>,
    count: usize,
    width: usize,
    progress: Option<&Bound<'_, PyAny>>,
    f: F,
) -> PyResult<Vec<f64>>
where
    F: Fn(usize, usize, &mut [f64]) -> Result<()> + Sync,
{
    const TARGET: f64 = 0.1;
    let threads = rayon::current_num_threads().max(1);
    let mut out = vec![0.0; count * width];
    let (mut done, mut chunk) = (0usize, threads);
    while done < count {
        let m = chunk.min(count - done);
        let t0 = Instant::now();
        let rows = &mut out[done * width..(done + m) * width];
        py.detach(|| f(done, m, rows))?;
        let per_item = t0.elapsed().as_secs_f64() / m as f64;
        done += m;
        py.check_signals()?;
        if let Some(cb) = progress {
            cb.call1((done, count))?;
        }
        let fit = if per_item > 0.0 {
            (TARGET / per_item) as usize
        } else {
            usize::MAX
        };
        chunk = fit.clamp(threads, (2 * m).max(threads)).min(1 << 20);
    }
    Ok(out)
}
