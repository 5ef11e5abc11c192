//! `_core.spatial_*`: three dimensions (ellipsoids, near-spherical bodies, Kirchhoff).

use super::convert::{array, count, shape_rows};
use super::runner::{detach, run_rows};
use crate::api::error::{require_finite, Error, Result};
use crate::api::spatial as sp;
use numpy::{PyArrayDyn, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

type Arr<'py> = Bound<'py, PyArrayDyn<f64>>;
/// `M_r`, `N`, `A` and the solve's report.
type LockedOut<'py> = (Arr<'py>, Arr<'py>, Arr<'py>, Option<Bound<'py, PyDict>>);
/// The states, the integrator's counts and the tabulation.
type StrokeOut<'py> = (Arr<'py>, Arr<'py>, (usize, usize, usize), (usize, f64));
/// The added mass, the solve's report, the volume, the centre and the unit inertia.
type StarOut<'py> = (Arr<'py>, Bound<'py, PyDict>, f64, [f64; 3], Arr<'py>);

pub(super) fn info_dict<'py>(py: Python<'py>, info: &sp::Info) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("method", info.method)?;
    d.set_item("n", info.n)?;
    d.set_item("estimate", info.estimate)?;
    d.set_item("tol", info.tol)?;
    d.set_item("tried", info.tried.clone())?;
    Ok(d)
}

fn flat(m: &sp::M6) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

pub(super) fn density(rho: f64) -> Result<f64> {
    if rho.is_finite() && rho >= 0.0 {
        Ok(rho)
    } else {
        Err(Error::Input(format!(
            "fluid_density={rho} must be finite and >= 0"
        )))
    }
}

/// Lamb's added masses `(m_x, m_y, m_z, m_rot,x, m_rot,y, m_rot,z)` of the ellipsoid with
/// semi-axes `axes` about its centre, and the uniform solid's own `(M, M, M, I_x, I_y, I_z)`.
#[pyfunction]
pub fn spatial_ellipsoid<'py>(
    py: Python<'py>,
    axes: Vec<f64>,
    fluid_density: f64,
    mass: f64,
) -> PyResult<(Arr<'py>, Arr<'py>)> {
    let axes = sp::check_axes(&axes)?;
    let rho = density(fluid_density)?;
    require_finite("mass", &[mass])?;
    let f = sp::ellipsoid_added_mass(axes, rho);
    let b = sp::ellipsoid_body_mass(axes, mass);
    Ok((array(py, 6, f.to_vec())?, array(py, 6, b.to_vec())?))
}

/// Lamb's `(k1, k2, k')` of the prolate spheroid with axis ratio `ratio >= 1`.
#[pyfunction]
pub fn spatial_lamb(ratio: f64) -> PyResult<(f64, f64, f64)> {
    let k = sp::lamb_coefficients(ratio)?;
    Ok((k[0], k[1], k[2]))
}

pub(super) fn degree(max_degree: i64) -> Result<usize> {
    use crate::api::limits::{MAX_DEGREE_3D, MIN_DEGREE_3D};
    count(
        "max_degree",
        max_degree,
        MIN_DEGREE_3D as i64,
        MAX_DEGREE_3D as i64,
    )
}

/// The 6x6 fluid added mass of the near-spherical body `r = 1 + eps sum s_j Y_j` about its
/// centre of mass (axes of the parametrisation), what the solve did, the volume, the centre and
/// the unit-mass solid's inertia tensor about the centre.
#[pyfunction]
#[pyo3(signature = (modes, eps, s, fluid_density, solver_tol, max_degree))]
pub fn spatial_star_added_mass<'py>(
    py: Python<'py>,
    modes: Vec<(i64, i64)>,
    eps: f64,
    s: Vec<f64>,
    fluid_density: f64,
    solver_tol: f64,
    max_degree: i64,
) -> PyResult<StarOut<'py>> {
    let rho = density(fluid_density)?;
    let tol = sp::check_solver_tol(solver_tol)?;
    let max = degree(max_degree)?;
    let (m, info, v, c, inertia) = detach(py, || {
        let sf = sp::Spherical::new(&modes, eps, &s)?;
        let (v, c, inertia) = sf.moments();
        let (m, info) = sp::added_mass(&sf, c, rho, tol, max)?;
        Ok((m, info, v, c, inertia))
    })?;
    let inertia: Vec<f64> = inertia.iter().flatten().copied().collect();
    Ok((
        array(py, (6, 6), flat(&m))?,
        info_dict(py, &info)?,
        v,
        c,
        array(py, (3, 3), inertia)?,
    ))
}

