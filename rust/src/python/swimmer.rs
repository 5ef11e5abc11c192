//! `_core.Swimmer` and `_core.added_mass`.

use super::convert::{complex_array, points, rows2, run_rows, shape_rows, vec1};
use super::shape::Shape;
use crate::error::{Error, Result};
use crate::fluid::dense::{lu_solve_in_place, parallelism};
use crate::fluid::{bie, Monopole};
use crate::model::{self, BodyModel};
use crate::shape::{self as core_shape, Curve};
use faer::Mat;
use numpy::ndarray::{Array, Dimension, IntoDimension};
use numpy::{Complex64, IntoPyArray, PyArray1, PyArrayDyn, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

type Blocks<'py> = (
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
);

type Pair<'py> = (Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArrayDyn<f64>>);

type BoundaryValues<'py> = (Bound<'py, PyArray1<Complex64>>, Bound<'py, PyArray1<f64>>);

/// A swimmer: shape family, body model, exterior solver.
#[pyclass(module = "swimrs._core", frozen)]
pub struct Swimmer {
    pub(crate) inner: model::Swimmer,
}

fn array<'py, D: IntoDimension>(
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

/// Splits row-major full matrices of size `(3 + n)^2` into the blocks `M_r`, `N`, `M_d`.
fn split(full: &[f64], k: usize, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let d = 3 + n;
    let (mut mr, mut nn, mut md) = (
        Vec::with_capacity(9 * k),
        Vec::with_capacity(3 * n * k),
        Vec::with_capacity(n * n * k),
    );
    for r in 0..k {
        let f = &full[r * d * d..(r + 1) * d * d];
        for i in 0..d {
            for j in 0..d {
                let v = f[i * d + j];
                match (i < 3, j < 3) {
                    (true, true) => mr.push(v),
                    (true, false) => nn.push(v),
                    (false, false) => md.push(v),
                    (false, true) => {}
                }
            }
        }
    }
    (mr, nn, md)
}

fn nboundary(n: Option<i64>) -> Result<Option<usize>> {
    match n {
        None => Ok(None),
        Some(v) if v < 0 => Err(Error::Input(format!(
            "n_boundary={v} must be between {} and {}",
            model::MIN_BOUNDARY,
            model::MAX_BOUNDARY
        ))),
        Some(v) => Ok(Some(v as usize)),
    }
}

#[pymethods]
impl Swimmer {
    #[new]
    #[pyo3(signature = (shape, mass, fluid_density, body, solver, n_boundary, monopole))]
    fn new(
        shape: &Shape,
        mass: f64,
        fluid_density: f64,
        body: &str,
        solver: &str,
        n_boundary: Option<i64>,
        monopole: &str,
    ) -> PyResult<Self> {
        let inner = model::Swimmer::new(
            shape.inner.clone(),
            mass,
            fluid_density,
            BodyModel::parse(body)?,
            solver,
            nboundary(n_boundary)?,
            Monopole::parse(monopole)?,
        )?;
        Ok(Swimmer { inner })
    }

    /// Number of shape parameters.
    #[getter]
    fn n_params(&self) -> usize {
        self.inner.n_params()
    }

    /// Boundary nodes used by the boundary-integral solver.
    #[getter]
    fn n_boundary(&self) -> usize {
        self.inner.n_boundary
    }

