//! `_core.Swimmer` and `_core.added_mass`.

use super::convert::{
    array, complex_array, complex_rows, points, real_rows, row_major, rows2, shape_rows, vec1,
};
use super::runner::{detach, run_rows};
use super::shape::Shape;
use crate::api::error::{Error, Result};
use crate::api::fluid::Exterior;
use crate::api::fluid::Monopole;
use crate::api::fluid::{lu_solve_in_place, parallelism};
use crate::api::fluid::{Resolution, SolverInfo};
use crate::api::mass;
use crate::api::model::{self, BodyModel};
use crate::api::scalar::Cx;
use faer::Mat;
use numpy::{Complex64, PyArray1, PyArrayDyn, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

type Blocks<'py> = (
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
);

type Pair<'py> = (Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArrayDyn<f64>>);

type BoundaryValues<'py> = (Bound<'py, PyArray1<Complex64>>, Bound<'py, PyArray1<f64>>);

type ComplexPair<'py> = (
    Bound<'py, PyArray1<Complex64>>,
    Bound<'py, PyArray1<Complex64>>,
);

type CauchyValues<'py> = (
    Bound<'py, PyArrayDyn<Complex64>>,
    Bound<'py, PyArray1<Complex64>>,
);

/// A swimmer: shape family, body model, exterior solver.
#[pyclass(module = "swimrs._core", frozen)]
pub struct Swimmer {
    pub(crate) inner: model::Swimmer,
}

pub(super) fn resolution(n: Option<i64>, max: Option<i64>, curve: bool) -> Result<Resolution> {
    let max = max.unwrap_or(if curve {
        crate::api::limits::DEFAULT_MAX_CURVE
    } else {
        crate::api::fluid::DEFAULT_MAX
    } as i64);
    if max < 0 {
        return Err(Error::Input(format!(
            "max_boundary={max} must be between {} and {}",
            crate::api::limits::MIN_BOUNDARY,
            crate::api::limits::MAX_BOUNDARY
        )));
    }
    match n {
        None => Ok(Resolution::Auto { max: max as usize }),
        Some(v) if v < 0 => Err(Error::Input(format!(
            "n_boundary={v} must be between {} and {}",
            crate::api::limits::MIN_BOUNDARY,
            crate::api::limits::MAX_BOUNDARY
        ))),
        Some(v) => Ok(Resolution::Fixed(v as usize)),
    }
}

/// A [`SolverInfo`] as a dict: method, n, estimate, tol, strip, tried.
pub fn info_dict<'py>(py: Python<'py>, info: &SolverInfo) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("method", info.method)?;
    d.set_item("n", info.n)?;
    d.set_item("estimate", info.estimate)?;
    d.set_item("tol", info.tol)?;
    d.set_item("strip", info.strip)?;
    d.set_item("tried", info.tried.clone())?;
    Ok(d)
}

#[pymethods]
impl Swimmer {
    #[new]
    #[pyo3(signature = (shape, mass, fluid_density, body, solver, n_boundary, monopole, solver_tol, max_boundary))]
    fn new(
        shape: &Shape,
        mass: f64,
        fluid_density: f64,
        body: &str,
        solver: &str,
        n_boundary: Option<i64>,
        monopole: &str,
        solver_tol: f64,
        max_boundary: Option<i64>,
    ) -> PyResult<Self> {
        let curve = matches!(shape.inner, crate::api::shape::Shape::Curve(_));
        let inner = model::Swimmer::new(
            shape.inner.clone(),
            mass,
            fluid_density,
            BodyModel::parse(body)?,
            solver,
            resolution(n_boundary, max_boundary, curve)?,
            Monopole::parse(monopole)?,
            solver_tol,
        )?;
        Ok(Swimmer { inner })
    }

    /// The relative tolerance of the exterior solves.
    #[getter]
    fn solver_tol(&self) -> f64 {
        self.inner.tol
    }