/// The volume, centre of mass and unit-mass inertia tensor of a near-spherical body; raises
/// `ShapeError` where `min r <= 0`.
#[pyfunction]
pub fn spatial_star_moments<'py>(
    py: Python<'py>,
    modes: Vec<(i64, i64)>,
    eps: f64,
    s: Vec<f64>,
) -> PyResult<(f64, [f64; 3], Arr<'py>)> {
    let sf = sp::Spherical::new(&modes, eps, &s)?;
    let (v, c, inertia) = sf.moments();
    let inertia: Vec<f64> = inertia.iter().flatten().copied().collect();
    Ok((v, c, array(py, (3, 3), inertia)?))
}

/// `r(theta, phi)` of a near-spherical body at the given angles.
#[pyfunction]
pub fn spatial_star_radius(
    modes: Vec<(i64, i64)>,
    eps: f64,
    s: Vec<f64>,
    theta: Vec<f64>,
    phi: Vec<f64>,
) -> PyResult<Vec<f64>> {
    use crate::api::spatial::Star;
    let sf = sp::Spherical::new(&modes, eps, &s)?;
    require_finite("theta", &theta)?;
    require_finite("phi", &phi)?;
    Ok(theta
        .iter()
        .zip(&phi)
        .map(|(t, p)| sf.radius(*t, *p).0)
        .collect())
}

/// The ellipsoid's 6x6 added mass through the star-shaped solver (the second method), and what
/// the solve did.
#[pyfunction]
pub fn spatial_ellipsoid_star<'py>(
    py: Python<'py>,
    axes: Vec<f64>,
    fluid_density: f64,
    solver_tol: f64,
    max_degree: i64,
) -> PyResult<(Arr<'py>, Bound<'py, PyDict>)> {
    let axes = sp::check_axes(&axes)?;
    let rho = density(fluid_density)?;
    let tol = sp::check_solver_tol(solver_tol)?;
    let max = degree(max_degree)?;
    let (m, info) = detach(py, || {
        sp::added_mass(&sp::EllipsoidSurface { axes }, [0.0; 3], rho, tol, max)
    })?;
    Ok((array(py, (6, 6), flat(&m))?, info_dict(py, &info)?))
}

/// Kirchhoff's equations from the state `y0 = (P, Pi, q, X)` (13 numbers) with the 6x6 mass
/// matrix `mass_matrix` (row-major): the states at the times `t` (increasing), and the
/// integrator's report `(steps, rejected, rhs)`.
#[pyfunction]
#[pyo3(signature = (mass_matrix, y0, t, rtol, atol, max_steps))]
pub fn spatial_kirchhoff<'py>(
    py: Python<'py>,
    mass_matrix: Vec<f64>,
    y0: Vec<f64>,
    t: Vec<f64>,
    rtol: f64,
    atol: f64,
    max_steps: usize,
) -> PyResult<(Arr<'py>, (usize, usize, usize))> {
    crate::api::error::require_len("mass_matrix", &mass_matrix, 36)?;
    crate::api::error::require_len("y0", &y0, 13)?;
    require_finite("y0", &y0)?;
    require_finite("t", &t)?;
    let m: sp::M6 = std::array::from_fn(|i| std::array::from_fn(|j| mass_matrix[6 * i + j]));
    let n = t.len();
    let (ys, rep) = detach(py, || {
        let kir = sp::Kirchhoff::new(&m)?;
        let mut f = |_t: f64, y: &[f64], dy: &mut [f64]| -> Result<()> {
            kir.rate(y, dy);
            Ok(())
        };
        let h0 = if n > 1 {
            (t[n - 1] - t[0]).abs() / 100.0
        } else {
            1.0
        };
        sp::integrate(
            &mut f,
            &y0,
            &t,
            h0.max(1e-6),
            sp::Options {
                rtol,
                atol,
                max_steps,
            },
        )
    })?;
    let flat: Vec<f64> = ys.into_iter().flatten().collect();
    Ok((
        array(py, (n, 13), flat)?,
        (rep.steps, rep.rejected, rep.rhs),
    ))
}

/// A 3-D swimmer as Python passes it: `(kind, modes, eps, mass, fluid_density, solver_tol,
/// max_degree)`.
type FamilyArgs = (String, Vec<(i64, i64)>, f64, f64, f64, f64, i64);

