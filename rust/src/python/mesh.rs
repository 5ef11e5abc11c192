//! `_core.spatial_mesh_*`: a closed triangulated surface and its panel solve.

use super::convert::{array, count};
use super::runner::detach;
use super::spatial::{density, info_dict};
use crate::api::error::{Error, Result};
use crate::api::limits::{MAX_PANELS, MIN_PANELS};
use crate::api::spatial as sp;
use numpy::{PyArrayDyn, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

type Arr<'py> = Bound<'py, PyArrayDyn<f64>>;

/// The checked mesh of `vertices` `(n, 3)` and `faces` `(m, 3)` (vertex indices).
fn mesh(
    vertices: &PyReadonlyArray2<'_, f64>,
    faces: &PyReadonlyArray2<'_, i64>,
) -> Result<sp::Mesh> {
    let (v, f) = (vertices.as_array(), faces.as_array());
    if v.ncols() != 3 || f.ncols() != 3 {
        return Err(Error::Input(format!(
            "vertices must be (n, 3) and faces (m, 3), got {:?} and {:?}",
            v.shape(),
            f.shape()
        )));
    }
    let pts = v.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
    let mut tri = Vec::with_capacity(f.nrows());
    for (k, r) in f.rows().into_iter().enumerate() {
        if let Some(&i) = r.iter().find(|&&i| i < 0) {
            return Err(Error::Input(format!(
                "face {k} names vertex {i}: indices must be >= 0"
            )));
        }
        tri.push([r[0] as usize, r[1] as usize, r[2] as usize]);
    }
    sp::Mesh::new(pts, tri)
}

/// The checked mesh: its faces oriented outward `(m, 3)`, whether they were reversed, and
/// `(area, volume, centroid)`.
#[pyfunction]
#[allow(clippy::type_complexity)]
pub fn spatial_mesh_check<'py>(
    py: Python<'py>,
    vertices: PyReadonlyArray2<'py, f64>,
    faces: PyReadonlyArray2<'py, i64>,
) -> PyResult<(Vec<[usize; 3]>, bool, sp::MeshMoments)> {
    let m = mesh(&vertices, &faces)?;
    let moments = py.detach(|| m.moments());
    Ok((m.faces().to_vec(), m.reversed(), moments))
}

/// The 6x6 added mass about the coordinates' origin by the panel solve with Richardson
/// extrapolation, and its report (with the observed order `order`).
#[pyfunction]
#[pyo3(signature = (vertices, faces, fluid_density, solver_tol, max_panels))]
pub fn spatial_mesh_added_mass<'py>(
    py: Python<'py>,
    vertices: PyReadonlyArray2<'py, f64>,
    faces: PyReadonlyArray2<'py, i64>,
    fluid_density: f64,
    solver_tol: f64,
    max_panels: i64,
) -> PyResult<(Arr<'py>, Bound<'py, PyDict>)> {
    let rho = density(fluid_density)?;
    let tol = sp::check_solver_tol(solver_tol)?;
    let max = count(
        "max_panels",
        max_panels,
        MIN_PANELS as i64,
        MAX_PANELS as i64,
    )?;
    let m = mesh(&vertices, &faces)?;
    let (a, (info, order)) = detach(py, move || sp::mesh_added_mass(&m, rho, tol, max))?;
    let flat: Vec<f64> = a.iter().flatten().copied().collect();
    let d = info_dict(py, &info)?;
    d.set_item("order", order)?;
    Ok((array(py, (6, 6), flat)?, d))
}

/// Registers the functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(spatial_mesh_check, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_mesh_added_mass, m)?)?;
    Ok(())
}
