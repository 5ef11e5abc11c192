//! Array conversions between NumPy and the core.

use crate::api::error::Error;
use crate::api::scalar::Cx;
use numpy::ndarray::{Array, Dimension, IntoDimension};
use numpy::{
    Complex64, IntoPyArray, PyArray1, PyArrayDyn, PyReadonlyArray1, PyReadonlyArray2,
    PyUntypedArrayMethods,
};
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
        return Err(crate::api::error::Error::Input(format!(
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

/// Matrices flattened one after another, each row-major (for a NumPy array of them).
pub fn row_major(ms: &[nalgebra::DMatrix<f64>]) -> Vec<f64> {
    ms.iter()
        .flat_map(|m| {
            let c = m.ncols();
            (0..m.len()).map(move |k| m[(k / c, k % c)])
        })
        .collect()
}

/// A flat row-major vector as an n-dimensional NumPy array of `shape`.
pub fn array<'py, D: IntoDimension>(
    py: Python<'py>,
    shape: D,
    v: Vec<f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let dim = shape.into_dimension().into_dyn();
    let a = Array::from_shape_vec(dim.clone(), v).map_err(|_| {
        Error::Solver(format!(
            "internal: result does not fit shape {:?}",
            dim.slice()
        ))
    })?;
    Ok(a.into_pyarray(py))
}

/// Rows of complex values as a (rows, n) NumPy array.
pub fn complex_rows<'py>(
    py: Python<'py>,
    rows: &[Vec<Cx<f64>>],
    n: usize,
) -> PyResult<Bound<'py, PyArrayDyn<Complex64>>> {
    let v: Vec<Complex64> = rows
        .iter()
        .flat_map(|r| r.iter().map(|c| Complex64::new(c.re, c.im)))
        .collect();
    let a = Array::from_shape_vec((rows.len(), n).into_dimension().into_dyn(), v)
        .map_err(|_| Error::Solver("internal: complex rows of unequal length".into()))?;
    Ok(a.into_pyarray(py))
}

/// Rows of real values as a (rows, n) NumPy array.
pub fn real_rows<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
    n: usize,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    array(py, (rows.len(), n), rows.concat())
}

/// `v` as a count in `[lo, hi]`, else an input error naming `what` and the range.
pub fn count(what: &str, v: i64, lo: i64, hi: i64) -> crate::api::error::Result<usize> {
    if (lo..=hi).contains(&v) {
        Ok(v as usize)
    } else {
        Err(Error::Input(format!(
            "{what}={v} must be between {lo} and {hi}"
        )))
    }
}