fn model(args: FamilyArgs) -> Result<sp::SpatialModel> {
    let (kind, modes, eps, mass, rho, tol, max_degree) = args;
    let family = match kind.as_str() {
        "ellipsoid" => sp::Family::Ellipsoid,
        "spherical" => sp::Family::Spherical { modes, eps },
        _ => {
            return Err(Error::Input(format!(
                "family {kind:?} must be \"ellipsoid\" or \"spherical\""
            )))
        }
    };
    require_finite("mass", &[mass])?;
    Ok(sp::SpatialModel {
        family,
        mass,
        rho: density(rho)?,
        tol: sp::check_solver_tol(tol)?,
        max_degree: degree(max_degree)?,
    })
}

/// The locked mass matrix `M_r` (6, 6), the coupling `N` (6, n), the connection `A` (6, n) at
/// `s`, and what the solve did (`None` for Lamb's closed form).
#[pyfunction]
#[pyo3(signature = (family, s))]
pub fn spatial_locked<'py>(
    py: Python<'py>,
    family: FamilyArgs,
    s: Vec<f64>,
) -> PyResult<LockedOut<'py>> {
    let m = model(family)?;
    require_finite("s", &s)?;
    let n = s.len();
    let l = detach(py, || m.locked(&s))?;
    let info = l.info.as_ref().map(|i| info_dict(py, i)).transpose()?;
    Ok((
        array(py, (6, 6), flat(&l.mass))?,
        array(py, (6, n), l.coupling)?,
        array(py, (6, n), l.connection)?,
        info,
    ))
}

/// The motion along the periodic stroke `gait` from `y0 = (P, Pi, q, X)` at the times `t`
/// (from 0): the states (n, 13), the body velocities (n, 6), the integrator's
/// `(steps, rejected, rhs)` and the tabulation's `(samples per period, estimate)`.
#[pyfunction]
#[pyo3(signature = (family, gait, y0, t, rtol, atol, max_steps))]
pub fn spatial_stroke<'py>(
    py: Python<'py>,
    family: FamilyArgs,
    gait: PyRef<'py, super::simulate::Gait>,
    y0: Vec<f64>,
    t: Vec<f64>,
    rtol: f64,
    atol: f64,
    max_steps: usize,
) -> PyResult<StrokeOut<'py>> {
    let m = model(family)?;
    crate::api::error::require_len("y0", &y0, 13)?;
    require_finite("y0", &y0)?;
    require_finite("t", &t)?;
    let g = gait.inner.clone();
    let n = t.len();
    let (ys, xis, rep, tab) = detach(py, || {
        sp::simulate_stroke(
            &m,
            &g,
            &y0,
            &t,
            sp::Options {
                rtol,
                atol,
                max_steps,
            },
        )
    })?;
    let flat: Vec<f64> = ys.into_iter().flatten().collect();
    let xi: Vec<f64> = xis.into_iter().flatten().collect();
    Ok((
        array(py, (n, 13), flat)?,
        array(py, (n, 6), xi)?,
        (rep.steps, rep.rejected, rep.rhs),
        (tab.samples, tab.estimate),
    ))
}