    /// What the exterior solve of the mass matrices (order 0) or of their shape derivatives to
    /// `order` at `s` does (a dict).
    #[pyo3(signature = (s, order=0))]
    fn solver_info<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
        order: i64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let s = vec1(&s);
        let max = crate::api::limits::MAX_ORDER as i64;
        let (info, per_degree) = detach(py, || match order {
            0 => mass::solver_info(&self.inner, &s).map(|i| (i, None)),
            1 | 2 => mass::rigid_taylor(&self.inner, &s, order as usize).map(|t| (t.info, None)),
            3.. if order <= max => mass::rigid_jets(&self.inner, &s, order as usize)
                .map(|j| (j.info, Some(j.estimates))),
            _ => Err(Error::Input(format!(
                "order={order} is out of range: 0 <= order <= {max}"
            ))),
        })?;
        let d = info_dict(py, &info)?;
        if let Some(e) = per_degree {
            d.set_item("order_estimates", e)?;
        }
        Ok(d)
    }

    /// The certified box model of the rigid rows the design functions last built (`lo`, `hi`,
    /// `degree`, `estimate`, `terms`), `{"failed": (lo, hi)}` where none could be, or None.
    #[getter]
    fn local_model<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let cache = self
            .inner
            .local
            .lock()
            .map_err(|_| Error::Solver("internal: the box-model cache was poisoned".into()))?;
        let Some(entry) = cache.clone() else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        match entry {
            model::LocalBox::Model(m) => {
                d.set_item("method", "chebyshev")?;
                d.set_item("lo", m.lo.clone())?;
                d.set_item("hi", m.hi.clone())?;
                d.set_item("degrees", m.degrees.clone())?;
                d.set_item("terms", m.terms())?;
                d.set_item("estimate", m.estimate)?;
                d.set_item("tol", self.inner.tol)?;
            }
            model::LocalBox::Failed(lo, hi) => {
                d.set_item("failed", (lo, hi))?;
            }
        }
        if let Ok(last) = self.inner.last_path.lock() {
            d.set_item("last_path", last.0)?;
            d.set_item("last_size", last.1)?;
        }
        Ok(Some(d))
    }

    /// Number of shape parameters.
    #[getter]
    fn n_params(&self) -> usize {
        self.inner.n_params()
    }

    /// The fixed number of boundary nodes, or None (chosen per shape).
    #[getter]
    fn n_boundary(&self) -> Option<usize> {
        self.inner.n_boundary()
    }

    /// The exterior solver in use: "spectral", "star" or "bie".
    #[getter]
    fn solver(&self) -> &'static str {
        self.inner.solver.name()
    }

    /// `(M_r, N, M_d)` at one shape `s` (n,).
    fn mass_matrices<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Blocks<'py>> {
        let s = vec1(&s);
        let n = self.inner.n_params();
        let (mr, nn, md) = detach(py, || mass::mass_matrices(&self.inner, &s))?.blocks();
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
        let full = run_rows(py, "mass matrices", &rows, n, d * d, progress, |r, out| {
            mass::mass_form_into(&self.inner, r, out).map(|_| ())
        })?;
        array(py, (k, d, d), full)
    }

    /// The full mass form and its exact shape derivatives (spectral solver) for a batch (k, n):
    /// (k, 1 + n, d, d), `d = 3 + n`, the form first.
    #[pyo3(signature = (s, progress=None))]
    fn mass_matrices_derivatives_batch<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray2<'py, f64>,
        progress: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.inner.n_params();
        let (rows, k) = shape_rows(&s, n)?;
        let d = 3 + n;
        let what = "mass matrix derivatives";
        let out = run_rows(py, what, &rows, n, (1 + n) * d * d, progress, |r, out| {
            let (value, d1) = mass::mass_form_derivatives(&self.inner, r)?;
            out[..d * d].copy_from_slice(&value);
            for (q, dq) in d1.iter().enumerate() {
                out[(1 + q) * d * d..(2 + q) * d * d].copy_from_slice(dq);
            }
            Ok(())
        })?;
        array(py, vec![k, 1 + n, d, d], out)
    }

    /// The local connection `A = M_r^-1 N` (3, n) at one shape.
    fn connection<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let s = vec1(&s);
        let a = detach(py, || mass::connection(&self.inner, &s))?;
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
        let a = run_rows(py, "connection", &rows, n, 3 * n, progress, |r, out| {
            mass::connection_into(&self.inner, r, out)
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
        crate::api::error::require_len("shape parameter s", &s, n)?;
        let t = detach(py, || mass::rigid_taylor(&self.inner, &s, 1))?;
        let (a, da) = (t.a, t.da);
        let (flat_a, flat_da) = (row_major(std::slice::from_ref(&a)), row_major(&da));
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
        crate::api::error::require_len("shape parameter s", &s, n)?;
        let d2 = detach(py, || mass::rigid_taylor(&self.inner, &s, 2))?.d2a;
        array(py, (n, n, 3, n), row_major(&d2))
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
                let d = run_rows(
                    py,
                    "connection derivatives",
                    &rows,
                    n,
                    3 * n * n,
                    progress,
                    |r, out| {
                        let da = mass::rigid_taylor(&self.inner, r, 1)?.da;
                        for (q, m) in da.iter().enumerate() {
                            flat(m, &mut out[q * 3 * n..(q + 1) * 3 * n]);
                        }
                        Ok(())
                    },
                )?;
                array(py, vec![k, n, 3, n], d)
            }
            2 => {
                let d = run_rows(
                    py,
                    "second connection derivatives",
                    &rows,
                    n,
                    3 * n * n * n,
                    progress,
                    |r, out| {
                        let d2 = mass::rigid_taylor(&self.inner, r, 2)?.d2a;
                        for (q, m) in d2.iter().enumerate() {
                            flat(m, &mut out[q * 3 * n..(q + 1) * 3 * n]);
                        }
                        Ok(())
                    },
                )?;
                array(py, vec![k, n, n, 3, n], d)
            }
            3.. if order <= crate::api::limits::MAX_ORDER as i64 => {
                let o = order as usize;
                let width = n.pow(o as u32) * 3 * n;
                let d = run_rows(
                    py,
                    "connection derivatives",
                    &rows,
                    n,
                    width,
                    progress,
                    |r, out| {
                        out.copy_from_slice(&mass::connection_derivative_tensor(
                            &self.inner,
                            r,
                            o,
                        )?);
                        Ok(())
                    },
                )?;
                let mut dims = vec![k];
                dims.extend(std::iter::repeat(n).take(o));
                dims.extend([3, n]);
                array(py, dims, d)
            }
            _ => Err(Error::Input(format!(
                "order={order} is out of range: 1 <= order <= {}",
                crate::api::limits::MAX_ORDER
            ))
            .into()),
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
        let f = run_rows(py, "curvature", &rows, n, 3 * n * n, progress, |r, out| {
            out.copy_from_slice(&crate::api::geometry::curvature(&self.inner, r)?);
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
        crate::api::error::require_len("shape parameter s", &s, n)?;
        let f = detach(py, || crate::api::geometry::curvature(&self.inner, &s))?;
        array(py, (3, n, n), f)
    }

    /// Net flux `\oint V.n ds` of each unit generalized velocity (3 + n,).
    fn fluid_flux<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let s = vec1(&s);
        let (_, flux) = detach(py, || mass::fluid_form(&self.inner, &s))?;
        let n = flux.len();
        array(py, n, flux)
    }

    /// The boundary-integral system at shape `s` and `n` nodes: matrix (n, n) and right-hand
    /// sides (n, 3 + n_params).
    fn bie_system<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
        n: i64,
    ) -> PyResult<Pair<'py>> {
        let s = vec1(&s);
        let n = crate::api::limits::boundary_nodes("n", n)?;
        let sys = detach(py, || crate::api::flow::bie_system(&self.inner, &s, n))?;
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
        let (x, psi) = detach(py, || {
            crate::api::flow::boundary_potential(&self.inner, &s, &u)
        })?;
        Ok((complex_array(py, &x), PyArray1::from_vec(py, psi)))
    }

    /// The boundary flow at shape `s` on `n` nodes with its rates along the shape velocity
    /// `ds` (a dict of arrays, see `rust/src/fluid/flow.rs`).
    fn boundary_flow<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
        ds: PyReadonlyArray1<'py, f64>,
        n: i64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (s, ds) = (vec1(&s), vec1(&ds));
        let n = usize::try_from(n).map_err(|_| Error::Input(format!("n={n} must be >= 8")))?;
        let f = detach(py, || {
            crate::api::fluid::boundary_flow(&self.inner.shape, &s, &ds, n)
        })?;
        let d = PyDict::new(py);
        d.set_item("x", complex_array(py, &f.x))?;
        d.set_item("dx", complex_array(py, &f.dx))?;
        d.set_item("node_rate", complex_array(py, &f.node_rate))?;
        d.set_item("velocity", complex_rows(py, &f.velocity, n)?)?;
        d.set_item("data", real_rows(py, &f.data, n)?)?;
        d.set_item("ddata", real_rows(py, &f.ddata, n)?)?;
        d.set_item("psi", real_rows(py, &f.psi, n)?)?;
        d.set_item("dpsi", real_rows(py, &f.dpsi, n)?)?;
        d.set_item("flux", PyArray1::from_vec(py, f.flux))?;
        d.set_item("dflux", PyArray1::from_vec(py, f.dflux))?;
        Ok(d)
    }

    /// The rigid rows `[M_r | N]` (3, d) of the mass form at `s` and their exact shape
    /// derivatives (n, 3, d).
    fn rigid_rows_jet<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Pair<'py>> {
        let s = vec1(&s);
        let j = detach(py, || mass::rigid_rows_jet(&self.inner, &s))?;
        let (n, d) = (j.d1.len(), j.d);
        Ok((
            array(py, (3, d), j.value)?,
            array(py, (n, 3, d), j.d1.concat())?,
        ))
    }

    /// The conformal family's complex potential and complex velocity `u - i v` at body-frame
    /// points (Laurent series), for `velocity = (xi, s')`; NaN inside the body.
    fn laurent_field<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
        velocity: PyReadonlyArray1<'py, f64>,
        points_: PyReadonlyArray1<'py, Complex64>,
    ) -> PyResult<ComplexPair<'py>> {
        let (s, u, p) = (vec1(&s), vec1(&velocity), points(&points_));
        let v = detach(py, || {
            crate::api::flow::laurent_field(&self.inner, &s, &u, &p)
        })?;
        let (w, dw): (Vec<Cx<f64>>, Vec<Cx<f64>>) = v.into_iter().unzip();
        Ok((complex_array(py, &w), complex_array(py, &dw)))
    }

    /// The fluid potential at field points (complex, body frame); NaN inside the body;
    /// `method` `"auto"`, `"cauchy"`, `"laurent"` or `"green"`.
    #[pyo3(signature = (s, velocity, points_, method="auto"))]
    fn potential<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
        velocity: PyReadonlyArray1<'py, f64>,
        points_: PyReadonlyArray1<'py, Complex64>,
        method: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (s, u, p) = (vec1(&s), vec1(&velocity), points(&points_));
        let m = crate::api::flow::FieldMethod::parse(method, &self.inner)?;
        let psi = detach(py, || {
            crate::api::flow::potential(&self.inner, &s, &u, &p, m)
        })?;
        Ok(PyArray1::from_vec(py, psi))
    }
}

