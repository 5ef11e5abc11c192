//! The exception hierarchy, declared once and mapped from the core's [`Error`] in one place.

use crate::error::Error;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    swimrs,
    SwimrsError,
    PyValueError,
    "Base class of every swimrs error (a ValueError)."
);
create_exception!(
    swimrs,
    ShapeError,
    SwimrsError,
    "Shape parameters outside the admissible set."
);
create_exception!(
    swimrs,
    SolverError,
    SwimrsError,
    "A numerical solver failed."
);
create_exception!(
    swimrs,
    InputError,
    SwimrsError,
    "An argument is out of range, mis-shaped or not finite."
);
create_exception!(
    swimrs,
    IntegrationError,
    SwimrsError,
    "Time integration failed."
);

impl From<Error> for PyErr {
    fn from(e: Error) -> PyErr {
        match e {
            Error::Shape(m) => ShapeError::new_err(m),
            Error::Solver(m) => SolverError::new_err(m),
            Error::Input(m) => InputError::new_err(m),
            Error::Integration(m) => IntegrationError::new_err(m),
            e @ (Error::Cancelled | Error::Callback(_)) => super::runner::to_py(e),
        }
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SwimrsError", py.get_type::<SwimrsError>())?;
    m.add("ShapeError", py.get_type::<ShapeError>())?;
    m.add("SolverError", py.get_type::<SolverError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("IntegrationError", py.get_type::<IntegrationError>())?;
    Ok(())
}