    /// The exterior solver in use: "spectral" or "bie".
    #[getter]
    fn solver(&self) -> &'static str {
        match self.inner.solver {
            crate::fluid::SolverKind::Spectral => "spectral",
            crate::fluid::SolverKind::Bie => "bie",
        }
    }

    /// `(M_r, N, M_d)` at one shape `s` (n,).
    fn mass_matrices<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Blocks<'py>> {
        let s = vec1(&s);
        let n = self.inner.n_params();
        let full = py.detach(|| self.inner.mass_matrices(&s))?.full;
        let (mr, nn, md) = split(&full, 1, n);
        Ok((
            array(py, (3, 3), mr)?,
            array(py, (3, n), nn)?,
            array(py, (n, n), md)?,
        ))
    }

    /// Full mass matrices (k, 3 + n, 3 + n) for a batch `s` (k, n), written in place.
    #[pyo3(signature = (s, progress=None))]
    fn mass_matrices_batch<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray2<'py, f64>,
        progress: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.inner.n_params();
        let (rows, k) = shape_rows(&s, n)?;
        let d = 3 + n;
        let full = run_rows(py, &rows, n, d * d, progress, |r, out| {
            self.inner.mass_form_into(r, out)
        })?;
        array(py, (k, d, d), full)
    }

    /// The local connection `A = M_r^-1 N` (3, n) at one shape.
    fn connection<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let s = vec1(&s);
        let a = py.detach(|| self.inner.connection(&s))?;
        array(py, (3, self.inner.n_params()), a)
    }

    /// The local connection for a batch (k, n): (k, 3, n).
    #[pyo3(signature = (s, progress=None))]
    fn connection_batch<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray2<'py, f64>,
        progress: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.inner.n_params();
        let (rows, k) = shape_rows(&s, n)?;
        let a = run_rows(py, &rows, n, 3 * n, progress, |r, out| {
            self.inner.connection_into(r, out)
        })?;
        array(py, (k, 3, n), a)
    }

    /// `A` (3, n) and its exact shape derivatives `dA[k] = d A / d s_k` (n, 3, n).
    fn connection_derivatives<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Pair<'py>> {
        let s = vec1(&s);
        let n = self.inner.n_params();
        crate::error::require_len("shape parameter s", &s, n)?;
        let (a, da) = py.detach(|| self.inner.connection_derivatives(&s))?;
        let flat_a = (0..3 * n).map(|k| a[(k / n, k % n)]).collect();
        let flat_da = da
            .iter()
            .flat_map(|m| (0..3 * n).map(move |k| m[(k / n, k % n)]))
            .collect();
        Ok((array(py, (3, n), flat_a)?, array(py, (n, 3, n), flat_da)?))
    }

    /// Exact second derivatives `d2A[k, l] = d^2 A / d s_k d s_l` (n, n, 3, n).
    fn connection_second_derivatives<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let s = vec1(&s);
        let n = self.inner.n_params();
        crate::error::require_len("shape parameter s", &s, n)?;
        let d2 = py.detach(|| self.inner.connection_second_derivatives(&s))?;
        let flat = d2
            .iter()
            .flat_map(|m| (0..3 * n).map(move |k| m[(k / n, k % n)]))
            .collect();
        array(py, (n, n, 3, n), flat)
    }

    /// Exact connection derivatives for a batch (k, n): order 1 gives (k, n, 3, n), order 2
    /// gives (k, n, n, 3, n).
    #[pyo3(signature = (s, order, progress=None))]
    fn connection_derivatives_batch<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray2<'py, f64>,
        order: i64,
        progress: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.inner.n_params();
        let (rows, k) = shape_rows(&s, n)?;
        let flat = |m: &nalgebra::DMatrix<f64>, out: &mut [f64]| {
            for i in 0..3 * n {
                out[i] = m[(i / n, i % n)];
            }
        };
        match order {
            1 => {
                let d = run_rows(py, &rows, n, 3 * n * n, progress, |r, out| {
                    let (_, da) = self.inner.connection_derivatives(r)?;
                    for (q, m) in da.iter().enumerate() {
                        flat(m, &mut out[q * 3 * n..(q + 1) * 3 * n]);
                    }
                    Ok(())
                })?;
                array(py, vec![k, n, 3, n], d)
            }
            2 => {
                let d = run_rows(py, &rows, n, 3 * n * n * n, progress, |r, out| {
                    let d2 = self.inner.connection_second_derivatives(r)?;
                    for (q, m) in d2.iter().enumerate() {
                        flat(m, &mut out[q * 3 * n..(q + 1) * 3 * n]);
                    }
                    Ok(())
                })?;
                array(py, vec![k, n, n, 3, n], d)
            }
            _ => Err(Error::Input(format!("order={order} must be 1 or 2")).into()),
        }
    }

    /// Curvature for a batch (k, n): (k, 3, n, n).
    #[pyo3(signature = (s, progress=None))]
    fn curvature_batch<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray2<'py, f64>,
        progress: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.inner.n_params();
        let (rows, k) = shape_rows(&s, n)?;
        let f = run_rows(py, &rows, n, 3 * n * n, progress, |r, out| {
            out.copy_from_slice(&self.inner.curvature(r)?);
            Ok(())
        })?;
        array(py, (k, 3, n, n), f)
    }

    /// The curvature `F[c, i, j] = d_i A_j - d_j A_i - [A_i, A_j]` (3, n, n).
    fn curvature<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let s = vec1(&s);
        let n = self.inner.n_params();
        crate::error::require_len("shape parameter s", &s, n)?;
        let f = py.detach(|| self.inner.curvature(&s))?;
        array(py, (3, n, n), f)
    }

    /// Net flux `\oint V.n ds` of each unit generalized velocity (3 + n,).
    fn fluid_flux<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let s = vec1(&s);
        let (_, flux) = py.detach(|| self.inner.fluid_form(&s))?;
        let n = flux.len();
        array(py, n, flux)
    }

    /// The boundary-integral system at shape `s`: matrix (N, N) and right-hand sides (N, 3 + n).
    fn bie_system<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Pair<'py>> {
        let s = vec1(&s);
        let sys = py.detach(|| self.inner.bie_system(&s))?;
        Ok((mat_array(py, &sys.matrix)?, mat_array(py, &sys.rhs)?))
    }

    /// Boundary points (complex) and the fluid potential there, for `velocity = (xi, s')`.
    fn boundary_potential<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
        velocity: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<BoundaryValues<'py>> {
        let (s, u) = (vec1(&s), vec1(&velocity));
        let (x, psi) = py.detach(|| self.inner.boundary_potential(&s, &u))?;
        Ok((complex_array(py, &x), PyArray1::from_vec(py, psi)))
    }

    /// The fluid potential at field points (complex, body frame); NaN inside the body.
    fn potential<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
        velocity: PyReadonlyArray1<'py, f64>,
        points_: PyReadonlyArray1<'py, Complex64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (s, u, p) = (vec1(&s), vec1(&velocity), points(&points_));
        let psi = py.detach(|| self.inner.potential(&s, &u, &p))?;
        Ok(PyArray1::from_vec(py, psi))
    }
}

