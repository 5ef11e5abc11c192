//! `_core.added_mass_bodies`: several static bodies in one fluid, optionally in a container.

use super::convert::{array, points};
use super::runner::detach;
use super::shape::make_curve;
use super::swimmer::{info_dict, resolution};
use crate::api::error::{Error, Result};
use crate::api::fluid::SolverInfo;
use crate::api::mass;
use numpy::{Complex64, PyArrayDyn, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

type CurveArgs<'py> = (PyReadonlyArray1<'py, Complex64>, Option<Vec<i64>>);

/// Fluid added-mass matrix (3K, 3K) of K static closed curves (each as samples and corner
/// indices) in the fluid outside them and inside `container` if given, over `(v_x, v_y, omega)`
/// of each body in turn about the coordinates' origin, and what the solve did (a dict).
#[pyfunction]
#[pyo3(signature = (bodies, container, fluid_density, n_boundary=None, solver_tol=1e-12, max_boundary=None))]
pub fn added_mass_bodies<'py>(
    py: Python<'py>,
    bodies: Vec<CurveArgs<'py>>,
    container: Option<CurveArgs<'py>>,
    fluid_density: f64,
    n_boundary: Option<i64>,
    solver_tol: f64,
    max_boundary: Option<i64>,
) -> PyResult<(Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyDict>)> {
    if !(fluid_density.is_finite() && fluid_density >= 0.0) {
        return Err(Error::Input(format!(
            "fluid_density={fluid_density} must be finite and >= 0"
        ))
        .into());
    }
    let take = |(p, c): CurveArgs<'py>| (points(&p), c);
    let bodies: Vec<_> = bodies.into_iter().map(take).collect();
    let container = container.map(take);
    let k = bodies.len();
    let res = resolution(n_boundary, max_boundary, true)?;
    let (form, info) = detach(py, || -> Result<(Vec<f64>, SolverInfo)> {
        let curves = bodies
            .into_iter()
            .map(|(p, c)| make_curve(&p, false, c))
            .collect::<Result<Vec<_>>>()?;
        let wall = container
            .map(|(p, c)| make_curve(&p, false, c))
            .transpose()?;
        mass::added_mass_bodies(&curves, wall.as_ref(), fluid_density, res, solver_tol)
    })?;
    Ok((array(py, (3 * k, 3 * k), form)?, info_dict(py, &info)?))
}