/// The added mass (6, 6), its derivative along each shape parameter (n, 6, 6) and what the
/// solve did (`None` for Lamb's closed form): `kind` `"lamb"` (the ellipsoid's semi-axes, dual
/// numbers through Carlson), `"ellipsoid"` (the same through the star solve) or `"spherical"`
/// (about the moving centre of mass).
#[pyfunction]
#[pyo3(signature = (kind, modes, eps, s, fluid_density, solver_tol, max_degree))]
pub fn spatial_added_mass_jacobian<'py>(
    py: Python<'py>,
    kind: &str,
    modes: Vec<(i64, i64)>,
    eps: f64,
    s: Vec<f64>,
    fluid_density: f64,
    solver_tol: f64,
    max_degree: i64,
) -> PyResult<(Arr<'py>, Arr<'py>, Option<Bound<'py, PyDict>>)> {
    let rho = density(fluid_density)?;
    let tol = sp::check_solver_tol(solver_tol)?;
    let max = degree(max_degree)?;
    require_finite("s", &s)?;
    let (m, dm, info) = detach(py, || -> Result<(sp::M6, Vec<sp::M6>, Option<sp::Info>)> {
        let diag = |d: [f64; 6]| -> sp::M6 {
            std::array::from_fn(|i| std::array::from_fn(|j| if i == j { d[i] } else { 0.0 }))
        };
        match kind {
            "lamb" => {
                let axes = sp::check_axes(&s)?;
                let d = sp::ellipsoid_jacobian(axes, rho);
                let m = diag(sp::ellipsoid_added_mass(axes, rho));
                Ok((m, d.iter().map(|x| diag(*x)).collect(), None))
            }
            "ellipsoid" => {
                let sf = sp::EllipsoidSurface {
                    axes: sp::check_axes(&s)?,
                };
                let (m, d, info) =
                    sp::added_mass_jacobian(&sf, [0.0; 3], &[[0.0; 3]; 3], rho, tol, max)?;
                Ok((m, d, Some(info)))
            }
            "spherical" => {
                let sf = sp::Spherical::new(&modes, eps, &s)?;
                let (_, c) = sf.volume_centre();
                let dc = sf.centre_derivative();
                let (m, d, info) = sp::added_mass_jacobian(&sf, c, &dc, rho, tol, max)?;
                Ok((m, d, Some(info)))
            }
            _ => Err(Error::Input(format!(
                "kind {kind:?} must be \"lamb\", \"ellipsoid\" or \"spherical\""
            ))),
        }
    })?;
    let n = dm.len();
    let info = info.as_ref().map(|i| info_dict(py, i)).transpose()?;
    let flat_d: Vec<f64> = dm.iter().flat_map(flat).collect();
    Ok((
        array(py, (6, 6), flat(&m))?,
        array(py, (n, 6, 6), flat_d)?,
        info,
    ))
}

/// `M_r`, `N`, `A` and their exact derivatives at `s`.
type JetOut<'py> = (
    Arr<'py>,
    Arr<'py>,
    Arr<'py>,
    Arr<'py>,
    Arr<'py>,
    Arr<'py>,
    Option<Bound<'py, PyDict>>,
);

/// `M_r` (6, 6), `N` (6, n), `A` (6, n), `dM_r` (n, 6, 6), `dA` (n, 6, n) (`[i]` along `s_i`),
/// the curvature `F` (6, n, n) and what the solve did (`None` for Lamb's closed form).
#[pyfunction]
#[pyo3(signature = (family, s))]
pub fn spatial_locked_jet<'py>(
    py: Python<'py>,
    family: FamilyArgs,
    s: Vec<f64>,
) -> PyResult<JetOut<'py>> {
    let m = model(family)?;
    require_finite("s", &s)?;
    let n = s.len();
    let jet = detach(py, || {
        crate::api::error::require_len("s", &s, m.n_params())?;
        m.locked_jet(&s)
    })?;
    let f = sp::curvature(&jet, n);
    let l = &jet.locked;
    let info = l.info.as_ref().map(|i| info_dict(py, i)).transpose()?;
    Ok((
        array(py, (6, 6), flat(&l.mass))?,
        array(py, (6, n), l.coupling.clone())?,
        array(py, (6, n), l.connection.clone())?,
        array(py, (n, 6, 6), jet.dmass.iter().flat_map(flat).collect())?,
        array(py, (n, 6, n), jet.dconnection.concat())?,
        array(py, (6, n, n), f)?,
        info,
    ))
}

/// The curvature `F` (k, 6, n, n) at each row of `s` (k, n), in parallel over shapes, each row
/// bitwise the single call's.
#[pyfunction]
#[pyo3(signature = (family, s, progress=None))]
pub fn spatial_curvature_batch<'py>(
    py: Python<'py>,
    family: FamilyArgs,
    s: PyReadonlyArray2<'py, f64>,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<Arr<'py>> {
    let m = model(family)?;
    let n = m.n_params();
    let (rows, k) = shape_rows(&s, n)?;
    require_finite("s", &rows)?;
    let f = run_rows(py, "curvatures", &rows, n, 6 * n * n, progress, |r, out| {
        out.copy_from_slice(&sp::curvature(&m.locked_jet(r)?, n));
        Ok(())
    })?;
    array(py, (k, 6, n, n), f)
}

/// Registers the functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(spatial_curvature_batch, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_locked_jet, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_added_mass_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_ellipsoid, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_lamb, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_star_added_mass, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_ellipsoid_star, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_star_moments, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_star_radius, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_locked, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_stroke, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_kirchhoff, m)?)?;
    Ok(())
}
