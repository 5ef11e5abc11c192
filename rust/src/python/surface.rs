//! `_core.spatial_sources_*`: the general 3-D solver outside a closed surface `X(u, v)`.

use super::convert::{array, count};
use super::errors::InputError;
use super::runner::{detach, keep};
use super::spatial::{density, info_dict};
use crate::api::error::{Error, Result};
use crate::api::limits::{MAX_RESOLUTION_3D, MIN_RESOLUTION_3D};
use crate::api::spatial as sp;
use numpy::{PyArray1, PyArrayDyn, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

type Arr<'py> = Bound<'py, PyArrayDyn<f64>>;

/// A Python surface: `points(u, v)` returns an `(n, 3)` float array (the checked wrapper of
/// `spatial.SurfaceShape`); its exceptions are kept and raised unchanged.
struct PySurface {
    f: Py<PyAny>,
}

impl sp::Parametric for PySurface {
    fn points(&self, u: &[f64], v: &[f64]) -> Result<Vec<[f64; 3]>> {
        Python::attach(|py| -> Result<Vec<[f64; 3]>> {
            let (pu, pv) = (PyArray1::from_slice(py, u), PyArray1::from_slice(py, v));
            let out = self.f.call1(py, (pu, pv)).map_err(keep)?;
            let bad = || {
                keep(InputError::new_err(format!(
                    "the surface function must return an array of shape ({}, 3)",
                    u.len()
                )))
            };
            let arr: PyReadonlyArray2<'_, f64> = out.extract(py).map_err(|_| bad())?;
            let view = arr.as_array();
            if view.shape() != [u.len(), 3] {
                return Err(bad());
            }
            Ok(view
                .rows()
                .into_iter()
                .map(|r| [r[0], r[1], r[2]])
                .collect())
        })
    }
}

fn resolution(max_resolution: i64) -> Result<usize> {
    count(
        "max_resolution",
        max_resolution,
        MIN_RESOLUTION_3D as i64,
        MAX_RESOLUTION_3D as i64,
    )
}

/// The 6x6 added mass about the coordinates' origin by the source solve, and its report:
/// `kind` is `"callable"` (`surface` is `points(u, v) -> (n, 3)`), `"ellipsoid"` (semi-axes
/// `s`) or `"spherical"` (`modes`, `eps`, `s`; about the centre of mass).
#[pyfunction]
#[pyo3(signature = (kind, surface, modes, eps, s, fluid_density, solver_tol, max_resolution))]
pub fn spatial_sources_added_mass<'py>(
    py: Python<'py>,
    kind: &str,
    surface: Option<Py<PyAny>>,
    modes: Vec<(i64, i64)>,
    eps: f64,
    s: Vec<f64>,
    fluid_density: f64,
    solver_tol: f64,
    max_resolution: i64,
) -> PyResult<(Arr<'py>, Bound<'py, PyDict>)> {
    let rho = density(fluid_density)?;
    let tol = sp::check_solver_tol(solver_tol)?;
    let max = resolution(max_resolution)?;
    let kind = kind.to_string();
    let (m, info) = detach(py, move || match kind.as_str() {
        "callable" => {
            let f = surface.ok_or_else(|| Error::Input("a callable surface is needed".into()))?;
            sp::sources_added_mass(&PySurface { f }, rho, tol, max)
        }
        "ellipsoid" => {
            let axes = sp::check_axes(&s)?;
            sp::sources_added_mass(&sp::EllipsoidMap(axes), rho, tol, max)
        }
        "spherical" => {
            let sf = sp::Spherical::new(&modes, eps, &s)?;
            let (_, centre, _) = sf.moments();
            let map = sp::StarMap {
                surface: &sf,
                centre,
            };
            sp::sources_added_mass(&map, rho, tol, max)
        }
        other => Err(Error::Input(format!(
            "kind={other:?} must be 'callable', 'ellipsoid' or 'spherical'"
        ))),
    })?;
    let flat: Vec<f64> = m.iter().flatten().copied().collect();
    Ok((array(py, (6, 6), flat)?, info_dict(py, &info)?))
}

/// The added mass by the source solve and its exact derivatives along the family's
/// parameters (`(n, 6, 6)`), and the report: `kind` is `"ellipsoid"` (semi-axes `s`) or
/// `"spherical"` (`modes`, `eps`, `s`; about the moving centre of mass).
#[pyfunction]
#[pyo3(signature = (kind, modes, eps, s, fluid_density, solver_tol, max_resolution))]
pub fn spatial_sources_jacobian<'py>(
    py: Python<'py>,
    kind: &str,
    modes: Vec<(i64, i64)>,
    eps: f64,
    s: Vec<f64>,
    fluid_density: f64,
    solver_tol: f64,
    max_resolution: i64,
) -> PyResult<(Arr<'py>, Arr<'py>, Bound<'py, PyDict>)> {
    let rho = density(fluid_density)?;
    let tol = sp::check_solver_tol(solver_tol)?;
    let max = resolution(max_resolution)?;
    let kind = kind.to_string();
    let (m, dm, info) = detach(py, move || match kind.as_str() {
        "ellipsoid" => {
            let axes = sp::check_axes(&s)?;
            sp::sources_added_mass_jacobian(&sp::EllipsoidMap(axes), rho, tol, max)
        }
        "spherical" => {
            let sf = sp::Spherical::new(&modes, eps, &s)?;
            let (_, centre) = sf.volume_centre();
            let map = sp::VaryingStarMap {
                surface: &sf,
                centre,
                dcentre: sf.centre_derivative(),
            };
            sp::sources_added_mass_jacobian(&map, rho, tol, max)
        }
        other => Err(Error::Input(format!(
            "kind={other:?} must be 'ellipsoid' or 'spherical'"
        ))),
    })?;
    let flat: Vec<f64> = m.iter().flatten().copied().collect();
    let n = dm.len();
    let dflat: Vec<f64> = dm.iter().flatten().flatten().copied().collect();
    Ok((
        array(py, (6, 6), flat)?,
        array(py, (n, 6, 6), dflat)?,
        info_dict(py, &info)?,
    ))
}

/// The area, volume and centroid of the callable surface `points(u, v) -> (n, 3)` at
/// resolution `n` (even, in `[8, 128]`), the map's Fourier tail, and where it folds (if it
/// does).
#[pyfunction]
pub fn spatial_surface_moments(
    py: Python<'_>,
    surface: Py<PyAny>,
    n: i64,
) -> PyResult<sp::SurfaceMoments> {
    if n < 8 || n % 2 != 0 || n > MAX_RESOLUTION_3D as i64 {
        return Err(Error::Input(format!(
            "n={n} must be even and in [8, {MAX_RESOLUTION_3D}]"
        ))
        .into());
    }
    detach(py, move || {
        sp::surface_moments(&PySurface { f: surface }, n as usize)
    })
}

/// Registers the functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(spatial_sources_added_mass, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_surface_moments, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_sources_jacobian, m)?)?;
    Ok(())
}
