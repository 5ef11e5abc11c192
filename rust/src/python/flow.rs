//! `_core.Flow` (the flow at an instant), `_core.flow_kinematics` and
//! `_core.body_momentum_rate`: adapters over [`crate::api::flow`].

use super::convert::{complex_array, complex_rows, points, vec1};
use super::runner::detach;
use super::swimmer::{info_dict, Swimmer};
use crate::api::error::{Error, Result};
use crate::api::flow::Quantity;
use crate::api::flow::{body_momentum_rate as momentum_rate, kinematics, Motion};
use crate::api::flow::{instant, Instant};
use numpy::{Complex64, PyArray1, PyArrayDyn, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

type Velocities<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

fn three(name: &str, v: &[f64]) -> Result<[f64; 3]> {
    <[f64; 3]>::try_from(v)
        .map_err(|_| Error::Input(format!("{name} must have 3 entries, got {}", v.len())))
}

/// The [`Motion`] of the arrays `(s, s', s'')` and `(xi, xi', pose)`.
fn motion(
    shape: [&PyReadonlyArray1<'_, f64>; 3],
    body: [&PyReadonlyArray1<'_, f64>; 3],
) -> Result<Motion> {
    let [s, s_dot, s_ddot] = shape.map(vec1);
    let [xi, xi_dot, pose] = body.map(vec1);
    Ok(Motion {
        s,
        s_dot,
        s_ddot,
        xi: three("xi", &xi)?,
        xi_dot: three("xi_dot", &xi_dot)?,
        pose: three("pose", &pose)?,
    })
}

/// The flow around the body at one instant of a prescribed motion (see `rust/src/flow/`).
#[pyclass(module = "swimrs._core", frozen)]
pub struct Flow {
    inner: Instant,
}

/// The flow at the instant `(s, s', s'', xi, xi', pose)` of `model`: adaptive boundary
/// quadrature to `tol`, or `n_boundary` nodes with the estimate reported.
#[pyfunction]
#[pyo3(signature = (model, s, s_dot, s_ddot, xi, xi_dot, pose, tol, n_boundary=None))]
#[allow(clippy::too_many_arguments)]
pub fn flow_at(
    py: Python<'_>,
    model: &Swimmer,
    s: PyReadonlyArray1<'_, f64>,
    s_dot: PyReadonlyArray1<'_, f64>,
    s_ddot: PyReadonlyArray1<'_, f64>,
    xi: PyReadonlyArray1<'_, f64>,
    xi_dot: PyReadonlyArray1<'_, f64>,
    pose: PyReadonlyArray1<'_, f64>,
    tol: f64,
    n_boundary: Option<i64>,
) -> PyResult<Flow> {
    let motion = motion([&s, &s_dot, &s_ddot], [&xi, &xi_dot, &pose])?;
    let inner = detach(py, || instant(&model.inner, motion, tol, n_boundary))?;
    Ok(Flow { inner })
}

/// `(xi, xi')` of a free motion with impulse `p` at `(s, s', s'')` (eq. (3.44), Ham_reconstr).
#[pyfunction]
pub fn flow_kinematics<'py>(
    py: Python<'py>,
    model: &Swimmer,
    s: PyReadonlyArray1<'py, f64>,
    s_dot: PyReadonlyArray1<'py, f64>,
    s_ddot: PyReadonlyArray1<'py, f64>,
    p: PyReadonlyArray1<'py, f64>,
) -> PyResult<Velocities<'py>> {
    let (s, sd, sdd) = (vec1(&s), vec1(&s_dot), vec1(&s_ddot));
    let p = three("impulse", &vec1(&p))?;
    let m = detach(py, || kinematics(&model.inner, &s, &sd, &sdd, p, [0.0; 3]))?;
    Ok((
        PyArray1::from_slice(py, &m.xi),
        PyArray1::from_slice(py, &m.xi_dot),
    ))
}

/// The rate of change of the body's own momentum `(F_x, F_y, torque)` (lab frame, about the
/// centre of mass) at the instant `(s, s', s'', xi, xi', pose)`.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn body_momentum_rate<'py>(
    py: Python<'py>,
    model: &Swimmer,
    s: PyReadonlyArray1<'py, f64>,
    s_dot: PyReadonlyArray1<'py, f64>,
    s_ddot: PyReadonlyArray1<'py, f64>,
    xi: PyReadonlyArray1<'py, f64>,
    xi_dot: PyReadonlyArray1<'py, f64>,
    pose: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let m = motion([&s, &s_dot, &s_ddot], [&xi, &xi_dot, &pose])?;
    let r = detach(py, || momentum_rate(&model.inner, &m))?;
    Ok(PyArray1::from_slice(py, &r))
}

#[pymethods]
impl Flow {
    /// Boundary nodes used.
    #[getter]
    fn n(&self) -> usize {
        self.inner.level.n
    }

    /// The estimated relative error of force, torque and the field's boundary data.
    #[getter]
    fn error_estimate(&self) -> f64 {
        self.inner.info.estimate
    }

    /// What the resolution did (method, n, estimate, tol, tried).
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        info_dict(py, &self.inner.info)
    }

    /// `(F_x, F_y, torque)`: lab-frame force, torque about the centre of mass.
    fn force<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.force())
    }

    /// Body-frame boundary nodes (N,) complex.
    fn nodes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        complex_array(py, &self.inner.level.flow.x)
    }

    /// Pressure `p - p_inf` at the nodes (N,).
    fn boundary_pressure<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.level.p)
    }

    /// Body-frame components of the lab velocity of the boundary points (N,) complex.
    fn boundary_motion<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        complex_array(py, &self.inner.level.ub)
    }

    /// Fluid velocity `u + i v` at the nodes (N,) complex, body frame.
    fn boundary_velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        let w: Vec<_> = self
            .inner
            .level
            .complex_velocity()
            .into_iter()
            .map(|z| z.conj())
            .collect();
        complex_array(py, &w)
    }

    /// The quantities (`"velocity"`: `u - i v`, `"potential"`: `W`, `"rate"`: `d_t W`) at
    /// body-frame points: (k, P) complex, NaN inside the body.
    fn field<'py>(
        &self,
        py: Python<'py>,
        quantities: Vec<String>,
        points_: PyReadonlyArray1<'py, Complex64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<Complex64>>> {
        let qs = quantities
            .iter()
            .map(|q| Quantity::parse(q))
            .collect::<Result<Vec<_>>>()?;
        let p = points(&points_);
        let v = detach(py, || self.inner.field(&qs, &p))?;
        complex_rows(py, &v, p.len())
    }

    /// Pressure `p - p_inf` at body-frame points (P,), NaN inside the body.
    fn field_pressure<'py>(
        &self,
        py: Python<'py>,
        points_: PyReadonlyArray1<'py, Complex64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let p = points(&points_);
        let v = detach(py, || self.inner.field_pressure(&p))?;
        Ok(PyArray1::from_vec(py, v))
    }
}