fn mat_array<'py>(py: Python<'py>, m: &Mat<f64>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (r, c) = (m.nrows(), m.ncols());
    array(py, (r, c), (0..r * c).map(|k| m[(k / c, k % c)]).collect())
}

/// Solves the dense system `a x = b` with the LU used by the boundary-integral solver (faer,
/// partial pivoting; parallel from 512 unknowns). Inputs (N, N) and (N, k); returns x (N, k).
#[pyfunction]
pub fn lu_solve<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    b: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (av, n, n2) = rows2(&a);
    let (bv, nb, k) = rows2(&b);
    if n != n2 || nb != n || n == 0 {
        return Err(Error::Input(format!(
            "lu_solve needs a square (N, N) matrix and (N, k) right-hand sides, got ({n}, {n2}) and ({nb}, {k})"
        ))
        .into());
    }
    crate::error::require_finite("matrix a", &av)?;
    crate::error::require_finite("right-hand side b", &bv)?;
    let x = py.detach(|| -> Result<Mat<f64>> {
        let mut m = Mat::from_fn(n, n, |i, j| av[i * n + j]);
        let mut r = Mat::from_fn(n, k, |i, j| bv[i * k + j]);
        lu_solve_in_place(&mut m, &mut r, parallelism(n), "lu_solve")?;
        Ok(r)
    })?;
    mat_array(py, &x)
}

/// Fluid added-mass matrix (3, 3) of a static closed curve about the origin of its coordinates.
#[pyfunction]
#[pyo3(signature = (points_, fluid_density, n_boundary=None))]
pub fn added_mass<'py>(
    py: Python<'py>,
    points_: PyReadonlyArray1<'py, Complex64>,
    fluid_density: f64,
    n_boundary: Option<i64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if !(fluid_density.is_finite() && fluid_density >= 0.0) {
        return Err(Error::Input(format!(
            "fluid_density={fluid_density} must be finite and >= 0"
        ))
        .into());
    }
    let pts = points(&points_);
    let form = py.detach(|| -> Result<Vec<f64>> {
        let curve = Curve::new(&pts, false)?;
        let shape = core_shape::Shape::Curve(curve);
        let sw = model::Swimmer::new(
            shape,
            1.0,
            fluid_density,
            BodyModel::Paper,
            "bie",
            nboundary(n_boundary)?,
            Monopole::Error,
        )?;
        let b = sw.shape.samples(&[], sw.n_boundary);
        let v = vec![
            vec![crate::scalar::Cx::real(1.0); b.len()],
            vec![crate::scalar::Cx::i(); b.len()],
            b.x.iter().map(|x| x.mul_i()).collect(),
        ];
        Ok(bie::solve(&b, &v, fluid_density, false, false, parallelism(b.len()))?.form)
    })?;
    array(py, (3, 3), form)
}
