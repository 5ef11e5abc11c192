//! Python bindings: the only module that knows about Python.
//!
//! Thin wrappers: borrow the arrays, copy the small inputs, release the GIL around real work,
//! call the core, convert the result or map the error ([`errors`]).

mod bodies;
mod chain;
mod control;
mod convert;
mod errors;
mod flow;
mod hessian;
mod mesh;
mod runner;
mod shape;
mod simulate;
mod spatial;
mod surface;
mod swimmer;

use pyo3::prelude::*;

/// The compiled core of swimrs.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    runner::register_interrupt(m.py())?;
    m.add_function(wrap_pyfunction!(output_limit, m)?)?;
    m.add_function(wrap_pyfunction!(set_output_limit, m)?)?;
    m.add_function(wrap_pyfunction!(memory_budget, m)?)?;
    m.add_function(wrap_pyfunction!(after_fork, m)?)?;
    m.add_function(wrap_pyfunction!(set_memory_budget, m)?)?;
    m.add_class::<shape::Shape>()?;
    m.add_class::<swimmer::Swimmer>()?;
    m.add_class::<chain::Chain>()?;
    m.add_function(wrap_pyfunction!(swimmer::added_mass, m)?)?;
    m.add_function(wrap_pyfunction!(bodies::added_mass_bodies, m)?)?;
    m.add_function(wrap_pyfunction!(swimmer::lu_solve, m)?)?;
    m.add_function(wrap_pyfunction!(swimmer::exterior_cauchy, m)?)?;
    m.add_class::<flow::Flow>()?;
    m.add_function(wrap_pyfunction!(flow::flow_at, m)?)?;
    m.add_function(wrap_pyfunction!(flow::flow_kinematics, m)?)?;
    m.add_function(wrap_pyfunction!(flow::body_momentum_rate, m)?)?;
    m.add_class::<simulate::Gait>()?;
    m.add_class::<simulate::ClosedForm>()?;
    m.add_class::<control::ControlSystem>()?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::invariants, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate_many, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::stroke_sensitivity, m)?)?;
    spatial::register(m)?;
    surface::register(m)?;
    mesh::register(m)?;
    hessian::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("LIMITS", limits(m.py())?)?;
    Ok(())
}

/// The largest output one call may allocate, in bytes (default 8 GiB).
#[pyfunction]
fn output_limit() -> u64 {
    runner::output_limit()
}

/// Sets the largest output one call may allocate, in bytes (at least 1 MiB).
#[pyfunction]
fn set_output_limit(nbytes: u64) -> PyResult<()> {
    Ok(runner::set_output_limit(nbytes)?)
}

/// Marks the process as forked (``os.register_at_fork(after_in_child=...)``): its parallel work
/// then runs on a thread pool of its own.
#[pyfunction]
fn after_fork() {
    crate::api::run::mark_forked();
}

/// The solvers' memory budget: ``budget`` (the user's or the default, bytes), ``default``,
/// ``effective`` (the budget in force now: at most half the address space left under
/// ``RLIMIT_AS``), ``reason`` and ``in_use`` (bytes reserved by the solves running now).
#[pyfunction]
fn memory_budget(py: Python<'_>) -> PyResult<Bound<'_, pyo3::types::PyDict>> {
    use crate::api::memory;
    let d = pyo3::types::PyDict::new(py);
    let (effective, reason) = memory::effective_budget();
    d.set_item("budget", memory::budget())?;
    d.set_item("default", memory::default_budget())?;
    d.set_item("effective", effective)?;
    d.set_item("reason", reason)?;
    d.set_item("in_use", memory::in_use())?;
    Ok(d)
}

/// Sets the solvers' memory budget in bytes (at least 1 MiB); ``None`` restores the default.
#[pyfunction]
#[pyo3(signature = (nbytes))]
fn set_memory_budget(nbytes: Option<u64>) -> PyResult<()> {
    let b = nbytes.map(|b| usize::try_from(b).unwrap_or(usize::MAX));
    Ok(crate::api::memory::set_budget(b)?)
}

/// The core's size limits, the one source of the Python layer's range checks.
fn limits(py: Python<'_>) -> PyResult<Bound<'_, pyo3::types::PyDict>> {
    let d = pyo3::types::PyDict::new(py);
    d.set_item("max_coefficients", crate::api::limits::MAX_COEFFICIENTS)?;
    d.set_item("max_modes", crate::api::limits::MAX_MODES)?;
    d.set_item("max_wavenumber", crate::api::limits::MAX_WAVENUMBER)?;
    d.set_item("max_samples", crate::api::limits::MAX_SAMPLES)?;
    d.set_item("min_curve_points", crate::api::limits::MIN_POINTS)?;
    d.set_item("max_curve_points", crate::api::limits::MAX_POINTS)?;
    d.set_item("min_boundary_nodes", crate::api::limits::MIN_BOUNDARY)?;
    d.set_item("max_boundary_nodes", crate::api::limits::MAX_BOUNDARY)?;
    d.set_item("min_scale", crate::api::limits::MIN_SCALE)?;
    d.set_item("max_scale", crate::api::limits::MAX_SCALE)?;
    d.set_item("min_solver_tol", crate::api::limits::MIN_SOLVER_TOL)?;
    d.set_item("min_flow_tol", crate::api::limits::FLOW_TOL.0)?;
    d.set_item("max_flow_tol", crate::api::limits::FLOW_TOL.1)?;
    d.set_item("max_degree_3d", crate::api::limits::MAX_DEGREE_3D)?;
    d.set_item("min_degree_3d", crate::api::limits::MIN_DEGREE_3D)?;
    d.set_item("max_resolution_3d", crate::api::limits::MAX_RESOLUTION_3D)?;
    d.set_item("min_resolution_3d", crate::api::limits::MIN_RESOLUTION_3D)?;
    d.set_item("min_panels", crate::api::limits::MIN_PANELS)?;
    d.set_item("max_panels", crate::api::limits::MAX_PANELS)?;
    d.set_item("default_degree_3d", crate::api::limits::DEFAULT_DEGREE_3D)?;
    d.set_item("max_modes_3d", crate::api::limits::MAX_MODES_3D)?;
    d.set_item("max_mode_degree_3d", crate::api::limits::MAX_MODE_DEGREE_3D)?;
    Ok(d)
}
