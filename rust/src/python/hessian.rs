//! `_core.spatial_added_mass_hessian`: exact second shape derivatives of the 3-D added mass.

use super::convert::array;
use super::runner::detach;
use super::spatial::{degree, density, info_dict};
use crate::api::error::{require_finite, Error, Result};
use crate::api::spatial as sp;
use numpy::PyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyDict;

type Arr<'py> = Bound<'py, PyArrayDyn<f64>>;

/// The matrix, its first and second derivatives, and the solve's report.
type Hessian = (sp::M6, Vec<sp::M6>, Vec<sp::M6>, Option<sp::Info>);

/// The added mass (6, 6), its first (n, 6, 6) and second (n, n, 6, 6) derivatives along the
/// family's parameters and what the solve did (`None` for Lamb's closed form): `kind` is
/// `"lamb"` or `"ellipsoid"` (semi-axes `s`; Lamb's formulas or the star solve) or
/// `"spherical"` (`modes`, `eps`, `s`; about the moving centre of mass).
#[pyfunction]
#[pyo3(signature = (kind, modes, eps, s, fluid_density, solver_tol, max_degree))]
#[allow(clippy::too_many_arguments)]
pub fn spatial_added_mass_hessian<'py>(
    py: Python<'py>,
    kind: &str,
    modes: Vec<(i64, i64)>,
    eps: f64,
    s: Vec<f64>,
    fluid_density: f64,
    solver_tol: f64,
    max_degree: i64,
) -> PyResult<(Arr<'py>, Arr<'py>, Arr<'py>, Option<Bound<'py, PyDict>>)> {
    let rho = density(fluid_density)?;
    let tol = sp::check_solver_tol(solver_tol)?;
    let max = degree(max_degree)?;
    require_finite("s", &s)?;
    let kind = kind.to_string();
    let (m, dm, hm, info) = detach(py, move || -> Result<Hessian> {
        let diag = |d: [f64; 6]| -> sp::M6 {
            std::array::from_fn(|i| std::array::from_fn(|j| if i == j { d[i] } else { 0.0 }))
        };
        match kind.as_str() {
            "lamb" => {
                let axes = sp::check_axes(&s)?;
                let m = diag(sp::ellipsoid_added_mass(axes, rho));
                let d = sp::ellipsoid_jacobian(axes, rho).map(diag).to_vec();
                let h = sp::ellipsoid_hessian(axes, rho)
                    .iter()
                    .flat_map(|row| row.map(diag))
                    .collect();
                Ok((m, d, h, None))
            }
            "ellipsoid" => {
                let sf = sp::EllipsoidSurface {
                    axes: sp::check_axes(&s)?,
                };
                let zero = vec![vec![[0.0; 3]; 3]; 3];
                let (m, d, h, info) =
                    sp::added_mass_hessian(&sf, [0.0; 3], &[[0.0; 3]; 3], &zero, rho, tol, max)?;
                Ok((m, d, h, Some(info)))
            }
            "spherical" => {
                let sf = sp::Spherical::new(&modes, eps, &s)?;
                let jet = sf.moment_jet();
                let c = jet.moments.1;
                let (m, d, h, info) =
                    sp::added_mass_hessian(&sf, c, &jet.dc, &jet.d2c, rho, tol, max)?;
                Ok((m, d, h, Some(info)))
            }
            other => Err(Error::Input(format!(
                "kind {other:?} must be \"lamb\", \"ellipsoid\" or \"spherical\""
            ))),
        }
    })?;
    let n = dm.len();
    let flat = |x: &[sp::M6]| -> Vec<f64> { x.iter().flatten().flatten().copied().collect() };
    let info = info.as_ref().map(|i| info_dict(py, i)).transpose()?;
    Ok((
        array(py, (6, 6), flat(&[m]))?,
        array(py, (n, 6, 6), flat(&dm))?,
        array(py, (n, n, 6, 6), flat(&hm))?,
        info,
    ))
}

/// Registers the function.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(spatial_added_mass_hessian, m)?)?;
    Ok(())
}
