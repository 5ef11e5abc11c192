//! Array conversions between NumPy and the core.

use crate::scalar::Cx;
use numpy::{Complex64, PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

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
