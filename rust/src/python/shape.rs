//! `_core.Shape`: one class for the three shape families.

use super::convert::{complex_array, count, points, vec1};
use crate::api::error::{Error, Result};
use crate::api::limits::MAX_SAMPLES;
use crate::api::shape::Mode;
use crate::api::shape::{self, Conformal, Curve, Radial};
use numpy::{Complex64, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;

/// A shape family (conformal, radial or a static curve).
#[pyclass(module = "swimrs._core", frozen)]
pub struct Shape {
    pub inner: shape::Shape,
}

/// A smooth curve, or one with corners at the given indices (checked to be in range).
pub fn make_curve(
    pts: &[crate::api::scalar::Cx<f64>],
    recentre: bool,
    corners: Option<Vec<i64>>,
) -> Result<Curve> {
    match corners {
        None => Curve::new(pts, recentre),
        Some(c) => {
            let n = pts.len() as i64;
            let idx = c
                .iter()
                .map(|&i| count("corner index", i, 0, n - 1))
                .collect::<Result<Vec<usize>>>()?;
            Curve::with_corners(pts, &idx, recentre)
        }
    }
}

#[pymethods]
impl Shape {
    /// The conformal family with `m` coefficients.
    #[staticmethod]
    fn conformal(m: i64, normalize_area: bool) -> PyResult<Self> {
        let m = count("m", m, 1, 64)?;
        Ok(Shape {
            inner: shape::Shape::Conformal(Conformal::new(m, normalize_area)?),
        })
    }

    /// The radial family with modes `[("cos"|"sin", k), ...]` and amplitude `eps`.
    #[staticmethod]
    fn radial(modes: Vec<(String, i64)>, eps: f64) -> PyResult<Self> {
        let modes = modes
            .into_iter()
            .map(|(kind, k)| Mode::parse(&kind, count("mode wavenumber k", k, 0, 512)? as u32))
            .collect::<Result<Vec<_>>>()?;
        Ok(Shape {
            inner: shape::Shape::Radial(Radial::new(modes, eps)?),
        })
    }

    /// A static closed curve through `points`; `recentre` puts its centroid at the origin;
    /// `corners` (indices into the points) makes it piecewise smooth on a graded mesh.
    #[staticmethod]
    #[pyo3(signature = (points_, recentre, corners=None))]
    fn curve(
        points_: PyReadonlyArray1<'_, Complex64>,
        recentre: bool,
        corners: Option<Vec<i64>>,
    ) -> PyResult<Self> {
        Ok(Shape {
            inner: shape::Shape::Curve(make_curve(&points(&points_), recentre, corners)?),
        })
    }

    /// Number of declared corners of a static curve (0 when smooth or not a curve).
    #[getter]
    fn corners(&self) -> usize {
        match &self.inner {
            shape::Shape::Curve(c) => c.corners(),
            _ => 0,
        }
    }

    /// How well the samples of a smooth curve resolve it (see `Curve::data_tail`; 0 otherwise).
    #[getter]
    fn data_tail(&self) -> f64 {
        match &self.inner {
            shape::Shape::Curve(c) => c.data_tail(),
            _ => 0.0,
        }
    }

    /// "conformal", "radial" or "curve".
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner {
            shape::Shape::Conformal(_) => "conformal",
            shape::Shape::Radial(_) => "radial",
            shape::Shape::Curve(_) => "curve",
        }
    }

    /// Number of real shape parameters.
    #[getter]
    fn n_params(&self) -> usize {
        self.inner.n_params()
    }

    /// Raises unless `s` is admissible.
    fn validate(&self, s: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        Ok(self.inner.validate(&vec1(&s))?)
    }

    /// `n` boundary points (complex), counter-clockwise, in the body frame.
    fn boundary<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
        n: i64,
    ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        let s = vec1(&s);
        self.inner.validate(&s)?;
        let n = count("n", n, 3, MAX_SAMPLES as i64)?;
        Ok(complex_array(py, &self.inner.samples(&s, n).x))
    }

    /// Area of the body.
    fn area(&self, s: PyReadonlyArray1<'_, f64>) -> PyResult<f64> {
        Ok(self.inner.area(&vec1(&s))?)
    }

    /// Area centroid `(x, y)`.
    fn centroid(&self, s: PyReadonlyArray1<'_, f64>) -> PyResult<(f64, f64)> {
        let c = self.inner.centroid(&vec1(&s))?;
        Ok((c.re, c.im))
    }

    /// The conformal family's T-norm `sup |sum k c_k e^{ik sigma}|` (admissible below 1).
    fn t_norm(&self, s: PyReadonlyArray1<'_, f64>) -> PyResult<f64> {
        let s = vec1(&s);
        match &self.inner {
            shape::Shape::Conformal(f) => {
                crate::api::error::require_len("shape parameter s", &s, f.n_params())?;
                crate::api::error::require_finite("shape parameter s", &s)?;
                Ok(f.t_norm(&s))
            }
            _ => Err(Error::Input("t_norm is defined for the conformal family only".into()).into()),
        }
    }

    /// The radial family's `min F` (admissible above 0).
    fn min_radius(&self, s: PyReadonlyArray1<'_, f64>) -> PyResult<f64> {
        let s = vec1(&s);
        match &self.inner {
            shape::Shape::Radial(f) => {
                crate::api::error::require_len("shape parameter s", &s, f.n_params())?;
                crate::api::error::require_finite("shape parameter s", &s)?;
                Ok(f.min_radius(&s))
            }
            _ => {
                Err(Error::Input("min_radius is defined for the radial family only".into()).into())
            }
        }
    }
}