/// Values at `points` of functions analytic outside a smooth counter-clockwise curve and bounded
/// at infinity, from their values `h` (F, N) at the curve's nodes `x` (N,) with `dx/dsigma`
/// `dx` (N,) and a point `inside` the body (x, y): barycentric Cauchy integrals (Helsing–Ojala
/// panels near the boundary). Returns `(values (F, P), h_inf (F,))`; `NaN` inside the body.
#[pyfunction]
pub fn exterior_cauchy<'py>(
    py: Python<'py>,
    x: PyReadonlyArray1<'py, Complex64>,
    dx: PyReadonlyArray1<'py, Complex64>,
    h: PyReadonlyArray2<'py, Complex64>,
    inside: (f64, f64),
    points_: PyReadonlyArray1<'py, Complex64>,
) -> PyResult<CauchyValues<'py>> {
    let (xs, dxs, pts) = (points(&x), points(&dx), points(&points_));
    let hv: Vec<Vec<Cx<f64>>> = h
        .as_array()
        .rows()
        .into_iter()
        .map(|r| r.iter().map(|c| Cx::new(c.re, c.im)).collect())
        .collect();
    for v in xs.iter().chain(&dxs).chain(hv.iter().flatten()) {
        crate::api::error::require_finite("boundary data", &[v.re, v.im])?;
    }
    let p = pts.len();
    let (vals, hinf) = detach(py, || -> Result<_> {
        let ex = Exterior::new(&xs, &dxs, &hv, Cx::new(inside.0, inside.1))?;
        Ok((ex.eval(&pts)?, ex.h_inf.clone()))
    })?;
    Ok((complex_rows(py, &vals, p)?, complex_array(py, &hinf)))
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
    crate::api::error::require_finite("matrix a", &av)?;
    crate::api::error::require_finite("right-hand side b", &bv)?;
    let x = detach(py, || -> Result<Mat<f64>> {
        let mut m = crate::api::memory::mat("the matrix a", n, n, |i, j| av[i * n + j])?;
        let mut r = crate::api::memory::mat("the right-hand side b", n, k, |i, j| bv[i * k + j])?;
        lu_solve_in_place(&mut m, &mut r, parallelism(n), "lu_solve")?;
        Ok(r)
    })?;
    mat_array(py, &x)
}

/// Fluid added-mass matrix (3, 3) of a static closed curve about the origin of its coordinates,
/// and what the solve did (a dict).
#[pyfunction]
#[pyo3(signature = (points_, fluid_density, n_boundary=None, solver_tol=1e-12, max_boundary=None, corners=None))]
pub fn added_mass<'py>(
    py: Python<'py>,
    points_: PyReadonlyArray1<'py, Complex64>,
    fluid_density: f64,
    n_boundary: Option<i64>,
    solver_tol: f64,
    max_boundary: Option<i64>,
    corners: Option<Vec<i64>>,
) -> PyResult<(Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyDict>)> {
    if !(fluid_density.is_finite() && fluid_density >= 0.0) {
        return Err(Error::Input(format!(
            "fluid_density={fluid_density} must be finite and >= 0"
        ))
        .into());
    }
    let pts = points(&points_);
    let res = resolution(n_boundary, max_boundary, true)?;
    let (form, info) = detach(py, || -> Result<(Vec<f64>, SolverInfo)> {
        let curve = super::shape::make_curve(&pts, false, corners)?;
        mass::added_mass(curve, fluid_density, res, solver_tol)
    })?;
    Ok((array(py, (3, 3), form)?, info_dict(py, &info)?))
}
