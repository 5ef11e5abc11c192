//! Array conversions and the one helper that runs long work: GIL released, in chunks, with
//! Ctrl-C checks and an optional progress callback between chunks.

use crate::batch::map_rows;
use crate::error::Result;
use crate::scalar::Cx;
use numpy::{Complex64, PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// Rows per chunk between Ctrl-C checks (a chunk takes well under a second).
const CHUNK_ROWS: usize = 2048;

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
/// with the GIL released; between chunks checks for Ctrl-C and calls `progress(done, total)`.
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
    let mut out = Vec::with_capacity(k * out_len);
    let mut start = 0;
    while start < k {
        let end = (start + CHUNK_ROWS).min(k);
        let part =
            py.detach(|| map_rows(&rows[start * width..end * width], width, out_len, start, &f))?;
        out.extend_from_slice(&part);
        py.check_signals()?;
        if let Some(cb) = progress {
            cb.call1((end, k))?;
        }
        start = end;
    }
    Ok(out)
}
